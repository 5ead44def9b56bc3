"""Benchmark: the compiled kernel against the numpy engine, JSBSim and the machine's bound.

`python -m validation.benchmarks.bench_kernel [--rounds 3]` (part of `make bench`) prints, and keeps in
validation/benchmarks/results/bench_kernel.json:
1. fly-outs per second, F-16, T/W 0.57, ramp 15 deg, default controller, dt 0.02 s, every run flown for 15 s
   (no early stop): the kernel on 1 and 2 threads and the numpy engine on 1 process, constant psi and optimum
   alpha; each configuration in its own fresh process (compile cache warm), the configurations interleaved
   round after round, the best of the rounds kept; the ratios come from the same run;
2. a seeded `skijump montecarlo` of 10^6 runs from the command line (start-up, cache warm, every run written
   to Parquet, 2 workers): wall time and peak memory;
3. JSBSim stepping the same flight alone (bench_montecarlo's rig: in-model attitude hold, one instance reused),
   one process, in the same run, and the kernel's ratio to it per core;
4. the first-ever start: the same small fly-out with an empty compile cache (NUMBA_CACHE_DIR a new folder);
5. the fraction of the exact-IEEE divider/square-root bound (about 50,000 fly-outs/s per core, from the
   performance study) reached per core.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from .bench_montecarlo import _JSBSIM
from .common import save

BOUND_PER_CORE = 50_000.0
"""Fly-outs/s per core that this machine's divider and square-root rates allow an exact-IEEE kernel (constant
psi, dt 0.02 s, 15 s; the performance study's count of 34 divides and 5 square roots a run-step)."""

_FLY = r"""
import json, sys, time
import numpy as np
from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch, OptimumAlpha
from sim import Flyout, PitchController, Runs, fly_batch
law, engine, n, threads = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
fo = Flyout(load_aircraft("F-16"), 15 * DEG, ConstantPitch() if law == "constant-psi" else OptimumAlpha(15 * DEG),
            PitchController(), t_max_s=15.0)
runs = Runs.nominal(fo, np.linspace(100.0, 130.0, n) if law == "constant-psi" else np.linspace(90.0, 130.0, n))
fly_batch(fo, Runs.nominal(fo, [110.0]), engine=engine)  # loads the compiled kernel (cache warm) before the clock
t0 = time.perf_counter()
met = fly_batch(fo, runs, dt=0.02, engine=engine, stop_when_done=False, threads=threads)
wall = time.perf_counter() - t0
print(json.dumps({"law": law, "engine": engine, "runs": n, "threads": threads, "wall_s": wall,
                  "flyouts_per_s": n / wall}))
"""

_COLD = r"""
import time
t0 = time.perf_counter()
import numpy as np
from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch
from sim import Flyout, PitchController, Runs, fly_batch
fo = Flyout(load_aircraft("F-16"), 15 * DEG, ConstantPitch(), PitchController())
fly_batch(fo, Runs.nominal(fo, [110.0]), engine="compiled")
print(time.perf_counter() - t0)
"""

CONFIGS = [("constant-psi", "compiled", 20_000, 1), ("constant-psi", "compiled", 40_000, 2),
           ("constant-psi", "numpy", 10_000, 1), ("optimum-alpha", "compiled", 4_000, 1),
           ("optimum-alpha", "compiled", 8_000, 2), ("optimum-alpha", "numpy", 400, 1)]

MC_ARGS = ["montecarlo", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
           "--margin-kt", "5", "--runs", "1000000", "--seed", "1", "--thrust-error-sigma", "0.03",
           "--weight-error-sigma", "0.02", "--speed-error-sigma-kt", "3", "--temp-offset-sigma-c", "5",
           "--workers", "2", "--quiet", "--json"]


def _json_run(args, env=None):
    proc = subprocess.run(args, capture_output=True, text=True, check=True, env=env)
    return json.loads(proc.stdout.strip().splitlines()[-1])


def load() -> list[float]:
    return list(os.getloadavg())


def monte_carlo_1e6(folder: Path) -> dict:
    """The command line, timed from outside (start-up included), with its peak memory."""
    out = folder / "runs.parquet"
    code = ("import json, resource, subprocess, sys, time; t0 = time.perf_counter(); "
            "p = subprocess.run(sys.argv[1:], capture_output=True, text=True, check=True); "
            "wall = time.perf_counter() - t0; "
            "print(json.dumps({'wall_s': wall, 'peak_rss_mb': resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss"
            " / 1024, 'summary': json.loads(p.stdout)}))")
    skijump = str(Path(sys.executable).with_name("skijump"))
    r = _json_run([sys.executable, "-c", code, skijump, *MC_ARGS, "--out", str(out)])
    s = r.pop("summary")
    r.update(runs=s["runs"], p_fail=s["p_fail"], parquet_mb=out.stat().st_size / 2**20,
             command="skijump " + " ".join(MC_ARGS + ["--out", "runs.parquet"]))
    return r


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    t_start = time.perf_counter()
    load_before = load()
    _json_run([sys.executable, "-c", _COLD])  # the cache is warm from here on
    best = {}
    for _ in range(args.rounds):
        for law, engine, n, threads in CONFIGS:
            r = _json_run([sys.executable, "-c", _FLY, law, engine, str(n), str(threads)])
            key = f"{law}/{engine}/{threads}"
            if key not in best or r["flyouts_per_s"] > best[key]["flyouts_per_s"]:
                best[key] = r
        js = _json_run([sys.executable, "-c", _JSBSIM, "alone", "400", "1"])
        if "jsbsim" not in best or js["flyouts_per_s"] > best["jsbsim"]["flyouts_per_s"]:
            best["jsbsim"] = js
    with tempfile.TemporaryDirectory() as tmp:
        mc = monte_carlo_1e6(Path(tmp))
        cold = float(subprocess.run([sys.executable, "-c", _COLD], capture_output=True, text=True, check=True,
                                    env={**os.environ, "NUMBA_CACHE_DIR": str(Path(tmp) / "cold")}
                                    ).stdout.strip().splitlines()[-1])
    k = {law: best[f"{law}/compiled/1"]["flyouts_per_s"] for law in ("constant-psi", "optimum-alpha")}
    ratios = {
        "constant_psi_over_numpy": k["constant-psi"] / best["constant-psi/numpy/1"]["flyouts_per_s"],
        "optimum_alpha_over_numpy": k["optimum-alpha"] / best["optimum-alpha/numpy/1"]["flyouts_per_s"],
        "constant_psi_over_jsbsim_alone_per_core": k["constant-psi"] / best["jsbsim"]["flyouts_per_s"],
        "two_threads_over_one_constant_psi": best["constant-psi/compiled/2"]["flyouts_per_s"] / k["constant-psi"],
        "fraction_of_bound_per_core": k["constant-psi"] / BOUND_PER_CORE,
    }
    targets = {"constant_psi_per_core": 25_000, "constant_psi_2_cores": 45_000, "optimum_alpha_per_core": 10_000,
               "montecarlo_1e6_s": 40.0, "jsbsim_ratio": 40.0, "numpy_ratio_constant_psi": 5.0,
               "numpy_ratio_optimum_alpha": 30.0, "peak_memory_mb": 1024.0}
    print(f"machine load (1, 5, 15 min) before {load_before}, after {load()}")
    print(f"{'law':14s} {'engine':9s} {'threads':>7s} {'runs':>7s} {'fly-outs/s':>11s}")
    for key, r in best.items():
        if key != "jsbsim":
            print(f"{r['law']:14s} {r['engine']:9s} {r['threads']:7d} {r['runs']:7d} {r['flyouts_per_s']:11.0f}")
    print(f"JSBSim stepping alone, 1 process: {best['jsbsim']['flyouts_per_s']:.0f} fly-outs/s")
    for name, value in ratios.items():
        print(f"{name}: {value:.3g}")
    print(f"montecarlo 10^6 runs from the command line: {mc['wall_s']:.1f} s, peak RSS {mc['peak_rss_mb']:.0f} MB "
          f"(largest process)")
    print(f"first-ever start (empty compile cache): {cold:.1f} s")
    path = save("bench_kernel", {"flyouts": best, "ratios": ratios, "montecarlo_1e6": mc, "cold_start_s": cold,
                                 "targets": targets, "bound_per_core": BOUND_PER_CORE, "rounds": args.rounds,
                                 "load_before": load_before, "load_after": load(),
                                 "elapsed_s": time.perf_counter() - t_start})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
