"""The compiled fly-out engine: the batch RK4 of ``sim.engine`` flown by the numba kernel (``sim.kernel``).

The same equations, law, controller, effector model and monitor rules as the numpy engine, which stays as
the reference it is tested against (tests/test_kernel.py) and as the engine of time histories. The trim
point and the exit state come from the numpy engine's own code (``Plant.of``, ``initial_state``); the kernel
integrates from there and applies the monitor's rules run by run.

What each run's aircraft, law, controller and thrust model are reaches the kernel through their
``kernel_model`` methods (named tuples of parameters, one class each); numba compiles one kernel per
combination of those classes, cached on disk (``cache=True``), so only the first start on a machine
compiles (``sim.kernel.flight`` describes the layout).
"""

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from aircraft import InputError, checks
from aircraft.aero import describe_themselves
from aircraft.defaults import DT_S, ENGINE_CHUNK_RUNS, KERNEL_GROUP_RUNS

from .control import UnreadLawModel
from .dynamics import Plant, initial_state
from .monitor import Criteria
from .results import Metrics
from .setup import Flyout, Runs

PLANT_ROWS = ("rho_s", "weight", "mass", "thrust", "q_trim", "trim_along_g")
"""The per-run constants the kernel reads (``sim.dynamics.Plant``'s fields), in the order of its rows RHO_S to
TRIM_ALONG (sim.kernel.flight, whose N_PLANT is their number)."""


def kernel_inputs(flyout: Flyout, runs: Runs, chunk: int = ENGINE_CHUNK_RUNS):
    """(exit states (7, n), per-run constants (``PLANT_ROWS``, n)), by the numpy engine's own code, chunk by
    chunk (the optimum-alpha law's first command is a batch solve)."""
    n = len(runs)
    init, plant_rows = np.empty((7, n)), np.empty((len(PLANT_ROWS), n))
    for start in range(0, n, chunk):
        idx = np.arange(start, min(n, start + chunk))
        plant = Plant.of(flyout, runs.take(idx))
        init[:, idx] = initial_state(flyout, plant)
        plant_rows[:, idx] = np.vstack([getattr(plant, name) for name in PLANT_ROWS])
    return init, plant_rows


def kernel_supports(flyout: Flyout) -> bool:
    """Whether the kernel has compiled counterparts of this fly-out's law, controller and models: each describes
    itself with ``kernel_model`` (sim.kernel.models); one that does not is flown by the numpy engine."""
    parts = (flyout.law, flyout.controller, flyout.aircraft.aero, flyout.propulsion)
    return describe_themselves(parts)


def fly_compiled(flyout: Flyout, runs: Runs, dt: float = DT_S, stop_when_done: bool = True,
                 threads: int | None = None, group: int = KERNEL_GROUP_RUNS) -> Metrics:
    """Fly every run from the ramp exit to its outcome (or to t_max) with the compiled RK4 kernel.

    Parameters
    ----------
    flyout : Flyout
    runs : Runs
    dt : float
        RK4 step, s.
    stop_when_done : bool
        False integrates every run to t_max (the benchmark's fixed workload); outcomes are those of the first end.
    threads : int, optional
        Threads sharing the runs, a group of ``group`` runs at a time (None: one per core); 1 flies in this
        thread.
    group : int
        Runs per unit of work of a thread (results do not depend on it; a block flies KERNEL_LANES side by side).

    Returns
    -------
    Metrics
        Per run, as ``sim.engine.fly_rk4`` gives them (angles in rad, heights in ft, times in s).
    """
    from .kernel import threads as kernel_threads  # numba: imported only when the compiled engine flies
    from .kernel.flight import N_METRICS, N_SETTINGS, fly_groups

    checks.time_step(dt, flyout.t_max_s)  # the step's one rule, as every engine has it
    if not group >= 1:
        raise InputError("kernel group must be >= 1")
    ac = flyout.aircraft
    # a controller flying a schedule of its own reads no law: the kernel is not given one (nor compiled for each)
    law = flyout.law.kernel_model(ac, flyout.ramp_rad) if flyout.controller.reads_law else UnreadLawModel()
    ctl = flyout.controller.kernel_model(ac)
    aero = ac.aero.kernel_model()
    prop = flyout.propulsion.kernel_model()
    crit = Criteria.of(flyout)
    steps = int(math.ceil(flyout.t_max_s / dt - 1e-9))
    settings = np.zeros(N_SETTINGS)
    settings[:] = (ac.thrust_angle_rad, dt, steps, crit.exit_height_ft, crit.stall_rad, crit.max_sink_ft,
                   crit.hold_s, 1.0 if stop_when_done else 0.0)
    init, plant_rows = kernel_inputs(flyout, runs)
    n = len(runs)
    metrics = np.empty((N_METRICS, n))
    outcomes = np.empty(n, dtype=np.int8)
    args = (ctl, law, aero, prop, settings, init, plant_rows, metrics, outcomes)
    threads = min(kernel_threads(threads), -(-n // group))
    if threads <= 1:
        fly_groups(*args, 0, n, group)
    else:  # threads take groups as they come free (the kernel releases the interpreter lock)
        with ThreadPoolExecutor(threads) as pool:
            for f in [pool.submit(fly_groups, *args, g, min(n, g + group), group) for g in range(0, n, group)]:
                f.result()
    return Metrics(outcomes, *(np.ascontiguousarray(row) for row in metrics))
