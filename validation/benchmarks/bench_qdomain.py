"""Benchmark: the report's whole family of Q-domain solutions (`make bench`).

Two sets, both laws, the four aircraft at sea level:
- report: what the report's programs run (T/W 0.4..2.0 at a 15 deg ramp, and ramps 6..20 deg at
  the nominal T/W), 136 cases;
- product: every T/W x every ramp, 576 cases.
Prints wall times (best of 5) and keeps them in validation/benchmarks/results/bench_qdomain.json.
"""

import numpy as np

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve_batch

from .common import best_of, save

TW_VALUES = np.round(np.arange(0.4, 2.001, 0.2), 6)
RAMPS_DEG = np.arange(6, 21, 2)


def family_cases():
    fleet = [load_aircraft(n) for n in shipped_aircraft_names()]
    laws = (ConstantPitch(), OptimumAlpha(15 * DEG))
    report = ([QCase(ac, tw, 15 * DEG, law) for ac in fleet for tw in TW_VALUES for law in laws]
              + [QCase(ac, ac.nominal_tw, r * DEG, law) for ac in fleet for r in RAMPS_DEG for law in laws])
    product = [QCase(ac, tw, r * DEG, law) for ac in fleet for tw in TW_VALUES for r in RAMPS_DEG for law in laws]
    return report, product


def main():
    report, product = family_cases()
    results = {}
    print(f"{'set':8s} {'cases':>6s} {'feasible':>9s} {'wall (s)':>9s} {'per case (ms)':>14s}")
    for name, cases in (("report", report), ("product", product)):
        sols = solve_batch(cases)
        wall = best_of(lambda cases=cases: solve_batch(cases), 5)
        feasible = sum(s.feasible for s in sols)
        results[name] = {"cases": len(cases), "feasible": feasible, "wall_s": round(wall, 4),
                         "per_case_ms": round(1e3 * wall / len(cases), 3)}
        print(f"{name:8s} {len(cases):6d} {feasible:9d} {wall:9.3f} {1e3 * wall / len(cases):14.2f}")
    print(f"kept in {save('bench_qdomain', results)}")


if __name__ == "__main__":
    main()
