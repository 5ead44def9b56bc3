"""Benchmark: the ground run and its fly-out (``skijump rollup``), and the shortest-deck-run search.

Case: the F-16 at T/W 0.9, 35,000 lb, a 12 deg circular-arc ramp of 600 ft radius, the effector held at 0 deg,
then constant psi with the default controller. Times: one brake-release-to-the-fly-out's-end run (deck run
500 ft; RK4 at the default steps), and the search for the shortest deck run that flies out. Wall time (best
of 3) and CPU time of the process, with /proc/loadavg (the machine is shared). Targets: one run < 0.5 s, the
search < 10 s. Kept in validation/benchmarks/results/bench_ground.json.
"""

import time
from pathlib import Path

from aircraft import DEG, load_aircraft
from aircraft.defaults import GROUND_DT_S
from ground import GroundRun, Rollup, arc, fly_rollup, shortest_deck_run

from .common import best_of, save


def _loadavg() -> str:
    try:
        return Path("/proc/loadavg").read_text().strip()
    except OSError:
        return "unknown"


def _timed(fun, repeat):
    cpu0 = time.process_time()
    wall = best_of(fun, repeat)
    return wall, (time.process_time() - cpu0) / repeat


def main():
    ac = load_aircraft("F-16")
    rollup = Rollup(GroundRun(ac, arc(12 * DEG, radius_ft=600.0)))
    load_before = _loadavg()
    one = fly_rollup(rollup, [500.0], tw=0.9)
    wall_one, cpu_one = _timed(lambda: fly_rollup(rollup, [500.0], tw=0.9), 3)
    found = shortest_deck_run(rollup, tw=0.9)
    wall_search, cpu_search = _timed(lambda: shortest_deck_run(rollup, tw=0.9), 1)
    results = {
        "case": "F-16, T/W 0.9, arc 12 deg radius 600 ft, elevator 0 deg, constant psi, default controller",
        "ground_dt_s": GROUND_DT_S,
        "one_run": {"deck_run_ft": 500.0, "outcome": one.outcome(0), "t_ground_s": float(one.ground.t_end_s[0]),
                    "wall_s": round(wall_one, 4), "cpu_s": round(cpu_one, 4), "target_s": 0.5},
        "deck_run_search": {"deck_run_min_ft": found.deck_run_ft, "rollups": found.runs,
                            "wall_s": round(wall_search, 3), "cpu_s": round(cpu_search, 3), "target_s": 10.0},
        "loadavg_before": load_before, "loadavg_after": _loadavg(),
    }
    print(f"one run (500 ft deck, {one.outcome(0)}): wall {wall_one:.3f} s, cpu {cpu_one:.3f} s (target 0.5 s)")
    print(f"deck-run search ({found.deck_run_ft:.2f} ft, {found.runs} rollups): wall {wall_search:.2f} s, "
          f"cpu {cpu_search:.2f} s (target 10 s)")
    print(f"loadavg before {load_before}, after {_loadavg()}")
    print(f"kept in {save('bench_ground', results)}")


if __name__ == "__main__":
    main()
