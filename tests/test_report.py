"""The cross-validation report on a reduced grid: the page, its tables, and marks computed from them that
can fail: every check's range is tightened (or widened) in turn, and its mark flips."""

import re

import numpy as np
import pandas as pd
import pytest

from tests.keys import columns_not_in_vocabulary
from validation.report.checks import DIFFERS, FAIL, PASS
from validation.report.page import write_report

pytestmark = [pytest.mark.slow, pytest.mark.jsbsim, pytest.mark.xdist_group("report")]


@pytest.fixture(scope="module")
def data(quick_report):
    return quick_report[0]


def test_page_and_tables(data, tmp_path):
    res = write_report(data, tmp_path)
    page = res.html_path.read_text(encoding="utf-8")
    assert page.startswith("<!DOCTYPE html>") and page.rstrip().endswith("</html>")
    assert not re.search(r"""(src|href)=["'](https?:)?//""", page)  # self-contained: nothing fetched
    assert page.count("data:image/png;base64,") >= 5
    for section in ("Q domain against time domain", "Time domain against JSBSim", "own numbers against the solver",
                    "Stock JSBSim F-16", "Monte Carlo", "figures, from the Q-domain solver", "Versions", "numpy",
                    "scipy", "jsbsim", "turning point", "Stick fixed: the pitching-moment equation"):
        assert section in page
    for path in res.csv_paths:
        assert len(pd.read_csv(path)) > 0, path.name
        assert columns_not_in_vocabulary(path) == [], path.name
    assert res.passed, [r for r in res.rows if r["result"] == FAIL]


def test_headline_counts_pass_differ_and_fail(data, tmp_path):
    """Known disagreements with the report are 'differs, explained', with their explanation, and counted as
    such; they are never folded into 'pass'."""
    res = write_report(data, tmp_path)
    marks = [r["result"] for r in res.rows]
    n_pass, n_diff = marks.count(PASS), marks.count(DIFFERS)
    assert n_diff >= 6 and n_pass > n_diff and FAIL not in marks
    assert f"{n_pass} pass, {n_diff} differ with explanation, 0 fail" in res.html_path.read_text(encoding="utf-8")
    for r in res.rows:
        assert (r["result"] == DIFFERS) == bool(r["explanation"]), r
        assert " " in r["check"] and not re.fullmatch(r"[a-z0-9_.]+", r["check"]), r["check"]  # words, not keys


def test_every_mark_can_flip(data, tmp_path):
    """Each check's range, tightened past its value, turns that mark (and only it) to FAIL; a known
    disagreement's range widened to its value turns it to pass."""
    base = {r["key"]: r["result"] for r in write_report(data, tmp_path / "base").rows}
    for check in data.checks:
        v = check.value
        if base[check.key] == PASS:
            low, high = data.tolerances[check.key]
            tight = (None, v - 1.0 - abs(v)) if high is not None else (v + 1.0 + abs(v), None)
        else:
            tight = (None, v * (1 + 1e-9) + 1e-300)
        rows = {r["key"]: r["result"] for r in write_report(data, tmp_path / "t", {check.key: tight}).rows}
        assert rows[check.key] == (FAIL if base[check.key] == PASS else PASS), check.name
        assert all(rows[k] == base[k] for k in rows if k != check.key)


def test_marks_are_computed_from_the_numbers_on_the_page(data, tmp_path):
    write_report(data, tmp_path / "ok")
    grid = pd.read_csv(tmp_path / "ok" / "time_vs_q.csv")
    checks = pd.read_csv(tmp_path / "ok" / "checks.csv")
    ideal = checks[checks["key"] == "time.ideal_vs_q"].iloc[0]
    assert ideal["value"] == pytest.approx(np.nanmax(np.abs(grid["gap_ideal"])), rel=1e-9)
    turning = pd.read_csv(tmp_path / "ok" / "time_vs_q_turning.csv")
    assert (turning["accel_along_g_at_launch"] < 0).all() and (turning["q_min_on_path"] < turning["q_launch"]).all()


def test_a_known_disagreement_fails_when_its_number_moves(data, tmp_path):
    """'differs, explained' holds only while the solver gives the value its explanation was written for."""
    from dataclasses import replace
    differing = [c for c in data.checks if c.explanation is not None]
    moved = replace(differing[0], explanation=replace(differing[0].explanation,
                                                      current=differing[0].explanation.recorded * 1.01))
    assert differing[0].result(data.tolerances) == DIFFERS and moved.result(data.tolerances) == FAIL
