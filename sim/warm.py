"""Compile every kernel ahead of use: ``python -m sim.warm`` (``make install`` runs it).

numba compiles the fly-out kernel (``sim.kernel``) once per combination of the classes of the law, controller,
aerodynamic and pitch models and thrust model, and the Q-domain pitch kernel (``sim.qkernel``) once per model and
law class, and keeps each on disk (``cache=True``); a cold compile takes 10-20 s a kernel, 1-2 minutes for the
optimum-alpha law's. This flies one short run of every combination the shipped aircraft use (the ideal laws with
both controllers, the effector laws with the held effector, the replay controllers of an optimal control's
histories; constant and tabulated thrust where the aircraft has a table), an aircraft with tabulated
aerodynamics (an aircraft file's ``aero`` table, linear or cubic) and the stock JSBSim F-16's cross-check, so that
the first `skijump demo`, `report`, `crosscheck` or test run of an installed checkout starts at once.

The compiles are independent: they run side by side on one process per core (numba compiles in one thread; at
most one per 2 GB of memory), then every kernel is read back from the cache in this process, which proves the
cache complete (any that is not is compiled then). Already-compiled combinations are read from the cache in well
under a second.
"""

import argparse
import os
import sys
import time
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import replace
from multiprocessing import get_context

import numpy as np

from aircraft import TabulatedAero, load_aircraft, make_propulsion, shipped_aircraft_names
from aircraft.constants import DEG

from .control import CONTROLLERS, EffectorHistory, PitchController, ReferenceFollowing
from .setup import Flyout, Runs

QDOMAIN_JOB = "Q-domain pitch kernels"
TABLE_ALPHA_DEG = np.arange(-10.0, 30.01, 2.5)
"""The samples of the tabulated-aerodynamics example (its numbers do not matter: numba specialises on classes)."""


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


def _tabulated_aero_flights(laws):
    """An aircraft of one's own with its aerodynamics as a table (linear and cubic interpolation; the F-16's polar
    sampled), flown by the ideal laws with the default controller and constant thrust; and the stock JSBSim F-16's
    cross-check (``validation.jsbsim.stock_f16``: a linear table, constant psi, the ideal controller, constant
    thrust and its thrust table)."""
    f16 = load_aircraft("F-16")
    linear = f16.aero.tabulate(TABLE_ALPHA_DEG)
    cubic = TabulatedAero(linear.alpha_rad, linear.cl_table, linear.cd_table, "cubic")
    for label, aero in (("linear-table aero", linear), ("cubic-table aero", cubic)):
        for law_name in ("constant-psi", "optimum-alpha"):
            yield (f"F-16 {label}", replace(f16, aero=aero), law_name, laws[law_name], "default", PitchController(),
                   ["constant"])
    yield ("F-16 linear-table aero", replace(f16, aero=linear), "constant-psi", laws["constant-psi"], "ideal",
           CONTROLLERS["ideal"](), ["constant", "table"])


def combinations():
    """(label, Flyout) for every fly-out kernel the shipped aircraft and a tabulated aircraft use, the optimum-alpha
    law's first (its kernels take several times as long to compile as the others')."""
    seen = set()
    laws = _example_laws()
    flights = []
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        thrusts = ["constant"] + (["table"] if ac.thrust_table is not None else [])
        flights += [(name, ac, law_name, law, controller_name, controller(), thrusts)
                    for law_name, law in laws.items() for controller_name, controller in _controllers_for(law).items()]
        flights += [(name, ac, "any law", laws["optimum-alpha"], controller_name, controller, thrusts)
                    for controller_name, controller in _replay_controllers().items()]
    flights += list(_tabulated_aero_flights(laws))
    flights.sort(key=lambda flight: flight[2] != "optimum-alpha")  # stable: otherwise in the order above
    for name, ac, law_name, law, controller_name, controller, thrusts in flights:
        for thrust in thrusts:
            flyout = Flyout(ac, 15 * DEG, law, controller, propulsion=make_propulsion(thrust, ac), t_max_s=0.5)
            # the classes numba specialises on (the pitch model enters through the controller)
            key = (law_name, controller_name, type(ac.aero.kernel_model()).__name__,
                   type(ac.pitch.moment.kernel_model()).__name__, thrust)
            if key not in seen:
                seen.add(key)
                yield f"{name} {law_name} {controller_name} {thrust}", flyout


def _fly_once(flyout) -> float:
    """Compile (or read back) ``flyout``'s kernel by flying one short run: seconds taken."""
    from .compiled import fly_compiled
    t = time.perf_counter()
    fly_compiled(flyout, Runs.nominal(flyout, [150.0], flyout.aircraft.nominal_tw), threads=1)
    return time.perf_counter() - t


def _fly(index: int) -> tuple[str, float]:
    """In a compiling process: the ``index``-th combination's kernel, (its label, seconds taken)."""
    label, flyout = list(combinations())[index]
    return label, _fly_once(flyout)


def _qdomain() -> tuple[str, float]:
    from .qkernel import warm
    t = time.perf_counter()
    warm()
    return QDOMAIN_JOB, time.perf_counter() - t


COMPILER_MEMORY_BYTES = 2 * 1024**3
"""Memory to allow one compiling process (the largest measured here: 1.6 GB)."""


def default_workers() -> int:
    """One compiling process per core, as many as the machine's memory holds."""
    try:
        memory = os.sysconf("SC_PHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError, AttributeError):
        memory = COMPILER_MEMORY_BYTES
    return max(1, min(os.cpu_count() or 1, memory // COMPILER_MEMORY_BYTES))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m sim.warm", description=__doc__.split("\n\n")[0])
    parser.add_argument("--workers", type=int, default=default_workers(),
                        help="processes compiling side by side (default: one per core, as many as memory holds at "
                             "2 GB each)")
    workers = max(1, parser.parse_args(argv).workers)
    t0 = time.perf_counter()
    combos = list(combinations())
    count = len(combos)
    # spawn: each compiler a fresh interpreter, none inheriting this one's numba state
    with ProcessPoolExecutor(max_workers=workers, mp_context=get_context("spawn")) as pool:
        # longest first: the optimum-alpha kernels (combinations() lists them first; 60-115 s each here), the
        # Q-domain set (about 60 s), the rest
        slow = sum(1 for label, _ in combos if " optimum-alpha " in label)
        jobs = ([pool.submit(_fly, i) for i in range(slow)] + [pool.submit(_qdomain)]
                + [pool.submit(_fly, i) for i in range(slow, count)])
        for job in as_completed(jobs):
            label, seconds = job.result()
            print(f"kernel ready: {label} ({seconds:.1f} s)", file=sys.stderr, flush=True)
    compiled = time.perf_counter() - t0
    # every kernel read back here: a combination the pool's cache writes missed is compiled now
    again = [(label, _fly_once(flyout)) for label, flyout in combos]
    recompiled = [f"{label} ({seconds:.0f} s)" for label, seconds in again if seconds > 5.0]
    print(f"{count} fly-out combinations and the Q-domain kernels ready in {compiled:.0f} s on {workers} "
          f"process{'es' if workers > 1 else ''}; "
          f"all read back from the cache in {sum(s for _, s in again):.1f} s"
          + (f" (compiled again: {', '.join(recompiled)})" if recompiled else ""), file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
