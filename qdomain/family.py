"""Families of solutions: the report's two kinds of program run (report section 2.5).

One aircraft over a list of T/W at a fixed ramp, or over a list of ramp angles at a fixed T/W;
each family is one vectorized batch.
"""

from collections.abc import Sequence
from dataclasses import dataclass, replace

import pandas as pd

from aircraft import InputError, load_aircraft, shipped_aircraft_names
from aircraft.constants import DEG

from .laws import ConstantPitch, OptimumAlpha
from .pitch import check_max_sink
from .solver import QCase, QSolution, check_sink_allowed, solve_batch

FAMILY_COLUMNS = ["tw", "ramp_deg", "law", "feasible", "q_launch", "q_trim", "v_launch_kt_q", "v_trim_kt",
                  "alpha_launch_deg", "accel_along_g", "accel_normal_g", "dtheta_dq", "distance_to_trim_ft",
                  "time_to_trim_s", "reason"]


def tw_family(base: QCase, tw_values: Sequence[float], **solve_kwargs) -> list[QSolution]:
    """``base`` with its T/W replaced by each value (same ramp, law and condition)."""
    return solve_batch([replace(base, tw=float(tw)) for tw in tw_values], **solve_kwargs)


def ramp_family(base: QCase, ramp_values_rad: Sequence[float], **solve_kwargs) -> list[QSolution]:
    """``base`` with its ramp angle replaced by each value (radians). A constant-psi law with
    psi unset flies psi = ramp angle for each, as the report does."""
    return solve_batch([replace(base, ramp_rad=float(r)) for r in ramp_values_rad], **solve_kwargs)


def family_frame(solutions: Sequence[QSolution]) -> pd.DataFrame:
    """One row per solution, units in the column names (with a sink allowed, each launch path's ``sink_ft``; None
    for an infeasible member)."""
    summaries = [s.summary() for s in solutions]
    extra = [k for k in EFFECTOR_COLUMNS if summaries and k in summaries[0]]
    sink = ["sink_ft"] if any("sink_ft" in row for row in summaries) else []
    columns = extra + FAMILY_COLUMNS[:-1] + sink + FAMILY_COLUMNS[-1:]
    rows = [{k: row.get(k) for k in columns} for row in summaries]
    return pd.DataFrame(rows, columns=columns)


VARIES = ("tw", "ramp", "elevator", "q-exit")
EFFECTOR_VARIES = ("elevator", "q-exit")  # of a stick-fixed law: its setting (deg), its exit pitch rate (deg/s)
EFFECTOR_COLUMNS = ["elevator_deg", "q_exit_deg_s"]


def effector_family(base: QCase, vary: str, values: Sequence[float], **solve_kwargs) -> list[QSolution]:
    """``base`` (a stick-fixed case) with its effector setting (``vary="elevator"``, deg) or its exit pitch rate
    (``"q-exit"``, deg/s) replaced by each value."""
    law = base.law
    if not hasattr(law, "with_delta"):
        raise InputError(f"`vary` {vary} varies the stick-fixed law's setting or exit rate, not law {law.name}")
    laws = ([law.with_delta(v * DEG) for v in values] if vary == "elevator"
            else [replace(law.with_delta(law.delta_rad), q_exit_rad_s=v * DEG) for v in values])
    return solve_batch([replace(base, law=x) for x in laws], **solve_kwargs)


@dataclass(frozen=True)
class Family:
    """A family of solutions: ``base`` with one parameter (``vary``: "tw" or "ramp") set to each value
    (T/W, or ramp angles in deg). Infeasible members are solutions with their reason."""

    base: QCase
    vary: str
    values: tuple[float, ...]
    solutions: tuple[QSolution, ...]

    def to_frame(self) -> pd.DataFrame:
        return family_frame(self.solutions)


def solve_family(base: QCase, vary: str, values: Sequence[float], **solve_kwargs) -> Family:
    """The report's two kinds of run: ``base`` over a list of T/W (``vary="tw"``) or of ramp angles in
    degrees (``vary="ramp"``; a constant-psi law with psi unset flies psi = each ramp angle).

    Parameters
    ----------
    base : QCase
        The case whose T/W or ramp angle is replaced.
    vary : {"tw", "ramp", "elevator", "q-exit"}
    values : sequence of float
        T/W values, ramp angles in degrees, or (a stick-fixed law) effector settings in degrees or exit pitch
        rates in deg/s.

    Returns
    -------
    Family
        The solutions in the order of ``values``; ``.to_frame()`` for pandas.
    """
    if vary not in VARIES:
        raise InputError(f"`vary` {vary!r} is not allowed: one of {', '.join(VARIES)}")
    values = tuple(float(v) for v in values)
    # the sink allowance's errors are its own, not those of a member of `values`
    check_max_sink(solve_kwargs.get("max_sink_ft", 0.0))
    check_sink_allowed([base.law], solve_kwargs.get("max_sink_ft", 0.0))
    try:
        sols = (tw_family(base, values, **solve_kwargs) if vary == "tw"
                else effector_family(base, vary, values, **solve_kwargs) if vary in EFFECTOR_VARIES
                else ramp_family(base, [v * DEG for v in values], **solve_kwargs))
    except InputError as exc:  # a member out of range: say it came from the list of values
        raise InputError(f"`values`: {exc}") from None
    return Family(base, vary, values, tuple(sols))



def headline_cases(ramp_rad: float) -> list[QCase]:
    """The headline analysis: each shipped aircraft at its nominal T/W and weight, sea level, both
    laws (constant psi = ramp angle; optimum alpha with alpha_max = alpha_trim = 15 deg)."""
    laws = (ConstantPitch(), OptimumAlpha())
    return [QCase(ac, ac.nominal_tw, ramp_rad, law)
            for ac in map(load_aircraft, shipped_aircraft_names()) for law in laws]
