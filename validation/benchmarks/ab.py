"""A/B benchmark: the same workloads on this tree and on an earlier commit, interleaved, in one run.

`python -m validation.benchmarks.ab --base REV [--rounds 3]` checks REV out into a temporary git worktree
and times, each in its own fresh process (PYTHONPATH pointing at one tree or the other) and alternating
between the trees round after round: the report's Q-domain family (136 cases), the batch engine flying
100,000 constant-psi and 10,000 optimum-alpha fly-outs for 15 s each (default controller, dt 0.05 s), and
a seeded Monte Carlo study of 20,000 runs. The public API these workloads use is the one both trees share.
Prints the best time of each and the ratio; keeps them in results/ab.json.
"""

import argparse
import os
import subprocess
import sys
import tempfile
from contextlib import contextmanager
from pathlib import Path

from .common import save

ROOT = Path(__file__).resolve().parents[2]

WORKLOADS = {
    "qdomain_family_136": """
import numpy as np
from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve_batch
fleet = [load_aircraft(n) for n in shipped_aircraft_names()]
laws = (ConstantPitch(), OptimumAlpha(15 * DEG))
report = ([QCase(ac, tw, 15 * DEG, law) for ac in fleet for tw in np.round(np.arange(0.4, 2.001, 0.2), 6)
           for law in laws] + [QCase(ac, ac.nominal_tw, r * DEG, law) for ac in fleet for r in range(6, 21, 2)
                                for law in laws])
solve_batch(report)
t0 = time.perf_counter(); solve_batch(report); wall = time.perf_counter() - t0
""",
    "rk4_constant_psi_100k": """
import numpy as np
from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch
from sim import Flyout, PitchController, Runs, fly_rk4
fo = Flyout(load_aircraft("F-16"), 15 * DEG, ConstantPitch(), PitchController(), t_max_s=15.0)
runs = Runs.nominal(fo, np.linspace(100.0, 130.0, 100_000))
t0 = time.perf_counter(); fly_rk4(fo, runs, dt=0.05, stop_when_done=False); wall = time.perf_counter() - t0
""",
    "rk4_optimum_alpha_10k": """
import numpy as np
from aircraft import DEG, load_aircraft
from qdomain import OptimumAlpha
from sim import Flyout, PitchController, Runs, fly_rk4
fo = Flyout(load_aircraft("F-16"), 15 * DEG, OptimumAlpha(15 * DEG), PitchController(), t_max_s=15.0)
runs = Runs.nominal(fo, np.linspace(90.0, 130.0, 10_000))
t0 = time.perf_counter(); fly_rk4(fo, runs, dt=0.05, stop_when_done=False); wall = time.perf_counter() - t0
""",
    "montecarlo_20k": """
from aircraft import DEG, SEA_LEVEL, load_aircraft
from montecarlo import ErrorModel, Study, run_study
from qdomain import ConstantPitch, QCase, solve
from sim import Flyout, PitchController
ac = load_aircraft("F-16")
v_q = solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), max_sink_ft=0.0)
study = Study(fo, 0.57, ac.weight_lb, SEA_LEVEL, v_q + 5.0, ErrorModel(0.03, 0.02, 3.0, 5.0), 20_000, seed=1)
t0 = time.perf_counter(); run_study(study, workers=1); wall = time.perf_counter() - t0
""",
}


def run_in(tree: Path, code: str) -> str:
    """The last line ``code`` prints, run in a fresh process importing ``tree``."""
    env = {**os.environ, "PYTHONPATH": str(tree)}
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True, cwd=tree, env=env)
    return out.stdout.strip().splitlines()[-1]


def _time(tree: Path, code: str) -> float:
    return float(run_in(tree, "import time\n" + code + "\nprint(wall)\n"))


@contextmanager
def base_tree(rev: str):
    """REV checked out in a temporary git worktree (removed afterwards): (its path, its short hash)."""
    with tempfile.TemporaryDirectory() as tmp:
        base = Path(tmp) / "base"
        subprocess.run(["git", "-C", str(ROOT), "worktree", "add", "-q", "--detach", str(base), rev], check=True)
        try:
            yield base, subprocess.run(["git", "-C", str(ROOT), "rev-parse", "--short", rev], capture_output=True,
                                       text=True).stdout.strip()
        finally:
            subprocess.run(["git", "-C", str(ROOT), "worktree", "remove", "--force", str(base)], check=True)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", required=True, help="the earlier commit (any git revision)")
    parser.add_argument("--rounds", type=int, default=3)
    args = parser.parse_args()
    with base_tree(args.base) as (base, rev):
        times = {name: {"base": [], "this": []} for name in WORKLOADS}
        for _ in range(args.rounds):
            for name, code in WORKLOADS.items():
                for label, tree in (("base", base), ("this", ROOT)):
                    times[name][label].append(_time(tree, code))
    print(f"{'workload':26s} {'base ' + rev + ' (s)':>16s} {'this tree (s)':>14s} {'this / base':>12s}")
    rows = {}
    for name, t in times.items():
        b, h = min(t["base"]), min(t["this"])
        rows[name] = {"base_s": b, "this_s": h, "ratio": h / b, "all": t}
        print(f"{name:26s} {b:16.3f} {h:14.3f} {h / b:12.3f}")
    print(f"kept in {save('ab', {'base': rev, 'rounds': args.rounds, 'workloads': rows})}")


if __name__ == "__main__":
    main()
