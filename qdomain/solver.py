"""The exact Q-domain solution of eq 2.21 for either alpha law (report sections 2.3, 3).

Integration starts at the trim point (theta = 0, N = 0) and runs backwards in Q until theta
reaches the ramp angle: that Q is the launch Q. Distance, time, horizontal distance and height
follow by quadrature along the same integration (ds = W/(rho S g) dQ/F, dt = ds/V).
State vector, in Q: [theta, s~, t~, x~, h~] with ds~/dQ = 1/F, dt~/dQ = 1/(F sqrt Q),
dx~/dQ = cos(theta)/F, dh~/dQ = sin(theta)/F, all zero at trim (so negative at launch).

Cases are solved in batches (``solve_batch``): one vectorized integration per aerodynamic model.
"""

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Aircraft, Atmosphere, InputError
from aircraft.constants import DEG, deg_out, fps_to_kt
from aircraft.defaults import RAMP_MAX_DEG, TW_MAX

from .batch_ivp import REACHED_END, SINGULAR, TERMINAL_EVENT, DenseSegments, Event, solve_batch_ivp
from .equations import airspeed_from_q, distance_scale_ft, dtheta_dq, path_accels_g, time_scale_s, trim_q
from .laws import ConstantPitch, Law
from .optimum import AlphaChoice

RTOL, ATOL = 1e-10, 1e-12
"""Default integration tolerances (relative, absolute) in the Q domain."""

Q_FLOOR_FRACTION = 1e-6  # integrate down to this fraction of Q_trim at most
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
        if not (math.isfinite(self.tw) and 0.0 < self.tw <= TW_MAX):
            raise InputError(f"T/W {self.tw:g} is not allowed: T/W must be > 0 and <= {TW_MAX:g}")
        if not (math.isfinite(self.ramp_rad) and 0.0 < self.ramp_rad < RAMP_MAX_DEG * DEG):
            raise InputError(f"ramp angle {self.ramp_rad / DEG:g} deg is not allowed: it must be in (0, "
                             f"{RAMP_MAX_DEG:g}) deg")
        if self.weight_lb is not None and not (math.isfinite(self.weight_lb) and self.weight_lb > 0):
            raise InputError(f"weight {self.weight_lb:g} lb is not allowed: it must be > 0")
        self.law.check(self.aircraft, self.ramp_rad)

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
    """The solved path, ascending in Q (from the lowest Q reached to trim). Radians; accelerations
    in g; dtheta_dq in radians per unit Q; nondimensional quadratures measured from trim."""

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

    @property
    def psi_rad(self) -> np.ndarray:
        return self.alpha_rad + self.theta_rad

    def theta_at(self, q) -> np.ndarray:
        """Climb angle (rad) at any Q inside the solved range, from the integrator's interpolant."""
        q = np.asarray(q, dtype=float)
        lo, hi = self.q[0], self.q[-1]
        if np.any((q < lo - 1e-12) | (q > hi + 1e-12)):
            raise ValueError(f"Q outside the solved range [{lo:.6g}, {hi:.6g}]")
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
            "v_trim_kt": self.v_trim_kt, "v_launch_kt": self.v_launch_kt,
            "alpha_trim_deg": deg_out(c.alpha_trim_rad), "alpha_launch_deg": deg_out(self.alpha_launch_rad),
            "accel_along_g": self.accel_along_g, "accel_normal_g": self.accel_normal_g,
            "dtheta_dq": self.dtheta_dq, "level_at_launch": self.level_at_launch,
            "distance_to_trim_ft": self.distance_to_trim_ft,
            "horizontal_distance_to_trim_ft": self.horizontal_distance_to_trim_ft,
            "height_gain_ft": self.height_gain_ft, "time_to_trim_s": self.time_to_trim_s,
            "weight_lb": c.weight, "altitude_ft": c.atmosphere.altitude_ft,
            "temp_offset_c": c.atmosphere.temp_offset_c, "density_slug_ft3": c.rho,
            **c.law.summary(c.ramp_rad),
        }
        return out

    def to_frame(self) -> pd.DataFrame:
        """The summary as one row (see ``path_frame`` for the whole path)."""
        return pd.DataFrame([self.summary()])

    def path_frame(self) -> pd.DataFrame:
        """The whole path as a table with units in the column names (degrees, kt, ft, s),
        distance and time measured from the ramp exit (negative before it, on a path continued
        past the launch point)."""
        if self.path is None:
            raise ValueError("no path was recorded for this solution")
        p, c = self.path, self.case
        s0, t0, x0, h0 = ((self.s_launch_nd, self.t_launch_nd, self.x_launch_nd, self.h_launch_nd)
                          if self.feasible else (p.s_nd[0], p.t_nd[0], p.x_nd[0], p.h_nd[0]))
        return pd.DataFrame({
            "q": p.q, "v_kt": c.v_kt(p.q), "theta_deg": p.theta_rad / DEG, "alpha_deg": p.alpha_rad / DEG,
            "psi_deg": p.psi_rad / DEG, "accel_along_g": p.accel_along_g, "accel_normal_g": p.accel_normal_g,
            "dtheta_dq": p.dtheta_dq, "level_flight": p.level,
            "distance_ft": (p.s_nd - s0) * c.distance_scale_ft, "x_ft": (p.x_nd - x0) * c.distance_scale_ft,
            "height_ft": (p.h_nd - h0) * c.distance_scale_ft, "time_s": (p.t_nd - t0) * c.time_scale_s,
        })


class _Members:
    """Per-member parameters of one batch: one tabulated model, or analytic models stacked; the laws
    stacked by class (each class evaluates its members in one set of numpy operations)."""

    def __init__(self, cases):
        aeros = [c.aircraft.aero for c in cases]
        self.aero = type(aeros[0]).stack(aeros)
        self.tau = np.array([c.tw for c in cases])
        self.alpha_e = np.array([c.aircraft.thrust_angle_rad for c in cases])
        self.ramp = np.array([c.ramp_rad for c in cases])
        kinds = [type(c.law) for c in cases]
        self.laws = []  # (stacked law, member mask, position of each member within its law's stack)
        for kind in dict.fromkeys(kinds):
            mask = np.array([k is kind for k in kinds])
            members = np.nonzero(mask)[0]
            position = np.full(len(cases), -1)
            position[members] = np.arange(members.size)
            self.laws.append((kind.stack([cases[i].law for i in members], self.ramp[members]), mask, position))

    def choose(self, q, theta, idx) -> AlphaChoice:
        """The law's alpha at (q, theta) for members idx, with N, F and the level flag."""
        alpha = np.empty_like(q)
        level = np.zeros(q.shape, dtype=bool)
        normal, along = np.empty_like(q), np.empty_like(q)
        for law, mask, position in self.laws:
            sel = mask[idx]
            if sel.any():
                i = idx[sel]
                ch = law.take(position[i]).choose(self.aero.take(i), self.tau[i], self.alpha_e[i], q[sel], theta[sel])
                alpha[sel], normal[sel], along[sel], level[sel] = ch.alpha_rad, ch.normal_g, ch.along_g, ch.level
        return AlphaChoice(alpha, normal, along, level)

    def rhs(self, q, y, idx):
        theta = y[:, 0]
        ch = self.choose(q, theta, idx)
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_f = np.where(ch.along_g > 0.0, 1.0 / ch.along_g, np.nan)
            slope = np.where(ch.level, 0.0, dtheta_dq(q, ch.normal_g, ch.along_g))
            out = np.stack([slope, inv_f, inv_f / np.sqrt(q), np.cos(theta) * inv_f, np.sin(theta) * inv_f], axis=1)
        out[~np.isfinite(inv_f)] = np.nan
        return out


def _infeasible(case, reason, q_trim=math.nan) -> QSolution:
    nan = math.nan
    return QSolution(case, False, reason, q_trim, nan, nan, nan, nan, nan, False, nan, nan, nan, nan, None)


def _trim_check(case: QCase):
    """(q_trim, reason) where reason is '' when the trim point exists and can be accelerated to."""
    ac, a_trim = case.aircraft, case.alpha_trim_rad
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


def solve_batch(cases, *, rtol: float = RTOL, atol: float = ATOL, record_path: bool = False,
                theta_stop_rad=None, q_stop=None) -> list[QSolution]:
    """Solve many cases: one vectorized integration for all analytic models, one per table.

    Parameters
    ----------
    cases : iterable of QCase
    rtol, atol : float
        Integration tolerances (relative, absolute).
    record_path : bool
        Keep each solution's whole path (``QSolution.path``, ``path_frame()``).
    theta_stop_rad, q_stop : float or sequence of float, optional
        Continue a path past the launch point, to this climb angle (rad) or Q (for plotting); the launch
        values are unaffected.

    Returns
    -------
    list of QSolution
        In the order of ``cases``; an infeasible case is a solution with ``feasible`` False and its reason.
    """
    cases = list(cases)
    n = len(cases)
    stop_theta = np.broadcast_to(np.asarray(np.nan if theta_stop_rad is None else theta_stop_rad, float), (n,))
    stop_q = np.broadcast_to(np.asarray(np.nan if q_stop is None else q_stop, float), (n,))
    results: list[QSolution | None] = [None] * n
    groups: dict[object, list[int]] = {}
    trims = {}
    for i, case in enumerate(cases):
        q_t, reason = _trim_check(case)
        if reason:
            results[i] = _infeasible(case, reason, q_t)
        else:
            trims[i] = q_t
            groups.setdefault(case.aircraft.aero.stack_key, []).append(i)
    for members in groups.values():
        sub = [cases[i] for i in members]
        for i, sol in zip(members, _solve_group(sub, np.array([trims[i] for i in members]), stop_theta[members],
                                                stop_q[members], rtol, atol, record_path), strict=True):
            results[i] = sol
    return results


def solve(case: QCase, **kwargs) -> QSolution:
    """Solve one case exactly (a batch of one; ``record_path`` defaults to True here).

    Parameters
    ----------
    case : QCase
    **kwargs
        As ``solve_batch``.

    Returns
    -------
    QSolution
        Launch and trim Q and airspeeds (kt), alpha at launch (rad), the accelerations (g), distance (ft)
        and time (s) to trim; ``summary()`` with units in the names, ``to_frame()``, ``path_frame()``.
    """
    kwargs.setdefault("record_path", True)
    return solve_batch([case], **kwargs)[0]


def _solve_group(cases, q_trim, stop_theta, stop_q, rtol, atol, record_path):
    members = _Members(cases)
    n = len(cases)
    theta_end = np.where(np.isnan(stop_theta), members.ramp, np.maximum(stop_theta, members.ramp))
    q_end = np.where(np.isnan(stop_q), Q_FLOOR_FRACTION * q_trim, np.minimum(stop_q, q_trim))
    continuing = ~np.isnan(stop_q) & np.isnan(stop_theta)
    theta_end = np.where(continuing, np.inf, theta_end)
    events = [
        Event(lambda q, y, idx: y[:, 0] - members.ramp[idx], terminal=False, direction=1.0),
        Event(lambda q, y, idx: y[:, 0] - theta_end[idx], terminal=True, direction=1.0),
    ]
    sol = solve_batch_ivp(members.rhs, q_trim, np.zeros((n, 5)), q_end, events, rtol=rtol, atol=atol,
                          dense_output=record_path)
    out = []
    for i, case in enumerate(cases):
        launch_q = sol.x_events[0][i]
        path = _path(members, sol, i, q_trim[i]) if record_path else None
        if launch_q.size == 0:
            out.append(_no_launch(case, q_trim[i], sol, i, path))
            continue
        q_l, y_l = float(launch_q[0]), sol.y_events[0][i][0]
        ch = members.choose(np.array([q_l]), np.array([members.ramp[i]]), np.array([i]))
        slope = 0.0 if ch.level[0] else float(dtheta_dq(q_l, ch.normal_g[0], ch.along_g[0]))
        out.append(QSolution(case, True, "", float(q_trim[i]), q_l, float(ch.alpha_rad[0]), float(ch.along_g[0]),
                             float(ch.normal_g[0]), slope, bool(ch.level[0]), *map(float, y_l[1:]), path))
    return out


def _no_launch(case, q_trim, sol, i, path) -> QSolution:
    theta_deg = sol.y[i, 0] / DEG
    ramp_deg = case.ramp_rad / DEG
    if sol.status[i] == SINGULAR:
        reason = (f"infeasible: the along-path acceleration falls to zero at theta = {theta_deg:.3f} deg "
                  f"(Q = {sol.x[i]:.4g}), before the ramp angle {ramp_deg:g} deg is reached: "
                  "too little thrust for this ramp")
    elif sol.status[i] == REACHED_END:
        reason = (f"infeasible: theta only reaches {theta_deg:.3f} deg down to Q = {sol.x[i]:.3g}; "
                  f"the ramp angle {ramp_deg:g} deg is never reached")
    elif sol.status[i] == TERMINAL_EVENT:
        reason = "internal: stopped before the ramp angle"  # cannot happen: stop angle >= ramp
    else:
        reason = f"infeasible: the integration did not converge (stopped at Q = {sol.x[i]:.4g})"
    return replace(_infeasible(case, reason, q_trim), path=path)


def _path(members, sol, i, q_trim) -> QPath:
    dense = sol.dense[i]
    nodes = np.append(dense.x_nodes, sol.x[i]) if dense.h.size else np.array([q_trim])
    q_lo = float(sol.x[i])
    q = np.unique(np.concatenate([nodes, np.linspace(q_lo, q_trim, PATH_SAMPLES)]))
    q = q[(q >= q_lo) & (q <= q_trim)]
    y = dense(q) if dense.h.size else np.zeros((q.size, 5))
    if q[-1] == q_trim:
        y[-1] = 0.0  # the trim point itself: theta and every quadrature start at zero there, exactly
    idx = np.full(q.size, i)
    ch = members.choose(q, y[:, 0], idx)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where(ch.level, 0.0, dtheta_dq(q, ch.normal_g, ch.along_g))
    return QPath(q, y[:, 0], ch.alpha_rad, ch.along_g, ch.normal_g, slope, ch.level,
                 y[:, 1], y[:, 2], y[:, 3], y[:, 4], dense)
