"""Benchmark: Monte Carlo runs per second and peak memory, against JSBSim flying the same flight.

`python -m validation.benchmarks.bench_montecarlo` (part of `make bench`) prints, and keeps in
validation/benchmarks/results/bench_montecarlo.json:
- runs per second and peak memory of `montecarlo.run_study` for N = 10^4, 10^5, 10^6 (F-16, T/W 0.57,
  15 deg ramp, constant psi, default controller, nominal exit 5 kt above the Q-domain launch speed,
  errors 3 % thrust, 2 % weight, 3 kt, 5 C; two local worker processes; every run written to Parquet;
  each N in a fresh process, so its peak memory is its own: the parent's and the largest worker's);
- the same flight flown by JSBSim (the model generated from the same aircraft file, pitch loop closed
  from Python with sim's controller, dt 1/120 s), one process per core; and, as a lower bound on
  JSBSim's cost, JSBSim stepping alone (the generated model with its own exact attitude hold, one
  instance re-initialised per fly-out, nothing in Python but run(), for the flight's duration);
- the ratios.
"""

import json
import subprocess
import sys
import time

from sim import DT_S

from .bench_sim import BENCH_DT_S
from .common import save

SIZES = (10_000, 100_000, 1_000_000)
WORKERS = 2

_MC = r"""
import json, resource, sys, tempfile, time
from pathlib import Path
from aircraft import DEG, SEA_LEVEL, load_aircraft
from montecarlo import ErrorModel, Study, run_study
from qdomain import ConstantPitch, QCase, solve
from sim import Flyout, PitchController
n, workers, dt = int(sys.argv[1]), int(sys.argv[2]), float(sys.argv[3])
ac = load_aircraft("F-16")
v_q = solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), max_sink_ft=0.0)
study = Study(fo, 0.57, ac.weight_lb, SEA_LEVEL, v_q + 5.0, ErrorModel(0.03, 0.02, 3.0, 5.0), n, seed=1, dt_s=dt)
with tempfile.TemporaryDirectory() as tmp:
    t0 = time.perf_counter()
    res = run_study(study, workers=workers, out=Path(tmp) / "runs.parquet")
    wall = time.perf_counter() - t0
    size_mb = (Path(tmp) / "runs.parquet").stat().st_size / 2**20
ru = resource.getrusage
print(json.dumps({"runs": n, "workers": workers, "dt_s": dt, "wall_s": wall, "runs_per_s": n / wall,
                  "p_fail": res.summary["p_fail"], "parquet_mb": size_mb,
                  "peak_rss_parent_mb": ru(resource.RUSAGE_SELF).ru_maxrss / 1024,
                  "peak_rss_largest_worker_mb": ru(resource.RUSAGE_CHILDREN).ru_maxrss / 1024}))
"""

_JSBSIM = r"""
import json, sys, time
from concurrent.futures import ProcessPoolExecutor
import numpy as np

def setup():
    from aircraft import DEG, load_aircraft
    from qdomain import ConstantPitch, QCase, solve
    from sim import Flyout, Ideal, PitchController, Runs, fly_rk4
    ac = load_aircraft("F-16")
    v_q = solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    t_end = float(fly_rk4(fo, Runs.nominal(fo, [v_q + 5.0], 0.57)).metrics.t_end_s[0])
    return ac, v_q, fo, Flyout(ac, 15 * DEG, ConstantPitch(), Ideal()), t_end

def fly_with_controller(args):
    count, offset = args
    from validation.jsbsim.fly import fly as jsbsim_fly
    ac, v_q, fo, _, _ = setup()
    jsbsim_fly(fo, [v_q + 5.0], 0.57)  # model written and loaded once before the clock starts
    t0 = time.perf_counter()
    done = 0
    for k in range(0, count, 8):
        speeds = v_q + 5.0 + 0.01 * (offset + np.arange(k, min(count, k + 8)))
        done += len(jsbsim_fly(fo, speeds, 0.57))
    return done, time.perf_counter() - t0

def fly_alone(args):
    count, offset = args
    from aircraft import SEA_LEVEL
    from sim import Runs
    from validation.jsbsim.fly import JsbsimSetup, open_sessions
    from validation.jsbsim.session import write_aircraft
    ac, v_q, _, hold, t_end = setup()
    js = JsbsimSetup()
    files = write_aircraft(ac, js.planet, "hold")
    fdm = open_sessions(hold, Runs.nominal(hold, [v_q + 5.0], 0.57), js, files, SEA_LEVEL)[0].fdm
    steps = int(round(t_end / js.dt_s))
    t0 = time.perf_counter()
    for _ in range(count):  # one instance re-initialised per fly-out, nothing in Python but run()
        fdm.run_ic()
        for _ in range(steps):
            fdm.run()
    return count, time.perf_counter() - t0

mode, count, workers = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
fun = fly_with_controller if mode == "controller" else fly_alone
with ProcessPoolExecutor(workers) as pool:
    parts = list(pool.map(fun, [(count, 1000 * i) for i in range(workers)]))
flown = sum(p[0] for p in parts)
slowest = max(p[1] for p in parts)  # the processes fly side by side: the wall time is the slowest's
print(json.dumps({"mode": mode, "flyouts": flown, "workers": workers, "wall_s": slowest,
                  "flyouts_per_s": flown / slowest}))
"""


def _run(code, *args):
    proc = subprocess.run([sys.executable, "-c", code, *map(str, args)], capture_output=True, text=True, check=True)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main():
    t0 = time.perf_counter()
    print(f"Monte Carlo (F-16, constant psi, default controller, {WORKERS} workers, every run to Parquet)")
    print(f"{'runs':>9s} {'dt (s)':>7s} {'wall (s)':>9s} {'runs/s':>9s} {'peak RSS parent (MB)':>21s} "
          f"{'largest worker (MB)':>20s}")
    mc = []
    # The default step, then the step bench_sim.py shows this flight affords (launch speed within 4e-10).
    for n, dt in [(n, DT_S) for n in SIZES] + [(SIZES[-1], BENCH_DT_S)]:
        r = _run(_MC, n, WORKERS, dt)
        mc.append(r)
        print(f"{n:9d} {dt:7.3f} {r['wall_s']:9.2f} {r['runs_per_s']:9.0f} {r['peak_rss_parent_mb']:21.0f} "
              f"{r['peak_rss_largest_worker_mb']:20.0f}")
    js = [_run(_JSBSIM, "controller", 48, WORKERS), _run(_JSBSIM, "alone", 400, WORKERS)]
    print("\nJSBSim, the same flight, one process per core")
    for r in js:
        what = ("generated model, sim's controller closed from Python each step (the cross-check's way)"
                if r["mode"] == "controller" else
                "generated model with its own exact attitude hold, one instance reused, only run() in the loop")
        print(f"  {what}: {r['flyouts']} fly-outs in {r['wall_s']:.2f} s, {r['flyouts_per_s']:.0f} fly-outs/s")
    best = max(r["runs_per_s"] for r in mc if r["dt_s"] == DT_S)
    ratios = {r["mode"]: best / r["flyouts_per_s"] for r in js}
    fast = max(r["runs_per_s"] for r in mc if r["dt_s"] == BENCH_DT_S)
    ratios.update({f"{k}_at_{BENCH_DT_S:g}_s": fast / v for k, v in
                   ((r["mode"], r["flyouts_per_s"]) for r in js)})
    print(f"\nratio, Monte Carlo engine over JSBSim: {ratios['controller']:.0f}x (same flight, same controller), "
          f"{ratios['alone']:.0f}x (JSBSim stepping alone, its lower bound); at dt {BENCH_DT_S:g} s: "
          f"{fast / js[0]['flyouts_per_s']:.0f}x and {fast / js[1]['flyouts_per_s']:.0f}x")
    path = save("bench_montecarlo", {"montecarlo": mc, "jsbsim": js, "ratio": ratios,
                                     "elapsed_s": time.perf_counter() - t0})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
