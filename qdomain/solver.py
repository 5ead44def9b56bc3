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

from dataclasses import dataclass, replace

import numpy as np

from aircraft import InputError
from aircraft.constants import DEG

from .batch_ivp import REACHED_END, SINGULAR, TERMINAL_EVENT, Event, solve_batch_ivp
from .equations import dtheta_dq
from .optimum import AlphaChoice
from .pitch import solve_pitch_batch
from .solution import PATH_SAMPLES, QCase, QPath, QSolution, _infeasible, _trim_check

__all__ = ["PATH_SAMPLES", "QCase", "QPath", "QSolution", "solve", "solve_batch"]

RTOL, ATOL = 1e-10, 1e-12
"""Default integration tolerances (relative, absolute) in the Q domain."""

Q_FLOOR_FRACTION = 1e-6  # integrate down to this fraction of Q_trim at most
ARC_SPAN_ND = 100.0  # the arc-length continuation goes at most this far (s~; 100 x W/(rho S g), some 150,000 ft)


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


def check_sink_allowed(laws, max_sink_ft: float) -> None:
    """InputError if a sink is allowed (``max_sink_ft`` != 0) for a law whose Q-domain solution has no sink
    criterion (the ideal laws: solved back from the trim point)."""
    ideal = [law.name for law in laws if not type(law).pitch_dynamics]
    if max_sink_ft != 0 and ideal:
        raise InputError(f"`max_sink_ft` {max_sink_ft:g} ft: law {ideal[0]}'s Q-domain solution runs back from its "
                         "trim point and gives the no-sink launch speed only; a sink is allowed in the Q domain for "
                         "the laws that set the effector (stick-fixed, scheduled), or in the time domain "
                         "(launch-speed --method time)")


def solve_batch(cases, *, rtol: float = RTOL, atol: float = ATOL, record_path: bool = False,
                theta_stop_rad=None, q_stop=None, max_sink_ft: float = 0.0, engine=None) -> list[QSolution]:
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
    max_sink_ft : float
        Height loss allowed below the highest point so far, ft (0: theta never below zero). Only the laws that
        set the effector (flown forward from the exit) have a sink criterion in the Q domain.
    engine : object, optional
        What flies the launch search's flights of the laws that set the effector: the compiled kernel
        (``sim.engine.pitch_engine("compiled")``), or None, the numpy flights of ``qdomain.pitch`` (the reference).
        The results agree to the search's tolerance (tests/test_qkernel.py); the ideal laws ignore it.

    Returns
    -------
    list of QSolution
        In the order of ``cases``; an infeasible case is a solution with ``feasible`` False and its reason.
    """
    cases = list(cases)
    n = len(cases)
    check_sink_allowed([c.law for c in cases], max_sink_ft)
    if any(type(c.law).pitch_dynamics for c in cases):  # the laws set by the effector: eq 2.28 with 2.21
        pitch = [i for i, c in enumerate(cases) if type(c.law).pitch_dynamics]
        if theta_stop_rad is not None or q_stop is not None:
            raise InputError("`theta_stop_rad` and `q_stop` continue the paths of the laws that set alpha only")
        rest = [i for i in range(n) if i not in set(pitch)]
        out: list = [None] * n
        for i, sol in zip(pitch, solve_pitch_batch([cases[i] for i in pitch], rtol=rtol, atol=atol,
                                                   record_path=record_path, max_sink_ft=max_sink_ft,
                                                   engine=engine), strict=True):
            out[i] = sol
        for i, sol in zip(rest, solve_batch([cases[i] for i in rest], rtol=rtol, atol=atol,
                                            record_path=record_path) if rest else [], strict=True):
            out[i] = sol
        return out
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
            reason = (f"no Q-domain launch speed: going back from the trim point the path reaches at most theta = "
                      f"{theta_deg:.3f} deg (Q = {q:.4g}), below the ramp angle {ramp_deg:g} deg, so no exit from "
                      "this ramp lies on the path that leads to the trim point under this law")
        elif a.status[j] == TERMINAL_EVENT and a.event[j] == 2:
            reason = (f"no Q-domain launch speed: going back from the trim point theta only reaches "
                      f"{theta_deg:.3f} deg where Q falls to {q:.3g}; "
                      f"the ramp angle {ramp_deg:g} deg is never reached")
        else:
            reason = (f"no Q-domain launch speed: the path through the turning point did not reach the ramp angle "
                      f"{ramp_deg:g} deg (stopped at theta = {theta_deg:.3f} deg, Q = {q:.4g})")
    elif sol.status[i] == REACHED_END:
        reason = (f"no Q-domain launch speed: going back from the trim point theta only reaches "
                  f"{sol.y[i, 0] / DEG:.3f} deg down to Q = {sol.x[i]:.3g}; "
                  f"the ramp angle {ramp_deg:g} deg is never reached")
    elif sol.status[i] == TERMINAL_EVENT:
        reason = "internal: stopped before the ramp angle"  # cannot happen: stop angle >= ramp
    else:
        reason = f"infeasible: the integration did not converge (stopped at Q = {sol.x[i]:.4g})"
    # every reason but the last two: the path back from trim misses the ramp (QSolution.misses_ramp)
    misses = j is not None or sol.status[i] == REACHED_END
    return replace(_infeasible(case, reason, q_trim), path=path, misses_ramp=misses)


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
