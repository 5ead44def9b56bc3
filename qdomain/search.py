"""The one launch-speed search: the lowest value of a variable (an exit speed, an exit Q) at which a
pass/fail margin is >= 0, for any engine that can evaluate that margin.

``evaluate(case_index, x)`` returns the margin of case ``case_index[j]`` at ``x[j]`` (arrays), >= 0
where the fly-out passes; it is called with every point of a round at once, so an engine that flies
a batch in one go (the RK4 engine, JSBSim instances side by side) is vectorised over points and over
cases. The margin must be a smooth function of x near its root (the smallest flight-path angle is;
the search ends with linear interpolation in the last bracket).

The search: a first bracket around a guess, flown at its ends and at ``per_round`` points inside (the
lowest passing point and the one below it become the bracket), moved or widened until it holds a sign
change or hits the limits (``Bracketing``); then rounds of ``per_round`` points evenly inside the bracket, the new
bracket being the first passing point and the one below it, until it is narrower than ``rel_tol``
of its upper end; then linear interpolation of the margin inside it.
"""

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aircraft import InputError
from aircraft.defaults import SEARCH_REL_TOL, SPEEDS_PER_ROUND, V_SEARCH_KT


@dataclass(frozen=True)
class Bracketing:
    """How the first bracket is found. It starts at [guess * below, guess * above]. While its lower end
    still passes, the lower end moves to lo * widen_below; while its upper end fails, the upper end moves
    to hi * widen_above (never past ``limits``). ``slide``: the end that was moved away from becomes the
    other end (the bracket slides, keeping its width ratio); otherwise that other end stays (it widens).
    At most ``max_rounds`` such moves."""

    below: float = 0.8
    above: float = 1.3
    widen_below: float = 0.7
    widen_above: float = 1.5
    slide: bool = False
    limits: tuple[float, float] = V_SEARCH_KT
    max_rounds: int = 100

    def __post_init__(self):
        if not (0 < self.widen_below < 1 < self.widen_above and 0 < self.below < self.above):
            raise InputError("bracketing factors must satisfy 0 < widen_below < 1 < widen_above and below < above")


@dataclass(frozen=True, eq=False)
class SearchResult:
    """One element per case: whether a passing value was found, the value (NaN if not), the last
    bracket, and why not (or why at the search limit). ``evaluations``: margins evaluated by the whole
    search (shared by the cases searched together)."""

    found: np.ndarray
    value: np.ndarray
    low: np.ndarray
    high: np.ndarray
    reason: list
    evaluations: int


def lowest_passing(evaluate: Callable, guess, bracketing: Bracketing = Bracketing(),
                   rel_tol: float = SEARCH_REL_TOL, per_round: int = SPEEDS_PER_ROUND,
                   quantity: str = "exit speed", unit: str = "kt") -> SearchResult:
    """The lowest x with ``evaluate`` >= 0 for each case (``guess``: one first guess per case); ``quantity``
    and ``unit`` name x in the reasons."""
    guess = np.atleast_1d(np.asarray(guess, dtype=float))
    if not (np.all(np.isfinite(guess)) and np.all(guess > 0)):
        raise InputError(f"a launch-speed search needs positive first guesses, got {guess!r}")
    if not (rel_tol > 0 and per_round >= 1):
        raise InputError("`rel_tol` must be > 0 and `per_round` >= 1")
    n = guess.size
    b = bracketing
    x_min, x_max = b.limits
    lo = np.maximum(x_min, b.below * guess)
    hi = np.minimum(x_max, b.above * guess)
    cases = np.arange(n)
    frac = np.arange(1, per_round + 1) / (per_round + 1)
    # The first round flies the bracket's ends and per_round points inside it: a margin that passes inside
    # a bracket whose both ends fail (it need not be monotonic far from its root) is not missed.
    x = np.column_stack([lo, lo[:, None] + (hi - lo)[:, None] * frac[None, :], hi])
    m = evaluate(np.repeat(cases, per_round + 2), x.ravel()).reshape(n, per_round + 2)
    evaluations = m.size
    ok = m >= 0
    first = np.where(ok.any(axis=1), np.argmax(ok, axis=1), per_round + 1)
    inside = ok.any(axis=1) & (first > 0)
    lo = np.where(inside, x[cases, np.maximum(first - 1, 0)], lo)
    hi = np.where(inside, x[cases, first], hi)
    m_lo = np.where(inside, m[cases, np.maximum(first - 1, 0)], m[:, 0])
    m_hi = np.where(inside, m[cases, first], m[:, -1])
    for _ in range(b.max_rounds):  # until each bracket holds its root, or hits the limits
        down = (m_lo >= 0) & (lo > x_min)
        up = ~down & (m_hi < 0) & (hi < x_max)
        if not (down.any() or up.any()):
            break
        d, u = np.nonzero(down)[0], np.nonzero(up)[0]
        if b.slide:
            hi[d], m_hi[d] = lo[d], m_lo[d]
            lo[u], m_lo[u] = hi[u], m_hi[u]
        lo[d] = np.maximum(x_min, b.widen_below * lo[d])
        hi[u] = np.minimum(x_max, b.widen_above * hi[u])
        m = evaluate(np.concatenate([d, u]), np.concatenate([lo[d], hi[u]]))
        evaluations += m.size
        m_lo[d], m_hi[u] = m[:d.size], m[d.size:]
    active = (m_lo < 0) & (m_hi >= 0)
    while True:
        active &= hi - lo > rel_tol * hi
        i = np.nonzero(active)[0]
        if i.size == 0:
            break
        x = lo[i, None] + (hi - lo)[i, None] * frac[None, :]
        m = evaluate(np.repeat(i, per_round), x.ravel()).reshape(i.size, per_round)
        evaluations += m.size
        ok = m >= 0
        j = np.where(ok.any(axis=1), np.argmax(ok, axis=1), per_round)  # the first point that passes
        rows = np.arange(i.size)
        has_lo, has_hi = j > 0, j < per_round
        new_lo = np.where(has_lo, x[rows, np.maximum(j - 1, 0)], lo[i])
        new_hi = np.where(has_hi, x[rows, np.minimum(j, per_round - 1)], hi[i])
        m_lo[i] = np.where(has_lo, m[rows, np.maximum(j - 1, 0)], m_lo[i])
        m_hi[i] = np.where(has_hi, m[rows, np.minimum(j, per_round - 1)], m_hi[i])
        lo[i], hi[i] = new_lo, new_hi
    found = np.zeros(n, dtype=bool)
    value = np.full(n, math.nan)
    reason = [""] * n
    for k in range(n):
        if m_lo[k] >= 0:
            found[k], value[k] = True, lo[k]
            reason[k] = f"meets the criterion at the lowest {quantity} searched, {lo[k]:g} {unit}"
        elif m_hi[k] < 0:
            reason[k] = f"no {quantity} up to {hi[k]:g} {unit} meets the criterion"
        else:
            f = -m_lo[k] / (m_hi[k] - m_lo[k]) if np.isfinite(m_lo[k]) else 1.0
            found[k], value[k] = True, lo[k] + f * (hi[k] - lo[k])
    return SearchResult(found, value, lo, hi, reason, evaluations)
