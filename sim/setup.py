"""What a time-domain fly-out is: the aircraft, law, controller and propulsion (shared by a batch)
and the per-run inputs.

Angles in radians, speeds in ft/s inside; the ``_kt``/``_deg`` helpers are for the edges.
Sink is the height lost below the highest point reached so far (so it is zero exactly when the
flight-path angle never goes below zero, the report's criterion); the lowest height relative to
the ramp exit is reported beside it as ``drop_below_exit_ft``. The criterion of a fly-out is the
report's by default (``max_sink_ft = 0``: theta never below zero after the exit); the ramp exit is
``exit_height_ft`` above the surface, and a fly-out that comes down to it is an impact.
"""

import math
from dataclasses import dataclass, field, fields

import numpy as np

from aircraft import SEA_LEVEL, Aircraft, Atmosphere, ConstantThrust, InputError, Propulsion
from aircraft.constants import DEG, G0_FT_S2, kt_to_fps
from aircraft.defaults import ALPHA_EXIT_LIMIT_DEG, EXIT_HEIGHT_FT, RAMP_MAX_DEG, T_MAX_S
from qdomain import ConstantPitch, Law

from .control import Controller, PitchController


@dataclass(frozen=True)
class Flyout:
    """The part of a fly-out that a batch of runs shares."""

    aircraft: Aircraft
    ramp_rad: float
    law: Law = field(default_factory=ConstantPitch)
    controller: Controller = field(default_factory=PitchController)
    alpha_exit_rad: float = 0.0
    q_exit_rad_s: float = 0.0
    propulsion: Propulsion = field(default_factory=ConstantThrust)
    t_max_s: float = T_MAX_S
    max_sink_ft: float = 0.0  # the allowed sink, ft: a run that sinks more fails (outcome sink)
    exit_height_ft: float = EXIT_HEIGHT_FT  # the ramp exit above the surface, ft (impact below it)

    def __post_init__(self):
        ac = self.aircraft
        if not (math.isfinite(self.ramp_rad) and 0.0 < self.ramp_rad < RAMP_MAX_DEG * DEG):
            raise InputError(f"ramp angle {self.ramp_rad / DEG:g} deg is not allowed: it must be in (0, "
                             f"{RAMP_MAX_DEG:g}) deg")
        self.controller.check(ac)
        if not (self.t_max_s > 0 and math.isfinite(self.t_max_s)):
            raise InputError("t_max must be a positive number of seconds")
        if not self.max_sink_ft >= 0:
            raise InputError(f"max sink {self.max_sink_ft:g} ft is not allowed: it must be >= 0")
        if not (self.exit_height_ft > 0 and math.isfinite(self.exit_height_ft)):
            raise InputError(f"exit height {self.exit_height_ft:g} ft is not allowed: it must be > 0 (the ramp exit "
                             "above the surface)")
        if not abs(self.alpha_exit_rad) < ALPHA_EXIT_LIMIT_DEG * DEG:
            raise InputError(f"alpha at exit must be within +-{ALPHA_EXIT_LIMIT_DEG:g} deg")
        self.law.check(ac, self.ramp_rad)

    @property
    def ideal(self) -> bool:
        """The law is flown exactly (no pitch dynamics)."""
        return self.controller.exact


@dataclass(frozen=True, eq=False)
class Runs:
    """Per-run inputs, one array element per run: exit airspeed (ft/s), T/W, weight (lb), air
    density (slug/ft^3). Thrust is T/W times the run's weight."""

    v_exit_fps: np.ndarray
    tw: np.ndarray
    weight_lb: np.ndarray
    rho: np.ndarray

    def __post_init__(self):
        n = np.size(self.v_exit_fps)
        for f in fields(self):
            arr = np.broadcast_to(np.asarray(getattr(self, f.name), dtype=float), (n,)).copy()
            object.__setattr__(self, f.name, arr)
        if not np.all(self.v_exit_fps > 0):
            raise InputError("exit speed must be > 0 kt")
        if not np.all(self.tw > 0):
            raise InputError("T/W must be > 0")
        if not np.all(self.weight_lb > 0):
            raise InputError("weight must be > 0 lb")
        if not np.all(self.rho > 0):
            raise InputError("air density must be > 0")

    @classmethod
    def nominal(cls, flyout: Flyout, v_exit_kt, tw=None, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL):
        ac = flyout.aircraft
        v = np.atleast_1d(np.asarray(v_exit_kt, dtype=float))
        if not np.all(v > 0):
            raise InputError(f"exit speed {float(np.min(v)):g} kt is not allowed: it must be > 0 kt")
        return cls(kt_to_fps(v), ac.nominal_tw if tw is None else tw, ac.weight_lb if weight_lb is None else weight_lb,
                   atmosphere.density_slug_ft3)

    def __len__(self):
        return self.v_exit_fps.size

    def take(self, idx) -> "Runs":
        return Runs(*(getattr(self, f.name)[idx] for f in fields(self)))

    @property
    def mass_slug(self):
        return self.weight_lb / G0_FT_S2

    @property
    def thrust_lb(self):
        return self.tw * self.weight_lb
