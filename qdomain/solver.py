"""The exact Q-domain solution of eq 2.21 for either alpha law (report sections 2.3, 3).

Integration starts at the trim point (theta = 0, N = 0) and runs backwards in Q until theta
reaches the ramp angle: that Q is the launch Q. Distance, time, horizontal distance and height
follow by quadrature along the same integration (ds = W/(rho S g) dQ/F, dt = ds/V).
State vector, in Q: [theta, s~, t~, x~, h~] with ds~/dQ = 1/F, dt~/dQ = 1/(F sqrt Q),
dx~/dQ = cos(theta)/F, dh~/dQ = sin(theta)/F, all zero at trim (so negative at launch).

Through a turning point. Where the along-path acceleration F falls to zero before theta reaches the
ramp angle, Q stops decreasing along the path (going back in time the aircraft was slower: it
decelerated after the exit, then accelerated), and dtheta/dQ = N / (2 Q F) is infinite there. The
exact solution goes on with the nondimensional arc length s~ as the independent variable (eqs 2.18,
2.19: dQ/ds~ = F, dtheta/ds~ = N / (2 Q), dt~/ds~ = 1/sqrt(Q), dx~/ds~ = cos theta, dh~/ds~ = sin theta),
which is regular through it, from the last point the Q integration reached, until theta reaches the
ramp angle. A case is infeasible only where the trim point does not exist or cannot be accelerated
to, or where the path from the trim point never reaches the ramp angle (the reason says which).

Cases are solved in batches (``solve_batch``): one vectorized integration per aerodynamic model.
"""

import math
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Aircraft, Atmosphere, InputError, checks
from aircraft.constants import DEG, deg_out, fps_to_kt
from aircraft.defaults import RAMP_MAX_DEG, TW_MAX, WEIGHT_MAX_LB

from .batch_ivp import REACHED_END, SINGULAR, TERMINAL_EVENT, DenseSegments, Event, solve_batch_ivp
from .equations import airspeed_from_q, distance_scale_ft, dtheta_dq, path_accels_g, time_scale_s, trim_q
from .laws import ConstantPitch, Law
from .optimum import AlphaChoice

RTOL, ATOL = 1e-10, 1e-12
"""Default integration tolerances (relative, absolute) in the Q domain."""

Q_FLOOR_FRACTION = 1e-6  # integrate down to this fraction of Q_trim at most
ARC_SPAN_ND = 100.0  # the arc-length continuation goes at most this far (s~; 100 x W/(rho S g), some 150,000 ft)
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
        self.stall = np.array([c.aircraft.alpha_stall_rad for c in cases])
        # Members whose law may command alpha above the stall limit (their trim alpha is below it: _trim_check).
        self.may_stall = np.array([c.law.max_alpha(c.ramp_rad) > c.aircraft.alpha_stall_rad for c in cases])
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

    def above_stall(self, q, theta, idx):
        """alpha - alpha_stall (rad) where the law may exceed the stall, else -1 (the event never fires)."""
        out = np.full(q.shape, -1.0)
        sel = self.may_stall[idx]
        if sel.any():
            out[sel] = self.choose(q[sel], theta[sel], idx[sel]).alpha_rad - self.stall[idx[sel]]
        return out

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
        Event(lambda q, y, idx: members.above_stall(q, y[:, 0], idx), terminal=False, direction=1.0),
    ]
    sol = solve_batch_ivp(members.rhs, q_trim, np.zeros((n, 5)), q_end, events, rtol=rtol, atol=atol,
                          dense_output=record_path)
    arc = _continue_in_arc_length(members, sol, q_trim, q_end, theta_end, rtol, atol, record_path)
    out = []
    for i, case in enumerate(cases):
        launch_q = sol.x_events[0][i]
        j = arc.index.get(i)
        path = _path(members, sol, i, q_trim[i], arc, j) if record_path else None
        stalls = [(float(q), float(y[0])) for q, y in zip(sol.x_events[2][i], sol.y_events[2][i], strict=True)
                  if not launch_q.size or q > launch_q[0]]  # before the launch point (Q falls along the integration)
        if launch_q.size:
            q_l, y_l = float(launch_q[0]), sol.y_events[0][i][0]
            s_l = float(y_l[1])
        elif j is not None and arc.sol.x_events[0][j].size:
            z_l = arc.sol.y_events[0][j][0]  # [Q, theta, t~, x~, h~] at s~ = the event's abscissa
            q_l, s_l = float(z_l[0]), float(arc.sol.x_events[0][j][0])
            y_l = np.array([z_l[1], s_l, z_l[2], z_l[3], z_l[4]])
            stalls += [(float(z[0]), float(z[1])) for s, z in zip(arc.sol.x_events[4][j], arc.sol.y_events[4][j],
                                                                   strict=True) if s > s_l]
        else:
            out.append(_no_launch(case, q_trim[i], sol, i, arc, j, path))
            continue
        if stalls:
            q_s, theta_s = stalls[0]
            reason = (f"infeasible: the law commands alpha above {case.aircraft.name}'s stall limit "
                      f"{case.aircraft.alpha_stall_rad / DEG:g} deg at Q = {q_s:.4g} (theta = "
                      f"{theta_s / DEG:.3f} deg), on the way from the {case.ramp_rad / DEG:g} deg ramp to trim")
            out.append(replace(_infeasible(case, reason, q_trim[i]), path=path))
            continue
        ch = members.choose(np.array([q_l]), np.array([members.ramp[i]]), np.array([i]))
        slope = 0.0 if ch.level[0] else float(dtheta_dq(q_l, ch.normal_g[0], ch.along_g[0]))
        out.append(QSolution(case, True, "", float(q_trim[i]), q_l, float(ch.alpha_rad[0]), float(ch.along_g[0]),
                             float(ch.normal_g[0]), slope, bool(ch.level[0]), s_l, *map(float, y_l[2:]), path))
    return out


@dataclass(frozen=True)
class _Arc:
    """The arc-length continuation of the members whose Q integration met F = 0 (``index``: member ->
    row of ``sol``); ``sol`` has state [Q, theta, t~, x~, h~] against s~, or is None."""

    index: dict
    sol: object


def _continue_in_arc_length(members, sol, q_trim, q_end, theta_end, rtol, atol, record_path) -> _Arc:
    """Go on past F = 0 with s~ as the independent variable, for the members whose Q integration stopped
    there (SINGULAR: dtheta/dQ infinite) before their end: to the ramp angle (or the stop angle), or until
    the path turns away from it (N = 0), or Q falls to the floor."""
    rows = np.nonzero((sol.status == SINGULAR) & (sol.y[:, 0] < theta_end))[0]
    if rows.size == 0:
        return _Arc({}, None)
    y = sol.y[rows]
    z0 = np.column_stack([sol.x[rows], y[:, 0], y[:, 2], y[:, 3], y[:, 4]])
    s0 = y[:, 1]
    q_floor = q_end[rows]

    def rhs(s, z, k):
        i = rows[k]
        q, theta = z[:, 0], z[:, 1]
        ch = members.choose(q, theta, i)
        with np.errstate(divide="ignore", invalid="ignore"):
            slope = np.where(ch.level, 0.0, ch.normal_g / (2.0 * q))
            return np.stack([ch.along_g, slope, 1.0 / np.sqrt(q), np.cos(theta), np.sin(theta)], axis=1)

    def normal(s, z, k):
        return members.choose(z[:, 0], z[:, 1], rows[k]).normal_g

    events = [
        Event(lambda s, z, k: z[:, 1] - members.ramp[rows[k]], terminal=False, direction=1.0),
        Event(lambda s, z, k: z[:, 1] - theta_end[rows[k]], terminal=True, direction=1.0),
        Event(lambda s, z, k: q_floor[k] - z[:, 0], terminal=True, direction=1.0),  # Q down to the floor
        Event(normal, terminal=True, direction=1.0),  # N = 0 rising backwards: theta has its maximum here
        Event(lambda s, z, k: members.above_stall(z[:, 0], z[:, 1], rows[k]), terminal=False, direction=1.0),
    ]
    arc = solve_batch_ivp(rhs, s0, z0, s0 - ARC_SPAN_ND, events, rtol=rtol, atol=atol, dense_output=record_path)
    return _Arc({int(i): j for j, i in enumerate(rows)}, arc)


def _no_launch(case, q_trim, sol, i, arc, j, path) -> QSolution:
    ramp_deg = case.ramp_rad / DEG
    if j is not None:
        a = arc.sol
        q, theta_deg = float(a.y[j, 0]), a.y[j, 1] / DEG
        if a.status[j] == TERMINAL_EVENT and a.event[j] == 3:
            reason = (f"infeasible: going back from the trim point the path reaches at most theta = "
                      f"{theta_deg:.3f} deg (Q = {q:.4g}), below the ramp angle {ramp_deg:g} deg: no exit "
                      "from this ramp leads to the trim point under this law")
        elif a.status[j] == TERMINAL_EVENT and a.event[j] == 2:
            reason = (f"infeasible: theta only reaches {theta_deg:.3f} deg where Q falls to {q:.3g}; "
                      f"the ramp angle {ramp_deg:g} deg is never reached")
        else:
            reason = (f"infeasible: the path through the turning point did not reach the ramp angle "
                      f"{ramp_deg:g} deg (stopped at theta = {theta_deg:.3f} deg, Q = {q:.4g})")
    elif sol.status[i] == REACHED_END:
        reason = (f"infeasible: theta only reaches {sol.y[i, 0] / DEG:.3f} deg down to Q = {sol.x[i]:.3g}; "
                  f"the ramp angle {ramp_deg:g} deg is never reached")
    elif sol.status[i] == TERMINAL_EVENT:
        reason = "internal: stopped before the ramp angle"  # cannot happen: stop angle >= ramp
    else:
        reason = f"infeasible: the integration did not converge (stopped at Q = {sol.x[i]:.4g})"
    return replace(_infeasible(case, reason, q_trim), path=path)


def _path(members, sol, i, q_trim, arc, j) -> QPath:
    """The path in flight order: the arc-length part (if any, from where it stopped to where the Q
    integration had stopped), then the Q part up to trim."""
    dense = sol.dense[i]
    nodes = np.append(dense.x_nodes, sol.x[i]) if dense.h.size else np.array([q_trim])
    q_lo = float(sol.x[i])
    q = np.unique(np.concatenate([nodes, np.linspace(q_lo, q_trim, PATH_SAMPLES)]))
    q = q[(q >= q_lo) & (q <= q_trim)]
    y = dense(q) if dense.h.size else np.zeros((q.size, 5))
    if q[-1] == q_trim:
        y[-1] = 0.0  # the trim point itself: theta and every quadrature start at zero there, exactly
    dense_arc = None
    if j is not None:
        dense_arc = arc.sol.dense[j]
        s_hi = float(dense_arc.x_start[0]) if dense_arc.h.size else float(arc.sol.x[j])
        s_lo = float(arc.sol.x[j])
        s = np.unique(np.concatenate([dense_arc.x_nodes, np.linspace(s_lo, s_hi, PATH_SAMPLES)]))
        s = s[(s >= s_lo) & (s < s_hi)]
        if s.size and dense_arc.h.size:
            z = dense_arc(s)
            q = np.concatenate([z[:, 0], q])
            y = np.concatenate([np.column_stack([z[:, 1], s, z[:, 2], z[:, 3], z[:, 4]]), y])
    idx = np.full(q.size, i)
    ch = members.choose(q, y[:, 0], idx)
    with np.errstate(divide="ignore", invalid="ignore"):
        slope = np.where(ch.level, 0.0, dtheta_dq(q, ch.normal_g, ch.along_g))
    return QPath(q, y[:, 0], ch.alpha_rad, ch.along_g, ch.normal_g, slope, ch.level,
                 y[:, 1], y[:, 2], y[:, 3], y[:, 4], dense, dense_arc)
