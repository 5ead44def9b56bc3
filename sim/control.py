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


class Controller(Protocol):
    name: ClassVar[str]
    exact: ClassVar[bool]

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


@dataclass(frozen=True)
class PitchController:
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

    def alpha(self, flyout, plant, s, tau, q_nd, theta):
        return s[PSI] - theta, s[PSI] + flyout.aircraft.thrust_angle_rad  # alpha + alpha_e + theta

    def attitude(self, s, alpha, theta):
        return s[PSI]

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


CONTROLLERS: dict[str, type[Controller]] = {Ideal.name: Ideal, PitchController.name: PitchController}
"""Every controller by its name (the command line's ``--controller``)."""
