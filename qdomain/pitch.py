"""The report's "most complete solution": the pitching-moment equation (2.28) integrated together with
(2.21), Q the independent variable (report section 2.4; derivation in validation/notes/pitch-q-domain.md).

For a law that sets the pitch effector (``qdomain.effector``: stick fixed, scheduled), alpha is not
chosen: it is psi - theta, and psi follows from the moment. With u = sqrt(Q) F dpsi/dQ
(nondimensional pitch rate: q = u / t*, t* = sqrt(W / (2 rho S)) / g), eps = rho S c g / W and
r^2 = I_yy g / (W c^2) (the radius of gyration in mean chords, squared):

    dtheta/dQ = N / (2 Q F)                                  (2.21)
    dpsi/dQ   = u / (sqrt(Q) F)                              (definition of u)
    du/dQ     = C_m(alpha, delta(Q), qhat) sqrt(Q) / (2 eps r^2 F),  qhat = q c / 2V = eps u / (2 sqrt Q)   (2.28)

with the quadratures of the other laws (ds~/dQ = 1/F, dt~/dQ = 1/(F sqrt Q), dx~, dh~). The problem is an
initial-value problem from the ramp exit (theta = ramp, psi = ramp + alpha_exit, u = q_exit t*), integrated
forward in Q by the same batched Dormand-Prince integrator, to the first point past the trim Q where theta
is no longer falling (N >= 0). Where F falls to zero, dQ/ds = 0 and every right-hand side is infinite: the
path is infeasible there (the Q and theta where it happened are the reason). Alpha past the stall limit
ends the path (infeasible, with the Q and theta). The launch Q is the lowest exit Q whose smallest theta
on the path is >= 0, by the one launch-speed search (``qdomain.search``), over x = Q_exit / Q_trim. With a
sink allowed (``max_sink_ft``) the criterion is the time domain's (``sim.monitor``): the height lost below the
highest point so far at most the allowance, and the surface (EXIT_HEIGHT_FT below the exit) not reached. Height
is the quadrature h~; its peaks and troughs are where theta crosses zero (events), and the path then ends only
past trim with theta >= 0 and not falling, so that the whole loss is on it.

The flights are integrated here (numpy, the reference) or by an engine handed down by the caller
(``solve_batch(..., engine=sim.pitch_engine())``: the compiled kernel of ``sim.qkernel``, the same steps and
events); what their events and ends mean is decided here either way.
"""

import functools
import math
from dataclasses import dataclass

import numpy as np

from aircraft import InputError, checks
from aircraft.aero import describe_themselves
from aircraft.constants import DEG, G0_FT_S2
from aircraft.defaults import EXIT_HEIGHT_FT, MAX_SINK_LIMIT_FT, SPEEDS_PER_ROUND

from .batch_ivp import MAX_STEPS, SINGULAR, TERMINAL_EVENT, DenseSegments, Event, solve_batch_ivp
from .equations import dtheta_dq, path_accels_g, trim_q
from .search import Bracketing, lowest_passing
from .solution import PATH_SAMPLES, QPath, QSolution, _infeasible, _trim_check

LAUNCH_REL_TOL = 1e-6  # last bracket of the launch search, relative; the margin (smallest theta) is smooth
#                        there, so the interpolated root is good to about LAUNCH_REL_TOL^2 (see qdomain.search)
SEARCH_RTOL = 1e-9  # integration tolerance of the search's flights (the launch path itself: ``rtol``)
MARGIN_SLACK = 1e-7  # the launch path's margin (smallest theta, rad; or, with a sink allowed, the sink and height
#                      margins in units of l* = W / (rho S g), some 1e-4 ft) may miss zero by the search flights' error
X_LIMITS = (1e-3, 1.0)  # the launch search's range of Q_exit / Q_trim
Q_END_FACTOR = 4.0  # a path still falling at this multiple of Q_trim has not settled (fails)
N_STATE = 7  # theta, psi, u, s~, t~, x~, h~
STALL, THETA_MIN, ALPHA_PEAK, AT_TRIM = range(4)  # the events of a flight; END after them (``_Flight.end_event``)
# The columns of ``SearchFlights.constants``: T/W, thrust angle, stall alpha, ramp (rad), eps, 2 eps r^2, trim Q, the
# Q where a flight still falling ends, alpha at the exit (rad), u at the exit, the allowed sink and the surface / l*
TAU, ALPHA_E, ALPHA_STALL, RAMP, EPS, TWO_EPS_R2, Q_TRIM, Q_END, ALPHA_EXIT, U_EXIT, SINK_ND, FLOOR_ND = range(12)


def pitch_constants(case) -> tuple[float, float, float]:
    """(eps, r^2, t* s) of a case: eps = rho S c g / W, r^2 = I_yy g / (W c^2), t* = sqrt(W / (2 rho S)) / g."""
    ac = case.aircraft
    eps = ac.mean_chord_ft / case.distance_scale_ft
    r2 = ac.iyy_slug_ft2 * G0_FT_S2 / (case.weight * ac.mean_chord_ft ** 2)
    return eps, r2, case.time_scale_s


@dataclass(frozen=True, eq=False)
class _Group:
    """Cases sharing an aerodynamic model stack and a law class: per-member arrays. The pitch models are
    stacked by their ``stack_key`` as the aerodynamic models are (``moments``: each stack, the members it
    holds and each member's position in it)."""

    cases: tuple
    aero: object
    moments: tuple  # (stacked pitch model, member mask, position of each member in the stack)
    law: object
    tau: np.ndarray
    alpha_e: np.ndarray
    stall: np.ndarray
    ramp: np.ndarray
    eps: np.ndarray
    r2: np.ndarray
    t_star: np.ndarray
    q_trim: np.ndarray
    sink_nd: np.ndarray | None  # the allowed sink / l* of each member; None: theta must stay >= 0
    floor_nd: np.ndarray  # the surface below the exit (EXIT_HEIGHT_FT) / l*: coming down to it is an impact

    @classmethod
    def of(cls, cases, q_trim, max_sink_ft=0.0):
        aeros = [c.aircraft.aero for c in cases]
        consts = np.array([pitch_constants(c) for c in cases])
        laws = [c.law for c in cases]
        models = [c.aircraft.pitch.moment for c in cases]
        keys = [m.stack_key for m in models]
        moments = []
        for key in dict.fromkeys(keys):
            mask = np.array([k == key for k in keys])
            members = np.nonzero(mask)[0]
            position = np.full(len(cases), -1)
            position[members] = np.arange(members.size)
            moments.append((type(models[members[0]]).stack([models[i] for i in members]), mask, position))
        return cls(tuple(cases), type(aeros[0]).stack(aeros), tuple(moments),
                   type(laws[0]).stack(laws, [c.ramp_rad for c in cases]),
                   np.array([c.tw for c in cases]), np.array([c.aircraft.thrust_angle_rad for c in cases]),
                   np.array([c.aircraft.alpha_stall_rad for c in cases]), np.array([c.ramp_rad for c in cases]),
                   consts[:, 0], consts[:, 1], consts[:, 2], np.asarray(q_trim, dtype=float),
                   None if max_sink_ft == 0 else np.array([max_sink_ft / c.distance_scale_ft for c in cases]),
                   np.array([EXIT_HEIGHT_FT / c.distance_scale_ft for c in cases]))

    def select(self, mem) -> "_Selected":
        return _Selected(self, np.asarray(mem, dtype=int))

    def accels(self, mem, q, theta, alpha):
        return self.select(mem).accels(q, theta, alpha)


@dataclass(frozen=True, eq=False)
class SearchFlights:
    """What an engine needs to fly the flights of a group, the launch search's (``engine.margins``) and the launch
    paths (``engine.recorded``): per case its aerodynamic model, pitch model and law as the compiled kernel takes
    them (their ``kernel_model``), and a row of constants (columns ``TAU`` ... ``FLOOR_ND``); ``sink``: the
    criterion is the sink allowance (else theta >= 0)."""

    models: tuple
    constants: np.ndarray
    sink: bool

    @staticmethod
    def describable(group: _Group) -> bool:
        """Whether every case's models and law describe themselves to the compiled kernel (``kernel_model``)."""
        return describe_themselves(part for c in group.cases for part in (c.aircraft.aero, c.aircraft.pitch.moment,
                                                                           c.law))

    @classmethod
    def of(cls, group: _Group) -> "SearchFlights":
        cases = group.cases
        models = tuple((c.aircraft.aero.kernel_model(), c.aircraft.pitch.moment.kernel_model(),
                        c.law.kernel_model(c.aircraft, c.ramp_rad)) for c in cases)
        sink = group.sink_nd is not None
        constants = np.column_stack([
            group.tau, group.alpha_e, group.stall, group.ramp, group.eps, 2.0 * group.eps * group.r2, group.q_trim,
            Q_END_FACTOR * group.q_trim, [c.law.alpha_exit_rad for c in cases],
            [c.law.q_exit_rad_s for c in cases] * group.t_star, group.sink_nd if sink else np.zeros(len(cases)),
            group.floor_nd])
        return cls(models, constants, sink)


class _Selected:
    """The group's members ``mem`` (an index array): their models and parameters taken once, for every
    evaluation at those members (the stages of one integrator step, the events of that step)."""

    def __init__(self, group: _Group, mem: np.ndarray):
        self.aero = group.aero.take(mem)
        self.law = group.law.take(mem)
        self.tau, self.alpha_e, self.eps = group.tau[mem], group.alpha_e[mem], group.eps[mem]
        self.two_eps_r2 = 2.0 * self.eps * group.r2[mem]
        self.moments = []  # (pitch model of the members it holds, their rows here, or None: all rows)
        for moment, mask, position in group.moments:
            sel = mask[mem]
            if sel.all():
                self.moments.append((moment.take(position[mem]), None))
            elif sel.any():
                rows = np.nonzero(sel)[0]
                self.moments.append((moment.take(position[mem[rows]]), rows))

    def accels(self, q, theta, alpha):
        return path_accels_g(self.aero, self.tau, self.alpha_e, q, alpha, theta)

    def cm(self, alpha, delta, qhat):
        """C_m of each member from its aircraft's pitch model."""
        if self.moments[0][1] is None:
            return self.moments[0][0].cm(alpha, delta, qhat)
        out = np.empty(alpha.shape)
        for moment, rows in self.moments:
            out[rows] = moment.cm(alpha[rows], delta[rows], qhat[rows])
        return out

    def rhs(self, q, y):
        """dy/dQ (the module docstring); NaN rows where F <= 0. Called inside the integrator's errstate."""
        theta, psi, u = y[:, 0], y[:, 1], y[:, 2]
        alpha = psi - theta
        normal, along = self.accels(q, theta, alpha)
        sq = np.sqrt(q)
        cm = self.cm(alpha, self.law.effector_rad(q), self.eps * u / (2.0 * sq))
        out = np.empty((q.size, N_STATE))
        inv_f = np.where(along > 0.0, 1.0 / along, np.nan)
        out[:, 0] = normal * inv_f / (2.0 * q)
        out[:, 1] = u * inv_f / sq
        out[:, 2] = cm * sq * inv_f / self.two_eps_r2
        out[:, 3] = inv_f
        out[:, 4] = inv_f / sq
        out[:, 5] = np.cos(theta) * inv_f
        out[:, 6] = np.sin(theta) * inv_f
        out[~np.isfinite(inv_f)] = np.nan
        return out


class _Members:
    """``_Selected`` of the members of one flight at the integrator's index arrays, kept while the same index
    array (or an equal one) comes back: the batch integrator passes one array to every stage of a step, the
    accepted members to the events of that step (mostly the same), a part of them to each event search."""

    def __init__(self, group: _Group, mem: np.ndarray):
        self.group, self.mem = group, mem
        self._key, self._sel = None, None

    def __call__(self, k) -> _Selected:
        key = self._key
        if not (k is key or (key is not None and k.size == key.size and np.array_equal(k, key))):
            self._key, self._sel = k, self.group.select(self.mem[k])
        return self._sel


@dataclass(frozen=True, eq=False)
class _Flight:
    """Forward Q-domain flights of some members from their exit Q: the batch solution and per-flight
    results. ``margin``: the smallest theta (rad) of a completed path, -inf otherwise."""

    mem: np.ndarray
    q_exit: np.ndarray
    sol: object
    started_done: np.ndarray
    margin: np.ndarray
    min_theta: np.ndarray
    along_exit_g: np.ndarray
    end_event: int  # the index of the END event in this flight's events (AT_TRIM only in a recorded flight)
    sink_nd: np.ndarray | None  # with a sink allowed: each flight's sink and lowest height, / l*
    low_nd: np.ndarray | None
    peak_stall: np.ndarray  # an alpha maximum above the stall inside a step (the STALL event saw no crossing)
    y0: np.ndarray  # the state at the exit


def _fly(group: _Group, mem, q_exit, rtol, atol, dense, recorded=None) -> _Flight:
    """Forward flights of members ``mem`` from ``q_exit``; ``dense``: recorded (dense output, the trim point).
    ``recorded(mem, q_exit, rtol, atol)``: an engine's integration of recorded flights (the BatchSolution of the
    events below), instead of ``solve_batch_ivp``."""
    mem = np.asarray(mem, dtype=int)
    q_exit = np.asarray(q_exit, dtype=float)
    n = mem.size
    alpha_exit = np.broadcast_to(group.law.take(mem).alpha_exit_rad, (n,))
    q_exit_rate = np.broadcast_to(group.law.take(mem).q_exit_rad_s, (n,))
    theta0 = group.ramp[mem]
    y0 = np.zeros((n, N_STATE))
    y0[:, 0], y0[:, 1], y0[:, 2] = theta0, theta0 + alpha_exit, q_exit_rate * group.t_star[mem]

    at = _Members(group, mem)
    q_trim, stall = group.q_trim[mem], group.stall[mem]
    last = [None, None, None, None]  # (q, y, k, N): the events of a step share their arrays (batch_ivp)

    def normal(q, y, k):
        if not (q is last[0] and y is last[1] and k is last[2]):
            last[:] = q, y, k, at(k).accels(q, y[:, 0], y[:, 1] - y[:, 0])[0]
        return last[3]

    sink = group.sink_nd is not None

    def alpha_rate(q, y, k):  # F dalpha/dQ = u / sqrt Q - N / 2Q: its sign is alpha's (F > 0 on the path)
        return y[:, 2] / np.sqrt(q) - normal(q, y, k) / (2.0 * q)

    def end(q, y, k):
        # past trim, theta not falling, and alpha not rising: the pitch transient's overshoot is behind the path,
        # so that a stall it leads to is on it (an exit at the trim speed with a nose-up rate is not done there)
        past = np.minimum(np.minimum(normal(q, y, k), (q - q_trim[k]) / q_trim[k]), -alpha_rate(q, y, k))
        # with a sink allowed theta may be below zero at trim: the path ends once it climbs again (as the time
        # domain's completion needs theta >= 0), so that the whole height loss is on it
        return np.minimum(past, y[:, 0]) if sink else past

    def at_trim(q, y, k):
        return q - q_trim[k]

    events = [
        Event(lambda q, y, k: (y[:, 1] - y[:, 0]) - stall[k], terminal=True, direction=1.0),
        Event(normal, terminal=False, direction=1.0),  # N rising through 0: a minimum of theta
        # the maxima of alpha: one above the stall inside a step, where alpha - alpha_stall is negative at both ends
        # of the step, is a stall the first event cannot see
        Event(alpha_rate, terminal=False, direction=-1.0),
    ]
    if dense:  # the trim point (a search flight keeps no quadratures)
        events.append(Event(at_trim, terminal=False, direction=1.0))
    if sink:  # theta through zero: the peaks and troughs of height
        events.append(Event(lambda q, y, k: y[:, 0], terminal=False, direction=0.0))
    events.append(Event(end, terminal=True, direction=1.0))  # past trim and theta no longer falling
    end_event = len(events) - 1
    started_done = end(q_exit, y0, np.arange(n)) >= 0.0
    along_exit = group.accels(mem, q_exit, theta0, alpha_exit)[1]
    slowing = ~(along_exit > 0.0)  # F <= 0 at the exit: Q does not rise from it
    q_end = np.where(started_done | slowing, q_exit, Q_END_FACTOR * group.q_trim[mem])
    if dense and recorded is not None:
        sol = recorded(mem, q_exit, rtol, atol)
    else:
        sol = solve_batch_ivp(lambda q, y, k: at(k).rhs(q, y), q_exit, y0, q_end, events, rtol=rtol, atol=atol,
                              dense_output=dense)
    peak_stall = np.array([bool(np.any(p[:, 1] - p[:, 0] > stall[j])) for j, p in enumerate(sol.y_events[ALPHA_PEAK])])
    peak_stall |= alpha_exit > stall  # it leaves the ramp stalled (the stall event sees no crossing either)
    done = ~slowing & ~peak_stall & (started_done | ((sol.status == TERMINAL_EVENT) & (sol.event == end_event)))
    min_theta = np.array([min(theta0[j], sol.y[j, 0], *(sol.y_events[THETA_MIN][j][:, 0])) for j in range(n)])
    if sink:
        sink_nd, low_nd = _sink(sol, end_event - 1)
        margin = np.where(done, np.minimum(group.sink_nd[mem] - sink_nd, group.floor_nd[mem] + low_nd), -np.inf)
    else:
        sink_nd = low_nd = None
        margin = np.where(done, min_theta, -np.inf)
    return _Flight(mem, q_exit, sol, started_done & ~slowing, margin, min_theta, along_exit, end_event, sink_nd,
                   low_nd, peak_stall, y0)


def _sink(sol, zero_event) -> tuple[np.ndarray, np.ndarray]:
    """(the largest height loss below the highest point so far, the lowest height) of each flight, both in
    units of l* = W / (rho S g), from the exit (height 0), the points where theta crosses zero (its peaks and
    troughs: dh~/dQ = sin(theta) / F) and the end of the flight."""
    n = sol.x.size
    sink, low = np.zeros(n), np.zeros(n)
    for j in range(n):
        h = np.concatenate([[0.0], sol.y_events[zero_event][j][:, 6], [sol.y[j, 6]]])
        sink[j] = float(np.max(np.maximum.accumulate(h) - h))
        low[j] = float(np.min(h))
    return sink, low


def _failure(group, flight, j) -> str:
    """Why flight j did not complete, in words with the numbers."""
    case = group.cases[int(flight.mem[j])]
    sol = flight.sol
    q, theta = float(sol.x[j]), float(sol.y[j, 0])
    alpha = float(sol.y[j, 1] - sol.y[j, 0])
    where = f"at Q = {q:.4g} (theta = {theta / DEG:.3f} deg, alpha = {alpha / DEG:.3f} deg)"
    alpha_exit = float(flight.y0[j, 1] - flight.y0[j, 0])
    if alpha_exit > case.aircraft.alpha_stall_rad:
        return (f"infeasible: alpha at the exit {alpha_exit / DEG:g} deg is above {case.aircraft.name}'s stall limit "
                f"{case.aircraft.alpha_stall_rad / DEG:g} deg: the aircraft leaves the ramp stalled")
    if not flight.along_exit_g[j] > 0:
        return (f"infeasible: the along-path acceleration F is {flight.along_exit_g[j]:.4g} g <= 0 at the exit "
                f"{where}, even at the trim speed: the aircraft decelerates off the ramp, and the Q-domain path "
                "of this law needs dQ/ds > 0")
    if flight.peak_stall[j] and not (sol.status[j] == TERMINAL_EVENT and sol.event[j] == STALL):
        k = int(np.nonzero(sol.y_events[ALPHA_PEAK][j][:, 1] - sol.y_events[ALPHA_PEAK][j][:, 0]
                           > case.aircraft.alpha_stall_rad)[0][0])
        q, y = float(sol.x_events[ALPHA_PEAK][j][k]), sol.y_events[ALPHA_PEAK][j][k]
        where = (f"at Q = {q:.4g} (theta = {y[0] / DEG:.3f} deg, alpha = {(y[1] - y[0]) / DEG:.3f} deg at its "
                 "peak)")
    if flight.peak_stall[j] or (sol.status[j] == TERMINAL_EVENT and sol.event[j] == STALL):
        return (f"infeasible: the aircraft pitches past {case.aircraft.name}'s stall limit "
                f"{case.aircraft.alpha_stall_rad / DEG:g} deg {where}, before it trims")
    if sol.status[j] == SINGULAR:
        return (f"infeasible: the along-path acceleration F falls to 0 {where}: the aircraft stops accelerating "
                "and the Q-domain path ends there (dQ/ds = 0)")
    if sol.status[j] == TERMINAL_EVENT and sol.event[j] == flight.end_event:
        if flight.sink_nd is not None:
            scale = case.distance_scale_ft
            return (f"infeasible: the aircraft sinks {flight.sink_nd[j] * scale:.4g} ft (allowed "
                    f"{group.sink_nd[flight.mem[j]] * scale:g} ft; lowest {flight.low_nd[j] * scale:.4g} ft, the "
                    f"surface at -{EXIT_HEIGHT_FT:g} ft) even from an exit at Q = {flight.q_exit[j]:.4g}")
        return (f"infeasible: theta falls to {flight.min_theta[j] / DEG:.3f} deg below zero even from an exit "
                f"at Q = {flight.q_exit[j]:.4g}")
    return f"infeasible: the path did not settle by Q = {q:.4g} (theta still falling, or the integration stopped)"


def _trim_reason(case) -> tuple[float, str]:
    a = case.law.trim_alpha(case.ramp_rad)
    if not np.isfinite(a):
        aero = case.aircraft.aero
        return math.nan, (f"infeasible: no moment trim: C_m(alpha, delta_trim, 0) of {case.aircraft.name} has no "
                          f"stable zero for alpha in [{aero.alpha_min_rad / DEG:g}, {aero.alpha_max_rad / DEG:g}] "
                          "deg at this effector setting")
    return _trim_check(case)


def _check_schedule(group, k, q_launch, q_lo_hi):
    law = group.cases[k].law
    if not hasattr(law, "q_range"):
        return
    lo, hi = law.q_range
    q_trim = group.q_trim[k]
    if lo > q_lo_hi[0] * (1 + 1e-9) or hi < q_trim:
        raise InputError(f"`elevator_schedule` '{law.source}' covers Q {lo:g} to {hi:g}; the path needs Q from the "
                         f"launch ({q_launch:.4g}) to trim ({q_trim:.4g}): allowed a table whose q starts at or below "
                         "the launch Q and ends at or above the trim Q")


def check_max_sink(max_sink_ft: float) -> None:
    """InputError unless the sink allowance is a number of ft in [0, MAX_SINK_LIMIT_FT]."""
    checks.number("max_sink_ft", max_sink_ft, 0.0, MAX_SINK_LIMIT_FT, unit="ft")


def solve_pitch_batch(cases, *, rtol: float = 1e-10, atol: float = 1e-12, record_path: bool = False,
                      rel_tol: float = LAUNCH_REL_TOL, max_sink_ft: float = 0.0, engine=None) -> list[QSolution]:
    """Solve cases whose laws set the effector: launch Q (lowest exit Q with theta never below zero, or with
    ``max_sink_ft`` > 0 whose path loses at most that height below its highest point so far and stays above
    the surface EXIT_HEIGHT_FT below the exit), trim, and the path with distance and time, as
    ``qdomain.solve_batch`` (which calls this). ``engine``: what integrates the flights, an object with
    ``margins(SearchFlights, case_index, q_exit, rtol, atol, max_steps)`` (the launch search's flights: their
    margins) and ``recorded(...)`` with the same arguments (the launch paths: a ``BatchSolution`` of ``_fly``'s
    events with dense output), as the compiled kernel ``sim.qkernel`` has; None: this module's numpy flights.
    What a flight's events and end mean (margins, reasons, paths, quadratures) is decided here either way."""
    check_max_sink(max_sink_ft)
    cases = list(cases)
    out: list = [None] * len(cases)
    groups: dict = {}
    trims = {}
    for i, c in enumerate(cases):
        q_t, reason = _trim_reason(c)
        if reason:
            out[i] = _infeasible(c, reason, q_t)
            continue
        trims[i] = q_t
        key = (c.aircraft.aero.stack_key, type(c.law))
        groups.setdefault(key, []).append(i)
    for members in groups.values():
        group = _Group.of([cases[i] for i in members], [trims[i] for i in members], max_sink_ft)
        for i, sol in zip(members, _solve_group(group, rtol, atol, record_path, rel_tol, engine), strict=True):
            out[i] = sol
    return out


def _solve_group(group, rtol, atol, record_path, rel_tol, engine):
    n = len(group.cases)
    q_first = np.array([c.law.q_range[0] if hasattr(c.law, "q_range") else 0.0 for c in group.cases])
    if engine is not None and not SearchFlights.describable(group):
        engine = None  # a model the compiled kernel has no counterpart of: the numpy flights
    flights = None if engine is None else SearchFlights.of(group)

    def evaluate(k, x):
        q_exit = x * group.q_trim[k]
        if engine is None:
            m = _fly(group, k, q_exit, max(rtol, SEARCH_RTOL), atol, False).margin
        else:
            m = engine.margins(flights, k, q_exit, max(rtol, SEARCH_RTOL), atol, MAX_STEPS)
        return np.where(q_exit < q_first[k] * (1 - 1e-12), -np.inf, m)

    found = lowest_passing(evaluate, np.full(n, 0.5), Bracketing(limits=X_LIMITS), rel_tol, SPEEDS_PER_ROUND,
                           quantity="exit Q / trim Q", unit="")
    x = np.where(found.found, found.value, X_LIMITS[1])
    recorded = None if engine is None else functools.partial(engine.recorded, flights, max_steps=MAX_STEPS)
    flight = _fly(group, np.arange(n), x * group.q_trim, rtol, atol, True, recorded)
    rows = {k: (flight, k) for k in range(n)}  # each member's launch flight and its row there
    # Where the margin jumps at the root (a stall limits the launch: the flights below it stall, -inf, and those
    # above fly with theta > 0) the launch is the bracket's passing end, and the path there touches the stall
    # alpha to within the integration error: fly it as the search passed it (its tolerance), not tighter.
    edge = np.nonzero(found.found & ~(flight.margin >= -MARGIN_SLACK) & (x >= found.high * (1 - 1e-12)))[0]
    if edge.size:
        again = _fly(group, edge, found.high[edge] * group.q_trim[edge], max(rtol, SEARCH_RTOL), atol, True,
                     recorded)
        rows.update({int(k): (again, j) for j, k in enumerate(edge)})
    sols = []
    for k, case in enumerate(group.cases):
        fl, j = rows[k]
        if found.found[k]:
            _check_schedule(group, k, float(fl.q_exit[j]), (found.low[k] * group.q_trim[k],))
        if not found.found[k] or not fl.margin[j] >= -MARGIN_SLACK:
            reason = _failure(group, fl, j) if not np.isfinite(fl.margin[j]) or not found.found[k] else \
                f"infeasible: {found.reason[k]}"
            sols.append(_infeasible(case, reason, float(group.q_trim[k])))
            continue
        sols.append(_solution(group, fl, k, j, record_path))
    return sols


def _solution(group, flight, k, j, record_path) -> QSolution:
    """Member k's solution from row j of its launch flight."""
    case, sol = group.cases[k], flight.sol
    q_l = float(flight.q_exit[j])
    y_trim = np.zeros(N_STATE) if flight.started_done[j] or not sol.y_events[AT_TRIM][j].size \
        else sol.y_events[AT_TRIM][j][0]
    mem = np.array([k])
    theta0 = group.ramp[k]
    alpha0 = float(np.broadcast_to(group.law.take(mem).alpha_exit_rad, (1,))[0])
    normal, along = group.accels(mem, np.array([q_l]), np.array([theta0]), np.array([alpha0]))
    path = _path(group, flight, k, j, y_trim) if record_path else None
    sink_ft = None if flight.sink_nd is None else float(flight.sink_nd[j]) * case.distance_scale_ft
    return QSolution(case, True, "", float(group.q_trim[k]), q_l, alpha0, float(along[0]), float(normal[0]),
                     float(dtheta_dq(q_l, normal[0], along[0])), False, *(-float(v) for v in y_trim[3:]), path,
                     sink_ft)


def _path(group, flight, k, j, y_trim) -> QPath:
    dense: DenseSegments = flight.sol.dense[j]
    # from the exit to the trim Q (the integration went on until theta stopped falling, for the criterion)
    q0, q1 = float(flight.q_exit[j]), min(float(flight.sol.x[j]), float(group.q_trim[k]))
    q1 = max(q0, q1)
    if dense.h.size:
        q = np.unique(np.concatenate([dense.x_nodes, np.linspace(q0, q1, PATH_SAMPLES)]))
        q = q[(q >= q0) & (q <= q1)]
        y = dense(q)
    else:
        q, y = np.array([q0]), flight.sol.y[[j]]
    mem = np.full(q.size, k)
    theta, alpha = y[:, 0], y[:, 1] - y[:, 0]
    normal, along = group.accels(mem, q, theta, alpha)
    rel = y[:, 3:] - y_trim[3:]
    return QPath(q, theta, alpha, along, normal, dtheta_dq(q, normal, along), np.zeros(q.size, dtype=bool),
                 rel[:, 0], rel[:, 1], rel[:, 2], rel[:, 3], dense)


def pitch_rate_rad_s(case, path: QPath) -> np.ndarray:
    """The pitch rate q = psi' (rad/s) along a recorded path of an effector law (u / t*)."""
    return path.dense(path.q)[:, 2] / case.time_scale_s


def trim_q_of(case) -> float:
    """The trim Q of an effector law's case (its moment-trim alpha)."""
    return float(trim_q(case.aircraft.aero, case.tw, case.aircraft.thrust_angle_rad, case.law.trim_alpha()))

