"""The best fixed effector setting: the stick-fixed setting with the lowest launch speed (issue 14)."""

import math
from dataclasses import dataclass, replace

import numpy as np

from aircraft.constants import DEG

from .effector import moment_trim_alpha
from .solution import QSolution
from .solver import solve_batch

BEST_POINTS = 9  # settings per level of the best-setting search
BEST_LEVELS = 4  # levels: the bracket shrinks by (BEST_POINTS - 1) / 2 at each
TRIM_SCAN = 201  # settings scanned over the travel for a moment trim below the stall


@dataclass(frozen=True)
class BestSetting:
    """The stick-fixed setting with the lowest launch speed over the effector's travel (radians, kt):
    the solution there, the bracket searched last, how many cases were solved, and the flatness: the
    launch-speed rise 1 deg either side of the optimum (NaN where that side cannot fly)."""

    solution: QSolution
    delta_rad: float
    bracket_rad: tuple[float, float]
    trimmable_rad: tuple[float, float]
    evaluations: int
    rise_1deg_kt: tuple[float, float]

    def summary(self) -> dict:
        return {"elevator_best_bracket_deg": [b / DEG for b in self.bracket_rad],
                "elevator_trimmable_deg": [b / DEG for b in self.trimmable_rad],
                "elevator_search_cases": self.evaluations,
                "launch_rise_1deg_below_kt": self.rise_1deg_kt[0], "launch_rise_1deg_above_kt": self.rise_1deg_kt[1]}


def _trims(aircraft, delta_rad: float) -> bool:
    alpha = moment_trim_alpha(aircraft, delta_rad)
    return math.isfinite(alpha) and alpha <= aircraft.alpha_stall_rad


def _trim_edge(aircraft, inside_rad: float, outside_rad: float | None, xtol_rad: float = 1e-10) -> float:
    """Where the settings that trim below the stall end, between a scanned setting that does (``inside_rad``)
    and its neighbour that does not (None: the end of the travel, which is then the edge): bisection (one
    crossing between the two assumed, as between any two samples of the scan)."""
    if outside_rad is None:
        return inside_rad
    while abs(outside_rad - inside_rad) > xtol_rad:
        mid = 0.5 * (inside_rad + outside_rad)
        inside_rad, outside_rad = (mid, outside_rad) if _trims(aircraft, mid) else (inside_rad, mid)
    return inside_rad


def best_stick_fixed(case, **solve_kwargs) -> BestSetting:
    """The fixed effector setting that gives the lowest launch speed (a bounded scalar search over the travel).

    Bracketing: the settings whose moment trim lies inside the aerodynamic data and below the stall are
    found on a scan of the travel (TRIM_SCAN settings); the launch speed is solved at BEST_POINTS settings
    evenly across that interval (one batch), the bracket becomes the two grid cells around the lowest, and so
    on for BEST_LEVELS levels (a grid refinement: the minimum need not be smooth where a stall or a failure
    bounds it). When no setting flies, the solution returned is infeasible with its reason.

    Parameters
    ----------
    case : QCase
        A stick-fixed case; its setting is replaced.

    Returns
    -------
    BestSetting
    """

    ac = case.aircraft
    eff = ac.pitch.effector
    scan = np.linspace(eff.delta_min_rad, eff.delta_max_rad, TRIM_SCAN)
    alphas = np.array([moment_trim_alpha(ac, d) for d in scan])
    ok = np.isfinite(alphas) & (alphas <= ac.alpha_stall_rad)
    law0 = case.law
    if not ok.any():
        sol = solve_batch([replace(case, law=law0.with_delta(float(scan[TRIM_SCAN // 2])))], **solve_kwargs)[0]
        return BestSetting(sol, float("nan"), (eff.delta_min_rad, eff.delta_max_rad), (math.nan, math.nan),
                           1, (math.nan, math.nan))
    k = np.nonzero(ok)[0]
    step = scan[1] - scan[0]
    lo, hi = max(eff.delta_min_rad, scan[k[0]] - step), min(eff.delta_max_rad, scan[k[-1]] + step)
    trimmable = (_trim_edge(ac, float(scan[k[0]]), float(scan[k[0] - 1]) if k[0] > 0 else None),
                 _trim_edge(ac, float(scan[k[-1]]), float(scan[k[-1] + 1]) if k[-1] + 1 < scan.size else None))
    evaluations = 0
    best = None
    for _ in range(BEST_LEVELS):
        grid = np.linspace(lo, hi, BEST_POINTS)
        sols = solve_batch([replace(case, law=law0.with_delta(float(d))) for d in grid], **solve_kwargs)
        evaluations += grid.size
        v = np.array([s.v_launch_kt if s.feasible else np.inf for s in sols])
        j = int(np.argmin(v))
        if not np.isfinite(v[j]):
            break
        best = (sols[j], float(grid[j]))
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]
    if best is None:
        sol = solve_batch([replace(case, law=law0.with_delta(float(np.mean(trimmable))))], **solve_kwargs)[0]
        return BestSetting(sol, float("nan"), (float(lo), float(hi)), trimmable, evaluations + 1,
                           (math.nan, math.nan))
    sol, d = best
    side = solve_batch([replace(case, law=law0.with_delta(x)) for x in (d - DEG, d + DEG)
                        if eff.delta_min_rad <= x <= eff.delta_max_rad], **solve_kwargs)
    rises = [s.v_launch_kt - sol.v_launch_kt if s.feasible else math.nan for s in side]
    if d - DEG < eff.delta_min_rad:
        rises.insert(0, math.nan)
    if len(rises) < 2:
        rises.append(math.nan)
    return BestSetting(sol, d, (float(lo), float(hi)), trimmable, evaluations + len(side), (rises[0], rises[1]))
