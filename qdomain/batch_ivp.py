"""A batch of independent ODE initial-value problems, each with its own adaptive step.

The Q-domain solver needs hundreds of small (scalar plus quadratures) problems solved to
1e-10 with terminal events, in well under a second. scipy's ``solve_ivp`` solves one problem
per call, with Python overhead per step; here every member of the batch advances by its own
Dormand-Prince 5(4) step in one set of numpy operations. The interface follows ``solve_ivp``:
``fun(x, y, idx)`` returns dy/dx for the members ``idx``; events are plain functions
``g(x, y, idx)`` with ``terminal`` and ``direction`` (same meaning as in solve_ivp); dense output
is the method's own quartic interpolant. The Butcher tableau is scipy's ``RK45`` tableau.
"""

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import RK45

_A, _B, _C, _E, _P = RK45.A, RK45.B, RK45.C, RK45.E, RK45.P
_STAGES = RK45.n_stages
_ERR_EXP = -1.0 / (RK45.error_estimator_order + 1)
SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
MAX_STEPS = 20000  # attempted steps of a member before it stops (TOO_MANY_STEPS)
TINY_STEP = 1e-13  # a refused step below this, relative to max(1, |x|), stops its member (SINGULAR)
LOCATE_ITERATIONS, LOCATE_TOL = 100, 1e-15  # the event search: at most this many iterations, to this width of sigma

REACHED_END, TERMINAL_EVENT, SINGULAR, TOO_MANY_STEPS = 0, 1, -1, -2


@dataclass(frozen=True)
class Event:
    """g(x, y, idx) -> array; a zero crossing is an event. direction > 0: only where g rises
    along the integration; < 0: only where it falls; 0: both. terminal: stop that member."""

    fun: Callable
    terminal: bool = True
    direction: float = 0.0


@dataclass(frozen=True)
class DenseSegments:
    """One member's accepted steps with the interpolant: y(x) for x inside the solved range."""

    x_start: np.ndarray  # (steps,)
    h: np.ndarray  # (steps,) signed step
    y_start: np.ndarray  # (steps, m)
    coef: np.ndarray  # (steps, m, 4)

    @property
    def x_nodes(self) -> np.ndarray:
        return np.append(self.x_start, self.x_start[-1] + self.h[-1]) if self.h.size else self.x_start

    def __call__(self, x) -> np.ndarray:
        """States at x (array, inside the solved range) -> (len(x), m)."""
        x = np.atleast_1d(np.asarray(x, dtype=float))
        lo = np.minimum(self.x_start, self.x_start + self.h)
        order = np.argsort(lo)
        k = np.clip(np.searchsorted(lo[order], x, side="right") - 1, 0, lo.size - 1)
        seg = order[k]
        sigma = (x - self.x_start[seg]) / self.h[seg]
        powers = sigma[:, None] ** np.arange(1, 5)[None, :]
        return self.y_start[seg] + self.h[seg, None] * np.einsum("kmj,kj->km", self.coef[seg], powers)


@dataclass(frozen=True)
class BatchSolution:
    x: np.ndarray  # (n,) where each member stopped
    y: np.ndarray  # (n, m) its state there
    status: np.ndarray  # (n,) REACHED_END, TERMINAL_EVENT, SINGULAR or TOO_MANY_STEPS
    event: np.ndarray  # (n,) index of the terminal event, -1 if none
    x_events: list  # [event][member] -> array of crossing abscissae
    y_events: list  # [event][member] -> (k, m) states at the crossings
    dense: list | None  # [member] -> DenseSegments, when recorded
    n_steps: np.ndarray  # (n,) accepted steps


def _rms(v):
    return np.sqrt(np.mean(v * v, axis=-1))


def _crossed(g_old, g_new, direction):
    if direction > 0:
        return (g_old < 0) & (g_new >= 0)
    if direction < 0:
        return (g_old > 0) & (g_new <= 0)
    return ((g_old < 0) & (g_new >= 0)) | ((g_old > 0) & (g_new <= 0))


def _dense_coef(K):
    """(k, stages+1, m) stage derivatives -> (k, m, 4) quartic interpolant coefficients."""
    return np.einsum("ksm,sj->kmj", K, _P)


def _dense_eval(y0, h, coef, sigma):
    powers = sigma[:, None] ** np.arange(1, 5)[None, :]
    return y0 + h[:, None] * np.einsum("kmj,kj->km", coef, powers)


def _locate(event, x0, h, y0, coef, idx, g0, g1, tol=LOCATE_TOL):
    """Illinois root search of event g on each member's interpolant, sigma in (0, 1]."""
    a, b = np.zeros_like(x0), np.ones_like(x0)
    ga, gb = g0.copy(), g1.copy()  # weighted end values (Illinois)
    ta, tb = np.abs(g0), np.abs(g1)  # true |g| at the ends
    side = np.zeros(x0.shape, dtype=int)
    for _ in range(LOCATE_ITERATIONS):
        denom = gb - ga
        s = np.where(denom != 0, b - gb * (b - a) / np.where(denom != 0, denom, 1.0), 0.5 * (a + b))
        s = np.minimum(np.maximum(s, a), b)
        gs = event.fun(x0 + s * h, _dense_eval(y0, h, coef, s), idx)
        keep_b = np.sign(gs) == np.sign(ga)  # root in [s, b]
        ga = np.where(keep_b, gs, np.where(side == -1, 0.5 * ga, ga))
        gb = np.where(keep_b, np.where(side == 1, 0.5 * gb, gb), gs)
        ta = np.where(keep_b, np.abs(gs), ta)
        tb = np.where(keep_b, tb, np.abs(gs))
        a, b = np.where(keep_b, s, a), np.where(keep_b, b, s)
        side = np.where(keep_b, 1, -1)
        exact = gs == 0
        a, b = np.where(exact, s, a), np.where(exact, s, b)
        if np.all((b - a) <= tol):
            break
    sigma = np.where(ta < tb, a, b)
    return x0 + sigma * h, _dense_eval(y0, h, coef, sigma)


def _initial_step(fun, x0, y0, f0, direction, span, rtol, atol, idx):
    scale = atol + rtol * np.abs(y0)
    d0, d1 = _rms(y0 / scale), _rms(f0 / scale)
    h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / np.maximum(d1, 1e-300))
    h0 = np.minimum(h0, span)
    y1 = y0 + (direction * h0)[:, None] * f0
    f1 = fun(x0 + direction * h0, y1, idx)
    d2 = _rms((f1 - f0) / scale) / h0
    d2 = np.where(np.isfinite(d2), d2, np.inf)
    big = np.maximum(d1, d2)
    h1 = np.where(big <= 1e-15, np.maximum(1e-6, h0 * 1e-3), (0.01 / np.maximum(big, 1e-300)) ** (-_ERR_EXP))
    return np.minimum(np.minimum(100 * h0, h1), span)


def solve_batch_ivp(fun: Callable, x0, y0, x_end, events: Sequence[Event] = (), rtol: float = 1e-10,
                    atol: float = 1e-12, max_steps: int = MAX_STEPS, dense_output: bool = False) -> BatchSolution:
    """Integrate n independent problems y' = fun(x, y) from x0 to x_end (either direction).

    x0, x_end: (n,); y0: (n, m). A member stops at x_end, at its first terminal event, when its
    step size underflows because fun is not finite there (SINGULAR: the equation has no solution
    past that point), or after max_steps attempted steps.
    """
    with np.errstate(all="ignore"):  # a member's fun may be infinite or NaN: that member's step is refused
        return _solve(fun, x0, y0, x_end, events, rtol, atol, max_steps, dense_output)


def _solve(fun, x0, y0, x_end, events, rtol, atol, max_steps, dense_output) -> BatchSolution:
    x = np.array(x0, dtype=float)
    y = np.array(y0, dtype=float)
    n, m = y.shape
    x_end = np.broadcast_to(np.asarray(x_end, dtype=float), (n,)).copy()
    direction = np.sign(x_end - x)
    direction[direction == 0] = 1.0
    idx_all = np.arange(n)
    f = fun(x, y, idx_all)
    status = np.full(n, REACHED_END)
    event_hit = np.full(n, -1)
    x_events = [[[] for _ in range(n)] for _ in events]
    y_events = [[[] for _ in range(n)] for _ in events]
    g = [np.asarray(ev.fun(x, y, idx_all), dtype=float) for ev in events]
    segments = [[] for _ in range(n)] if dense_output else None
    n_steps = np.zeros(n, dtype=int)
    attempts = np.zeros(n, dtype=int)
    active = np.abs(x_end - x) > 0
    h = np.zeros(n)
    if active.any():
        ia = np.nonzero(active)[0]
        h[ia] = _initial_step(fun, x[ia], y[ia], f[ia], direction[ia], np.abs(x_end[ia] - x[ia]), rtol, atol, ia)
    rejected_last = np.zeros(n, dtype=bool)

    while active.any():
        ia = np.nonzero(active)[0]
        xa, ya, fa, da = x[ia], y[ia], f[ia], direction[ia]
        remaining = np.abs(x_end[ia] - xa)
        hh = np.minimum(h[ia], remaining)
        last = hh >= remaining
        hs = da * hh
        K = np.empty((ia.size, _STAGES + 1, m))
        K[:, 0] = fa
        hcol = hs[:, None]
        for s in range(1, _STAGES):
            dy = np.einsum("ksm,s->km", K[:, :s], _A[s, :s]) * hcol
            K[:, s] = fun(xa + _C[s] * hs, ya + dy, ia)
        y_new = ya + hcol * np.einsum("ksm,s->km", K[:, :_STAGES], _B)
        x_new = np.where(last, x_end[ia], xa + hs)
        f_new = fun(x_new, y_new, ia)
        K[:, _STAGES] = f_new
        err = hcol * np.einsum("ksm,s->km", K, _E)
        scale = atol + rtol * np.maximum(np.abs(ya), np.abs(y_new))
        err_norm = _rms(err / scale)
        finite = np.all(np.isfinite(K), axis=(1, 2)) & np.all(np.isfinite(y_new), axis=1) & np.isfinite(err_norm)
        accept = finite & (err_norm < 1.0)
        attempts[ia] += 1

        grow = np.where(err_norm == 0, MAX_FACTOR, SAFETY * err_norm ** _ERR_EXP)
        floor = np.maximum(grow, MIN_FACTOR)
        factor = np.where(accept, np.minimum(floor, MAX_FACTOR), np.minimum(floor, 1.0))
        factor = np.where(accept & rejected_last[ia], np.minimum(factor, 1.0), factor)
        factor = np.where(finite, factor, 0.25)
        h[ia] = hh * factor
        rejected_last[ia] = ~accept

        tiny = TINY_STEP * np.maximum(1.0, np.abs(xa))
        underflow = ~accept & (h[ia] < tiny)
        status[ia[underflow]] = SINGULAR
        active[ia[underflow]] = False
        exhausted = ~accept & ~underflow & (attempts[ia] >= max_steps)
        status[ia[exhausted]] = TOO_MANY_STEPS
        active[ia[exhausted]] = False

        acc = np.nonzero(accept)[0]
        if acc.size == 0:
            continue
        ib = ia[acc]
        # the interpolant of every accepted step when it is kept, else only of the steps where an event fell
        coef = _dense_coef(K[acc]) if dense_output else None
        xs_acc, hs_acc, ys_acc = xa[acc], hs[acc], ya[acc]
        x_acc, y_acc = x_new[acc], y_new[acc]  # one pair of arrays for every event (an event may cache on them)
        stop_x, stop_y = x_acc.copy(), y_acc.copy()
        stopped = np.zeros(acc.size, dtype=bool)
        first_sigma = np.full(acc.size, np.inf)
        for e, ev in enumerate(events):
            g_new = np.asarray(ev.fun(x_acc, y_acc, ib), dtype=float)
            g_old = g[e][ib]
            hit = np.nonzero(_crossed(g_old, g_new, ev.direction))[0]
            if hit.size:
                coef_hit = coef[hit] if dense_output else _dense_coef(K[acc[hit]])
                xe, ye = _locate(ev, xs_acc[hit], hs_acc[hit], ys_acc[hit], coef_hit, ib[hit], g_old[hit], g_new[hit])
                sig = (xe - xs_acc[hit]) / hs_acc[hit]
                for k, j in enumerate(hit):
                    if stopped[j] and sig[k] > first_sigma[j]:
                        continue  # past an earlier terminal event in this step
                    x_events[e][ib[j]].append(xe[k])
                    y_events[e][ib[j]].append(ye[k])
                    if ev.terminal and sig[k] < first_sigma[j]:
                        stopped[j], first_sigma[j] = True, sig[k]
                        stop_x[j], stop_y[j] = xe[k], ye[k]
                        event_hit[ib[j]] = e
            g[e][ib] = g_new
        if dense_output:
            for j, i in enumerate(ib):
                segments[i].append((xs_acc[j], hs_acc[j], ys_acc[j], coef[j]))
        x[ib], y[ib], f[ib] = stop_x, stop_y, f_new[acc]
        n_steps[ib] += 1
        status[ib[stopped]] = TERMINAL_EVENT
        done = stopped | last[acc]
        active[ib[done]] = False

    dense = None
    if dense_output:
        dense = []
        for i in range(n):
            if segments[i]:
                xs, hs_, ys, cs = zip(*segments[i], strict=True)
                dense.append(DenseSegments(np.array(xs), np.array(hs_), np.array(ys), np.array(cs)))
            else:
                dense.append(DenseSegments(np.empty(0), np.empty(0), np.empty((0, m)), np.empty((0, m, 4))))
    return BatchSolution(
        x=x, y=y, status=status, event=event_hit,
        x_events=[[np.array(v) for v in per] for per in x_events],
        y_events=[[np.array(v).reshape(-1, m) for v in per] for per in y_events],
        dense=dense, n_steps=n_steps,
    )
