"""Benchmark: fly-outs per second of the batch RK4 engine, and the step it can afford.

`python -m validation.benchmarks.bench_sim` (or `make bench`) prints, and keeps in
validation/benchmarks/results/bench_sim.json:
1. the launch speed (F-16, T/W 0.57, 15 deg ramp, default controller) against the step dt,
   relative to its dt -> 0 limit (dt = 0.0025 s), for both laws: the accuracy a step buys;
2. fly-outs per second for batches of 1, 1,000 and 100,000 runs, each flown for 15 s of
   simulated time (no early stop), default controller, constant psi, at the benchmark step and at
   the default step, in one process and (100,000) in two worker processes; peak memory of each
   measurement (its own fresh process, so the numbers do not mix).
"""

import json
import subprocess
import sys
import time

from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch, OptimumAlpha
from sim import DT_S, Flyout, PitchController, launch_speeds

from .common import save

BENCH_DT_S = 0.05
LIMIT_DT_S = 0.0025
STEPS_S = (0.1, 0.05, 0.02, 0.01)
BATCHES = (1, 1000, 100_000)

_WORKER = r"""
import json, resource, sys, time
from concurrent.futures import ProcessPoolExecutor
import numpy as np
from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch
from sim import Flyout, PitchController, Runs, fly_rk4

def fly(args):
    n, dt, lo = args
    ac = load_aircraft("F-16")
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), t_max_s=15.0)
    runs = Runs.nominal(fo, np.linspace(100.0, 130.0, n) + lo)
    res = fly_rk4(fo, runs, dt=dt, stop_when_done=False)
    return int(np.sum(np.isfinite(res.metrics.min_theta_rad)))

n, dt, workers = int(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3])
t0 = time.perf_counter()
if workers == 1:
    done = fly((n, dt, 0.0))
else:
    parts = [(n // workers + (i < n % workers), dt, 0.001 * i) for i in range(workers)]
    with ProcessPoolExecutor(workers) as pool:
        done = sum(pool.map(fly, parts))
wall = time.perf_counter() - t0
peak = max(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,
           resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)
print(json.dumps({"runs": n, "dt_s": dt, "workers": workers, "wall_s": wall, "flown": done,
                  "peak_rss_mb": peak / 1024}))
"""


def step_convergence():
    ac = load_aircraft("F-16")
    out = {}
    for law in (ConstantPitch(), OptimumAlpha(15 * DEG)):
        fo = Flyout(ac, 15 * DEG, law, PitchController())
        limit = launch_speeds(fo, [0.57], dt=LIMIT_DT_S, rel_tol=1e-10)[0].v_launch_kt
        rows = {}
        for dt in STEPS_S:
            v = launch_speeds(fo, [0.57], dt=dt, rel_tol=1e-10)[0].v_launch_kt
            rows[str(dt)] = {"v_launch_kt": v, "rel_error": v / limit - 1}
        out[law.name] = {"limit_dt_s": LIMIT_DT_S, "v_limit_kt": limit, "steps": rows}
    return out


def throughput(n, dt, workers):
    proc = subprocess.run([sys.executable, "-c", _WORKER, str(n), str(dt), str(workers)], capture_output=True,
                          text=True, check=True)
    r = json.loads(proc.stdout.strip().splitlines()[-1])
    r["flyouts_per_s"] = n / r["wall_s"]
    return r


def main():
    t0 = time.perf_counter()
    conv = step_convergence()
    print("launch speed against the RK4 step (F-16, T/W 0.57, ramp 15 deg, default controller)")
    print(f"{'law':14s} {'dt (s)':>7s} {'V launch (kt)':>14s} {'rel. to dt->0':>14s}")
    for law, c in conv.items():
        for dt, row in c["steps"].items():
            print(f"{law:14s} {float(dt):7.3f} {row['v_launch_kt']:14.7f} {row['rel_error']:14.2e}")
    runs = []
    print("\nfly-outs per second (15 s simulated each, default controller, constant psi)")
    print(f"{'runs':>8s} {'dt (s)':>7s} {'workers':>8s} {'wall (s)':>9s} {'fly-outs/s':>11s} {'peak RSS (MB)':>14s}")
    configs = [(n, BENCH_DT_S, 1) for n in BATCHES] + [(BATCHES[-1], BENCH_DT_S, 2), (BATCHES[-1], DT_S, 1),
                                                         (BATCHES[-1], DT_S, 2)]
    for n, dt, workers in configs:
        r = throughput(n, dt, workers)
        runs.append(r)
        print(f"{n:8d} {dt:7.3f} {workers:8d} {r['wall_s']:9.2f} {r['flyouts_per_s']:11.0f} {r['peak_rss_mb']:14.0f}")
    path = save("bench_sim", {"step_convergence": conv, "throughput": runs, "bench_dt_s": BENCH_DT_S,
                              "default_dt_s": DT_S, "elapsed_s": time.perf_counter() - t0})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
