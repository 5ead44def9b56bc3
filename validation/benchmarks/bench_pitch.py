"""Benchmark: the stick-fixed family of the Q-domain pitching-moment solution (issue 14).

The four aircraft at their nominal T/W, sea level, 9 effector settings each (evenly across the settings
whose moment trim lies inside the aerodynamic data and below the stall) x 2 ramps (12 and 15 deg): 72
launch-speed searches, each solving eq 2.28 with 2.21 many times, in one ``solve_batch``. Target: < 2 s.
Prints the wall time (best of 3) with the load average and keeps them in
validation/benchmarks/results/bench_pitch.json.
"""

import os

import numpy as np

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import QCase, solve_batch
from qdomain.best import TRIM_SCAN
from qdomain.effector import StickFixed, moment_trim_alpha

from .common import best_of, save

SETTINGS = 9
RAMPS_DEG = (12.0, 15.0)
TARGET_S = 2.0


def trimmable_settings(ac, count=SETTINGS):
    """``count`` settings evenly across the travel's stable moment trims below the stall, rad."""
    eff = ac.pitch.effector
    scan = np.linspace(eff.delta_min_rad, eff.delta_max_rad, TRIM_SCAN)
    alpha = np.array([moment_trim_alpha(ac, d) for d in scan])
    ok = scan[np.isfinite(alpha) & (alpha <= ac.alpha_stall_rad)]
    return np.linspace(ok[0], ok[-1], count)


def family_cases():
    fleet = [load_aircraft(n) for n in shipped_aircraft_names()]
    return [QCase(ac, ac.nominal_tw, r * DEG, StickFixed(float(d))) for ac in fleet
            for d in trimmable_settings(ac) for r in RAMPS_DEG]


def main():
    cases = family_cases()
    sols = solve_batch(cases)
    wall = best_of(lambda: solve_batch(cases), 3)
    feasible = sum(s.feasible for s in sols)
    load = os.getloadavg()
    results = {"cases": len(cases), "feasible": feasible, "wall_s": round(wall, 3), "target_s": TARGET_S,
               "meets_target": wall < TARGET_S, "per_case_ms": round(1e3 * wall / len(cases), 2),
               "loadavg_1_5_15": [round(x, 2) for x in load], "cpus": os.cpu_count()}
    print(f"stick-fixed family: {len(cases)} cases ({feasible} feasible) in {wall:.3f} s (best of 3; target "
          f"< {TARGET_S:g} s: {'met' if wall < TARGET_S else 'NOT met'}); load average {load[0]:.2f}")
    print(f"kept in {save('bench_pitch', results)}")


if __name__ == "__main__":
    main()
