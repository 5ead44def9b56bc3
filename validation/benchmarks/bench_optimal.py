"""Benchmark: one optimal-control solve per aircraft (nominal T/W, ramp 12 deg, default mesh; `make bench`).

For each: the warm start (the default controller's launch-speed search and its fly-out), the IPOPT solve
(iterations, status, wall time) and the minimum launch speed. The target: a solve under 60 s on this machine.
Keeps the numbers, with the load average, in validation/benchmarks/results/bench_optimal.json.
"""

import os
import time

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from optimal import OptimalCase, solve_optimal, warm_start
from qdomain import OptimumAlpha
from sim import Flyout

from .common import save

RAMP_DEG = 12.0
TARGET_S = 60.0


def main():
    results = {"ramp_deg": RAMP_DEG, "target_s": TARGET_S, "loadavg_before": os.getloadavg()[0], "aircraft": {}}
    print(f"{'aircraft':8s} {'warm (s)':>9s} {'solve (s)':>10s} {'iterations':>10s} {'V optimal (kt)':>15s}  status")
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        case = OptimalCase(Flyout(ac, RAMP_DEG * DEG, OptimumAlpha()), ac.nominal_tw)
        t0 = time.perf_counter()
        warm = warm_start(case)
        t_warm = time.perf_counter() - t0
        sol = solve_optimal(case, warm)
        results["aircraft"][ac.name] = {
            "tw": ac.nominal_tw, "nodes": case.mesh.intervals, "warm_start_s": round(t_warm, 3),
            "solve_s": round(sol.solve_time_s, 3), "iterations": sol.iterations, "status": sol.status,
            "v_launch_kt_optimal": sol.v_launch_kt if sol.found else None,
            "under_target": sol.solve_time_s + t_warm < TARGET_S}
        print(f"{ac.name:8s} {t_warm:9.2f} {sol.solve_time_s:10.2f} {sol.iterations:10d} {sol.v_launch_kt:15.3f}  "
              f"{sol.status}")
    results["loadavg_after"] = os.getloadavg()[0]
    print(f"load average {results['loadavg_before']:.2f} before, {results['loadavg_after']:.2f} after")
    print(f"kept in {save('bench_optimal', results)}")


if __name__ == "__main__":
    main()
