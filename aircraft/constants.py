"""Physical constants and unit conversions: each lives here and nowhere else.

Convention for the whole project: angles are radians inside the code and degrees only at
the edges (command line, aircraft files, CSV/JSON output), where names say ``_deg``.
"""

import math

G0_FT_S2 = 32.174
"""Standard gravity, ft/s^2 (SPEC section 3)."""

RHO_SL_SLUG_FT3 = 0.0023769
"""Standard sea-level air density, slug/ft^3 (SPEC section 3)."""

FT_S_PER_KT = 1.687810
"""Feet per second in one knot (SPEC section 3)."""

T_SL_K = 288.15
"""ISA sea-level temperature, K."""

LAPSE_K_PER_FT = 0.0065 * 0.3048
"""ISA troposphere lapse rate, K/ft (6.5 K/km)."""

TROPOPAUSE_FT = 11000.0 / 0.3048
"""ISA tropopause, ft (11 km)."""

PRESSURE_EXPONENT = 5.25588
"""g0 / (R L) for the ISA troposphere (dimensionless)."""

DEG = math.pi / 180.0
"""Radians in one degree (multiply degrees by DEG to get radians)."""


def deg_out(angle_rad) -> float:
    """Degrees for output, rounded to 1e-10 deg so that 15 deg in comes back as 15."""
    return round(float(angle_rad) / DEG, 10)


def kt_to_fps(v_kt):
    """Knots to ft/s."""
    return v_kt * FT_S_PER_KT


def fps_to_kt(v_fps):
    """ft/s to knots."""
    return v_fps / FT_S_PER_KT
