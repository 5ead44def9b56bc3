"""skijump: ski-jump fly-out performance for fighter aircraft, as a Python API.

``import skijump`` gives what a researcher uses; the packages behind it stay importable on their own:
``aircraft`` (data, aerodynamics, propulsion, atmosphere; errors, defaults, file writing) <- ``qdomain``
(the exact Q-domain solver and the laws) <- ``sim`` (the time-domain simulator) <- ``ground`` (deck, ramp
and gear before the fly-out) <- ``montecarlo`` (errors and margins) <- ``validation`` (JSBSim, the report,
benchmarks); ``skijump.cli`` is the command
line over all of them. Angles are radians in the API (``DEG`` converts), degrees on the command line.

>>> import skijump as sj
>>> f16 = sj.load_aircraft("F-16")
>>> sol = sj.solve(sj.QCase(f16, 0.57, 15 * sj.DEG, sj.ConstantPitch()))
>>> round(sol.v_launch_kt, 2)
106.26
"""

__version__ = "0.1.0"

import importlib

_EXPORTS = {
    "aircraft": ("DEG", "SEA_LEVEL", "Aircraft", "Atmosphere", "ConstantThrust", "InfeasibleError", "InputError",
                 "RuntimeFailure", "SkijumpError", "TabulatedThrust", "load_aircraft", "load_aircraft_file",
                 "make_propulsion", "shipped_aircraft_files", "shipped_aircraft_names"),
    "ground": ("GroundRun", "Rollup", "RollupResult", "arc", "fly_rollup", "read_table", "shortest_deck_run"),
    "montecarlo": ("ErrorModel", "MarginResult", "Study", "StudyResult", "failure_curve", "margin_study",
                   "nominal_study", "run_study"),
    "optimal": ("FourSpeeds", "Mesh", "OptimalCase", "OptimalSolution", "four_speeds", "solve_optimal"),
    "qdomain": ("LAWS", "ConstantPitch", "Family", "Law", "OptimumAlpha", "QCase", "QSolution", "make_law", "solve",
                "solve_batch", "solve_family"),
    "sim": ("CONTROLLERS", "EffectorHistory", "FasterExits", "Flyout", "FlyoutResult", "Ideal", "LaunchSpeed",
            "Metrics", "Outcome", "PitchController", "ReferenceFollowing", "Runs", "faster_exits", "fly",
            "launch_speed", "launch_speeds", "pitch_engine"),
}
"""Package -> the names ``skijump`` gives from it. They are imported on first use (PEP 562), not by ``import
skijump``: the command's entry point (``skijump.entry``) is in this package and must install its signal handling
before numpy, scipy and numba are loaded (an interrupt during their import would otherwise show a traceback)."""
_HOME = {name: package for package, names in _EXPORTS.items() for name in names}


def __getattr__(name):
    package = _HOME.get(name)
    if package is None:
        raise AttributeError(f"module 'skijump' has no attribute {name!r}")
    value = getattr(importlib.import_module(package), name)
    globals()[name] = value  # once found, an ordinary attribute
    return value


def __dir__():
    return sorted(set(globals()) | set(_HOME))

def crosscheck_jsbsim(aircraft, tw: float, ramp_deg: float, law="constant-psi", **kwargs):
    """The same fly-out in JSBSim against ``sim`` and the Q domain (``validation.jsbsim.compare.crosscheck``).

    Parameters
    ----------
    aircraft : str, path or Aircraft
        A shipped name, an aircraft file or an ``Aircraft``.
    tw : float
        Thrust/weight.
    ramp_deg : float
        Ramp exit angle, deg.
    law : Law or str
        The law (or its name, with default options).
    **kwargs
        ``stock``, ``dt_s``, ``rel_tol``, ``world_studies``, ``verbose`` (see ``crosscheck``).

    Returns
    -------
    CrosscheckResult
        A dict of launch speeds (kt) and largest differences over the same fly-out (deg, kt, ft); the time
        histories as ``.histories``.
    """
    from validation.jsbsim.compare import crosscheck  # JSBSim is loaded only when asked for
    return crosscheck(aircraft, tw, ramp_deg, law, **kwargs)


__all__ = [
    "CONTROLLERS", "DEG", "LAWS", "SEA_LEVEL", "Aircraft", "Atmosphere", "ConstantPitch", "ConstantThrust",
    "ErrorModel", "Family", "Flyout", "FlyoutResult", "Ideal", "InfeasibleError", "InputError", "LaunchSpeed", "Law",
    "MarginResult", "Metrics", "OptimumAlpha", "Outcome", "PitchController", "QCase", "QSolution", "Runs",
    "RuntimeFailure", "SkijumpError", "Study", "StudyResult", "TabulatedThrust", "crosscheck_jsbsim",
    "failure_curve", "FasterExits", "faster_exits",
    "fly", "launch_speed", "launch_speeds", "load_aircraft", "load_aircraft_file", "make_law",
    "make_propulsion", "margin_study", "nominal_study", "pitch_engine", "run_study", "shipped_aircraft_files",
    "shipped_aircraft_names", "solve",
    "solve_batch", "solve_family",
    "GroundRun", "Rollup", "RollupResult", "arc", "fly_rollup", "read_table", "shortest_deck_run",
    # optimal control (optimal/): the lowest exit speed over effector histories, and its controllers
    "EffectorHistory", "FourSpeeds", "Mesh", "OptimalCase", "OptimalSolution", "ReferenceFollowing", "four_speeds",
    "solve_optimal",
]
