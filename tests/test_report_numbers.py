"""The report's numbers (those in its text) against the solver.

Where the solver agrees within the reading precision, that is the assertion. Where it does not,
the test asserts that the difference is real (beyond the reading precision), that the solver
still gives the value recorded in validation/report_numbers.py (explained in
validation/notes/report-numbers.md), and, for the launch and trim values, that an independent
integrator (tests/reference_q.py) gives the same number: the disagreement is the report's.
"""

from pathlib import Path

import pytest

from tests.reference_q import REPORT_AERO, solve_reference
from validation.report.report_numbers import AGREES, DIFFERS, REPORT_NUMBERS

NOTES = Path(__file__).resolve().parents[1] / "validation" / "notes" / "report-numbers.md"

INDEPENDENT = {  # key -> the same quantity from the reference integrator
    "trim_q_f15": lambda: solve_reference(REPORT_AERO["F-15"], 0.71, 15, "optimum-alpha", alpha_max_deg=15)["q_trim"],
    "case1_launch_q": lambda: solve_reference(REPORT_AERO["F-15"], 0.71, 15, "constant-psi")["q_launch"],
    "case3_trim_q": lambda: solve_reference(REPORT_AERO["F-15"], 0.71, 20, "constant-psi")["q_trim"],
    "case3_launch_q": lambda: solve_reference(REPORT_AERO["F-15"], 0.71, 20, "constant-psi")["q_launch"],
}


@pytest.mark.parametrize("number", REPORT_NUMBERS, ids=lambda n: n.key)
def test_report_number(number):
    value = number.compute()
    if number.status == AGREES:
        assert number.within_precision(value), (number.key, value, number.report_value)
    else:
        assert number.status == DIFFERS
        assert not number.within_precision(value), f"{number.key} now agrees: update the notes"
        assert value == pytest.approx(number.solver_value, rel=1e-5), number.key
        assert number.note
    if number.key in INDEPENDENT:
        assert INDEPENDENT[number.key]() == pytest.approx(value, rel=1e-8)


def test_every_discrepancy_is_written_down():
    notes = NOTES.read_text(encoding="utf-8")
    for number in REPORT_NUMBERS:
        if number.status == DIFFERS:
            assert f"`{number.key}`" in notes, f"{number.key} is not explained in {NOTES.name}"
