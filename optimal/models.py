"""The aircraft's own models as CasADi expressions: the same lift/drag, pitching-moment and thrust laws the
simulator evaluates with numpy (``aircraft.aero``, ``aircraft.propulsion``), written once more in CasADi
symbols so that IPOPT gets exact derivatives.

One function per model class, chosen by the model's class (``CASADI_FORMS``); a model with no CasADi form
is an input error naming it. Tables are interpolated linearly and held at their ends, as the numpy models
do, with one difference: their corners are rounded over ``ROUNDING`` (1 %) of the smallest row spacing, so that
the NLP is twice differentiable (``piecewise_linear``). The open-loop check flies the optimum on the
simulator's exact tables.
"""

from collections.abc import Callable

import casadi as ca
import numpy as np

from aircraft import (
    AnalyticAero,
    ConstantThrust,
    InputError,
    LinearPitch,
    TabulatedAero,
    TabulatedPitch,
    TabulatedThrust,
)
from aircraft.constants import DEG, fps_to_kt

ROUNDING = 0.01
"""Corners of linear tables are rounded over this fraction of the smallest row spacing."""


def _analytic_aero(m: AnalyticAero) -> Callable:
    slope = float(m.cl_alpha_per_deg) / DEG
    cl0 = -float(m.cl_alpha_per_deg) * float(m.alpha_zero_lift_deg)

    def coefficients(alpha):
        cl = slope * alpha + cl0
        return cl, float(m.k_induced) * cl * cl + float(m.cd0)

    return coefficients


def smooth_ramp(z, width):
    """max(z, 0) with its corner rounded: (z + sqrt(z^2 + width^2)) / 2, within width / 2 of it."""
    return 0.5 * (z + ca.sqrt(z * z + width * width))


def piecewise_linear(x, knots, values, rounding: float = ROUNDING):
    """Linear interpolation of ``values`` (numbers or CasADi expressions) at ``knots``, held beyond the ends
    (as the numpy tables), written as a sum of ramps whose corners are rounded over ``rounding`` times the
    smallest knot spacing: twice differentiable, so IPOPT's Newton steps do not chatter on a corner (the
    optimal fly-out rides alpha = 15 deg, a row of the F-15's table)."""
    knots = np.asarray(knots, dtype=float)
    width = rounding * float(np.min(np.diff(knots)))
    slopes = [(values[i + 1] - values[i]) / (knots[i + 1] - knots[i]) for i in range(knots.size - 1)]
    slopes = [0.0, *slopes, 0.0]
    out = values[0]
    for i, k in enumerate(knots):
        out = out + (slopes[i + 1] - slopes[i]) * smooth_ramp(x - k, width)
    return out


def _table_aero(m: TabulatedAero) -> Callable:
    if m.interpolation != "linear":
        raise InputError("the optimal-control solver takes linear C_L/C_D tables only (the file asks for cubic)")
    alpha = np.asarray(m.alpha_rad, dtype=float)
    cl, cd = np.asarray(m.cl_table, dtype=float), np.asarray(m.cd_table, dtype=float)
    return lambda a: (piecewise_linear(a, alpha, cl), piecewise_linear(a, alpha, cd))


def _linear_pitch(m: LinearPitch) -> Callable:
    def cm(alpha, delta, qhat):
        return m.cm0 + m.cm_alpha_per_rad * alpha + m.cm_q_per_rad * qhat + m.cm_delta_per_rad * delta

    return cm


def _table_pitch(m: TabulatedPitch) -> Callable:
    alpha = np.asarray(m.alpha_rad, dtype=float)
    delta = np.asarray(m.delta_rad, dtype=float)
    grid = np.asarray(m.cm_grid, dtype=float)

    def cm(a, d, qhat):
        columns = [piecewise_linear(a, alpha, grid[:, j]) for j in range(delta.size)]  # C_m(alpha, delta_j)
        return piecewise_linear(d, delta, columns) + m.cm_q_per_rad * qhat

    return cm


def _constant_thrust(p: ConstantThrust) -> Callable:
    return lambda nominal_lb, v_fps: nominal_lb


def _table_thrust(p: TabulatedThrust) -> Callable:
    kt = np.asarray(p.table.airspeed_kt, dtype=float)
    ratio = np.asarray(p.table.thrust_ratio, dtype=float)
    return lambda nominal_lb, v_fps: nominal_lb * piecewise_linear(fps_to_kt(v_fps), kt, ratio)


CASADI_FORMS: dict[type, Callable] = {
    AnalyticAero: _analytic_aero, TabulatedAero: _table_aero,
    LinearPitch: _linear_pitch, TabulatedPitch: _table_pitch,
    ConstantThrust: _constant_thrust, TabulatedThrust: _table_thrust,
}
"""CasADi form of each model class: ``aero -> (alpha -> (C_L, C_D))``, ``pitch -> ((alpha, delta, qhat) -> C_m)``,
``propulsion -> ((nominal thrust lb, V ft/s) -> thrust lb)``."""


def casadi_form(model) -> Callable:
    """The CasADi form of ``model`` (an aerodynamic, pitching-moment or thrust model), by its class."""
    form = CASADI_FORMS.get(type(model))
    if form is None:
        raise InputError(f"the optimal-control solver has no CasADi form of {type(model).__name__}: "
                         f"allowed {', '.join(t.__name__ for t in CASADI_FORMS)}")
    return form(model)
