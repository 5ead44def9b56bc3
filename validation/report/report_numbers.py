"""The numbers the report states in its text, next to what the solver computes.

Each entry says where the number is, what it is, the report's value and its reading precision
(the report's numbers were read off plots), and whether the solver agrees within that precision.
Where it does not, ``note`` explains what was measured (see validation/notes/report-numbers.md)
and ``solver_value`` records the solver's value, so that a change in the solver shows up.
Nothing here is tuned to match: the solver runs on the report's own data.
"""

from collections.abc import Callable
from dataclasses import dataclass
from functools import cache

import numpy as np
from scipy.optimize import brentq

from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch, OptimumAlpha, QCase, optimum_alpha, solve

AGREES, DIFFERS = "agrees", "differs"


@dataclass(frozen=True)
class ReportNumber:
    key: str
    where: str
    quantity: str
    unit: str
    report_value: float
    reading_precision: float
    compute: Callable[[], float]
    status: str
    note: str = ""
    solver_value: float | None = None

    def difference(self, value: float) -> float:
        return value - self.report_value

    def within_precision(self, value: float) -> bool:
        return abs(value - self.report_value) <= self.reading_precision


@cache
def _f15():
    return load_aircraft("F-15")


def _launch_q(tw, ramp_deg, law):
    return solve(QCase(_f15(), tw, ramp_deg * DEG, law)).q_launch


def _trim_q(tw, ramp_deg, law):
    return solve(QCase(_f15(), tw, ramp_deg * DEG, law)).q_trim


def _theta_deg_at(q):
    sol = solve(QCase(_f15(), 0.71, 15 * DEG, OptimumAlpha(15 * DEG)), q_stop=0.2)
    return float(sol.path.theta_at(q)) / DEG


def _curve_a_alpha_deg():
    """alpha that makes dtheta/dQ = 0 (N = 0) at point A (Q 0.5, theta 0.8 deg), unconstrained."""
    choice = optimum_alpha(_f15().aero, 0.71, 0.0, 0.5, 0.8 * DEG, 30 * DEG)
    return float(choice.alpha_rad) / DEG


def _min_alpha_deg(tw, ramp_deg, law, q_stop=None):
    sol = solve(QCase(_f15(), tw, ramp_deg * DEG, law), q_stop=q_stop)
    return float(np.min(sol.path.alpha_rad)) / DEG


def _min_alpha_over_tw_deg():
    return min(_min_alpha_deg(tw, 15, OptimumAlpha(15 * DEG)) for tw in np.arange(0.6, 2.01, 0.2))


def _switch_q(sol, flag) -> float:
    """Where along a solved path ``flag(q, theta)`` last changes going down from trim: bisection
    between the path samples that bracket it, on the path's own interpolant."""
    p = sol.path
    on = flag(p.q, p.theta_rad)
    k = np.nonzero(on != on[-1])[0].max()  # last sample (from the low-Q end) on the other side
    lo, hi = p.q[k], p.q[k + 1]
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        if flag(np.array([mid]), p.theta_at(np.array([mid])))[0] == on[-1]:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


def _alpha_leaves_max_q(alpha_max_deg, q_stop):
    """Q below which the optimum alpha leaves alpha_max (alpha_trim = alpha_max, T/W 0.71)."""
    law = OptimumAlpha(alpha_max_deg * DEG)
    sol = solve(QCase(_f15(), 0.71, alpha_max_deg * DEG, law), q_stop=q_stop)

    def at_max(q, theta):
        return optimum_alpha(_f15().aero, 0.71, 0.0, q, theta, law.alpha_max_rad).alpha_rad >= law.alpha_max_rad

    return _switch_q(sol, at_max)


def _transition_end_q():
    """Q where the level-flight transition of case (5) (alpha_trim 15, alpha_max 20) ends."""
    law = OptimumAlpha(20 * DEG, 15 * DEG)
    sol = solve(QCase(_f15(), 0.71, 20 * DEG, law))

    def level(q, theta):
        return optimum_alpha(_f15().aero, 0.71, 0.0, q, theta, law.alpha_max_rad).level

    return _switch_q(sol, level)


def _min_tw_positive_accel():
    """Smallest T/W at which the constant-psi 15 deg fly-out accelerates all the way from the ramp (F > 0 at
    launch); below it the aircraft decelerates first (a turning point in the Q domain) down to T/W 0.2,
    where thrust no longer exceeds drag at trim."""
    def margin(tw):
        sol = solve(QCase(_f15(), tw, 15 * DEG, ConstantPitch()))
        return sol.accel_along_g if sol.feasible else -1.0
    return brentq(margin, 0.25, 0.4, xtol=1e-9)


def _normal_accel_at_launch_worst():
    return min(solve(QCase(_f15(), tw, 15 * DEG)).accel_normal_g for tw in np.arange(0.4, 2.01, 0.2))


POINT_TABLE_NOTE = ("the report's points A-D are fitted by T/W 0.828 (rms 0.06 deg, trim Q 0.631), not by the "
                    "stated 0.71 (trim Q 0.656, which the report's own trim value confirms): the table is "
                    "inconsistent with its stated T/W; see notes/report-numbers.md")

REPORT_NUMBERS: tuple[ReportNumber, ...] = (
    ReportNumber("trim_q_f15", "3.2.1, point table", "trim Q, F-15, T/W 0.71, alpha_trim 15 deg", "", 0.66, 0.01,
                 lambda: _trim_q(0.71, 15, OptimumAlpha(15 * DEG)), AGREES),
    ReportNumber("case1_launch_q", "3.2.3 case (1)", "launch Q, F-15, T/W 0.71, constant psi 15 deg", "", 0.32, 0.01,
                 lambda: _launch_q(0.71, 15, ConstantPitch()), DIFFERS,
                 "solver 4.5 % higher; the report's value fits T/W 0.742, not 0.71; a reading of Fig 29/30",
                 0.33428853266),
    ReportNumber("case1_trim_q", "3.2.3 case (1)", "trim Q, F-15, T/W 0.71, constant psi 15 deg", "", 0.66, 0.01,
                 lambda: _trim_q(0.71, 15, ConstantPitch()), AGREES),
    ReportNumber("case3_trim_q", "3.2.3 case (3)", "trim Q, F-15, T/W 0.71, constant psi 20 deg", "", 0.46, 0.01,
                 lambda: _trim_q(0.71, 20, ConstantPitch()), DIFFERS,
                 "closed form (1 - 0.71 sin 20 deg) / C_L(20 deg) = 0.4733; the report's 0.46 fits T/W 0.772",
                 0.47333802082),
    ReportNumber("case3_launch_q", "3.2.3 case (3)", "launch Q, F-15, T/W 0.71, constant psi 20 deg", "", 0.21, 0.01,
                 lambda: _launch_q(0.71, 20, ConstantPitch()), AGREES),
    ReportNumber("case5_transition_q", "3.2.3 case (5)",
                 "Q where alpha reaches 20 deg (end of level transition), alpha_trim 15, alpha_max 20", "", 0.46,
                 0.01, _transition_end_q, DIFFERS,
                 "the transition ends exactly at case (3)/(4)'s trim Q, as the report says; that trim Q is "
                 "0.4733 by the closed form, not 0.46", 0.47333802082),
    ReportNumber("point_a_theta", "3.2.1 point table, A", "theta at Q 0.5, optimum alpha <= 15 deg, T/W 0.71",
                 "deg", 0.8, 0.1, lambda: _theta_deg_at(0.5), DIFFERS, POINT_TABLE_NOTE, 1.4936411),
    ReportNumber("point_b_theta", "3.2.1 point table, B", "theta at Q 0.4, optimum alpha <= 15 deg, T/W 0.71",
                 "deg", 3.1, 0.1, lambda: _theta_deg_at(0.4), DIFFERS, POINT_TABLE_NOTE, 4.6893143),
    ReportNumber("point_c_theta", "3.2.1 point table, C", "theta at Q 0.3, optimum alpha <= 15 deg, T/W 0.71",
                 "deg", 7.9, 0.1, lambda: _theta_deg_at(0.3), DIFFERS, POINT_TABLE_NOTE, 11.471906),
    ReportNumber("point_d_theta", "3.2.1 point table, D", "theta at Q 0.2, optimum alpha <= 15 deg, T/W 0.71",
                 "deg", 18.1, 0.1, lambda: _theta_deg_at(0.2), DIFFERS, POINT_TABLE_NOTE, 31.652999),
    ReportNumber("curve_a_alpha", "3.2.1, curve A", "alpha giving dtheta/dQ = 0 at Q 0.5, theta 0.8 deg", "deg",
                 19.1, 0.1, _curve_a_alpha_deg, AGREES),
    ReportNumber("alpha_max_throughout", "3.2.1", "lowest alpha along the optimum path, alpha <= 15, T/W 0.6-2.0, "
                 "ramp 15 deg ('alpha_max along the entire trajectory')", "deg", 15.0, 1e-6,
                 _min_alpha_over_tw_deg, AGREES),
    ReportNumber("case2_alpha_constant_to", "3.2.3 case (2)", "Q down to which alpha stays at alpha_max 15 deg "
                 "('remains constant at speeds down to as low as Q = 0.20')", "", 0.20, 0.01,
                 lambda: _alpha_leaves_max_q(15, 0.18), AGREES),
    ReportNumber("case4_alpha_constant_to", "3.2.3 case (4)", "Q down to which alpha stays at alpha_max 20 deg "
                 "('remains constant at speeds down to as low as Q = 0.15')", "", 0.15, 0.01,
                 lambda: _alpha_leaves_max_q(20, 0.13), AGREES),
    ReportNumber("min_tw_accel", "3.1.3", "minimum T/W with positive acceleration, F-15, constant psi 15 deg", "",
                 0.4, 0.05, _min_tw_positive_accel, DIFFERS,
                 "'about the minimum' read off Fig 11; the solver keeps F > 0 from the ramp down to T/W 0.30 "
                 "(F at launch is 0.106 g at T/W 0.4), and below it the aircraft still flies out, decelerating "
                 "first", 0.301113612),
    ReportNumber("normal_accel_launch", "3.1.3", "normal acceleration leaving the ramp, constant psi 15 deg, "
                 "T/W 0.4-2.0 (most negative)", "g", -1.0, 0.1, _normal_accel_at_launch_worst, AGREES),
)
