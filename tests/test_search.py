"""The one launch-speed search (qdomain.search.lowest_passing) on margins whose roots are known in closed form,
and the fly-out monitor's located minimum against the exact minimum of a cubic."""

import math

import numpy as np
import pytest

from qdomain import Bracketing, lowest_passing
from sim.monitor import hermite_min


def sqrt_margin(roots):
    """A smooth, non-linear margin with root r: sqrt(x) - sqrt(r) (>= 0 above r), and a call counter."""
    calls = []

    def evaluate(case, x):
        calls.append(x.size)
        return np.sqrt(x) - np.sqrt(np.asarray(roots)[case])

    return evaluate, calls


@pytest.mark.parametrize("bracketing", [Bracketing(), Bracketing(0.98, 1.02, 0.96, 1.04, slide=True, max_rounds=60)],
                         ids=["widen", "slide"])
def test_roots_found_together_from_good_and_bad_guesses(bracketing):
    roots = np.array([100.0, 95.0, 250.0, 31.0])  # guesses below, at, far below and far above their roots
    guess = np.array([90.0, 95.0, 120.0, 80.0])
    evaluate, calls = sqrt_margin(roots)
    r = lowest_passing(evaluate, guess, bracketing, rel_tol=1e-10, per_round=4)
    assert r.found.all()
    np.testing.assert_allclose(r.value, roots, rtol=1e-12)  # interpolation inside a 1e-10 bracket: ~1e-20
    assert np.all(r.low <= roots) and np.all(r.high >= roots) and np.all(r.high - r.low <= 1e-10 * r.high)
    assert r.evaluations == sum(calls)


def test_limits_say_why():
    evaluate, _ = sqrt_margin([5.0, 1000.0])  # below the lowest speed searched, above the highest
    r = lowest_passing(evaluate, [40.0, 400.0], Bracketing(limits=(20.0, 600.0)))
    assert r.found[0] and r.value[0] == 20.0 and "lowest exit speed searched, 20 kt" in r.reason[0]
    assert not r.found[1] and math.isnan(r.value[1]) and "no exit speed up to 600 kt" in r.reason[1]


def test_hermite_minimum_of_a_cubic_is_exact():
    """On a cubic the Hermite interpolant is the cubic itself: its located minimum is the exact one."""
    h = 0.3
    t0 = 1.0
    f = lambda t: (t - 1.1) ** 3 - 0.05 * (t - 1.1) + 2.0  # noqa: E731
    df = lambda t: 3 * (t - 1.1) ** 2 - 0.05  # noqa: E731
    t_min = 1.1 + math.sqrt(0.05 / 3)
    got = hermite_min(np.array([f(t0)]), np.array([df(t0)]), np.array([f(t0 + h)]), np.array([df(t0 + h)]), h)
    assert got[0] == pytest.approx(f(t_min), abs=1e-14)
