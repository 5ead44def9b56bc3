"""The input layer: every number the library accepts is checked once, at the dataclass that owns it, finite
first and then in its stated range, with one message that names it and says what is allowed.

A message names the parameter between backquotes (```tw` 0 is not allowed: it must be > 0 and <= 10``);
the command line shows its flag there instead. Angles held in radians are shown in degrees.
"""

import math

import numpy as np

from .constants import DEG
from .defaults import DT_MAX_S, DT_MIN_S, MAX_STEPS
from .errors import InputError


def _bound(x: float) -> str:
    """A bound as written: whole numbers in full (1000000, not 1e+06; an int exactly, 2**63 - 1 as
    9223372036854775807), others shortest."""
    if isinstance(x, int | np.integer):
        return str(int(x))
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e16 else f"{x:g}"


def rule_text(low=None, high=None, low_open=False, high_open=False, unit="") -> str:
    """'it must be > 0 and <= 10 ft', 'it must be in (0, 60) deg', 'it must be a finite number'."""
    u = f" {unit}" if unit else ""
    if low is not None and high is not None:
        lb, hb = "(" if low_open else "[", ")" if high_open else "]"
        return f"it must be in {lb}{_bound(low)}, {_bound(high)}{hb}{u}"
    if low is not None:
        return f"it must be {'>' if low_open else '>='} {_bound(low)}{u}"
    if high is not None:
        return f"it must be {'<' if high_open else '<='} {_bound(high)}{u}"
    return "it must be a finite number"


def _in_shown_unit(x, scale):
    """``x * scale`` rounded to about 12 significant digits when a conversion was made, so that 60 deg held as
    60 * DEG is 60 deg again at an open bound of 60 (its round trip through radians is 59.99999999999999)."""
    if scale == 1.0:
        return x
    return _rounded(np.asarray(x * scale, dtype=float))


def _rounded(y):
    mantissa, exponent = np.frexp(y)  # rounded in binary, 40 bits (1e-12): no overflow at any magnitude
    rounded = np.ldexp(np.round(mantissa * 2.0**40) / 2.0**40, exponent)
    return np.where(np.isfinite(y), rounded, y)


def at_bound(value, bound) -> bool:
    """Whether ``value`` and ``bound`` (both in the unit shown, each perhaps from a conversion) are one number
    once rounded as the checks round."""
    return float(_rounded(np.float64(value))) == float(_rounded(np.float64(bound)))


def _bounds_in_shown_unit(low, high, scale):
    """Bounds given in the unit shown may come from a conversion too (an aircraft's alpha range held in radians,
    30 deg as 29.999999999999996): rounded as the value is, so that a value at its bound is allowed."""
    if scale == 1.0:
        return low, high
    return tuple(None if b is None else float(_rounded(np.float64(b))) for b in (low, high))


def _inside(x, low, high, low_open, high_open) -> bool:
    if low is not None and not (x > low if low_open else x >= low):
        return False
    return high is None or (x < high if high_open else x <= high)


def number(name: str, value, low=None, high=None, *, low_open=False, high_open=False, unit="", scale=1.0,
           how_to_ask: str = "") -> float:
    """``value`` as a float, finite and within [low, high] (open ends as asked), else an InputError naming
    ``name``. ``scale`` converts the stored value to the unit shown (1 / DEG for angles held in radians); the
    bounds are in the unit shown. ``how_to_ask``: added to the message (how to get more, where a bound
    keeps the work finite)."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InputError(f"`{name}` {value!r} is not allowed: it must be a number") from None
    shown = float(_in_shown_unit(np.float64(x), scale)) + 0.0  # -0 shown as 0
    low, high = _bounds_in_shown_unit(low, high, scale)
    u = f" {unit}" if unit else ""
    if not math.isfinite(x):
        raise InputError(f"`{name}` {shown:g} is not allowed: {rule_text(unit=unit)}")
    if not _inside(shown, low, high, low_open, high_open):
        extra = f"; {how_to_ask}" if how_to_ask else ""
        raise InputError(f"`{name}` {shown:g}{u} is not allowed: {rule_text(low, high, low_open, high_open, unit)}"
                         f"{extra}")
    return x


def angle(name: str, value_rad, low_deg=None, high_deg=None, **kwargs) -> float:
    """``number`` for an angle held in radians, bounds and message in degrees."""
    return number(name, value_rad, low_deg, high_deg, unit="deg", scale=1.0 / DEG, **kwargs)


def integer(name: str, value, low=None, high=None, how_to_ask: str = "") -> int:
    """An int (not a bool), within [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise InputError(f"`{name}` {value!r} is not allowed: it must be a whole number")
    n = int(value)
    if not _inside(n, low, high, False, False):
        extra = f"; {how_to_ask}" if how_to_ask else ""
        raise InputError(f"`{name}` {n} is not allowed: {rule_text(low, high)}{extra}")
    return n


def numbers(name: str, values, low=None, high=None, *, low_open=False, high_open=False, unit="", scale=1.0) -> None:
    """``number`` for every element of an array: the message shows the first one that is not allowed."""
    arr = _in_shown_unit(np.asarray(values, dtype=float), scale)
    low, high = _bounds_in_shown_unit(low, high, scale)
    bad = ~np.isfinite(arr)
    if low is not None:
        bad |= ~(arr > low) if low_open else ~(arr >= low)
    if high is not None:
        bad |= ~(arr < high) if high_open else ~(arr <= high)
    if bad.any():
        number(name, arr.ravel()[np.argmax(bad.ravel())], low, high, low_open=low_open, high_open=high_open,
               unit=unit)


def time_step(dt: float, t_max_s: float) -> float:
    """An integration step ``dt`` (s) in its range (aircraft.defaults) with a bounded number of steps to the end
    of time ``t_max_s`` (s): every fixed-step integrator's (the fly-out's, the deck run's) rule."""
    number("dt_s", dt, DT_MIN_S, DT_MAX_S, unit="s")
    if t_max_s / dt > MAX_STEPS:
        raise InputError(f"`dt_s` {dt:g} s over `t_max_s` {t_max_s:g} s is {t_max_s / dt:.3g} steps: at most "
                         f"{MAX_STEPS:,} are allowed; take a larger step or an earlier end of time")
    return dt
