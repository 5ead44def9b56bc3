"""The compiled flights of the Q-domain pitching-moment solution (eq 2.28 with 2.21): the launch search's and
the launch paths.

``qdomain.pitch`` finds the launch Q of a law that sets the effector by flying many forward Q-domain paths
from trial exit Qs and keeping only each path's margin (its smallest theta, or with a sink allowed its sink
margin). Its numpy flights advance the whole batch in lock step, and at this problem's size (tens of cases,
a few hundred steps) a step costs the fixed overhead of some hundred numpy calls, not arithmetic: 83 % of the
family benchmark's time. Here each path is one scalar loop: the same Dormand-Prince 5(4) step, step-size
rules, events (located by the same Illinois search on the same quartic interpolant) and margin as
``qdomain.batch_ivp`` and ``qdomain.pitch._fly``, with the aircraft's models, laws and the along-path
equations compiled by ``sim.kernel.models`` (the time-domain kernel's, chosen by the class of each model's
``kernel_model``). The launch paths are flown the same way and recorded (every accepted step's interpolant
and every event, handed back as the ``BatchSolution`` ``solve_batch_ivp`` gives); what their events mean
(the margins, reasons, quadratures and paths) stays qdomain.pitch's code.

``PitchSearchKernel`` is the engine ``qdomain.solve_batch(..., engine=...)`` takes; ``pitch_engine(name)``
resolves "compiled" or "numpy" (None: qdomain's own numpy flights) with the fly-out engine's fallback.
tests/test_qkernel.py holds the two engines together: on the analytic pitch models margins and solutions
identical (seen: bit for bit), on the F-15's C_m table within the search tolerance's integration error.

The compiled code is cached on disk (``cache=True``). numba keys a cached function on its own file only; this
one inlines the kernel's model code, so its cache is stamped with a hash of this file and of the kernel's
sources (``sim.kernel._STAMP``), and a change to either recompiles it.
"""

import hashlib
import math
from pathlib import Path

import numpy as np
from numba import njit

from qdomain.batch_ivp import (
    _A,
    _B,
    _C,
    _E,
    _ERR_EXP,
    _P,
    _STAGES,
    LOCATE_ITERATIONS,
    LOCATE_TOL,
    MAX_FACTOR,
    MIN_FACTOR,
    REACHED_END,
    SAFETY,
    SINGULAR,
    TERMINAL_EVENT,
    TINY_STEP,
    TOO_MANY_STEPS,
    BatchSolution,
    DenseSegments,
)
from qdomain.pitch import (
    ALPHA_E,
    ALPHA_EXIT,
    ALPHA_STALL,
    EPS,
    FLOOR_ND,
    N_STATE,
    Q_END,
    Q_TRIM,
    RAMP,
    SINK_ND,
    TAU,
    TWO_EPS_R2,
    U_EXIT,
)

from .kernel import _STAMP as _KERNEL_STAMP
from .kernel import _Impl, values_digest
from .kernel import _Locator as _KernelLocator
from .kernel.models import JIT, aero_coefficients, effector_rad, pitch_cm

# the integrator's tableau and controls and the case columns, compiled in as constants from qdomain's files
_OUTSIDE = (_A, _B, _C, _E, _ERR_EXP, _P, _STAGES, LOCATE_ITERATIONS, LOCATE_TOL, MAX_FACTOR, MIN_FACTOR,
            REACHED_END, SAFETY, SINGULAR, TERMINAL_EVENT, TINY_STEP, TOO_MANY_STEPS, ALPHA_E, ALPHA_EXIT,
            ALPHA_STALL, EPS, FLOOR_ND, N_STATE, Q_END, Q_TRIM, RAMP, SINK_ND, TAU, TWO_EPS_R2, U_EXIT)
_THIS = Path(__file__).resolve()
_STAMP_Q = hashlib.sha256(_KERNEL_STAMP.encode() + _THIS.read_bytes() + values_digest(_OUTSIDE)).hexdigest()


class _Locator(_KernelLocator):
    """The kernel's cache locator (``sim.kernel._Locator``, its folder too) for this file, stamped with the hash
    of it and of the kernel's sources."""

    def get_source_stamp(self):
        return _STAMP_Q

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve() != _THIS:
            return None
        return super(_KernelLocator, cls).from_function(py_func, py_file)  # numba's own, past the kernel's file test


if _Locator not in _Impl._locator_classes:
    _Impl._locator_classes.insert(0, _Locator)

_STAGE_A = np.ascontiguousarray(_A)
_STAGE_B = np.ascontiguousarray(_B)
_STAGE_C = np.ascontiguousarray(_C)
_STAGE_E = np.ascontiguousarray(_E)
_DENSE_P = np.ascontiguousarray(_P)
# the events of a flight, in qdomain.pitch._fly's order: the trim point only in a recorded flight, the zero
# crossings of theta only with a sink allowed
_STALL, _THETA_MIN, _ALPHA_PEAK, _AT_TRIM, _THETA_ZERO, _END = range(6)
_N_EVENTS = 6
RECORD_STEPS, RECORD_EVENTS = 2048, 256  # a recorded flight's first buffers (grown when full)
_DIRECTION = (1.0, 1.0, -1.0, 1.0, 0.0, 1.0)
_TERMINAL = (True, False, False, False, False, True)


@njit(**JIT)
def _accels(aero, c, q, theta, alpha):
    """(N, F) in g (qdomain.equations.path_accels_g)."""
    cl, cd = aero_coefficients(aero, alpha)
    tau, alpha_e = c[TAU], c[ALPHA_E]
    return (tau * math.sin(alpha + alpha_e) + cl * q - math.cos(theta),
            tau * math.cos(alpha + alpha_e) - cd * q - math.sin(theta))


@njit(**JIT)
def _rhs(aero, pitch, law, c, q, y, out):
    """dy/dQ of qdomain.pitch._Selected.rhs into ``out``; NaN where F <= 0."""
    theta, psi, u = y[0], y[1], y[2]
    alpha = psi - theta
    normal, along = _accels(aero, c, q, theta, alpha)
    sq = math.sqrt(q)
    cm = pitch_cm(pitch, alpha, effector_rad(law, q), c[EPS] * u / (2.0 * sq))
    if not along > 0.0:
        out[:] = np.nan
        return
    inv_f = 1.0 / along
    out[0] = normal * inv_f / (2.0 * q)
    out[1] = u * inv_f / sq
    out[2] = cm * sq * inv_f / c[TWO_EPS_R2]
    out[3] = inv_f
    out[4] = inv_f / sq
    out[5] = math.cos(theta) * inv_f
    out[6] = math.sin(theta) * inv_f


@njit(**JIT)
def _active(e, sink, trim_event):
    return not ((e == _THETA_ZERO and not sink) or (e == _AT_TRIM and not trim_event))


@njit(**JIT)
def _event(e, aero, c, sink, q, y):
    """The value of event ``e`` at (Q, y) (qdomain.pitch._fly's event functions)."""
    if e == _STALL:
        return (y[1] - y[0]) - c[ALPHA_STALL]
    if e == _THETA_ZERO:
        return y[0]
    if e == _AT_TRIM:
        return q - c[Q_TRIM]
    normal = _accels(aero, c, q, y[0], y[1] - y[0])[0]
    if e == _THETA_MIN:
        return normal
    alpha_rate = y[2] / math.sqrt(q) - normal / (2.0 * q)
    if e == _ALPHA_PEAK:
        return alpha_rate
    past = min(min(normal, (q - c[Q_TRIM]) / c[Q_TRIM]), -alpha_rate)
    return min(past, y[0]) if sink else past


@njit(**JIT)
def _crossed(g_old, g_new, direction):
    if direction > 0:
        return g_old < 0 and g_new >= 0
    if direction < 0:
        return g_old > 0 and g_new <= 0
    return (g_old < 0 and g_new >= 0) or (g_old > 0 and g_new <= 0)


@njit(**JIT)
def _dense(y0, h, coef, sigma, out):
    """The step's quartic interpolant at sigma (qdomain.batch_ivp._dense_eval)."""
    s1 = sigma
    s2 = s1 * sigma
    s3 = s2 * sigma
    s4 = s3 * sigma
    for m in range(y0.size):
        out[m] = y0[m] + h * (coef[m, 0] * s1 + coef[m, 1] * s2 + coef[m, 2] * s3 + coef[m, 3] * s4)


@njit(**JIT)
def _sign(x):
    return 1.0 if x > 0 else (-1.0 if x < 0 else (0.0 if x == 0 else np.nan))


@njit(**JIT)
def _locate(e, aero, c, sink, x0, h, y0, coef, g0, g1, ye):
    """Illinois root search of event e on the step's interpolant (qdomain.batch_ivp._locate, one member):
    the root's Q, its state into ``ye``."""
    a, b = 0.0, 1.0
    ga, gb = g0, g1
    ta, tb = abs(g0), abs(g1)
    side = 0
    for _ in range(LOCATE_ITERATIONS):
        denom = gb - ga
        s = b - gb * (b - a) / denom if denom != 0 else 0.5 * (a + b)
        s = min(max(s, a), b)
        _dense(y0, h, coef, s, ye)
        gs = _event(e, aero, c, sink, x0 + s * h, ye)
        keep_b = _sign(gs) == _sign(ga)  # root in [s, b]
        if keep_b:
            ga = gs
            if side == 1:
                gb = 0.5 * gb
            ta, a, side = abs(gs), s, 1
        else:
            if side == -1:
                ga = 0.5 * ga
            gb, tb, b, side = gs, abs(gs), s, -1
        if gs == 0:
            a = b = s
        if b - a <= LOCATE_TOL:
            break
    sigma = a if ta < tb else b
    _dense(y0, h, coef, sigma, ye)
    return x0 + sigma * h


@njit(**JIT)
def _rms(v, scale):
    total = 0.0
    for m in range(v.size):
        r = v[m] / scale[m]
        total += r * r
    return math.sqrt(total / v.size)


@njit(**JIT)
def _initial_step(aero, pitch, law, c, x0, y0, f0, span, rtol, atol, work, f1):
    """qdomain.batch_ivp._initial_step for one member (forward)."""
    scale = atol + rtol * np.abs(y0)
    d0, d1 = _rms(y0, scale), _rms(f0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / max(d1, 1e-300)
    h0 = min(h0, span)
    for m in range(y0.size):
        work[m] = y0[m] + h0 * f0[m]
    _rhs(aero, pitch, law, c, x0 + h0, work, f1)
    d2 = _rms(f1 - f0, scale) / h0
    if not math.isfinite(d2):
        d2 = np.inf
    big = max(d1, d2)
    h1 = max(1e-6, h0 * 1e-3) if big <= 1e-15 else (0.01 / max(big, 1e-300)) ** (-_ERR_EXP)
    return min(min(100 * h0, h1), span)


@njit(**JIT)
def _integrate(aero, pitch, law, c, q_exit, rtol, atol, max_steps, sink, trim_event, y, rec, seg_x, seg_h, seg_y,
               seg_coef, ev_kind, ev_x, ev_y):
    """One forward flight from ``q_exit`` (``y``: its state, set here and left at the end): qdomain.pitch._fly's
    integration and events, its events in that order (the trim point with ``trim_event``, the zero crossings of
    theta with ``sink``). With ``rec`` each accepted step's interpolant goes to the ``seg_*`` arrays and each event
    to the ``ev_*`` arrays; a full array stops the flight with ``overflow`` (the caller grows them and flies it
    again). Returns (Q at the end, status as qdomain.batch_ivp's, the terminal event or -1, accepted steps, steps
    and events recorded, smallest theta at a theta-minimum event, an alpha peak above the stall, height: highest,
    largest loss below the highest so far, lowest (units of l*), ended at END, F <= 0 at the exit, overflow)."""
    theta0 = c[RAMP]
    alpha_exit = c[ALPHA_EXIT]
    y[:] = 0.0
    y[0], y[1], y[2] = theta0, theta0 + alpha_exit, c[U_EXIT]
    g = np.empty(_N_EVENTS)
    for e in range(_N_EVENTS):
        g[e] = _event(e, aero, c, sink, q_exit, y) if _active(e, sink, trim_event) else 0.0
    started_done = g[_END] >= 0.0
    along_exit = _accels(aero, c, q_exit, theta0, alpha_exit)[1]
    slowing = not along_exit > 0.0
    peak_stall = alpha_exit > c[ALPHA_STALL]
    min_theta = theta0
    peak_h, sink_h, low_h = 0.0, 0.0, 0.0
    ended = started_done
    status, stop_event, n_steps, n_seg, n_ev, overflow = REACHED_END, -1, 0, 0, 0, False
    x = q_exit
    x_end = q_exit if (started_done or slowing) else c[Q_END]  # forward: every exit is below the trim Q
    f, work, f_new, y_new, err, scale, ye, stop_y = (np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE),
                                                     np.empty(N_STATE), np.empty(N_STATE), np.empty(N_STATE),
                                                     np.empty(N_STATE), np.empty(N_STATE))
    K = np.empty((_STAGES + 1, N_STATE))
    coef = np.empty((N_STATE, 4))
    active = abs(x_end - x) > 0
    h = 0.0
    if active:
        _rhs(aero, pitch, law, c, x, y, f)
        h = _initial_step(aero, pitch, law, c, x, y, f, abs(x_end - x), rtol, atol, work, f_new)
    rejected_last = False
    attempts = 0
    while active:
        remaining = abs(x_end - x)
        hh = min(h, remaining)
        last = hh >= remaining
        K[0] = f
        for s in range(1, _STAGES):
            for m in range(N_STATE):
                acc = 0.0
                for j in range(s):
                    acc += K[j, m] * _STAGE_A[s, j]
                work[m] = y[m] + acc * hh
            _rhs(aero, pitch, law, c, x + _STAGE_C[s] * hh, work, K[s])
        for m in range(N_STATE):
            acc = 0.0
            for j in range(_STAGES):
                acc += K[j, m] * _STAGE_B[j]
            y_new[m] = y[m] + hh * acc
        x_new = x_end if last else x + hh
        _rhs(aero, pitch, law, c, x_new, y_new, f_new)
        K[_STAGES] = f_new
        finite = True
        for m in range(N_STATE):
            acc = 0.0
            for j in range(_STAGES + 1):
                acc += K[j, m] * _STAGE_E[j]
                finite = finite and math.isfinite(K[j, m])
            err[m] = hh * acc
            scale[m] = atol + rtol * max(abs(y[m]), abs(y_new[m]))
            finite = finite and math.isfinite(y_new[m])
        err_norm = _rms(err, scale)
        finite = finite and math.isfinite(err_norm)
        accept = finite and err_norm < 1.0
        attempts += 1
        grow = MAX_FACTOR if err_norm == 0 else SAFETY * err_norm ** _ERR_EXP
        floor = max(grow, MIN_FACTOR)
        factor = min(floor, MAX_FACTOR) if accept else min(floor, 1.0)
        if accept and rejected_last:
            factor = min(factor, 1.0)
        if not finite:
            factor = 0.25
        h = hh * factor
        rejected_last = not accept
        if not accept:
            if h < TINY_STEP * max(1.0, abs(x)):
                status = SINGULAR  # F -> 0: the equation has no solution past here
                break
            if attempts >= max_steps:
                status = TOO_MANY_STEPS
                break
            continue
        for m in range(N_STATE):
            for j in range(4):
                acc = 0.0
                for s in range(_STAGES + 1):
                    acc += K[s, m] * _DENSE_P[s, j]
                coef[m, j] = acc
        stopped = False
        first_sigma = np.inf
        stop_x = x_new
        stop_y[:] = y_new
        for e in range(_N_EVENTS):
            if not _active(e, sink, trim_event):
                continue
            g_new = _event(e, aero, c, sink, x_new, y_new)
            if _crossed(g[e], g_new, _DIRECTION[e]):
                xe = _locate(e, aero, c, sink, x, hh, y, coef, g[e], g_new, ye)
                sig = (xe - x) / hh
                if not (stopped and sig > first_sigma):
                    if rec:
                        if n_ev == ev_kind.size:
                            overflow = True
                            break
                        ev_kind[n_ev], ev_x[n_ev] = e, xe
                        ev_y[n_ev] = ye
                        n_ev += 1
                    if e == _THETA_MIN:
                        min_theta = min(min_theta, ye[0])
                    elif e == _ALPHA_PEAK:
                        peak_stall = peak_stall or (ye[1] - ye[0] > c[ALPHA_STALL])
                    elif e == _THETA_ZERO:
                        peak_h = max(peak_h, ye[6])
                        sink_h = max(sink_h, peak_h - ye[6])
                        low_h = min(low_h, ye[6])
                    if _TERMINAL[e] and sig < first_sigma:
                        stopped, first_sigma, stop_x, stop_event = True, sig, xe, e
                        stop_y[:] = ye
            g[e] = g_new
        if rec and not overflow:
            if n_seg == seg_x.size:
                overflow = True
            else:
                seg_x[n_seg], seg_h[n_seg] = x, hh
                seg_y[n_seg] = y
                seg_coef[n_seg] = coef
                n_seg += 1
        if overflow:
            break
        x = stop_x
        y[:] = stop_y
        f[:] = f_new
        n_steps += 1
        if stopped:
            status = TERMINAL_EVENT
            ended = stop_event == _END
            break
        if last:
            break
    return (x, status, stop_event, n_steps, n_seg, n_ev, min_theta, peak_stall, peak_h, sink_h, low_h, ended,
            slowing, overflow)


@njit(**JIT)
def _fly_one(aero, pitch, law, c, q_exit, rtol, atol, max_steps, sink, y, buffers):
    """The margin of one search flight from ``q_exit`` (qdomain.pitch._fly with dense=False): its smallest theta
    (rad), or with a sink allowed min(allowed - sink, floor + lowest height) in units of l*; -inf where the
    path did not complete (a stall, F falling to zero, not settled)."""
    seg_x, seg_h, seg_y, seg_coef, ev_kind, ev_x, ev_y = buffers
    (_, _, _, _, _, _, min_theta, peak_stall, peak_h, sink_h, low_h, ended, slowing,
     _) = _integrate(aero, pitch, law, c, q_exit, rtol, atol, max_steps, sink, False, y, False, seg_x, seg_h, seg_y,
                     seg_coef, ev_kind, ev_x, ev_y)
    if not (ended and not slowing and not peak_stall):
        return -np.inf
    min_theta = min(min_theta, y[0])
    if not sink:
        return min_theta
    peak_h = max(peak_h, y[6])
    sink_h = max(sink_h, peak_h - y[6])
    low_h = min(low_h, y[6])
    return min(c[SINK_ND] - sink_h, c[FLOOR_ND] + low_h)


@njit(**JIT)
def _buffers(steps, events):
    return (np.empty(steps), np.empty(steps), np.empty((steps, N_STATE)), np.empty((steps, N_STATE, 4)),
            np.empty(events, dtype=np.int64), np.empty(events), np.empty((events, N_STATE)))


@njit(**JIT)
def fly_margins(aero, pitch, law, c, q_exits, rtol, atol, max_steps, sink, out):
    """The margin of a search flight from each of ``q_exits`` of one case (its models and constants ``c``)."""
    y = np.empty(N_STATE)
    unused = _buffers(0, 0)  # a search flight records nothing
    for i in range(q_exits.size):
        out[i] = _fly_one(aero, pitch, law, c, q_exits[i], rtol, atol, max_steps, sink, y, unused)


@njit(**JIT)
def fly_recorded(aero, pitch, law, c, q_exit, rtol, atol, max_steps, sink, steps, events):
    """One recorded flight (qdomain.pitch._fly with dense=True) into buffers of ``steps`` steps and ``events``
    events: (its end Q, state, status, terminal event, accepted steps, the buffers, steps and events recorded,
    overflow)."""
    y = np.empty(N_STATE)
    buffers = _buffers(steps, events)
    seg_x, seg_h, seg_y, seg_coef, ev_kind, ev_x, ev_y = buffers
    (x, status, stop_event, n_steps, n_seg, n_ev, _, _, _, _, _, _, _,
     overflow) = _integrate(aero, pitch, law, c, q_exit, rtol, atol, max_steps, sink, True, y, True, seg_x, seg_h,
                            seg_y, seg_coef, ev_kind, ev_x, ev_y)
    return x, y, status, stop_event, n_steps, buffers, n_seg, n_ev, overflow


class PitchSearchKernel:
    """The flights of ``qdomain.pitch`` (the launch search's and the launch paths) flown by the compiled kernel
    (the engine ``qdomain.solve_batch`` takes as ``engine``)."""

    name = "compiled"

    def margins(self, flights, case_index, q_exit, rtol, atol, max_steps):
        """The margin of a search flight of case ``case_index[j]`` of ``flights`` (``qdomain.pitch.SearchFlights``)
        from ``q_exit[j]``, flown to ``rtol``, ``atol`` in at most ``max_steps`` attempted steps."""
        case_index = np.asarray(case_index, dtype=np.int64)
        q_exit = np.ascontiguousarray(q_exit, dtype=float)
        out = np.empty(q_exit.size)
        for k in np.unique(case_index):
            at = np.nonzero(case_index == k)[0]
            part = np.empty(at.size)
            aero, pitch, law = flights.models[k]
            fly_margins(aero, pitch, law, np.ascontiguousarray(flights.constants[k]), np.ascontiguousarray(q_exit[at]),
                        float(rtol), float(atol), int(max_steps), bool(flights.sink), part)
            out[at] = part
        return out

    def recorded(self, flights, case_index, q_exit, rtol, atol, max_steps) -> BatchSolution:
        """The recorded flights (dense output, every event) of case ``case_index[j]`` from ``q_exit[j]``: the
        ``qdomain.batch_ivp.BatchSolution`` that ``solve_batch_ivp`` gives for qdomain.pitch._fly's events (stall,
        theta minima, alpha peaks, the trim point, with a sink allowed theta's zero crossings, the end)."""
        case_index = np.asarray(case_index, dtype=np.int64)
        q_exit = np.asarray(q_exit, dtype=float)
        n, sink = q_exit.size, bool(flights.sink)
        order = [_STALL, _THETA_MIN, _ALPHA_PEAK, _AT_TRIM, *([_THETA_ZERO] if sink else []), _END]
        position = {e: i for i, e in enumerate(order)}  # an event's place in the solution's lists
        x, y = np.empty(n), np.empty((n, N_STATE))
        status, event, n_steps = np.empty(n, dtype=int), np.full(n, -1), np.empty(n, dtype=int)
        x_events = [[None] * n for _ in order]
        y_events = [[None] * n for _ in order]
        dense = []
        for j in range(n):
            aero, pitch, law = flights.models[case_index[j]]
            constants = np.ascontiguousarray(flights.constants[case_index[j]])
            steps, events = RECORD_STEPS, RECORD_EVENTS
            while True:
                (x[j], y[j], status[j], stop, n_steps[j], buffers, n_seg, n_ev,
                 overflow) = fly_recorded(aero, pitch, law, constants, float(q_exit[j]), float(rtol), float(atol),
                                          int(max_steps), sink, steps, events)
                if not overflow:
                    break
                steps, events = 4 * steps, 4 * events  # rare: fly it again with room for its steps and events
            event[j] = position[stop] if stop >= 0 else -1
            seg_x, seg_h, seg_y, seg_coef, ev_kind, ev_x, ev_y = buffers
            dense.append(DenseSegments(seg_x[:n_seg].copy(), seg_h[:n_seg].copy(), seg_y[:n_seg].copy(),
                                       seg_coef[:n_seg].copy()))
            kinds = ev_kind[:n_ev]
            for e in order:
                at = kinds == e
                x_events[position[e]][j] = ev_x[:n_ev][at].copy()
                y_events[position[e]][j] = ev_y[:n_ev][at].reshape(-1, N_STATE).copy()
        return BatchSolution(x=x, y=y, status=status, event=event, x_events=x_events, y_events=y_events, dense=dense,
                             n_steps=n_steps)


def warm() -> int:
    """Compile (or load from the cache) the flights of every combination of model and law classes the
    shipped aircraft use with the laws that set the effector: ``python -m sim.qkernel``, or with every other kernel
    ``python -m sim.warm`` (``make install``). numba
    specialises on the classes, not the numbers: one flight of made-up constants compiles each."""
    import sys
    import time

    from aircraft import load_aircraft, shipped_aircraft_names
    from qdomain.effector import Scheduled, StickFixed
    from qdomain.pitch import FLOOR_ND, SearchFlights

    t0, seen = time.perf_counter(), set()
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        for law in (StickFixed(0.0), Scheduled(np.array([0.01, 100.0]), np.zeros(2))):
            key = (type(ac.aero).__name__, type(ac.pitch.moment).__name__, type(law).__name__)
            if key in seen:
                continue
            seen.add(key)
            t = time.perf_counter()
            models = ((ac.aero.kernel_model(), ac.pitch.moment.kernel_model(), law.kernel_model(ac, 0.2)),)
            flights = SearchFlights(models, np.full((1, FLOOR_ND + 1), 0.5), False)
            PitchSearchKernel().margins(flights, [0], [0.4], 1e-6, 1e-9, 50)
            PitchSearchKernel().recorded(flights, [0], [0.4], 1e-6, 1e-9, 50)
            print(f"Q-domain pitch kernel ready: {' '.join(key)} ({time.perf_counter() - t:.1f} s)", file=sys.stderr,
                  flush=True)
    print(f"{len(seen)} Q-domain pitch kernels ready in {time.perf_counter() - t0:.0f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(warm())
