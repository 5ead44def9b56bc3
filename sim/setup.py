"""What a time-domain fly-out is: the aircraft, law, controller and propulsion (shared by a batch)
and the per-run inputs.

Angles in radians, speeds in ft/s inside; the ``_kt``/``_deg`` helpers are for the edges.
Sink is the height lost below the highest point reached so far (so it is zero exactly when the
flight-path angle never goes below zero, the report's criterion); the lowest height relative to
the ramp exit is reported beside it as ``drop_below_exit_ft``. The criterion of a fly-out is the
report's by default (``max_sink_ft = 0``: theta never below zero after the exit); the ramp exit is
``exit_height_ft`` above the surface, and a fly-out that comes down to it is an impact.
"""

from dataclasses import dataclass, field, fields

import numpy as np

from aircraft import SEA_LEVEL, Aircraft, Atmosphere, ConstantThrust, InputError, Propulsion, checks
from aircraft.constants import DEG, G0_FT_S2, kt_to_fps
from aircraft.defaults import (
    ALPHA_EXIT_LIMIT_DEG,
    EXIT_HEIGHT_FT,
    EXIT_HEIGHT_MAX_FT,
    MAX_SINK_LIMIT_FT,
    Q_EXIT_LIMIT_DEG_S,
    RAMP_MAX_DEG,
    RHO_RANGE_SLUG_FT3,
    T_MAX_LIMIT_S,
    T_MAX_S,
    TW_MAX,
    V_EXIT_MAX_KT,
    WEIGHT_MAX_LB,
)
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
    theta_exit_rad: float | None = None  # flight-path angle at the exit (None: the ramp angle)
    delta_exit_rad: float | None = None  # effector at the exit (None: the controller's first command)

    def __post_init__(self):
        ac = self.aircraft
        checks.angle("ramp_rad", self.ramp_rad, 0.0, RAMP_MAX_DEG, low_open=True, high_open=True)
        self.controller.check(ac)
        checks.number("t_max_s", self.t_max_s, 0.0, T_MAX_LIMIT_S, low_open=True, unit="s")
        checks.number("max_sink_ft", self.max_sink_ft, 0.0, MAX_SINK_LIMIT_FT, unit="ft")
        checks.number("exit_height_ft", self.exit_height_ft, 0.0, EXIT_HEIGHT_MAX_FT, low_open=True, unit="ft",
                      how_to_ask="the height of the ramp exit above the surface")
        checks.angle("alpha_exit_rad", self.alpha_exit_rad, -ALPHA_EXIT_LIMIT_DEG, ALPHA_EXIT_LIMIT_DEG,
                     low_open=True, high_open=True)
        checks.number("q_exit_rad_s", self.q_exit_rad_s, -Q_EXIT_LIMIT_DEG_S, Q_EXIT_LIMIT_DEG_S, unit="deg/s",
                      scale=1.0 / DEG)
        if self.theta_exit_rad is not None:
            checks.angle("theta_exit_rad", self.theta_exit_rad, -RAMP_MAX_DEG, RAMP_MAX_DEG, low_open=True,
                         high_open=True)
        if self.delta_exit_rad is not None and ac.pitch is not None:
            eff = ac.pitch.effector
            checks.angle("delta_exit_rad", self.delta_exit_rad, eff.delta_min_rad / DEG, eff.delta_max_rad / DEG)
        self.law.check(ac, self.ramp_rad)
        object.__setattr__(self, "law", self.law.bind(ac))
        _check_law_and_controller(self)

    @property
    def theta_start_rad(self) -> float:
        """The flight-path angle the fly-out starts at: the ramp angle unless the exit state says otherwise."""
        return self.ramp_rad if self.theta_exit_rad is None else self.theta_exit_rad

    @property
    def ideal(self) -> bool:
        """The law is flown exactly (no pitch dynamics)."""
        return self.controller.exact


def _check_law_and_controller(flyout: Flyout) -> None:
    """A law that sets the effector flies with no pitch controller (the held effector), the other laws with a
    controller; a law's own exit conditions are the fly-out's."""
    law, ctl = flyout.law, flyout.controller
    open_loop = getattr(ctl, "open_loop", False)  # a controller without the attribute closes the loop
    if type(law).pitch_dynamics and not open_loop:
        raise InputError(f"law {law.name} sets the pitch effector: it flies with no controller (held-effector), "
                         f"not with controller {ctl.name}")
    if open_loop and not type(law).pitch_dynamics and ctl.name == "held-effector":
        raise InputError(f"controller held-effector flies the laws that set the effector (stick-fixed, scheduled), "
                         f"not law {law.name}")
    given = law.exit_conditions()
    if given is not None and (given[0] != flyout.alpha_exit_rad or given[1] != flyout.q_exit_rad_s):
        raise InputError(f"law {law.name} has alpha_exit {given[0] / DEG:g} deg and q_exit {given[1] / DEG:g} deg/s; "
                         f"the fly-out has `alpha_exit_rad` {flyout.alpha_exit_rad / DEG:g} deg and `q_exit_rad_s` "
                         f"{flyout.q_exit_rad_s / DEG:g} deg/s: give the same exit conditions to both")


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
        checks.numbers("v_exit_kt", self.v_exit_fps, 0.0, V_EXIT_MAX_KT, low_open=True, unit="kt",
                       scale=1.0 / kt_to_fps(1.0))
        checks.numbers("tw", self.tw, 0.0, TW_MAX, low_open=True)
        checks.numbers("weight_lb", self.weight_lb, 0.0, WEIGHT_MAX_LB, low_open=True, unit="lb")
        checks.numbers("density_slug_ft3", self.rho, *RHO_RANGE_SLUG_FT3, unit="slug/ft^3")

    @classmethod
    def nominal(cls, flyout: Flyout, v_exit_kt, tw=None, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL):
        ac = flyout.aircraft
        v = np.atleast_1d(np.asarray(v_exit_kt, dtype=float))
        checks.numbers("v_exit_kt", v, 0.0, V_EXIT_MAX_KT, low_open=True, unit="kt")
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
