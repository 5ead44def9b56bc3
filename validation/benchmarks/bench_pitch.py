"""Benchmark: the stick-fixed family of the Q-domain pitching-moment solution (issue 14).

The four aircraft at their nominal T/W, sea level, 9 effector settings each (evenly across the settings
whose moment trim lies inside the aerodynamic data and below the stall) x 2 ramps (12 and 15 deg): 72
launch-speed searches, each solving eq 2.28 with 2.21 many times, in one ``solve_batch``. Target: < 2 s on the
default engine (the launch search's flights compiled, ``sim.qkernel``). The numpy engine (the reference) is timed
beside it, each engine in its own fresh process, alternating round after round, with the largest relative
difference of the two engines' launch speeds. Prints the wall and CPU times (best of 3 in each process) with
the load average and keeps them in validation/results/bench_pitch.json (where issue 14 asked for them, beside the
family's own results).

``--base REV``: the same family on an earlier commit too, on its own default (a temporary git worktree, in its
own fresh process, in the same rounds, as ``validation.benchmarks.ab``), and the largest relative difference of
its launch speeds and this tree's numpy engine's, member by member (and the members whose verdict differs).
"""

import argparse
import contextlib
import json
import os

import numpy as np

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import QCase
from qdomain.best import TRIM_SCAN
from qdomain.effector import StickFixed, moment_trim_alpha

from .. import keep
from .ab import ROOT, base_tree, run_in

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


WORKLOAD = """
import json, time
from validation.benchmarks.bench_pitch import family_cases
from qdomain import solve_batch
kwargs = {{}}
if {engine!r} is not None:
    from sim import pitch_engine
    kwargs["engine"] = pitch_engine({engine!r})
cases = family_cases()
solve_batch(cases[:2], **kwargs)
best, cpu = float("inf"), float("inf")
for _ in range({repeat}):
    t0, c0 = time.perf_counter(), time.process_time()
    sols = solve_batch(cases, **kwargs)
    best, cpu = min(best, time.perf_counter() - t0), min(cpu, time.process_time() - c0)
v = [s.v_launch_kt if s.feasible else None for s in sols]
print(json.dumps({{"wall_s": best, "cpu_s": cpu, "v_launch_kt": v}}))
"""


def _run(tree, repeat, engine=None):
    """The workload in a fresh process on ``tree``: ``engine`` "compiled" or "numpy" (None: the tree's own
    default, for a commit that has no engine)."""
    return json.loads(run_in(tree, WORKLOAD.format(repeat=repeat, engine=engine)))


SAME_REL = 1e-9  # launch speeds closer than this (relative) count as unchanged


def _largest_difference(a, b):
    """(largest |relative difference| of launch speeds feasible in both, how many differ by more than SAME_REL,
    members feasible in one only)."""
    rel = [abs(y / x - 1) for x, y in zip(a, b, strict=True) if x is not None and y is not None]
    return (max(rel, default=0.0), sum(r > SAME_REL for r in rel),
            sum((x is None) != (y is None) for x, y in zip(a, b, strict=True)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--base", help="also time this earlier commit (any git revision), alternating with this tree")
    parser.add_argument("--rounds", type=int, default=2, help="rounds of (numpy, compiled[, base])")
    args = parser.parse_args()
    cases = family_cases()
    load = os.getloadavg()
    results = {"cases": len(cases), "target_s": TARGET_S, "cpus": os.cpu_count()}
    runs = {"numpy": [], "compiled": [], "base": []}
    with contextlib.ExitStack() as stack:
        base, rev = stack.enter_context(base_tree(args.base)) if args.base else (None, None)
        for _ in range(args.rounds):
            for label in ("numpy", "compiled"):
                runs[label].append(_run(ROOT, 3, label))
            if base is not None:
                runs["base"].append(_run(base, 3))
    this, reference = (min(runs[k], key=lambda r: r["wall_s"]) for k in ("compiled", "numpy"))
    rel_engines, changed_engines, verdicts_engines = _largest_difference(reference["v_launch_kt"], this["v_launch_kt"])
    results["numpy"] = {"wall_s": round(reference["wall_s"], 3), "cpu_s": round(reference["cpu_s"], 3),
                        "feasible": sum(v is not None for v in reference["v_launch_kt"])}
    results["numpy_over_compiled_wall"] = round(reference["wall_s"] / this["wall_s"], 2)
    results["engines_launch_speed_largest_rel_difference"] = rel_engines
    results["engines_members_differing_over_1e-9"] = changed_engines
    results["engines_members_whose_verdict_differs"] = verdicts_engines
    if base is not None:
        old = min(runs["base"], key=lambda r: r["wall_s"])
        rel, changed, verdicts = _largest_difference(old["v_launch_kt"], reference["v_launch_kt"])  # same engine
        results["base"] = {"rev": rev, "wall_s": round(old["wall_s"], 3), "cpu_s": round(old["cpu_s"], 3),
                           "feasible": sum(v is not None for v in old["v_launch_kt"])}
        results["launch_speed_largest_rel_difference"] = rel
        results["members_differing_over_1e-9"] = changed
        results["members_whose_verdict_differs"] = verdicts
    wall, feasible = this["wall_s"], sum(v is not None for v in this["v_launch_kt"])
    load = tuple(max(a, b) for a, b in zip(load, os.getloadavg(), strict=True))  # the busier of start and end
    results.update({"feasible": feasible, "wall_s": round(wall, 3), "cpu_s": round(this["cpu_s"], 3),
                    "meets_target": wall < TARGET_S, "per_case_ms": round(1e3 * wall / len(cases), 2),
                    "loadavg_1_5_15": [round(x, 2) for x in load]})
    print(f"stick-fixed family: {len(cases)} cases ({feasible} feasible) in {wall:.3f} s wall, {this['cpu_s']:.3f} s "
          f"CPU on the compiled engine (best of 3; target < {TARGET_S:g} s: {'met' if wall < TARGET_S else 'NOT met'});"
          f" load average {load[0]:.2f} on {os.cpu_count()} cores")
    r = results["numpy"]
    print(f"numpy engine (the reference): {r['wall_s']:.3f} s wall, {r['cpu_s']:.3f} s CPU ({r['feasible']} feasible), "
          f"{results['numpy_over_compiled_wall']:.2f}x the compiled; launch speeds differ by at most {rel_engines:.3g} "
          f"relative ({changed_engines} by more than {SAME_REL:g}), {verdicts_engines} verdicts differ")
    if args.base:
        b = results["base"]
        print(f"base {b['rev']} (numpy): {b['wall_s']:.3f} s wall, {b['cpu_s']:.3f} s CPU ({b['feasible']} feasible); "
              f"compiled / base {wall / b['wall_s']:.3f} wall, {this['cpu_s'] / b['cpu_s']:.3f} CPU; this tree's numpy "
              f"launch speeds differ from the base's by at most {rel:.3g} relative ({changed} by more than "
              f"{SAME_REL:g}), {verdicts} verdicts differ")
    print(f"kept in {keep('bench_pitch', results)}")


if __name__ == "__main__":
    main()
