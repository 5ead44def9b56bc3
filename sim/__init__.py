"""Time-domain fly-out: equations 2.2-2.4 with a pitch controller, flown off the ramp.

Depends on ``aircraft`` and ``qdomain`` (the laws and the trim point come from there).
Angles in radians; speeds ft/s inside, knots at the edges.

One interface, two integrators: ``fly(flyout, runs, method="rk4")`` advances a whole batch with
fixed-step RK4 (the Monte Carlo engine); ``method="dop853"`` flies each run with scipy's
solve_ivp and its event location (the reference). Both feed one fly-out monitor (``sim.monitor``),
which owns the outcome rules.
"""

from aircraft import InputError
from aircraft.defaults import DT_S

from .control import CONTROLLERS, Controller, EffectorHistory, HeldEffector, Ideal, PitchController, ReferenceFollowing
from .engine import FlyoutResult, fly_rk4
from .launch import METHODS, LaunchSpeed, launch_speed, launch_speeds
from .monitor import Criteria, FlyoutMonitor, Sample, pass_margin
from .reference import fly_dop853
from .results import OUTCOMES, History, Metrics, Outcome
from .setup import Flyout, Runs


def fly(flyout: Flyout, runs: Runs, method: str = "rk4", dt: float = DT_S, record=()) -> FlyoutResult:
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
        Runs whose time histories to keep.

    Returns
    -------
    FlyoutResult
        Per-run metrics (angles in rad, sink in ft, times in s) and the histories asked for.
    """
    if method == "rk4":
        return fly_rk4(flyout, runs, dt=dt, record=record)
    if method == "dop853":
        return fly_dop853(flyout, runs, record=record)
    raise InputError(f"integrator {method!r}: allowed {', '.join(METHODS)}")


__all__ = ["CONTROLLERS", "DT_S", "METHODS", "OUTCOMES", "Controller", "Criteria", "EffectorHistory", "Flyout",
           "FlyoutMonitor", "FlyoutResult", "HeldEffector", "History", "Ideal", "LaunchSpeed", "Metrics", "Outcome",
           "PitchController", "ReferenceFollowing", "Runs", "Sample", "fly", "fly_dop853", "fly_rk4", "launch_speed",
           "launch_speeds", "pass_margin"]
