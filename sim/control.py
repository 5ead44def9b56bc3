"""How the pitch axis follows the law: each controller is one class that acts, behind one protocol.

``alpha(...)`` gives the angle of attack of a state (and the thrust direction), ``pitch_rates(...)``
fills the pitch-axis rows of the state derivative; ``exact`` says whether the pitch axis is flown
exactly (no pitch dynamics: psi, q and delta are not integrated). Adding a controller is one class
and one line in ``CONTROLLERS``.

State rows (sim.dynamics): x, h, vx, vy, psi, q, delta.
"""

from collections import namedtuple
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np

from aircraft import InputError, checks

PSI, QRATE, DELTA = 4, 5, 6

# How each controller describes itself to the compiled fly-out kernel (sim.kernel), as the laws and models do:
# one named tuple class per controller, its parameters for one aircraft (the pitch model's own description
# inside). The kernel's dispatch on the tuple's class is the compiled counterpart of calling these methods.
IdealModel = namedtuple("IdealModel", "")
PitchControllerModel = namedtuple("PitchControllerModel", (
    "omega_sq damping inv_tau iyy inv_iyy chord half_chord delta_min delta_max rate_max moment"))
HeldEffectorModel = namedtuple("HeldEffectorModel", "inv_iyy chord half_chord moment")
EffectorHistoryModel = namedtuple("EffectorHistoryModel", (
    "x_points delta_points delta_slopes inv_tau rate_max inv_iyy chord half_chord moment"))
ReferenceFollowingModel = namedtuple("ReferenceFollowingModel", (
    "x_points psi_points psi_slopes q_points q_slopes delta_points delta_slopes omega_sq damping inv_tau iyy inv_iyy "
    "chord half_chord delta_min delta_max rate_max moment"))
UnreadLawModel = namedtuple("UnreadLawModel", "")
"""What the kernel is given for the law of a controller that does not read it (``reads_law`` False): the law's
only part in such a flight is its trim point, which the plant carries."""


class Controller(Protocol):
    name: ClassVar[str]
    exact: ClassVar[bool]
    open_loop: ClassVar[bool]  # True: no pitch controller, the law sets the effector (flies the effector laws)
    reads_law: ClassVar[bool]  # False: flies a schedule of its own; the law only sets the trim point

    def alpha(self, flyout, plant, s, tau, q_nd, theta) -> tuple[np.ndarray, np.ndarray]:
        """(alpha, alpha + alpha_e + theta): the angle of attack and the thrust line's angle to the horizon."""

    def attitude(self, s, alpha, theta) -> np.ndarray:
        """The pitch attitude psi of the state."""

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        """Write d[PSI], d[QRATE], d[DELTA]; return (delta_cmd, saturated) or (None, None)."""

    def kernel_model(self, aircraft) -> tuple:
        """This controller on ``aircraft`` for the compiled kernel (sim.kernel): its named tuple."""


@dataclass(frozen=True)
class Ideal:
    """The attitude (constant psi) or alpha (optimum) follows the law's command exactly."""

    name: ClassVar[str] = "ideal"
    exact: ClassVar[bool] = True
    open_loop: ClassVar[bool] = False
    reads_law: ClassVar[bool] = True

    def check(self, aircraft) -> None:
        pass

    def alpha(self, flyout, plant, s, tau, q_nd, theta):
        ac = flyout.aircraft
        alpha = flyout.law.flown_alpha(ac.aero, tau, ac.thrust_angle_rad, q_nd, theta, flyout.ramp_rad, plant.q_trim)
        return alpha, alpha + (ac.thrust_angle_rad + theta)

    def attitude(self, s, alpha, theta):
        return alpha + theta

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        d[PSI:] = 0.0
        return None, None

    def kernel_model(self, aircraft) -> IdealModel:
        return IdealModel()


class _PitchDynamics:
    """For the controllers that fly the pitch equation (eq 2.4): the pitch attitude psi is a state, and alpha is
    psi less the climb angle."""

    def alpha(self, flyout, plant, s, tau, q_nd, theta):
        return s[PSI] - theta, s[PSI] + flyout.aircraft.thrust_angle_rad  # alpha + alpha_e + theta

    def attitude(self, s, alpha, theta):
        return s[PSI]


@dataclass(frozen=True)
class PitchController(_PitchDynamics):
    """Nonlinear dynamic inversion of the pitch axis, tracking the law's pitch attitude.

    Desired pitch acceleration omega^2 (psi_cmd - psi) + 2 zeta omega (psi_cmd' - q); the
    effector command is what the aircraft's own pitch model says gives that moment at the current
    dynamic pressure, so the loop gain is scheduled with dynamic pressure by construction and one
    set of gains serves from launch to trim. The effector follows a first-order lag with travel and
    rate limits; what it cannot give is saturation, counted and reported, not hidden.
    """

    omega_rad_s: float = 3.0
    zeta: float = 0.9
    actuator_tau_s: float = 0.05
    name: ClassVar[str] = "default"
    exact: ClassVar[bool] = False
    open_loop: ClassVar[bool] = False
    reads_law: ClassVar[bool] = True

    def __post_init__(self):
        checks.number("omega_rad_s", self.omega_rad_s, 0.0, 100.0, low_open=True, unit="rad/s")
        checks.number("zeta", self.zeta, 0.0, 10.0, low_open=True)
        checks.number("actuator_tau_s", self.actuator_tau_s, 0.0, 10.0, low_open=True, unit="s")

    def check(self, aircraft) -> None:
        if aircraft.pitch is None or aircraft.iyy_slug_ft2 is None:
            raise InputError(f"{aircraft.name} has no pitch data ([pitch] and mass.iyy_slug_ft2): the default "
                             "controller needs them; use the ideal controller")

    def kernel_model(self, aircraft) -> PitchControllerModel:
        """The gains as ``pitch_rates`` forms them, the aircraft's inertia, chord and effector limits, and its
        pitch model's own description."""
        w, eff = self.omega_rad_s, aircraft.pitch.effector
        return PitchControllerModel(w * w, 2.0 * self.zeta * w, 1.0 / self.actuator_tau_s, aircraft.iyy_slug_ft2,
                                    1.0 / aircraft.iyy_slug_ft2, aircraft.mean_chord_ft, 0.5 * aircraft.mean_chord_ft,
                                    eff.delta_min_rad, eff.delta_max_rad, eff.rate_max_rad_s,
                                    aircraft.pitch.moment.kernel_model())

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        ac = flyout.aircraft
        pitch = ac.pitch
        eff = pitch.effector
        psi, q, delta = s[PSI], s[QRATE], s[DELTA]
        psi_cmd, psi_dot_cmd = flyout.law.attitude_command(ac.aero, tau, ac.thrust_angle_rad, q_nd, theta, theta_dot,
                                                           flyout.ramp_rad, plant.q_trim)
        psi_err = psi_cmd - psi
        moment_scale = qbar_s * ac.mean_chord_ft  # ft lb per unit C_m
        cm_now = pitch.moment.cm(alpha, delta, q * (0.5 * ac.mean_chord_ft) * inv_v)
        w = self.omega_rad_s
        psi_ddot_wanted = (w * w) * psi_err + (2.0 * self.zeta * w) * (psi_dot_cmd - q)
        raw = delta + (ac.iyy_slug_ft2 * psi_ddot_wanted / moment_scale - cm_now) / pitch.moment.cm_delta(alpha, delta)
        delta_cmd = np.clip(raw, eff.delta_min_rad, eff.delta_max_rad)
        wanted_rate = (delta_cmd - delta) * (1.0 / self.actuator_tau_s)
        delta_rate = np.clip(wanted_rate, -eff.rate_max_rad_s, eff.rate_max_rad_s)
        d[PSI] = q
        d[QRATE] = cm_now * moment_scale * (1.0 / ac.iyy_slug_ft2)
        d[DELTA] = delta_rate
        saturated = ((raw != delta_cmd) | (delta_rate != wanted_rate)) if with_point else None
        return delta_cmd, saturated


@dataclass(frozen=True)
class HeldEffector(_PitchDynamics):
    """No controller: the effector is where the law puts it, ``law.effector_rad(Q)`` (held at one setting
    for stick fixed, moved with Q for a schedule), and the aircraft's own pitching moment flies it (eq 2.4).
    The same effector function as the Q-domain solution of eq 2.28 (qdomain.pitch). The state's delta row
    records the position: its rate is d delta/dQ times dQ/dt; the moment uses ``effector_rad(Q)`` itself."""

    name: ClassVar[str] = "held-effector"
    exact: ClassVar[bool] = False
    open_loop: ClassVar[bool] = True
    reads_law: ClassVar[bool] = True

    def check(self, aircraft) -> None:
        if aircraft.pitch is None or aircraft.iyy_slug_ft2 is None:
            raise InputError(f"{aircraft.name} has no pitch data ([pitch] and mass.iyy_slug_ft2): the held "
                             "effector needs them")

    def kernel_model(self, aircraft) -> HeldEffectorModel:
        """The aircraft's pitch inertia and chord as ``pitch_rates`` forms them, and its pitch model's own
        description (the effector position comes from the law's own description)."""
        return HeldEffectorModel(1.0 / aircraft.iyy_slug_ft2, aircraft.mean_chord_ft, 0.5 * aircraft.mean_chord_ft,
                                 aircraft.pitch.moment.kernel_model())

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        ac = flyout.aircraft
        law = flyout.law
        delta = law.effector_rad(q_nd)
        cm = ac.pitch.moment.cm(alpha, delta, s[QRATE] * (0.5 * ac.mean_chord_ft) * inv_v)
        q_dot = 2.0 * plant.rho_s * (s[2] * d[2] + s[3] * d[3]) / plant.weight  # dQ/dt from V dV/dt
        d[PSI] = s[QRATE]
        d[QRATE] = cm * (qbar_s * ac.mean_chord_ft) * (1.0 / ac.iyy_slug_ft2)
        d[DELTA] = law.effector_slope(q_nd) * q_dot
        return delta, (np.zeros(np.shape(q_nd), dtype=bool) if with_point else None)


CONTROLLERS: dict[str, type[Controller]] = {Ideal.name: Ideal, PitchController.name: PitchController,
                                            HeldEffector.name: HeldEffector}
"""Every controller by its name (the command line's ``--controller``)."""


@dataclass(frozen=True, eq=False)
class EffectorHistory(_PitchDynamics):
    """Open loop: the effector follows a given schedule, no feedback at all (an optimal control's delta(t)).

    The schedule is delta against the horizontal distance from the ramp exit, ``x_ft`` (increasing) and
    ``delta_rad``, linear between its points and held after the last. The simulator's state carries no
    clock, and x increases monotonically from 0 during a fly-out, so x is the schedule's clock: on the
    trajectory the schedule was made from, delta(x(t)) is that trajectory's delta(t) exactly. The effector is
    a position servo on the schedule, with the schedule's own rate fed forward: rate = d(delta)/dx times the
    horizontal speed + (delta_schedule - delta) / ``actuator_tau_s``, clipped to the aircraft's rate limit
    (saturated when clipped); its travel is that of the schedule, checked against the aircraft's limits.
    There is no feedback of the flight (attitude, alpha, speed): the flight is open loop.
    """

    x_ft: np.ndarray
    delta_rad: np.ndarray
    actuator_tau_s: float = 0.02
    name: ClassVar[str] = "effector-history"
    exact: ClassVar[bool] = False
    open_loop: ClassVar[bool] = False  # not an effector law's: the schedule is the controller's own
    reads_law: ClassVar[bool] = False

    def __post_init__(self):
        x = np.asarray(self.x_ft, dtype=float)
        d = np.asarray(self.delta_rad, dtype=float)
        if x.ndim != 1 or x.shape != d.shape or x.size < 2 or not (np.all(np.isfinite(x)) and np.all(np.isfinite(d))):
            raise InputError("an effector history needs finite, equally long x_ft and delta_rad of at least 2 points")
        if x[0] != 0.0 or np.any(np.diff(x) <= 0):
            raise InputError("an effector history's x_ft must start at 0 ft (the ramp exit) and increase strictly")
        object.__setattr__(self, "x_ft", x)
        object.__setattr__(self, "delta_rad", d)
        checks.number("actuator_tau_s", self.actuator_tau_s, 0.0, 10.0, low_open=True, unit="s")

    def check(self, aircraft) -> None:
        PitchController().check(aircraft)
        eff = aircraft.pitch.effector
        tol = 1e-9
        if self.delta_rad.min() < eff.delta_min_rad - tol or self.delta_rad.max() > eff.delta_max_rad + tol:
            raise InputError(f"an effector history goes outside {aircraft.name}'s effector travel "
                             f"[{eff.delta_min_rad:.6g}, {eff.delta_max_rad:.6g}] rad")

    def kernel_model(self, aircraft) -> EffectorHistoryModel:
        """The schedule with its segment slopes (as ``_schedule`` forms them), the servo's and the aircraft's
        constants as ``pitch_rates`` forms them, and the pitch model's own description."""
        return EffectorHistoryModel(*_schedule_model(self.x_ft, self.delta_rad), 1.0 / self.actuator_tau_s,
                                    aircraft.pitch.effector.rate_max_rad_s, 1.0 / aircraft.iyy_slug_ft2,
                                    aircraft.mean_chord_ft, 0.5 * aircraft.mean_chord_ft,
                                    aircraft.pitch.moment.kernel_model())

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        ac = flyout.aircraft
        eff = ac.pitch.effector
        x, q, delta = s[0], s[QRATE], s[DELTA]
        delta_cmd, slope = _schedule(self.x_ft, self.delta_rad, x)
        wanted_rate = slope * d[0] + (delta_cmd - delta) * (1.0 / self.actuator_tau_s)  # d(delta)/dx * dx/dt + servo
        delta_rate = np.clip(wanted_rate, -eff.rate_max_rad_s, eff.rate_max_rad_s)
        moment_scale = qbar_s * ac.mean_chord_ft
        cm_now = ac.pitch.moment.cm(alpha, delta, q * (0.5 * ac.mean_chord_ft) * inv_v)
        d[PSI] = q
        d[QRATE] = cm_now * moment_scale * (1.0 / ac.iyy_slug_ft2)
        d[DELTA] = delta_rate
        saturated = (delta_rate != wanted_rate) if with_point else None
        return delta_cmd, saturated


def _schedule_model(x_ft: np.ndarray, values: np.ndarray) -> tuple[np.ndarray, ...]:
    """(x_ft, values, segment slopes) for the kernel, contiguous float arrays: the slopes as ``_schedule`` (and
    np.interp) form them."""
    x, v = np.ascontiguousarray(x_ft, dtype=float), np.ascontiguousarray(values, dtype=float)
    return x, v, np.ascontiguousarray(np.diff(v) / np.diff(x))


def _schedule(x_ft: np.ndarray, values: np.ndarray, x: np.ndarray):
    """A schedule against distance at x: (value, d(value)/dx), linear between points, held beyond them."""
    slopes = np.diff(values) / np.diff(x_ft)
    seg = np.searchsorted(x_ft, x, side="right") - 1
    slope = np.where((seg >= 0) & (seg < slopes.size), slopes[np.clip(seg, 0, slopes.size - 1)], 0.0)
    return np.interp(x, x_ft, values), slope


@dataclass(frozen=True, eq=False)
class ReferenceFollowing(_PitchDynamics):
    """Follows a reference trajectory (an optimal control's): its effector history fed forward, and the
    dynamic inversion of ``PitchController`` closed on the reference's attitude.

    The reference is a schedule against the horizontal distance from the ramp exit (as ``EffectorHistory``):
    attitude psi_ref, pitch rate q_ref and effector delta_ref, held after the last point. The pitch
    acceleration wanted is the reference's own, q_ref' (fed forward), plus omega^2 (psi_ref - psi) +
    2 zeta omega (q_ref - q); the effector command is the aircraft's pitch model inverted about delta_ref:
    delta_ref + (I psi''_wanted / (qbar S c) - C_m(alpha, delta_ref, qhat)) / C_m_delta, so that on the
    reference it is delta_ref exactly. The effector follows its command with the reference's rate fed forward
    and a first-order lag on the rest, within the aircraft's travel and rate limits (saturation reported).
    """

    x_ft: np.ndarray
    psi_rad: np.ndarray
    q_rad_s: np.ndarray
    delta_rad: np.ndarray
    omega_rad_s: float = 3.0
    zeta: float = 0.9
    actuator_tau_s: float = 0.05
    name: ClassVar[str] = "reference-following"
    exact: ClassVar[bool] = False
    open_loop: ClassVar[bool] = False
    reads_law: ClassVar[bool] = False

    def __post_init__(self):
        EffectorHistory(self.x_ft, self.delta_rad)  # the same checks of the schedule
        for f in ("x_ft", "psi_rad", "q_rad_s", "delta_rad"):
            arr = np.asarray(getattr(self, f), dtype=float)
            if arr.shape != np.shape(self.x_ft) or not np.all(np.isfinite(arr)):
                raise InputError(f"a reference's {f} must be finite and as long as its x_ft")
            object.__setattr__(self, f, arr)
        PitchController(self.omega_rad_s, self.zeta, self.actuator_tau_s)  # the same checks of the gains

    def check(self, aircraft) -> None:
        EffectorHistory(self.x_ft, self.delta_rad).check(aircraft)

    def kernel_model(self, aircraft) -> ReferenceFollowingModel:
        """The reference's three schedules with their segment slopes, the gains as ``pitch_rates`` forms them,
        the aircraft's inertia, chord and effector limits, and its pitch model's own description."""
        w, eff = self.omega_rad_s, aircraft.pitch.effector
        return ReferenceFollowingModel(*_schedule_model(self.x_ft, self.psi_rad),
                                       *_schedule_model(self.x_ft, self.q_rad_s)[1:],
                                       *_schedule_model(self.x_ft, self.delta_rad)[1:],
                                       w * w, 2.0 * self.zeta * w, 1.0 / self.actuator_tau_s, aircraft.iyy_slug_ft2,
                                       1.0 / aircraft.iyy_slug_ft2, aircraft.mean_chord_ft,
                                       0.5 * aircraft.mean_chord_ft, eff.delta_min_rad, eff.delta_max_rad,
                                       eff.rate_max_rad_s, aircraft.pitch.moment.kernel_model())

    def pitch_rates(self, flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau, with_point):
        ac = flyout.aircraft
        pitch, eff = ac.pitch, ac.pitch.effector
        x, psi, q, delta = s[0], s[PSI], s[QRATE], s[DELTA]
        vx = d[0]
        psi_ref, _ = _schedule(self.x_ft, self.psi_rad, x)
        q_ref, dq_dx = _schedule(self.x_ft, self.q_rad_s, x)
        delta_ref, ddelta_dx = _schedule(self.x_ft, self.delta_rad, x)
        moment_scale = qbar_s * ac.mean_chord_ft
        qhat = q * (0.5 * ac.mean_chord_ft) * inv_v
        w = self.omega_rad_s
        psi_ddot_wanted = dq_dx * vx + (w * w) * (psi_ref - psi) + (2.0 * self.zeta * w) * (q_ref - q)
        raw = delta_ref + ((ac.iyy_slug_ft2 * psi_ddot_wanted / moment_scale - pitch.moment.cm(alpha, delta_ref, qhat))
                           / pitch.moment.cm_delta(alpha, delta_ref))
        delta_cmd = np.clip(raw, eff.delta_min_rad, eff.delta_max_rad)
        wanted_rate = ddelta_dx * vx + (delta_cmd - delta) * (1.0 / self.actuator_tau_s)
        delta_rate = np.clip(wanted_rate, -eff.rate_max_rad_s, eff.rate_max_rad_s)
        d[PSI] = q
        d[QRATE] = pitch.moment.cm(alpha, delta, qhat) * moment_scale * (1.0 / ac.iyy_slug_ft2)
        d[DELTA] = delta_rate
        saturated = ((raw != delta_cmd) | (delta_rate != wanted_rate)) if with_point else None
        return delta_cmd, saturated
