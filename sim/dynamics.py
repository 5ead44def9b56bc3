"""Equations of motion 2.2-2.4 in the vertical plane, with the pitch controller, vectorized.

The state is a (7, n) array, one column per run (each component contiguous, which is what makes
large batches fast): x, h (ft), vx, vy (ft/s), psi (rad, pitch attitude), q (rad/s, pitch rate),
delta (rad, effector position, + trailing edge down). When the controller flies the law exactly
(``Ideal``) the law sets alpha directly and psi, q, delta are not integrated.

    m x'' = T cos(alpha + alpha_e + theta) - D cos(theta) - L sin(theta)      (2.2)
    m y'' = T sin(alpha + alpha_e + theta) + L cos(theta) - D sin(theta) - W  (2.3)
    I psi'' = M = C_m(alpha, delta, q c / 2V) qbar S c                        (2.4)
"""

from dataclasses import dataclass

import numpy as np

from aircraft.constants import DEG, G0_FT_S2, fps_to_kt
from qdomain import airspeed_from_q, along_path_accel_g, normal_accel_g, trim_q

from .control import DELTA, PSI, QRATE
from .setup import Flyout, Runs

X, H, VX, VY = range(4)
N_STATE = 7
__all__ = ["DELTA", "H", "N_STATE", "PSI", "QRATE", "VX", "VY", "X", "Plant", "Point", "history_rows", "initial_state",
           "rates"]


@dataclass(frozen=True, eq=False)
class Point:
    """Quantities at one state of every run, beside the derivative."""

    theta: np.ndarray  # flight-path angle, rad
    theta_dot: np.ndarray  # rad/s
    alpha: np.ndarray  # rad
    psi: np.ndarray  # pitch attitude, rad
    q_nd: np.ndarray  # nondimensional dynamic pressure Q
    v_fps: np.ndarray
    load_factor_g: np.ndarray  # (L + T sin(alpha + alpha_e)) / W, normal to the flight path
    tau: np.ndarray  # T/W at this airspeed
    delta_cmd: np.ndarray  # rad (NaN when the law is flown exactly)
    saturated: np.ndarray  # the effector could not give what the controller asked
    along_g: np.ndarray  # acceleration along the flight path, g (F of eq 2.23)

    def take(self, j) -> "Point":
        return Point(*(np.atleast_1d(getattr(self, f))[j] for f in self.__dataclass_fields__))


TRIM_ITERATIONS = 50


@dataclass(frozen=True, eq=False)
class Plant:
    """Per-run constants of a batch, computed once: the trim Q (at the thrust of the trim speed), mass,
    weight, thrust, rho S / 2, and the acceleration along the path at the law's trim point (level flight at
    the trim alpha and Q: (T - D) / W there, g)."""

    runs: Runs
    q_trim: np.ndarray
    mass: np.ndarray
    weight: np.ndarray
    thrust: np.ndarray
    rho_s: np.ndarray  # rho S / 2: qbar S = rho_s V^2
    trim_along_g: np.ndarray  # < 0: thrust below drag at trim, the trimmed condition cannot be held

    @staticmethod
    def of(flyout: Flyout, runs: Runs) -> "Plant":
        ac = flyout.aircraft
        alpha_trim = flyout.law.trim_alpha(flyout.ramp_rad)
        q_trim = np.asarray(trim_q(ac.aero, runs.tw, ac.thrust_angle_rad, alpha_trim), dtype=float)
        # The thrust at the trim speed sets the trim speed: a fixed-point iteration (one step when the
        # thrust does not depend on airspeed).
        w_s = runs.weight_lb / ac.wing_area_ft2

        def v_trim_kt(q):
            # q_trim < 0 where thrust alone carries the weight at alpha_trim (T/W sin(alpha + alpha_e) > 1): no trim
            # speed (NaN, quietly: the Q domain says "no trim"), and no fly-out of that run completes
            with np.errstate(invalid="ignore"):
                return fps_to_kt(airspeed_from_q(q, runs.rho, w_s))

        for _ in range(TRIM_ITERATIONS):
            tau = runs.tw * flyout.propulsion.ratio(v_trim_kt(q_trim))
            new = np.asarray(trim_q(ac.aero, tau, ac.thrust_angle_rad, alpha_trim), dtype=float)
            converged = np.all(np.abs(new - q_trim) <= 1e-14 * np.abs(new))
            q_trim = new
            if converged:
                break
        tau = runs.tw * flyout.propulsion.ratio(v_trim_kt(q_trim))
        _, cd_trim = ac.aero.coefficients(alpha_trim)
        trim_along = along_path_accel_g(tau, q_trim, alpha_trim, 0.0, ac.thrust_angle_rad, cd_trim)
        return Plant(runs, q_trim, runs.mass_slug, runs.weight_lb, runs.thrust_lb,
                     0.5 * runs.rho * ac.wing_area_ft2, np.broadcast_to(np.asarray(trim_along, dtype=float),
                                                                         q_trim.shape).copy())

    def take(self, idx) -> "Plant":
        return Plant(self.runs.take(idx), self.q_trim[idx], self.mass[idx], self.weight[idx], self.thrust[idx],
                     self.rho_s[idx], self.trim_along_g[idx])


def initial_state(flyout: Flyout, plant: Plant) -> np.ndarray:
    """Ramp exit: position 0, airspeed V_exit along theta_ramp (or the exit state's theta), psi = theta +
    alpha_exit, pitch rate q_exit, effector at the exit state's setting or else at the controller's first
    command (what holds the attitude)."""
    v = plant.runs.v_exit_fps
    theta = flyout.theta_start_rad
    s = np.zeros((N_STATE, v.size))
    s[VX] = v * np.cos(theta)
    s[VY] = v * np.sin(theta)
    s[PSI] = theta + flyout.alpha_exit_rad
    s[QRATE] = flyout.q_exit_rad_s
    if flyout.delta_exit_rad is not None and not flyout.ideal:
        s[DELTA] = flyout.delta_exit_rad
    elif not flyout.ideal:
        _, point = rates(flyout, plant, s, with_point=True)
        effector = flyout.aircraft.pitch.effector
        s[DELTA] = np.clip(point.delta_cmd, effector.delta_min_rad, effector.delta_max_rad)
    return s


def rates(flyout: Flyout, plant: Plant, s: np.ndarray, with_point: bool = False):
    """d(state)/dt of every run (7, n); with ``with_point`` also the quantities at the state."""
    ac = flyout.aircraft
    ctl = flyout.controller
    vx, vy = s[VX], s[VY]
    v2 = vx * vx + vy * vy
    v = np.sqrt(v2)
    inv_v = 1.0 / v
    theta = np.arctan2(vy, vx)
    cos_t, sin_t = vx * inv_v, vy * inv_v
    qbar_s = plant.rho_s * v2  # dynamic pressure times wing area, lb
    q_nd = qbar_s / plant.weight
    thrust = flyout.propulsion.thrust_lb(plant.thrust, v)
    tau = thrust / plant.weight
    alpha, thrust_dir = ctl.alpha(flyout, plant, s, tau, q_nd, theta)
    cl, cd = ac.aero.coefficients(alpha)
    lift, drag = cl * qbar_s, cd * qbar_s
    tx, ty = thrust * np.cos(thrust_dir), thrust * np.sin(thrust_dir)
    inv_m = 1.0 / plant.mass
    ax = (tx - drag * cos_t - lift * sin_t) * inv_m
    ay = (ty + lift * cos_t - drag * sin_t - plant.weight) * inv_m

    d = np.empty_like(s)
    d[X], d[H], d[VX], d[VY] = vx, vy, ax, ay

    def theta_dot():
        return (vx * ay - vy * ax) / v2

    delta_cmd, saturated = ctl.pitch_rates(flyout, plant, s, d, alpha, theta, theta_dot, q_nd, qbar_s, inv_v, tau,
                                           with_point)
    if not with_point:
        return d, None
    n = v.size
    load_factor = (lift + thrust * np.sin(alpha + ac.thrust_angle_rad)) / plant.weight
    point = Point(theta, theta_dot(), alpha, ctl.attitude(s, alpha, theta), q_nd, v, load_factor,
                  np.broadcast_to(thrust / plant.weight, (n,)),
                  np.full(n, np.nan) if delta_cmd is None else delta_cmd,
                  np.zeros(n, dtype=bool) if saturated is None else saturated,
                  (ax * cos_t + ay * sin_t) * (1.0 / G0_FT_S2))
    return d, point


def history_rows(flyout: Flyout, t, s: np.ndarray, point: Point) -> np.ndarray:
    """Rows of sim.results.HISTORY_COLUMNS for the (7, n) states s at times t (radians in, degrees out)."""
    ac = flyout.aircraft
    cl, cd = ac.aero.coefficients(point.alpha)
    along = along_path_accel_g(point.tau, point.q_nd, point.alpha, point.theta, ac.thrust_angle_rad, cd)
    normal = normal_accel_g(point.tau, point.q_nd, point.alpha, point.theta, ac.thrust_angle_rad, cl)
    return np.column_stack([
        np.broadcast_to(t, point.theta.shape), s[X], s[H], fps_to_kt(point.v_fps), point.q_nd,
        point.theta / DEG, point.alpha / DEG, point.psi / DEG, s[QRATE] / DEG, s[DELTA] / DEG,
        point.delta_cmd / DEG, along, normal, point.load_factor_g, point.saturated.astype(float),
    ])
