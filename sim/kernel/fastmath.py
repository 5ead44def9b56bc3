"""Branch-free atan2 and sincos for the compiled kernel (numba), so that the loops calling them vectorise.

numba from the package index calls libm for ``math.atan2``/``math.sin``/``math.cos``, and a loop with a
call in it does not vectorise. These are polynomials with the quadrant chosen by selects only (no branch,
no table), after SLEEF's 3.5-ulp double-precision kernels (Naoki Shibata and contributors, Boost Software
License 1.0): the same minimax coefficients, a Cody-Waite reduction by pi/2 in four parts (exact without
a fused multiply-add for |x| below about 1e8, far beyond any angle here), and the same quadrant rules.

Accuracy (``tests/test_kernel.py`` measures it against numpy on a dense sample and holds the bound):
``atan2`` and ``sincos`` are within ``MAX_ULP`` units in the last place of numpy's results for the
angles a fly-out meets (|x| < 1e3 rad for sincos). NaN in gives NaN out; infinities are not handled
(a fly-out state that is not finite has diverged and ends there).
"""

import math

from numba import njit

MAX_ULP = 4
"""Largest difference from numpy's atan2, sin and cos, in units in the last place, that the tests allow."""

_PI4_A = 0.78539816290140151978  # pi/4 in four parts, each with enough trailing zero bits that q * part
_PI4_B = 4.9604678871439933374e-10  # is exact for the quadrant counts q met here (Cody-Waite)
_PI4_C = 1.1258708853173288931e-18
_PI4_D = 1.7607799325916000908e-27
_TWO_OVER_PI = 2.0 / math.pi
_HALF_PI = 0.5 * math.pi


@njit(cache=True, error_model="numpy", inline="always")
def atan2(y, x):
    """atan2(y, x), rad, in (-pi, pi]: no branch, one divide."""
    ax, ay = abs(x), abs(y)
    swap = ay > ax
    num = -ax if swap else ay
    den = ay if swap else ax
    s = num / den
    t = s * s
    # the polynomial in t by Estrin's scheme (a short dependency chain: the loops calling this are latency-bound)
    t2 = t * t
    t4 = t2 * t2
    t8 = t4 * t4
    b0 = 0.199999999996591265594148 * t + -0.333333333333311110369124
    b1 = 0.111111105648261418443745 * t + -0.14285714266771329383765
    b2 = 0.0769219538311769618355029 * t + -0.090908995008245008229153
    b3 = 0.0587666392926673580854313 * t + -0.0666573579361080525984562
    b4 = 0.0466667150077840625632675 * t + -0.0523674852303482457616113
    b5 = 0.0337852580001353069993897 * t + -0.0407629191276836500001934
    b6 = 0.016599329773529201970117 * t + -0.0254517624932312641616861
    b7 = 0.00370026744188713119232403 * t + -0.00889896195887655491740809
    b8 = 0.000209850076645816976906797 * t + -0.00110611831486672482563471
    b9 = -1.88796008463073496563746e-05
    c0 = b1 * t2 + b0
    c1 = b3 * t2 + b2
    c2 = b5 * t2 + b4
    c3 = b7 * t2 + b6
    c4 = b9 * t2 + b8
    d0 = c1 * t4 + c0
    d1 = c3 * t4 + c2
    u = (c4 * t8 + d1) * t8 + d0
    r = u * t * s + s  # atan(s), |s| <= 1
    q = (-2.0 if x < 0.0 else 0.0) + (1.0 if swap else 0.0)
    r = q * _HALF_PI + r
    r = -r if x < 0.0 else r  # atan2(|y|, x)
    return -r if y < 0.0 else r


@njit(cache=True, error_model="numpy", inline="always")
def sincos(x):
    """(sin x, cos x): no branch; x in rad."""
    qf = math.floor(x * _TWO_OVER_PI + 0.5)
    s = x + qf * (-2.0 * _PI4_A)
    s = s + qf * (-2.0 * _PI4_B)
    s = s + qf * (-2.0 * _PI4_C)
    s = s + qf * (-2.0 * _PI4_D)
    t = s
    s = s * s
    u = 1.58938307283228937328511e-10
    u = u * s + -2.50506943502539773349318e-08
    u = u * s + 2.75573131776846360512547e-06
    u = u * s + -0.000198412698278911770864914
    u = u * s + 0.0083333333333191845961746
    u = u * s + -0.166666666666666130709393
    sin_r = t + u * s * t
    u = -1.13615350239097429531523e-11
    u = u * s + 2.08757471207040055479366e-09
    u = u * s + -2.75573144028847567498567e-07
    u = u * s + 2.48015872890001867311915e-05
    u = u * s + -0.00138888888888714019282329
    u = u * s + 0.0416666666666665519592062
    u = u * s + -0.5
    cos_r = u * s + 1.0
    q = qf - 4.0 * math.floor(qf * 0.25)  # quadrant 0..3
    odd = (q == 1.0) | (q == 3.0)
    sn = cos_r if odd else sin_r
    cs = sin_r if odd else cos_r
    sn = -sn if q >= 2.0 else sn
    cs = -cs if (q == 1.0) | (q == 2.0) else cs
    return sn, cs
