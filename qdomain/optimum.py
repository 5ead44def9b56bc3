"""The "optimum alpha" law's numerical core: at each (Q, theta) the alpha <= alpha_max that makes
dtheta/dQ as close to zero from below as possible (report section 3.2; SPEC section 2).

``optimum_alpha`` is the one implementation of the "best dtheta/dQ" law: the Q-domain solver
integrates with it and the time-domain controller takes its alpha command from it (through
``qdomain.laws.OptimumAlpha``).
"""

from dataclasses import dataclass

import numpy as np

from .equations import (
    along_path_accel_curvature,
    along_path_accel_g,
    along_path_accel_slope,
    normal_accel_curvature,
    normal_accel_g,
    normal_accel_slope,
)

OPTIMUM_GRID_POINTS = 9
"""Angles of attack sampled from the model's lowest alpha to alpha_max before the best one is
refined. N/F is assumed to have one maximum at most within two neighbouring sample intervals
(true of the report's analytic aerodynamics; a table with sharper features needs more points)."""


@dataclass(frozen=True)
class AlphaChoice:
    """What a law picks at each (Q, theta): alpha (rad), N and F there (g), and whether the
    point is in level flight (some alpha <= alpha_max holds N = 0: theta stays put)."""

    alpha_rad: np.ndarray
    normal_g: np.ndarray
    along_g: np.ndarray
    level: np.ndarray


def _safeguarded_newton(fun, lo, hi, x, lo_sign, iterations=60, xtol=1e-14):
    """Root of g in [lo, hi] (elementwise), g(lo) having sign ``lo_sign`` and g(hi) the other:
    Newton steps from x, replaced by bisection wherever they leave the shrinking bracket.
    ``fun(x)`` returns (g, dg/dx).

    Each element stops at its own first step of at most ``xtol``: its root is what it would be solved
    alone, whatever else is in the batch (and the compiled kernel's, which solves run by run). Stepping on
    after convergence is not harmless: at the root the sign of g is noise, the bracket closes on x from
    either side, and a Newton step that then leaves it is replaced by a bisection far from the root."""
    active = np.ones(np.shape(x), dtype=bool)
    for _ in range(iterations):
        value, slope = fun(x)
        same = np.sign(value) == lo_sign
        lo, hi = np.where(same, x, lo), np.where(same, hi, x)
        with np.errstate(divide="ignore", invalid="ignore"):
            new = x - value / slope
        new = np.where(~np.isfinite(new) | (new <= lo) | (new >= hi), 0.5 * (lo + hi), new)
        new = np.where(value == 0.0, x, new)
        done = np.abs(new - x) <= xtol
        x = np.where(active, new, x)
        active &= ~done
        if not active.any():
            break
    return x


@dataclass(frozen=True, eq=False)
class _Points:
    """The points (Q, theta) of one alpha search with their aircraft's parameters (elementwise arrays, rad):
    the aerodynamic model (stacked or scalar), T/W, the thrust angle. Every alpha tried at a point shares its
    theta, so cos and sin of theta are evaluated once here; N and F are evaluated only where asked for."""

    aero: object
    tau: np.ndarray
    alpha_e: np.ndarray
    q: np.ndarray
    theta: np.ndarray
    cos_theta: np.ndarray
    sin_theta: np.ndarray

    @classmethod
    def of(cls, aero, tau, alpha_e, q, theta) -> "_Points":
        return cls(aero, tau, alpha_e, q, theta, np.cos(theta), np.sin(theta))

    def take(self, i) -> "_Points":
        return _Points(self.aero.take(i), self.tau[i], self.alpha_e[i], self.q[i], self.theta[i], self.cos_theta[i],
                       self.sin_theta[i])

    def repeat(self, m: int) -> "_Points":
        """Each point m times in a row (a search grid's samples, point by point)."""
        k = self.q.size
        return _Points(self.aero.take(np.repeat(np.arange(k), m)), *(np.repeat(v, m) for v in (
            self.tau, self.alpha_e, self.q, self.theta, self.cos_theta, self.sin_theta)))

    def normal(self, a, cl):
        return normal_accel_g(self.tau, self.q, a, self.theta, self.alpha_e, cl, cos_theta=self.cos_theta)

    def along(self, a, cd):
        return along_path_accel_g(self.tau, self.q, a, self.theta, self.alpha_e, cd, sin_theta=self.sin_theta)

    def accels(self, a):
        """(N, F) at alpha a, g."""
        cl, cd = self.aero.coefficients(a)
        return self.normal(a, cl), self.along(a, cd)

    def ratio(self, a):
        """N/F at alpha a where F > 0, -inf elsewhere (where no climb-angle slope is defined)."""
        n, f = self.accels(a)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(f > 0.0, n / f, -np.inf)


def _normal_and_slope(pts: _Points):
    def fun(a):
        return pts.normal(a, pts.aero.coefficients(a)[0]), normal_accel_slope(pts.tau, pts.q, a, pts.alpha_e,
                                                                              pts.aero.lift_slope(a))
    return fun


def _along_and_slope(pts: _Points):
    def fun(a):
        return pts.along(a, pts.aero.coefficients(a)[1]), along_path_accel_slope(pts.tau, pts.q, a, pts.alpha_e,
                                                                                 pts.aero.drag_slope(a))
    return fun


def _ratio_slope(pts: _Points):
    """a -> (h, dh/da) with h = N' F - N F', the numerator of d(N/F)/d alpha (so its sign)."""
    aero, tau, alpha_e, q = pts.aero, pts.tau, pts.alpha_e, pts.q

    def fun(a):
        n, f = pts.accels(a)
        dn = normal_accel_slope(tau, q, a, alpha_e, aero.lift_slope(a))
        df = along_path_accel_slope(tau, q, a, alpha_e, aero.drag_slope(a))
        d2n = normal_accel_curvature(tau, q, a, alpha_e, aero.lift_curvature(a))
        d2f = along_path_accel_curvature(tau, q, a, alpha_e, aero.drag_curvature(a))
        return dn * f - n * df, d2n * f - n * d2f  # the dn*df terms cancel in the derivative
    return fun


def _level_alpha(pts: _Points, lo, hi):
    """alpha in [lo, hi] with N(alpha) = 0, given N(hi) >= 0 (lo itself where N(lo) >= 0)."""
    fun = _normal_and_slope(pts)
    n_lo, _ = fun(lo)
    root = _safeguarded_newton(fun, lo.copy(), hi.copy(), hi.copy(), -1.0)
    return np.where(n_lo >= 0.0, lo, root)


def _golden_max(fun, lo, hi, iterations=60):
    """Vectorized golden-section search for the maximum of fun on [lo, hi] (elementwise)."""
    r = 0.5 * (np.sqrt(5.0) - 1.0)
    c, d = hi - r * (hi - lo), lo + r * (hi - lo)
    fc, fd = fun(c), fun(d)
    for _ in range(iterations):
        left = fc > fd  # the maximum lies in [lo, d]
        hi = np.where(left, d, hi)
        lo = np.where(left, lo, c)
        new_c = np.where(left, hi - r * (hi - lo), d)
        new_d = np.where(left, c, lo + r * (hi - lo))
        f_new = fun(np.where(left, new_c, new_d))
        fc, fd = np.where(left, f_new, fd), np.where(left, fc, f_new)
        c, d = new_c, new_d
    return 0.5 * (lo + hi)


def _flat(*arrays):
    shape = np.broadcast_shapes(*(np.shape(a) for a in arrays))
    return shape, [np.broadcast_to(np.asarray(a, dtype=float), shape).ravel() for a in arrays]


def optimum_alpha(aero, tau, alpha_e, q, theta, alpha_max) -> AlphaChoice:
    """The optimum-alpha law at (Q, theta): elementwise over arrays, radians.

    Where some alpha <= alpha_max gives N >= 0 with F > 0, level flight is possible: the
    choice is the alpha with N = 0 and dtheta/dQ = 0. Elsewhere it is the alpha in
    [aero.alpha_min_rad, alpha_max] that maximizes N / F over F > 0, i.e. dtheta/dQ closest
    to zero from below. Where F <= 0 at every alpha, alpha is NaN.
    ``aero`` may be a stacked model with one parameter set per element (see ``take``).
    """
    shape, (q, theta, tau, alpha_e, amax) = _flat(q, theta, tau, alpha_e, alpha_max)
    amin = np.broadcast_to(np.asarray(aero.alpha_min_rad, dtype=float), shape).ravel()
    pts = _Points.of(aero, tau, alpha_e, q, theta)
    alpha = np.full(q.shape, np.nan)
    # Level flight is possible where N >= 0 at alpha_max (N rises with alpha, so N = 0 at some alpha <= alpha_max)
    # and F > 0 at that alpha; F at alpha_max itself does not enter: above the trim speed of alpha_max (an
    # alpha_trim below alpha_max) the drag at alpha_max exceeds the thrust while level flight is easy.
    n_hi = pts.normal(amax, pts.aero.coefficients(amax)[0])
    level = n_hi >= 0.0
    if level.any():
        i = np.nonzero(level)[0]
        sub = pts.take(i)
        a_level = _level_alpha(sub, amin[i], amax[i])
        f_level = sub.along(a_level, sub.aero.coefficients(a_level)[1])
        ok = f_level > 0.0
        alpha[i[ok]] = a_level[ok]
        level[i[~ok]] = False
    r = np.nonzero(~level)[0]
    if r.size:
        alpha[r] = _best_ratio_alpha(pts.take(r), amin[r], amax[r])
    normal, along = pts.accels(alpha)
    return AlphaChoice(alpha.reshape(shape), normal.reshape(shape), along.reshape(shape), level.reshape(shape))


def search_grid(aero, amin, amax):
    """(k, m) sorted angles per element: evenly spaced from amin to amax, plus the model's
    breakpoints, so that between neighbouring samples the model is smooth."""
    frac = np.linspace(0.0, 1.0, OPTIMUM_GRID_POINTS)
    grid = amin[:, None] + (amax - amin)[:, None] * frac[None, :]
    grid[:, -1] = amax
    kinks = np.asarray(aero.breakpoints_rad, dtype=float)
    if kinks.size:
        grid = np.sort(np.concatenate([grid, np.clip(kinks[None, :], amin[:, None], amax[:, None])], axis=1), axis=1)
    return grid


def _best_ratio_alpha(pts: _Points, amin, amax):
    """argmax of N/F over alpha in [amin, amax] with F > 0 (NaN where F <= 0 everywhere)."""
    grid = search_grid(pts.aero, amin, amax)
    k, m = grid.shape
    ratio = pts.repeat(m).ratio(grid.ravel()).reshape(k, m)
    best = np.argmax(ratio, axis=1)  # first of equal values: grid[best - 1] < grid[best]
    rows = np.arange(k)
    feasible = np.isfinite(ratio[rows, best])
    mid = grid[rows, best]
    result = mid.copy()
    # The usual answer: N/F still rising into alpha_max, which is then the choice exactly.
    slope_at_max, _ = _ratio_slope(pts)(amax)
    refine = np.nonzero(feasible & ~((mid == amax) & (slope_at_max >= 0.0)))[0]
    if refine.size:
        j = refine
        i_lo = np.maximum(best[j] - 1, 0)
        i_hi = np.minimum(np.sum(grid[j] <= mid[j, None], axis=1), m - 1)  # next sample strictly above
        lo, hi = grid[j, i_lo], grid[j, i_hi]
        c = np.clip(best[j], 1, m - 2)  # three samples around the best, inside the grid
        start = _parabola_vertex(*(grid[j, c + d] for d in (-1, 0, 1)), *(ratio[j, c + d] for d in (-1, 0, 1)))
        result[j] = _refine_max(pts.take(j), lo, mid[j], hi, amin[j], amax[j], start)
    lost = np.nonzero(~feasible)[0]
    if lost.size:  # no sample has F > 0: F > 0 may still hold on an interval narrower than the samples' spacing
        found = _narrow_interval_best(pts.take(lost), amin[lost], amax[lost])
        result[lost], feasible[lost] = found, np.isfinite(found)
    return np.where(feasible, result, np.nan)


def _narrow_interval_best(pts: _Points, amin, amax):
    """Where F <= 0 at every sample: the largest F over [amin, amax] (F is concave in alpha: one maximum),
    and where it is > 0, the maximum of N/F inside the interval of alpha where F > 0 (N/F falls to -inf
    at its ends): golden section. NaN where F <= 0 at every alpha. This is where a path nears its
    turning point (F -> 0): the interval shrinks to a point, and the law must still find it."""
    def along(a):
        return pts.along(a, pts.aero.coefficients(a)[1])

    a_f = _golden_max(along, amin.copy(), amax.copy())
    out = np.full(pts.q.shape, np.nan)
    k = np.nonzero(along(a_f) > 0.0)[0]
    if k.size == 0:
        return out
    sub = pts.take(k)
    lo = _inside_positive_f(sub, a_f[k], amin[k].copy())
    hi = _inside_positive_f(sub, a_f[k], amax[k].copy())
    out[k] = _golden_max(sub.ratio, lo, hi)
    return out


def _parabola_vertex(x0, x1, x2, y0, y1, y2):
    """Vertex of the parabola through three samples (divided differences; NaN or inf where there
    is none): only a starting point for Newton."""
    with np.errstate(divide="ignore", invalid="ignore"):
        f01 = (y1 - y0) / (x1 - x0)
        f012 = ((y2 - y1) / (x2 - x1) - f01) / (x2 - x0)
        return 0.5 * (x0 + x1) - f01 / (2.0 * f012)


def _inside_positive_f(pts: _Points, inner, end):
    """``end`` moved towards ``inner`` (where F > 0) up to F = 0, wherever F <= 0 at ``end``."""
    f_end = pts.along(end, pts.aero.coefficients(end)[1])
    k = np.nonzero(~(f_end > 0.0))[0]
    if k.size == 0:
        return end
    up = end[k] > inner[k]
    lo, hi = np.where(up, inner[k], end[k]), np.where(up, end[k], inner[k])
    fun = _along_and_slope(pts.take(k))
    out = end.copy()
    out[k] = _safeguarded_newton(fun, lo, hi, 0.5 * (lo + hi), np.where(up, 1.0, -1.0), xtol=ROOT_XTOL_RAD)
    return out


ROOT_XTOL_RAD = 1e-12  # the optimum is flat in alpha: N/F there is then exact to ~1e-24
ONE_SIDE_RAD = 1e-9  # offset for one-sided slopes at a sample (a table row may be a kink)


def _refine_max(pts: _Points, lo, mid, hi, amin, amax, start):
    """The maximum of N/F near the best sample ``mid`` (F > 0 there), its neighbours lo < mid < hi
    enclosing no kink of the model other than possibly ``mid`` itself; ``start`` is a guess.

    One-sided slopes at mid say which side the maximum is on, or that it is at mid (a kink, or an
    end of [amin, amax]). On that side the model is smooth: an end where F <= 0 is moved in to F = 0
    (where N/F falls to -inf), then Newton on the slope of N/F inside the bracket; golden section
    on N/F is the last resort where the slope does not change sign across it.
    """
    slope = _ratio_slope(pts)
    has_left, has_right = mid > amin, mid < amax
    s_minus, _ = slope(np.where(has_left, mid - ONE_SIDE_RAD, mid))
    s_plus, _ = slope(np.where(has_right, mid + ONE_SIDE_RAD, mid))
    rising = has_right & (s_plus > 0.0)
    falling = ~rising & has_left & (s_minus < 0.0)
    result = mid.copy()  # neither: the maximum is at mid
    side = np.nonzero(rising | falling)[0]
    if side.size == 0:
        return result
    r = rising[side]
    b_lo = np.where(r, mid[side], lo[side])
    b_hi = np.where(r, hi[side], mid[side])
    sub = pts.take(side)
    b_lo = _inside_positive_f(sub, mid[side], b_lo)
    b_hi = _inside_positive_f(sub, mid[side], b_hi)
    fun = _ratio_slope(sub)
    s_lo = np.where(r, s_plus[side], fun(b_lo + ONE_SIDE_RAD)[0])
    s_hi = np.where(r, fun(b_hi - ONE_SIDE_RAD)[0], s_minus[side])
    at_upper = r & (b_hi == amax[side]) & (s_hi >= 0.0)  # still rising at alpha_max
    bracketed = ~at_upper & (s_lo > 0.0) & (s_hi < 0.0)
    out = np.where(at_upper, b_hi, mid[side])
    i = np.nonzero(bracketed)[0]
    if i.size:
        fi = _ratio_slope(sub.take(i))
        guess = start[side][i]
        inside = np.isfinite(guess) & (guess > b_lo[i]) & (guess < b_hi[i])
        out[i] = _safeguarded_newton(fi, b_lo[i], b_hi[i], np.where(inside, guess, 0.5 * (b_lo[i] + b_hi[i])), 1.0,
                                     xtol=ROOT_XTOL_RAD)
    g = np.nonzero(~bracketed & ~at_upper)[0]
    if g.size:
        out[g] = _golden_max(sub.take(g).ratio, b_lo[g], b_hi[g])
    result[side] = out
    return result
