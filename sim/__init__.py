"""Time-domain fly-out: equations 2.2-2.4 with a pitch controller, flown off the ramp.

Depends on ``aircraft`` and ``qdomain`` (the laws and the trim point come from there).
Angles in radians; speeds ft/s inside, knots at the edges.

One interface, two integrators: ``fly(flyout, runs, method="rk4")`` advances a whole batch with
fixed-step RK4 (the Monte Carlo engine), flown by the compiled kernel (``engine="compiled"``, numba:
``sim.compiled`` and ``sim.kernel``) or by numpy (``engine="numpy"``, the reference, ``sim.engine``);
``method="dop853"`` flies each run with scipy's solve_ivp and its event location (the reference
integrator). All feed the one set of fly-out rules (``sim.monitor``; the kernel restates them per run).
"""

import numpy as np

from aircraft import InputError
from aircraft.defaults import DT_S, ENGINE

from .control import CONTROLLERS, Controller, EffectorHistory, HeldEffector, Ideal, PitchController, ReferenceFollowing
from .engine import ENGINES, FlyoutResult, fly_batch, fly_rk4, pitch_engine, resolve_engine
from .launch import METHODS, FasterExits, LaunchSpeed, faster_exits, launch_speed, launch_speeds
from .monitor import Criteria, FlyoutMonitor, Sample, pass_margin
from .reference import fly_dop853
from .results import OUTCOMES, History, Metrics, Outcome
from .setup import Flyout, Runs


def fly(flyout: Flyout, runs: Runs, method: str = "rk4", dt: float = DT_S, record=(),
        engine: str = ENGINE) -> FlyoutResult:
    """Fly a batch of runs from the ramp exit.

    Parameters
    ----------
    flyout : Flyout
        What the runs share (aircraft, ramp, law, controller, propulsion).
    runs : Runs
        Per-run exit speed (ft/s), T/W, weight (lb) and air density (slug/ft^3).
    method : {"rk4", "dop853"}
        The batch RK4 engine (step ``dt``, s) or the DOP853 reference.
    record : iterable of int
        Runs whose time histories to keep (the numpy engine flies them again for their histories).
    engine : {"compiled", "numpy"}
        The RK4 engine (``sim.engine.resolve_engine``): the compiled kernel, or numpy.

    Returns
    -------
    FlyoutResult
        Per-run metrics (angles in rad, sink in ft, times in s) and the histories asked for.
    """
    if method == "rk4":
        if resolve_engine(engine) == "numpy":
            return fly_rk4(flyout, runs, dt=dt, record=record)
        met = fly_batch(flyout, runs, dt=dt, engine="compiled")
        record = sorted(set(int(i) for i in record))
        histories = {}
        if record:  # time histories are the numpy engine's (it keeps them; the kernel keeps metrics only)
            kept = fly_rk4(flyout, runs.take(np.array(record)), dt=dt, record=range(len(record))).histories
            histories = {record[j]: h for j, h in kept.items()}
        return FlyoutResult(flyout, runs, met, histories, "rk4", dt, "compiled")
    if method == "dop853":
        return fly_dop853(flyout, runs, record=record)
    raise InputError(f"integrator {method!r}: allowed {', '.join(METHODS)}")


__all__ = ["CONTROLLERS", "Controller", "Criteria", "DT_S", "ENGINES", "EffectorHistory", "FasterExits", "Flyout",
           "FlyoutMonitor", "FlyoutResult", "HeldEffector", "History", "Ideal", "LaunchSpeed", "METHODS", "Metrics",
           "OUTCOMES", "Outcome", "PitchController", "ReferenceFollowing", "Runs", "Sample", "faster_exits", "fly",
           "fly_batch", "fly_dop853", "fly_rk4", "launch_speed", "launch_speeds", "pass_margin", "pitch_engine",
           "resolve_engine"]
