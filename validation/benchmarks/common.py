"""Shared by the benchmark scripts: keeping their last results in ``validation/benchmarks/results``."""

import time
from pathlib import Path

from .. import keep, machine

RESULTS = Path(__file__).resolve().parent / "results"

__all__ = ["RESULTS", "best_of", "machine", "save"]


def save(name: str, results: dict) -> Path:
    """Write results to validation/benchmarks/results/<name>.json (committed: the last run's numbers)."""
    return keep(name, results, RESULTS)


def best_of(fun, repeat: int) -> float:
    """Fastest wall time of ``repeat`` calls, s."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fun()
        times.append(time.perf_counter() - t0)
    return min(times)
