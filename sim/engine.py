"""Fixed-step RK4 over a whole batch of fly-outs at once: the numpy engine (the reference), and the choice of
engine (``fly_batch``: the compiled kernel of ``sim.compiled`` by default, this one with ``engine="numpy"``).

Every run advances by the same step in one set of numpy operations on (component, run) arrays;
runs that finish leave the batch. A large batch is flown in chunks of ENGINE_CHUNK_RUNS runs,
which keeps each chunk's arrays in cache (and memory flat). Each step's state and rates go to the
fly-out monitor (sim.monitor), which locates extremes inside the step and decides the outcomes.
"""

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np
import pandas as pd

from aircraft import InputError, checks
from aircraft.constants import fps_to_kt
from aircraft.defaults import DT_S, ENGINE, ENGINE_CHUNK_RUNS

from .dynamics import DELTA, VY, H, Plant, X, history_rows, initial_state, rates
from .monitor import Criteria, FlyoutMonitor, Sample
from .results import History, Metrics
from .setup import Flyout, Runs


@dataclass(frozen=True, eq=False)
class FlyoutResult:
    """What a batch of fly-outs gave: per-run metrics, the histories asked for, and how it was flown."""

    flyout: Flyout
    runs: Runs
    metrics: Metrics
    histories: dict  # run index -> History
    method: str
    dt_s: float | None
    engine: str = "numpy"  # the RK4 engine that flew the metrics ("compiled" or "numpy")

    def to_frame(self):
        """One row per run: its inputs (kt, lb, slug/ft^3) and its metrics, units in the column names."""
        runs = pd.DataFrame({"v_exit_kt": fps_to_kt(self.runs.v_exit_fps), "tw": self.runs.tw,
                             "weight_lb": self.runs.weight_lb, "density_slug_ft3": self.runs.rho})
        return pd.concat([runs, self.metrics.to_frame()], axis=1)


ENGINES = ("compiled", "numpy")
"""The RK4 engines: the compiled kernel (sim.compiled, numba) and the numpy reference (this module)."""


@functools.cache
def _numba_missing() -> str:
    """Why numba cannot be imported ("" when it can)."""
    try:
        import numba  # noqa: F401
    except Exception as exc:  # ImportError, or a broken install
        return f"{type(exc).__name__}: {exc}"
    return ""


def resolve_engine(engine: str) -> str:
    """The engine that will fly: ``engine``, except that "compiled" falls back to "numpy" where numba cannot be
    imported (with a warning, shown once)."""
    if engine not in ENGINES:
        raise InputError(f"`engine` {engine!r} is not known: allowed {', '.join(ENGINES)}")
    if engine == "compiled" and _numba_missing():
        warnings.warn(f"the compiled fly-out engine needs numba ({_numba_missing()}): flying with the numpy engine",
                      RuntimeWarning, stacklevel=3)
        return "numpy"
    return engine


def pitch_engine(engine: str = ENGINE):
    """The engine of the Q-domain pitch solution's launch search (``qdomain.solve_batch(..., engine=)``) for an
    engine name: the compiled kernel (``sim.qkernel``), or None, qdomain's own numpy flights (the reference;
    also where numba cannot be imported, with ``resolve_engine``'s warning)."""
    if resolve_engine(engine) == "numpy":
        return None
    from .qkernel import PitchSearchKernel  # numba: imported only when the compiled engine flies
    return PitchSearchKernel()


def fly_batch(flyout: Flyout, runs: Runs, dt: float = DT_S, engine: str = ENGINE, stop_when_done: bool = True,
              threads: int | None = 1) -> Metrics:
    """The metrics of every run, flown by ``engine`` ("compiled" or "numpy"; see ``resolve_engine``).

    Parameters
    ----------
    flyout, runs
        What the runs share, and each run's inputs.
    dt : float
        RK4 step, s.
    engine : {"compiled", "numpy"}
        A fly-out the kernel has no compiled counterparts for (``sim.compiled.kernel_supports``) is flown by numpy.
    stop_when_done : bool
        False flies every run to t_max (outcomes are still those of the first end).
    threads : int, optional
        Threads of the compiled engine (None: one per core).

    Returns
    -------
    Metrics
        One element per run (angles in rad, heights in ft, times in s).
    """
    if resolve_engine(engine) == "compiled":
        from .compiled import fly_compiled, kernel_supports
        if kernel_supports(flyout):
            return fly_compiled(flyout, runs, dt=dt, stop_when_done=stop_when_done, threads=threads)
    return fly_rk4(flyout, runs, dt=dt, stop_when_done=stop_when_done).metrics


def sample_of(state: np.ndarray, point) -> Sample:
    """The monitor's sample of states with their rates (the simulator's own engines)."""
    finite = np.isfinite(point.theta) & np.isfinite(state[DELTA]) & np.isfinite(state[H])
    return Sample(point.theta, state[H], state[X], point.q_nd, point.alpha, point.load_factor_g, point.saturated,
                  finite, point.theta_dot, state[VY], point.along_g)


def fly_rk4(flyout: Flyout, runs: Runs, dt: float = DT_S, record=(), stop_when_done: bool = True,
            chunk: int = ENGINE_CHUNK_RUNS) -> FlyoutResult:
    """Fly every run from the ramp exit to its outcome (or to t_max) with classical RK4 at step dt.

    ``record``: run indices whose time histories to keep. ``stop_when_done=False`` integrates
    every run to t_max (the benchmark's fixed workload); outcomes are still those of the first end.
    """
    checks.time_step(dt, flyout.t_max_s)
    n = len(runs)
    met = Metrics.empty(n)
    histories = {}
    record = sorted(set(int(i) for i in record))
    for start in range(0, n, chunk):
        idx = np.arange(start, min(n, start + chunk))
        mine = [i - start for i in record if start <= i < idx[-1] + 1]
        part, hist = _fly_chunk(flyout, runs.take(idx), dt, mine, stop_when_done)
        met.put(idx, part)
        histories.update({start + i: h for i, h in hist.items()})
    return FlyoutResult(flyout, runs, met, histories, "rk4", dt)


def _fly_chunk(flyout, runs, dt, record, stop_when_done):
    n = len(runs)
    met = Metrics.empty(n)
    rows = {i: [] for i in record}
    act = np.arange(n)
    plant = Plant.of(flyout, runs)
    state = initial_state(flyout, plant)
    monitor = FlyoutMonitor(plant.q_trim, plant.trim_along_g, Criteria.of(flyout), stop_when_done)
    steps = int(math.ceil(flyout.t_max_s / dt - 1e-9))
    for k in range(steps + 1):
        t = k * dt
        d1, p = rates(flyout, plant, state, with_point=True)
        monitor.observe(t, dt, sample_of(state, p), dt if k < steps else 0.0)
        for i in record:
            j = np.searchsorted(act, i)
            if j < act.size and act[j] == i:
                rows[i].append(history_rows(flyout, t, state[:, [j]], p.take([j]))[0])
        keep = monitor.keep
        if k == steps or not keep.any():
            break
        if not keep.all():
            met.put(act[~keep], monitor.release(~keep))
            act, state, plant, d1 = act[keep], state[:, keep], plant.take(keep), d1[:, keep]
        d2, _ = rates(flyout, plant, state + (0.5 * dt) * d1)
        d3, _ = rates(flyout, plant, state + (0.5 * dt) * d2)
        d4, _ = rates(flyout, plant, state + dt * d3)
        state = state + (dt / 6.0) * (d1 + 2.0 * (d2 + d3) + d4)
    met.put(act, monitor.finish(steps * dt))
    histories = {i: History.of(rows[i]) for i in record if rows[i]}
    return met, histories
