"""Compile the kernel ahead of use: ``python -m sim.kernel.warm`` (``make install`` runs it).

numba compiles one kernel per combination of the classes of the law, controller, aerodynamic and pitch models
and thrust model, and keeps it on disk (``cache=True``); a cold compile takes tens of seconds each. This flies
one short run of every combination the shipped aircraft use (the ideal laws with both controllers, the
effector laws with the held effector, the replay controllers of an optimal control's histories; constant and
tabulated thrust where the aircraft has a table), so that the first `skijump demo`, `report` or test run of an
installed checkout starts at once. Already-compiled combinations are read from the cache in milliseconds.
"""

import sys
import time

import numpy as np

from aircraft import load_aircraft, make_propulsion, shipped_aircraft_names
from aircraft.constants import DEG

from ..control import CONTROLLERS, EffectorHistory, ReferenceFollowing
from ..setup import Flyout, Runs


def _example_laws():
    """One law of each class, by name (numba specialises on the classes, not on the numbers): the defaults, and
    for the laws that set the effector the setting 0 (inside every shipped aircraft's travel), held or as a
    schedule."""
    from qdomain import LAWS
    from qdomain.effector import Scheduled, StickFixed
    examples = {StickFixed: StickFixed(0.0), Scheduled: Scheduled(np.array([0.01, 100.0]), np.zeros(2))}
    return {name: examples[law] if law in examples else law() for name, law in LAWS.items()}


def _controllers_for(law):
    """The controllers the shipped aircraft fly ``law`` with: the held effector for a law that sets the effector
    (open loop), the default and ideal controllers for the others."""
    return {name: controller for name, controller in CONTROLLERS.items()
            if (getattr(controller, "open_loop", False) if type(law).pitch_dynamics else name in ("default", "ideal"))}


def _replay_controllers():
    """The controllers that fly a schedule of their own against distance (an optimal control's), by name: the
    kernel is compiled for each without a law (the law only sets the trim point)."""
    x, zero = np.array([0.0, 100.0]), np.zeros(2)
    return {EffectorHistory.name: EffectorHistory(x, zero), ReferenceFollowing.name: ReferenceFollowing(x, zero, zero,
                                                                                                           zero)}


def combinations():
    """(label, Flyout) for every kernel the shipped aircraft use."""
    seen = set()
    laws = _example_laws()
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        thrust_models = ["constant"] + (["table"] if ac.thrust_table is not None else [])
        flights = [(law_name, law, controller_name, controller())
                   for law_name, law in laws.items() for controller_name, controller in _controllers_for(law).items()]
        flights += [("any law", laws["optimum-alpha"], controller_name, controller)
                    for controller_name, controller in _replay_controllers().items()]
        for law_name, law, controller_name, controller in flights:
            for thrust in thrust_models:
                flyout = Flyout(ac, 15 * DEG, law, controller, propulsion=make_propulsion(thrust, ac), t_max_s=0.5)
                # the classes numba specialises on (the pitch model enters through the controller)
                key = (law_name, controller_name, type(ac.aero).__name__, type(ac.pitch.moment).__name__, thrust)
                if key not in seen:
                    seen.add(key)
                    yield f"{name} {law_name} {controller_name} {thrust}", flyout


def main() -> int:
    from ..compiled import fly_compiled
    t0 = time.perf_counter()
    count = 0
    for label, flyout in combinations():
        t = time.perf_counter()
        fly_compiled(flyout, Runs.nominal(flyout, [150.0], flyout.aircraft.nominal_tw), threads=1)
        count += 1
        print(f"kernel ready: {label} ({time.perf_counter() - t:.1f} s)", file=sys.stderr, flush=True)
    print(f"{count} kernels ready in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
