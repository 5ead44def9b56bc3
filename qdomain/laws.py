"""Angle-of-attack laws: each is one class that acts, behind one protocol (report section 3; SPEC 2).

A law says what alpha (or attitude) it commands at a flight state, where it trims, what inputs it
accepts and how it describes itself. The Q-domain solver, the time-domain controller, the JSBSim
fly-out and the command line call these methods without knowing which law they have; adding a law
is one class, its tests and one line in ``LAWS``.

Batches: ``stack(laws, ramps)`` makes one law whose parameters are arrays (one element per batch
member, the ramp angle resolved), and ``take(idx)`` selects members, as the aerodynamic models do.
"""

from collections import namedtuple
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np

from aircraft import Aircraft, InputError, checks
from aircraft.constants import DEG, deg_out
from aircraft.defaults import ALPHA_MAX_DEG

from .effector import Scheduled, StickFixed
from .equations import path_accels_g
from .optimum import AlphaChoice, optimum_alpha, search_grid

# How each law describes itself to the compiled fly-out kernel (sim.kernel): a named tuple of its
# parameters for one fly-out (ramp resolved), one tuple class per law; the kernel's dispatch on the tuple's
# class is the compiled counterpart of calling the law's methods. Radians.
ConstantPitchModel = namedtuple("ConstantPitchModel", "psi_rad")
OptimumAlphaModel = namedtuple("OptimumAlphaModel", (
    "alpha_max_rad alpha_trim_rad alpha_min_rad grid_rad grid_sin grid_cos grid_cl grid_cd "
    "max_sin max_cos max_cl max_cd max_cl_slope max_cd_slope max_cl_curvature max_cd_curvature"))


class Law(Protocol):
    """What every law does. Angles in radians; arrays elementwise."""

    name: ClassVar[str]
    options: ClassVar[tuple[str, ...]]  # the keyword options of ``from_options`` (degrees)
    pitch_dynamics: ClassVar[bool]  # True: the law sets the effector and the pitching-moment equation (2.28)
    #                                 decides alpha (qdomain.pitch); False: the law sets alpha itself

    @classmethod
    def from_options(cls, **options) -> "Law": ...

    def check(self, aircraft: Aircraft, ramp_rad: float) -> None:
        """Raise InputError when the law cannot be flown by this aircraft from this ramp."""

    def bind(self, aircraft: Aircraft) -> "Law":
        """The law with what it needs from this aircraft resolved (a law set by the effector finds its
        moment-trim alpha in the aircraft's pitch model); the other laws return themselves."""

    def exit_conditions(self) -> tuple[float, float] | None:
        """(alpha_exit rad, q_exit rad/s) when they are inputs of the law itself, else None."""

    def trim_alpha(self, ramp_rad: float) -> float: ...

    def describe(self, ramp_rad: float | None) -> str:
        """One line for people; ``ramp_rad`` None: for a family over ramp angles."""

    def summary(self, ramp_rad: float) -> dict:
        """The law's own parameters for output, units in the names."""

    def option_values(self, ramp_rad: float) -> dict:
        """Each of ``options`` with the value the law flies (what an unset option stands for), in the
        vocabulary's names: the echo of a command's inputs."""

    def held_attitude(self, ramp_rad: float) -> float | None:
        """The pitch attitude the law holds constant, if it holds one."""

    def max_alpha(self, ramp_rad: float) -> float:
        """The largest alpha the law commands on a Q-domain path (theta >= 0 there), rad."""

    @classmethod
    def stack(cls, laws: Sequence["Law"], ramps_rad: Sequence[float]) -> "Law": ...

    def take(self, idx) -> "Law": ...

    def choose(self, aero, tau, alpha_e, q, theta) -> AlphaChoice:
        """Q domain: the alpha at (Q, theta) with N, F there (a stacked law, see the module docstring)."""

    def flown_alpha(self, aero, tau, alpha_e, q, theta, ramp_rad: float, q_trim) -> np.ndarray:
        """Time domain: the alpha the law commands at (Q, theta), trim Q ``q_trim`` (the law flown exactly)."""

    def attitude_command(self, aero, tau, alpha_e, q, theta, theta_dot: Callable, ramp_rad: float, q_trim):
        """Time domain: (psi_cmd, psi_dot_cmd) for a pitch controller; ``theta_dot()`` gives the flight-path
        angle rate when the law needs it."""

    def kernel_model(self, aircraft: Aircraft, ramp_rad: float) -> tuple:
        """This law flown by ``aircraft`` from this ramp, for the compiled kernel (sim.kernel): its named
        tuple of parameters (radians)."""


def _scalar_or_take(value, idx):
    return value if np.ndim(value) == 0 else np.asarray(value)[idx]


@dataclass(frozen=True)
class ConstantPitch:
    """Constant pitch attitude psi = alpha + theta. ``psi_rad=None`` means psi = the ramp angle."""

    psi_rad: float | None = None
    name: ClassVar[str] = "constant-psi"
    options: ClassVar[tuple[str, ...]] = ("psi_deg",)
    pitch_dynamics: ClassVar[bool] = False

    @classmethod
    def from_options(cls, psi_deg: float | None = None) -> "ConstantPitch":
        return cls(None if psi_deg is None else psi_deg * DEG)

    def psi(self, ramp_rad: float) -> float:
        return ramp_rad if self.psi_rad is None else self.psi_rad

    def check(self, aircraft: Aircraft, ramp_rad: float) -> None:
        aero = aircraft.aero
        unset = " (psi unset flies psi = `ramp_rad`)" if self.psi_rad is None else ""
        checks.angle("psi_rad", self.psi(ramp_rad), aero.alpha_min_rad / DEG, aero.alpha_max_rad / DEG,
                     how_to_ask=f"the pitch attitude must lie inside {aircraft.name}'s aerodynamic data{unset}")
        exit_alpha = self.psi(ramp_rad) - ramp_rad  # at the exit theta is the ramp angle; alpha rises to psi
        if exit_alpha < aero.alpha_min_rad and not checks.at_bound(exit_alpha / DEG, aero.alpha_min_rad / DEG):
            raise InputError(f"`psi_rad` {self.psi(ramp_rad) / DEG:g} deg on a `ramp_rad` {ramp_rad / DEG:g} deg ramp "
                             f"is not allowed: alpha at the exit, psi - ramp = {exit_alpha / DEG:g} deg, must be >= "
                             f"{aero.alpha_min_rad / DEG:g} deg, the lowest of {aircraft.name}'s aerodynamic data")

    def bind(self, aircraft: Aircraft) -> "ConstantPitch":
        return self

    def exit_conditions(self) -> None:
        return None

    def trim_alpha(self, ramp_rad: float) -> float:
        return self.psi(ramp_rad)

    def describe(self, ramp_rad: float | None) -> str:
        if ramp_rad is None and self.psi_rad is None:
            return "constant pitch attitude psi = ramp angle"
        return f"constant pitch attitude psi = {self.psi(ramp_rad) / DEG:g} deg"

    def summary(self, ramp_rad: float) -> dict:
        return {"psi_deg": deg_out(self.psi(ramp_rad))}

    def option_values(self, ramp_rad: float) -> dict:
        return self.summary(ramp_rad)

    def held_attitude(self, ramp_rad: float) -> float:
        return self.psi(ramp_rad)

    def max_alpha(self, ramp_rad: float) -> float:
        return self.psi(ramp_rad)  # alpha = psi - theta, theta >= 0

    @classmethod
    def stack(cls, laws, ramps_rad) -> "ConstantPitch":
        return cls(np.array([law.psi(r) for law, r in zip(laws, ramps_rad, strict=True)], dtype=float))

    def take(self, idx) -> "ConstantPitch":
        return ConstantPitch(_scalar_or_take(self.psi_rad, idx))

    def choose(self, aero, tau, alpha_e, q, theta) -> AlphaChoice:
        alpha = self.psi_rad - theta
        normal, along = path_accels_g(aero, tau, alpha_e, q, alpha, theta)
        return AlphaChoice(alpha, normal, along, np.zeros(np.shape(alpha), dtype=bool))

    def flown_alpha(self, aero, tau, alpha_e, q, theta, ramp_rad, q_trim):
        return self.psi(ramp_rad) - theta

    def attitude_command(self, aero, tau, alpha_e, q, theta, theta_dot, ramp_rad, q_trim):
        return self.psi(ramp_rad), 0.0

    def kernel_model(self, aircraft: Aircraft, ramp_rad: float) -> ConstantPitchModel:
        return ConstantPitchModel(float(self.psi(ramp_rad)))


@dataclass(frozen=True)
class OptimumAlpha:
    """Best dtheta/dQ with alpha <= alpha_max, trimmed at alpha_trim (None: alpha_trim = alpha_max)."""

    alpha_max_rad: float = ALPHA_MAX_DEG * DEG
    alpha_trim_rad: float | None = None
    name: ClassVar[str] = "optimum-alpha"
    options: ClassVar[tuple[str, ...]] = ("alpha_max_deg", "alpha_trim_deg")
    pitch_dynamics: ClassVar[bool] = False

    @classmethod
    def from_options(cls, alpha_max_deg: float | None = None, alpha_trim_deg: float | None = None) -> "OptimumAlpha":
        alpha_max = ALPHA_MAX_DEG if alpha_max_deg is None else alpha_max_deg
        return cls(alpha_max * DEG, None if alpha_trim_deg is None else alpha_trim_deg * DEG)

    def check(self, aircraft: Aircraft, ramp_rad: float) -> None:
        aero = aircraft.aero
        lo, hi = aero.alpha_min_rad / DEG, aero.alpha_max_rad / DEG
        data = f"alpha must lie inside {aircraft.name}'s aerodynamic data"
        checks.angle("alpha_max_rad", self.alpha_max_rad, lo, hi, low_open=True, how_to_ask=data)
        checks.angle("alpha_trim_rad", self.trim_alpha(), lo, hi, how_to_ask=data)
        if self.trim_alpha() > self.alpha_max_rad:
            raise InputError(f"`alpha_trim_rad` {self.trim_alpha() / DEG:g} deg is above `alpha_max_rad` "
                             f"{self.alpha_max_rad / DEG:g} deg: alpha_trim must be <= alpha_max")

    def bind(self, aircraft: Aircraft) -> "OptimumAlpha":
        return self

    def exit_conditions(self) -> None:
        return None

    def trim_alpha(self, ramp_rad: float = 0.0) -> float:
        return self.alpha_max_rad if self.alpha_trim_rad is None else self.alpha_trim_rad

    def describe(self, ramp_rad: float | None = None) -> str:
        return (f"optimum alpha, alpha_max = {self.alpha_max_rad / DEG:g} deg, "
                f"alpha_trim = {self.trim_alpha() / DEG:g} deg")

    def summary(self, ramp_rad: float) -> dict:
        return {"alpha_max_deg": deg_out(self.alpha_max_rad)}

    def option_values(self, ramp_rad: float) -> dict:
        return {**self.summary(ramp_rad), "alpha_trim_deg": deg_out(self.trim_alpha())}

    def held_attitude(self, ramp_rad: float) -> None:
        return None

    def max_alpha(self, ramp_rad: float) -> float:
        return self.alpha_max_rad

    @classmethod
    def stack(cls, laws, ramps_rad) -> "OptimumAlpha":
        return cls(np.array([law.alpha_max_rad for law in laws], dtype=float),
                   np.array([law.trim_alpha() for law in laws], dtype=float))

    def take(self, idx) -> "OptimumAlpha":
        return OptimumAlpha(_scalar_or_take(self.alpha_max_rad, idx),
                            None if self.alpha_trim_rad is None else _scalar_or_take(self.alpha_trim_rad, idx))

    def choose(self, aero, tau, alpha_e, q, theta) -> AlphaChoice:
        """``optimum_alpha``; where no alpha <= alpha_max keeps F > 0 (the aircraft decelerates whatever it
        does, as just after a low-thrust exit) the best dtheta/dQ has no meaning, and the law holds
        alpha_max (the most lift it allows)."""
        ch = optimum_alpha(aero, tau, alpha_e, q, theta, self.alpha_max_rad)
        lost = np.isnan(ch.alpha_rad)
        if not lost.any():
            return ch
        alpha = np.where(lost, self.alpha_max_rad, ch.alpha_rad)
        normal, along = path_accels_g(aero, tau, alpha_e, q, alpha, theta)
        return AlphaChoice(alpha, normal, along, ch.level)

    def flown_alpha(self, aero, tau, alpha_e, q, theta, ramp_rad, q_trim):
        """The law as the time domain flies it: ``choose`` below the trim speed, whose launch speed the Q domain
        finds. From the trim speed on the Q-domain solution has ended and the fly-out goes on: the law holds
        the pitch attitude of its trim point, psi = alpha_trim (alpha = alpha_trim - theta, within the
        aerodynamic data's lowest alpha and alpha_max), as the constant-psi law holds its psi. At the trim point
        that is alpha_trim; faster, it lifts more and the aircraft climbs, and the climb takes alpha off, so it
        settles into a climb. Holding alpha_trim at any theta instead pulls the harder the faster the exit:
        from well above the launch speed it zoomed and sank where a slower exit flew away."""
        held = np.minimum(np.maximum(self.trim_alpha() - np.asarray(theta, dtype=float), aero.alpha_min_rad),
                          self.alpha_max_rad)
        shape = np.broadcast_shapes(held.shape, *(np.shape(v) for v in (tau, alpha_e, q, q_trim)))
        q, theta, tau, alpha_e, q_trim, alpha = (np.broadcast_to(np.asarray(v, dtype=float), shape).ravel()
                                                 for v in (q, theta, tau, alpha_e, q_trim, held))
        alpha = alpha.copy()
        i = np.nonzero(q < q_trim)[0]
        if i.size:  # the search only where it is flown (a point's alpha does not depend on its batch)
            alpha[i] = self.take(i).choose(aero.take(i), tau[i], alpha_e[i], q[i], theta[i]).alpha_rad
        return alpha.reshape(shape)

    def attitude_command(self, aero, tau, alpha_e, q, theta, theta_dot, ramp_rad, q_trim):
        return self.flown_alpha(aero, tau, alpha_e, q, theta, ramp_rad, q_trim) + theta, theta_dot()

    def kernel_model(self, aircraft: Aircraft, ramp_rad: float) -> OptimumAlphaModel:
        """The law's limits and, evaluated once here with numpy as ``optimum_alpha`` evaluates them, the search
        grid (``optimum.search_grid``) with sin and cos of alpha + alpha_e, C_L and C_D at its angles, and the
        model's values and derivatives at alpha_max."""
        aero, alpha_e = aircraft.aero, aircraft.thrust_angle_rad
        amin, amax = float(aero.alpha_min_rad), float(self.alpha_max_rad)
        grid = np.ascontiguousarray(search_grid(aero, np.array([amin]), np.array([amax]))[0])
        cl, cd = (np.ascontiguousarray(np.broadcast_to(c, grid.shape), dtype=float) for c in aero.coefficients(grid))
        top = np.array([amax])
        cl_max, cd_max = (float(c[0]) for c in aero.coefficients(top))
        at_max = [float(np.broadcast_to(f(top), (1,))[0]) for f in (aero.lift_slope, aero.drag_slope,
                                                                      aero.lift_curvature, aero.drag_curvature)]
        return OptimumAlphaModel(amax, float(self.trim_alpha()), amin, grid, np.sin(grid + alpha_e),
                                 np.cos(grid + alpha_e), cl, cd, float(np.sin(top + alpha_e)[0]),
                                 float(np.cos(top + alpha_e)[0]), cl_max, cd_max, *at_max)


LAWS: dict[str, type[Law]] = {ConstantPitch.name: ConstantPitch, OptimumAlpha.name: OptimumAlpha,
                              StickFixed.name: StickFixed, Scheduled.name: Scheduled}
"""Every law by its name (the command line's ``--law``)."""


def as_law(law: "Law | str") -> Law:
    """A law given as an object, or by its name with its default options (the Python API's convenience)."""
    return make_law(law) if isinstance(law, str) else law


def make_law(name: str, **options) -> Law:
    """The law ``name`` (a key of LAWS) from its options (degrees; None: the law's default).

    An option that belongs to another law is an input error naming it and its law."""
    if name not in LAWS:
        raise InputError(f"`law` {name!r} is not known: allowed {', '.join(LAWS)}")
    law = LAWS[name]
    given = {k: v for k, v in options.items() if v is not None}
    foreign = [k for k in given if k not in law.options]
    if foreign:
        owners = sorted({other.name for other in LAWS.values() for k in foreign if k in other.options})
        names = " and ".join(f"`{k}`" for k in foreign)
        verb = "belongs" if len(foreign) == 1 else "belong"
        where = f"`law` {' or '.join(owners)}" if owners else "no law"
        raise InputError(f"{names} {verb} to {where}, not to `law` {name}")
    return law.from_options(**given)  # its numbers are checked, against the aircraft, by ``check``
