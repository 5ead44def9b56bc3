"""What a Q-domain case and its answer are: ``QCase`` (the inputs), ``QPath`` and ``QSolution`` (the
answer), and the trim-point check every law's solver starts from (``qdomain.solver`` for the laws that set
alpha, ``qdomain.pitch`` for the laws that set the effector)."""

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Aircraft, Atmosphere, InputError, checks
from aircraft.constants import DEG, deg_out, fps_to_kt
from aircraft.defaults import RAMP_MAX_DEG, TW_MAX, WEIGHT_MAX_LB

from .batch_ivp import DenseSegments
from .equations import airspeed_from_q, distance_scale_ft, path_accels_g, time_scale_s, trim_q
from .laws import ConstantPitch, Law

PATH_SAMPLES = 200  # evenly spaced points added to the step nodes of a returned path


@dataclass(frozen=True)
class QCase:
    """One fly-out in the Q domain.

    Only tau = T/W and the aerodynamics enter the Q-domain solution; weight, wing area and the
    atmosphere turn Q into airspeed, distance and time.

    Parameters
    ----------
    aircraft : Aircraft
    tw : float
        Thrust/weight, in (0, TW_MAX].
    ramp_rad : float
        Ramp exit angle, rad, in (0, RAMP_MAX_DEG) deg.
    law : Law
        The angle-of-attack law (``ConstantPitch``, ``OptimumAlpha``, ...); checked against the aircraft.
    atmosphere : Atmosphere
        Altitude and temperature offset (air density).
    weight_lb : float, optional
        Weight, lb; None: the aircraft's.
    """

    aircraft: Aircraft
    tw: float
    ramp_rad: float
    law: Law = field(default_factory=ConstantPitch)
    atmosphere: Atmosphere = SEA_LEVEL
    weight_lb: float | None = None

    def __post_init__(self):
        checks.number("tw", self.tw, 0.0, TW_MAX, low_open=True)
        checks.angle("ramp_rad", self.ramp_rad, 0.0, RAMP_MAX_DEG, low_open=True, high_open=True)
        if self.weight_lb is not None:
            checks.number("weight_lb", self.weight_lb, 0.0, WEIGHT_MAX_LB, low_open=True, unit="lb")
        self.law.check(self.aircraft, self.ramp_rad)
        object.__setattr__(self, "law", self.law.bind(self.aircraft))

    @property
    def weight(self) -> float:
        return self.aircraft.weight_lb if self.weight_lb is None else self.weight_lb

    @property
    def wing_loading_psf(self) -> float:
        return self.weight / self.aircraft.wing_area_ft2

    @property
    def rho(self) -> float:
        return self.atmosphere.density_slug_ft3

    @property
    def alpha_trim_rad(self) -> float:
        return self.law.trim_alpha(self.ramp_rad)

    def v_kt(self, q):
        """Airspeed, kt, at nondimensional dynamic pressure q for this case's weight and air."""
        return fps_to_kt(airspeed_from_q(q, self.rho, self.wing_loading_psf))

    @property
    def distance_scale_ft(self) -> float:
        return float(distance_scale_ft(self.rho, self.wing_loading_psf))

    @property
    def time_scale_s(self) -> float:
        return float(time_scale_s(self.rho, self.wing_loading_psf))


@dataclass(frozen=True, eq=False)
class QPath:
    """The solved path in flight order, from its first point (the launch point, or as far as the path
    was continued) to trim. Q ascends along it except before a turning point, where the aircraft
    decelerated (F < 0) after the exit. Radians; accelerations in g; dtheta_dq in radians per unit Q;
    nondimensional quadratures measured from trim (s_nd is also the arc length of the continuation)."""

    q: np.ndarray
    theta_rad: np.ndarray
    alpha_rad: np.ndarray
    accel_along_g: np.ndarray
    accel_normal_g: np.ndarray
    dtheta_dq: np.ndarray
    level: np.ndarray
    s_nd: np.ndarray
    t_nd: np.ndarray
    x_nd: np.ndarray
    h_nd: np.ndarray
    dense: DenseSegments = field(repr=False)
    dense_arc: DenseSegments | None = field(default=None, repr=False)  # [Q, theta, t~, x~, h~] against s~

    @property
    def turning(self) -> bool:
        """Whether Q has a minimum inside the path (the aircraft decelerated after the exit)."""
        return self.dense_arc is not None

    @property
    def q_min(self) -> float:
        return float(np.min(self.q))

    @property
    def psi_rad(self) -> np.ndarray:
        return self.alpha_rad + self.theta_rad

    def theta_at(self, q) -> np.ndarray:
        """Climb angle (rad) at any Q of the part of the path solved in Q (where Q rises along it: from
        the turning point, if any, to trim), from the integrator's interpolant."""
        q = np.asarray(q, dtype=float)
        lo = float(self.dense.x_start[-1] + self.dense.h[-1]) if self.dense.h.size else self.q[-1]
        hi = self.q[-1]
        if np.any((q < lo - 1e-12) | (q > hi + 1e-12)):
            raise InputError(f"Q outside the part of the path solved in Q, [{lo:.6g}, {hi:.6g}]")
        return self.dense(np.atleast_1d(q))[:, 0].reshape(q.shape)


@dataclass(frozen=True, eq=False)
class QSolution:
    """The Q-domain answer for one case. ``feasible`` False comes with a ``reason`` and NaN launch
    values. Launch-point quantities are those at theta = ramp angle."""

    case: QCase
    feasible: bool
    reason: str
    q_trim: float
    q_launch: float
    alpha_launch_rad: float
    accel_along_g: float
    accel_normal_g: float
    dtheta_dq: float
    level_at_launch: bool
    s_launch_nd: float
    t_launch_nd: float
    x_launch_nd: float
    h_launch_nd: float
    path: QPath | None = None
    sink_ft: float | None = None  # with a sink allowed (a law that sets the effector): the launch path's sink
    misses_ramp: bool = False
    """Not feasible only because the path back from the trim point never reaches the ramp angle: that rules out
    the exits on that path, not an exit whose own path reaches the trim speed otherwise (one at or above the trim
    speed starts there); the time domain, flying the law exactly, answers for those."""

    @property
    def v_trim_kt(self) -> float:
        return float(self.case.v_kt(self.q_trim)) if self.q_trim > 0 else math.nan

    @property
    def v_launch_kt(self) -> float:
        return float(self.case.v_kt(self.q_launch))

    @property
    def distance_to_trim_ft(self) -> float:
        """Along-path distance from the ramp exit to the trim point, ft."""
        return -self.s_launch_nd * self.case.distance_scale_ft

    @property
    def horizontal_distance_to_trim_ft(self) -> float:
        return -self.x_launch_nd * self.case.distance_scale_ft

    @property
    def height_gain_ft(self) -> float:
        """Height at trim above the ramp exit, ft."""
        return -self.h_launch_nd * self.case.distance_scale_ft

    @property
    def time_to_trim_s(self) -> float:
        return -self.t_launch_nd * self.case.time_scale_s

    def summary(self) -> dict:
        """The headline numbers with units in their names (degrees at this edge)."""
        c = self.case
        out = {
            "aircraft": c.aircraft.name, "law": c.law.name, "tw": c.tw, "ramp_deg": deg_out(c.ramp_rad),
            "feasible": self.feasible, "reason": self.reason,
            "q_trim": float(self.q_trim), "q_launch": float(self.q_launch),
            "v_trim_kt": self.v_trim_kt, "v_launch_kt_q": self.v_launch_kt,
            "alpha_trim_deg": deg_out(c.alpha_trim_rad), "alpha_launch_deg": deg_out(self.alpha_launch_rad),
            "accel_along_g": self.accel_along_g, "accel_normal_g": self.accel_normal_g,
            "dtheta_dq": self.dtheta_dq, "level_at_launch": self.level_at_launch,
            "distance_to_trim_ft": self.distance_to_trim_ft,
            "horizontal_distance_to_trim_ft": self.horizontal_distance_to_trim_ft,
            "height_gain_ft": self.height_gain_ft, "time_to_trim_s": self.time_to_trim_s,
            "psi_launch_deg": deg_out(c.ramp_rad + self.alpha_launch_rad),
            "weight_lb": c.weight, "altitude_ft": c.atmosphere.altitude_ft,
            "temp_offset_c": c.atmosphere.temp_offset_c, "density_slug_ft3": c.rho,
            **c.law.summary(c.ramp_rad),
        }
        if self.sink_ft is not None:
            out["sink_ft"] = self.sink_ft
        return out

    def to_frame(self) -> pd.DataFrame:
        """The summary as one row (see ``path_frame`` for the whole path)."""
        return pd.DataFrame([self.summary()])

    def path_frame(self) -> pd.DataFrame:
        """The whole path as a table with units in the column names (degrees, kt, ft, s), named as the
        time domain's histories name the same quantities (``q_nd``, ``t_s``, ``h_ft``), distance and time
        measured from the ramp exit (negative before it, on a path continued
        past the launch point)."""
        if self.path is None:
            raise ValueError("no path was recorded for this solution")
        p, c = self.path, self.case
        s0, t0, x0, h0 = ((self.s_launch_nd, self.t_launch_nd, self.x_launch_nd, self.h_launch_nd)
                          if self.feasible else (p.s_nd[0], p.t_nd[0], p.x_nd[0], p.h_nd[0]))
        at_launch = np.nonzero(p.q == self.q_launch)[0] if self.feasible else ()
        if len(at_launch):  # the launch point is a row: measured from it, it reads 0 exactly, not 1e-13 ft
            i = at_launch[0]
            s0, t0, x0, h0 = p.s_nd[i], p.t_nd[i], p.x_nd[i], p.h_nd[i]
        return pd.DataFrame({
            "q_nd": p.q, "v_kt": c.v_kt(p.q), "theta_deg": p.theta_rad / DEG, "alpha_deg": p.alpha_rad / DEG,
            "psi_deg": p.psi_rad / DEG, "accel_along_g": p.accel_along_g, "accel_normal_g": p.accel_normal_g,
            "dtheta_dq": p.dtheta_dq, "level_flight": p.level,
            "distance_ft": (p.s_nd - s0) * c.distance_scale_ft, "x_ft": (p.x_nd - x0) * c.distance_scale_ft,
            "h_ft": (p.h_nd - h0) * c.distance_scale_ft, "t_s": (p.t_nd - t0) * c.time_scale_s,
        })


def _infeasible(case, reason, q_trim=math.nan) -> QSolution:
    nan = math.nan
    return QSolution(case, False, reason, q_trim, nan, nan, nan, nan, nan, False, nan, nan, nan, nan, None)


def _trim_check(case: QCase):
    """(q_trim, reason) where reason is '' when the trim point exists, is below the stall and can be
    accelerated to."""
    ac, a_trim = case.aircraft, case.alpha_trim_rad
    if a_trim > ac.alpha_stall_rad:
        return math.nan, (f"no trim below the stall: the law trims at alpha {a_trim / DEG:g} deg, above "
                          f"{ac.name}'s stall limit {ac.alpha_stall_rad / DEG:g} deg")
    cl, _ = ac.aero.coefficients(a_trim)
    if not cl > 0:
        return math.nan, (f"no trim: C_L at alpha_trim {a_trim / DEG:g} deg is {float(cl):.4g} (must be > 0)")
    q_t = float(trim_q(ac.aero, case.tw, ac.thrust_angle_rad, a_trim))
    if not q_t > 0:
        return math.nan, (f"no trim: at alpha {a_trim / DEG:g} deg thrust alone carries the weight "
                          f"(T/W sin(alpha + alpha_e) >= 1), so there is no trim speed")
    _, f_t = path_accels_g(ac.aero, case.tw, ac.thrust_angle_rad, q_t, a_trim, 0.0)
    if not f_t > 0:
        return q_t, (f"infeasible: along-path acceleration at trim (Q = {q_t:.4g}) is {float(f_t):.4g} g "
                     "(thrust below drag): the aircraft cannot accelerate to trim")
    return q_t, ""
