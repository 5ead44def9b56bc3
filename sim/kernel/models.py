"""The compiled counterparts of the aerodynamic, pitch and thrust models, the laws and the controllers.

Each class describes itself to the kernel with ``kernel_model(...)``: a named tuple of its parameters, one
tuple class per model class (``aircraft.aero``, ``aircraft.propulsion``, ``qdomain.laws``, ``sim.control``).
Here each tuple class has its implementation: a small class of plain functions, registered in the table
of its role (``AERO``, ``PITCH``, ``THRUST``, ``LAWS``, ``CONTROLLERS``). The generic operations below
(``aero_coefficients``, ``flown_alpha``, ``pitch_rates``, ...) are numba overloads that pick the
implementation by the tuple's class when the kernel is compiled: the compiled counterpart of "chosen by
class", with no branch left in the compiled loop. A new law (or model) is one more tuple class beside its
class, one implementation class here and one line in its table.

Every formula is the numpy one's, written per run with the same operations in the same order, so that the
two engines agree to the last bits but those of sin, cos and atan2 (``fastmath``).
"""

import inspect
import math

import numpy as np
from numba import njit
from numba.extending import overload

from aircraft.aero import (
    AnalyticAeroModel,
    CubicTableAeroModel,
    LinearPitchModel,
    LinearTableAeroModel,
    TabulatedPitchModel,
)
from aircraft.constants import DEG, FT_S_PER_KT
from aircraft.propulsion import ConstantThrustModel, ThrustTableModel
from qdomain.effector import ScheduledModel, StickFixedModel
from qdomain.laws import ConstantPitchModel, OptimumAlphaModel

from ..control import (
    EffectorHistoryModel,
    HeldEffectorModel,
    IdealModel,
    PitchControllerModel,
    ReferenceFollowingModel,
    UnreadLawModel,
)
from .fastmath import sincos

JIT = {"cache": True, "error_model": "numpy", "nogil": True}
"""Options of every compiled function of the kernel: cached on disk, division by zero gives inf or NaN as in
numpy (no Python exception, so that loops vectorise), no interpreter lock."""

INLINE = {**JIT, "inline": "always"}
"""The same, inlined where called (numba's own inlining: a call left in a loop keeps it from vectorising)."""


def _dispatch(stub, table):
    """Make ``stub`` a compiled operation whose implementation is ``table[class of its first argument]``."""
    name = stub.__name__

    def _choose(model, *args):
        impl = table.get(getattr(model, "instance_class", None))
        if impl is None:
            raise TypeError(f"no compiled {name} for {model}")
        return getattr(impl, name)

    _choose.__signature__ = inspect.signature(stub)  # numba matches the typing and implementing signatures
    overload(stub, jit_options={"error_model": "numpy"}, inline="always")(_choose)
    return stub


# ---- tables ------------------------------------------------------------------------------------------------

@njit(**JIT)
def _clip(x, lo, hi):
    """np.clip of a scalar (NaN stays NaN)."""
    return lo if x < lo else (hi if x > hi else x)


@njit(**JIT)
def _segment(xp, x):
    """The j with xp[j] <= x < xp[j + 1] (j = 0 below, len - 1 at and above the end; NaN: 0)."""
    lo, hi = 0, xp.size - 1
    if not x >= xp[0]:
        return 0
    if x >= xp[hi]:
        return hi
    while hi - lo > 1:
        mid = (lo + hi) >> 1
        if xp[mid] <= x:
            lo = mid
        else:
            hi = mid
    return lo


@njit(**JIT)
def _interp(x, xp, fp, slopes):
    """np.interp(x, xp, fp) with its segment slopes given (numpy's own formula; ends held)."""
    if x != x:
        return x
    last = xp.size - 1
    if x <= xp[0]:
        return fp[0]
    if x >= xp[last]:
        return fp[last]
    j = _segment(xp, x)
    if xp[j] == x:
        return fp[j]
    return slopes[j] * (x - xp[j]) + fp[j]


@njit(**JIT)
def _slope_at(x, xp, slopes):
    """The slope of the segment x is in: 0 before the first point, from the last on, and for NaN (the derivative of
    np.interp's held ends)."""
    if not (x >= xp[0]) or x >= xp[-1]:
        return 0.0
    return slopes[_segment(xp, x)]


@njit(**JIT)
def _schedule_at(x, xp, fp, slopes):
    """sim.control._schedule at x: (np.interp(x, xp, fp), the slope of x's segment)."""
    return _interp(x, xp, fp, slopes), _slope_at(x, xp, slopes)


@njit(**JIT)
def _ppoly(coef, breaks, x, nu):
    """scipy PPoly (cubic) at x inside [breaks[0], breaks[-1]], derivative ``nu``, as scipy sums it."""
    i = min(_segment(breaks, x), breaks.size - 2)
    s = x - breaks[i]
    k = coef.shape[0] - 1
    res, z = 0.0, 1.0
    for kp in range(k + 1):
        if kp < nu:
            continue
        pre = 1.0
        for m in range(kp, kp - nu, -1):
            pre *= m
        res = res + coef[k - kp, i] * z * pre
        if kp < k:
            z *= s
    return res


# ---- aerodynamics ------------------------------------------------------------------------------------------

def aero_coefficients(model, alpha):
    """(C_L, C_D) at alpha (rad)."""


def aero_slopes(model, alpha):
    """(dC_L/d alpha, dC_D/d alpha), per rad."""


def aero_curvatures(model, alpha):
    """Second derivatives of C_L and C_D, per rad^2."""


class _Analytic:
    def aero_coefficients(model, alpha):
        cl = model.cl_alpha_per_rad * alpha - model.cl_offset
        return cl, model.k_induced * (cl * cl) + model.cd0

    def aero_slopes(model, alpha):
        cl = model.cl_alpha_per_rad * alpha - model.cl_offset
        return model.cl_alpha_per_rad, 2.0 * model.k_induced * cl * model.cl_alpha_per_deg / DEG

    def aero_curvatures(model, alpha):
        return 0.0, 2.0 * model.k_induced * (model.cl_alpha_per_rad * model.cl_alpha_per_rad)


class _LinearTable:
    def aero_coefficients(model, alpha):
        a = _clip(alpha, model.alpha_rad[0], model.alpha_rad[-1])
        return _interp(a, model.alpha_rad, model.cl, model.cl_slope), _interp(a, model.alpha_rad, model.cd,
                                                                             model.cd_slope)

    def aero_slopes(model, alpha):
        a = _clip(alpha, model.alpha_rad[0], model.alpha_rad[-1])
        j = min(_segment(model.alpha_rad, a), model.cl_slope.size - 1)
        return model.cl_slope[j], model.cd_slope[j]

    def aero_curvatures(model, alpha):
        return 0.0, 0.0


class _CubicTable:
    def aero_coefficients(model, alpha):
        a = _clip(alpha, model.alpha_rad[0], model.alpha_rad[-1])
        return _ppoly(model.cl_coef, model.alpha_rad, a, 0), _ppoly(model.cd_coef, model.alpha_rad, a, 0)

    def aero_slopes(model, alpha):
        a = _clip(alpha, model.alpha_rad[0], model.alpha_rad[-1])
        return _ppoly(model.cl_coef, model.alpha_rad, a, 1), _ppoly(model.cd_coef, model.alpha_rad, a, 1)

    def aero_curvatures(model, alpha):
        a = _clip(alpha, model.alpha_rad[0], model.alpha_rad[-1])
        return _ppoly(model.cl_coef, model.alpha_rad, a, 2), _ppoly(model.cd_coef, model.alpha_rad, a, 2)


AERO = {AnalyticAeroModel: _Analytic, LinearTableAeroModel: _LinearTable, CubicTableAeroModel: _CubicTable}
for _op in (aero_coefficients, aero_slopes, aero_curvatures):
    _dispatch(_op, AERO)


# ---- pitching moment ---------------------------------------------------------------------------------------

def pitch_cm(model, alpha, delta, qhat):
    """C_m at alpha, delta (rad) and qhat = q c / 2V."""


def pitch_cm_delta(model, alpha, delta):
    """dC_m/d delta, per rad."""


class _LinearPitch:
    def pitch_cm(model, alpha, delta, qhat):
        return (model.cm_alpha_per_rad * alpha + model.cm0) + (model.cm_q_per_rad * qhat
                                                               + model.cm_delta_per_rad * delta)

    def pitch_cm_delta(model, alpha, delta):
        return model.cm_delta_per_rad


@njit(**JIT)
def _bilinear(model, alpha, delta):
    """The C_m grid at (alpha, delta), held at its edges (as scipy's RegularGridInterpolator, linear)."""
    ax, dx, g = model.alpha_rad, model.delta_rad, model.cm_grid
    a = _clip(alpha, ax[0], ax[-1])
    d = _clip(delta, dx[0], dx[-1])
    i = min(_segment(ax, a), ax.size - 2)
    j = min(_segment(dx, d), dx.size - 2)
    ta = (a - ax[i]) / (ax[i + 1] - ax[i])
    td = (d - dx[j]) / (dx[j + 1] - dx[j])
    return ((g[i, j] * (1.0 - ta) * (1.0 - td) + g[i, j + 1] * (1.0 - ta) * td)
            + (g[i + 1, j] * ta * (1.0 - td) + g[i + 1, j + 1] * ta * td))


class _TabulatedPitch:
    def pitch_cm(model, alpha, delta, qhat):
        return _bilinear(model, alpha, delta) + model.cm_q_per_rad * qhat

    def pitch_cm_delta(model, alpha, delta):
        step = model.step_rad
        d = _clip(delta, model.delta_rad[0] + step, model.delta_rad[-1] - step)
        return (_bilinear(model, alpha, d + step) - _bilinear(model, alpha, d - step)) / (2 * step)


PITCH = {LinearPitchModel: _LinearPitch, TabulatedPitchModel: _TabulatedPitch}
for _op in (pitch_cm, pitch_cm_delta):
    _dispatch(_op, PITCH)


# ---- thrust ------------------------------------------------------------------------------------------------

def thrust_lb(model, nominal_lb, v_fps):
    """Thrust at true airspeed v, lb."""


class _ConstantThrust:
    def thrust_lb(model, nominal_lb, v_fps):
        return nominal_lb


class _ThrustTable:
    def thrust_lb(model, nominal_lb, v_fps):
        ratio = model.thrust_ratio
        x = model.airspeed_kt
        kt = v_fps / FT_S_PER_KT
        j = min(_segment(x, kt), x.size - 2)
        slope = (ratio[j + 1] - ratio[j]) / (x[j + 1] - x[j])
        if kt != kt:
            r = kt
        elif kt <= x[0]:
            r = ratio[0]
        elif kt >= x[-1]:
            r = ratio[-1]
        elif x[j] == kt:
            r = ratio[j]
        else:
            r = slope * (kt - x[j]) + ratio[j]
        return nominal_lb * r


THRUST = {ConstantThrustModel: _ConstantThrust, ThrustTableModel: _ThrustTable}
_dispatch(thrust_lb, THRUST)


# ---- laws --------------------------------------------------------------------------------------------------

def flown_alpha(law, aero, tau, alpha_e, q, theta, q_trim):
    """The alpha the law commands at (Q, theta), rad (``Law.flown_alpha``)."""


def attitude_command(law, law_alpha, theta, theta_dot):
    """(psi_cmd, psi_dot_cmd) for a pitch controller, given the law's alpha there (``Law.attitude_command``)."""


class _ConstantPitch:
    per_run = False  # closed form: the kernel fuses it into its vectorised loop

    def flown_alpha(law, aero, tau, alpha_e, q, theta, q_trim):
        return law.psi_rad - theta

    def attitude_command(law, law_alpha, theta, theta_dot):
        return law.psi_rad, 0.0


class _OptimumAlpha:
    per_run = True  # an iterative solve: the kernel solves it run by run (early exit), between vector loops

    def flown_alpha(law, aero, tau, alpha_e, q, theta, q_trim):
        if q >= q_trim:  # the trim point's pitch attitude held (OptimumAlpha.flown_alpha)
            return min(max(law.alpha_trim_rad - theta, law.alpha_min_rad), law.alpha_max_rad)
        alpha = optimum_alpha_1(law, aero, tau, alpha_e, q, theta)
        return law.alpha_max_rad if alpha != alpha else alpha

    def attitude_command(law, law_alpha, theta, theta_dot):
        return law_alpha + theta, theta_dot


def flown_alpha_rows(law, aero, alpha_e, w, n, lanes, tau_row, q_row, theta_row, q_trim_row, out_row, scratch):
    """``flown_alpha`` for lanes [0, n) of a kernel work array (``optimum_alpha_rows`` says how)."""


def _flown_alpha_each(law, aero, alpha_e, w, n, lanes, tau_row, q_row, theta_row, q_trim_row, out_row, scratch):
    """flown_alpha_rows run by run."""
    for i in range(n):
        w[out_row * lanes + i] = flown_alpha(law, aero, w[tau_row * lanes + i], alpha_e, w[q_row * lanes + i],
                                             w[theta_row * lanes + i], w[q_trim_row * lanes + i])


def effector_rad(law, q):
    """The effector position the law sets at Q, rad (``effector_rad`` of the laws that set the effector)."""


def effector_slope(law, q):
    """d delta / dQ of the law's effector position at Q, rad per unit Q (``effector_slope``)."""


class _EffectorLaw:
    """The laws that set the effector (qdomain.effector): the aircraft's pitching moment decides alpha, flown
    by the held effector (``_HeldEffector``); they command no alpha."""

    per_run = False  # closed form: fused into the vectorised loop

    def flown_alpha(law, aero, tau, alpha_e, q, theta, q_trim):
        return np.nan  # not read: the held effector's alpha is psi - theta


class _StickFixed(_EffectorLaw):
    def effector_rad(law, q):
        return law.delta_rad

    def effector_slope(law, q):
        return 0.0


class _Scheduled(_EffectorLaw):
    def effector_rad(law, q):
        return _interp(q, law.q_points, law.delta_points_rad, law.slopes)  # np.interp, ends held

    def effector_slope(law, q):
        """The slope of the segment Q is in (Scheduled.effector_slope: 0 outside the table and from its last
        point on, and for NaN)."""
        return _slope_at(q, law.q_points, law.slopes)


class _UnreadLaw(_EffectorLaw):
    """sim.control.UnreadLawModel: the law of a controller that flies a schedule of its own (no alpha command,
    no effector setting read)."""


_ConstantPitch.flown_alpha_rows = _flown_alpha_each  # _OptimumAlpha's: optimum_alpha_rows, below

LAWS = {ConstantPitchModel: _ConstantPitch, OptimumAlphaModel: _OptimumAlpha, StickFixedModel: _StickFixed,
        ScheduledModel: _Scheduled, UnreadLawModel: _UnreadLaw}
for _op in (flown_alpha, attitude_command, flown_alpha_rows, effector_rad, effector_slope):
    _dispatch(_op, LAWS)


# ---- controllers -------------------------------------------------------------------------------------------

def alpha_of(ctl, law_alpha, psi, theta, alpha_e):
    """(alpha, alpha + alpha_e + theta) of a state (``Controller.alpha``)."""


def attitude(ctl, alpha, theta, psi):
    """The pitch attitude of the state (``Controller.attitude``)."""


def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
    """(psi', q', delta', delta_cmd, saturated) (``Controller.pitch_rates``; delta_cmd NaN when exact), given
    also x and dx/dt = vx (the replay controllers' clock) and Q and dQ/dt (the held effector's); LLVM drops what a
    controller does not read."""


class _Ideal:
    def alpha_of(ctl, law_alpha, psi, theta, alpha_e):
        return law_alpha, law_alpha + (alpha_e + theta)

    def attitude(ctl, alpha, theta, psi):
        return alpha + theta

    def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
        return 0.0, 0.0, 0.0, np.nan, False


class _PitchController:
    def alpha_of(ctl, law_alpha, psi, theta, alpha_e):
        return psi - theta, psi + alpha_e

    def attitude(ctl, alpha, theta, psi):
        return psi

    def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
        psi_cmd, psi_dot_cmd = attitude_command(law, law_alpha, theta, theta_dot)
        psi_err = psi_cmd - psi
        moment_scale = qbar_s * ctl.chord
        cm_now = pitch_cm(ctl.moment, alpha, delta, q * ctl.half_chord * inv_v)
        psi_ddot_wanted = ctl.omega_sq * psi_err + ctl.damping * (psi_dot_cmd - q)
        raw = delta + (ctl.iyy * psi_ddot_wanted / moment_scale - cm_now) / pitch_cm_delta(ctl.moment, alpha, delta)
        delta_cmd = _clip(raw, ctl.delta_min, ctl.delta_max)
        wanted_rate = (delta_cmd - delta) * ctl.inv_tau
        delta_rate = _clip(wanted_rate, -ctl.rate_max, ctl.rate_max)
        saturated = (raw != delta_cmd) | (delta_rate != wanted_rate)
        return q, cm_now * moment_scale * ctl.inv_iyy, delta_rate, delta_cmd, saturated


class _HeldEffector(_PitchController):
    """sim.control.HeldEffector: the effector where the law puts it at Q, the aircraft's own moment (eq 2.4).
    Its alpha and attitude are the pitch controller's (alpha = psi - theta)."""

    def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
        held = effector_rad(law, q_nd)
        cm = pitch_cm(ctl.moment, alpha, held, q * ctl.half_chord * inv_v)
        return q, cm * (qbar_s * ctl.chord) * ctl.inv_iyy, effector_slope(law, q_nd) * q_dot, held, False


class _EffectorHistory(_PitchController):
    """sim.control.EffectorHistory: the effector a servo on a schedule against x, the schedule's rate fed forward;
    no feedback of the flight."""

    def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
        delta_cmd, slope = _schedule_at(x, ctl.x_points, ctl.delta_points, ctl.delta_slopes)
        wanted_rate = slope * vx + (delta_cmd - delta) * ctl.inv_tau
        delta_rate = _clip(wanted_rate, -ctl.rate_max, ctl.rate_max)
        moment_scale = qbar_s * ctl.chord
        cm_now = pitch_cm(ctl.moment, alpha, delta, q * ctl.half_chord * inv_v)
        return q, cm_now * moment_scale * ctl.inv_iyy, delta_rate, delta_cmd, delta_rate != wanted_rate


class _ReferenceFollowing(_PitchController):
    """sim.control.ReferenceFollowing: the reference's effector fed forward, the dynamic inversion closed on its
    attitude and rate, all scheduled against x."""

    def pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta, theta_dot, qbar_s, inv_v, q_nd, q_dot):
        psi_ref, _ = _schedule_at(x, ctl.x_points, ctl.psi_points, ctl.psi_slopes)
        q_ref, dq_dx = _schedule_at(x, ctl.x_points, ctl.q_points, ctl.q_slopes)
        delta_ref, ddelta_dx = _schedule_at(x, ctl.x_points, ctl.delta_points, ctl.delta_slopes)
        moment_scale = qbar_s * ctl.chord
        qhat = q * ctl.half_chord * inv_v
        psi_ddot_wanted = dq_dx * vx + ctl.omega_sq * (psi_ref - psi) + ctl.damping * (q_ref - q)
        raw = delta_ref + ((ctl.iyy * psi_ddot_wanted / moment_scale - pitch_cm(ctl.moment, alpha, delta_ref, qhat))
                           / pitch_cm_delta(ctl.moment, alpha, delta_ref))
        delta_cmd = _clip(raw, ctl.delta_min, ctl.delta_max)
        wanted_rate = ddelta_dx * vx + (delta_cmd - delta) * ctl.inv_tau
        delta_rate = _clip(wanted_rate, -ctl.rate_max, ctl.rate_max)
        saturated = (raw != delta_cmd) | (delta_rate != wanted_rate)
        q_dot_pitch = pitch_cm(ctl.moment, alpha, delta, qhat) * moment_scale * ctl.inv_iyy
        return q, q_dot_pitch, delta_rate, delta_cmd, saturated


CONTROLLERS = {IdealModel: _Ideal, PitchControllerModel: _PitchController, HeldEffectorModel: _HeldEffector,
               EffectorHistoryModel: _EffectorHistory, ReferenceFollowingModel: _ReferenceFollowing}
for _op in (alpha_of, attitude, pitch_rates):
    _dispatch(_op, CONTROLLERS)


# ---- the optimum-alpha law, one run at a time (qdomain.optimum, restated per run) ---------------------------
# The same algorithm as qdomain.optimum.optimum_alpha, element by element: the same grid (evaluated once,
# by numpy, in OptimumAlpha.kernel_model), the same safeguarded Newton and golden-section steps and
# tolerances; each run stops iterating at its own convergence, as each element of the numpy solve does
# (qdomain.optimum._safeguarded_newton), so a run's alpha is the numpy one's but for sin, cos and atan2's
# last bits. What the kernel's agreement tests hold it to: tests/test_kernel.py.

_NEWTON_ITERATIONS = 60
_LEVEL_XTOL_RAD = 1e-14
_ROOT_XTOL_RAD = 1e-12  # qdomain.optimum.ROOT_XTOL_RAD
_ONE_SIDE_RAD = 1e-9  # qdomain.optimum.ONE_SIDE_RAD
_GOLDEN_ITERATIONS = 60
_GOLDEN_R = 0.5 * (math.sqrt(5.0) - 1.0)
_NORMAL, _ALONG, _RATIO_SLOPE, _RATIO = 0, 1, 2, 3


@njit(**JIT)
def _path(aero, tau, alpha_e, q, a, ct, st):
    """N, F (eqs 2.22-2.23) and sin, cos of a + alpha_e."""
    sn, cs = sincos(a + alpha_e)
    cl, cd = aero_coefficients(aero, a)
    return tau * sn + cl * q - ct, tau * cs - cd * q - st, sn, cs


@njit(**JIT)
def _eval(kind, aero, tau, alpha_e, q, a, ct, st):
    """(value, slope) of N, F or h = N'F - NF' (the sign of d(N/F)/d alpha) at a; or (N/F masked, 0)."""
    n, f, sn, cs = _path(aero, tau, alpha_e, q, a, ct, st)
    if kind == _NORMAL:
        return n, tau * cs + aero_slopes(aero, a)[0] * q
    if kind == _ALONG:
        return f, -tau * sn - aero_slopes(aero, a)[1] * q
    if kind == _RATIO:
        return (n / f if f > 0.0 else -np.inf), 0.0
    cls, cds = aero_slopes(aero, a)
    clc, cdc = aero_curvatures(aero, a)
    dn = tau * cs + cls * q
    df = -tau * sn - cds * q
    d2n = -tau * sn + clc * q
    d2f = -tau * cs - cdc * q
    return dn * f - n * df, d2n * f - n * d2f


@njit(**JIT)
def _sign(x):
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else (0.0 if x == 0.0 else x))


@njit(**JIT)
def _newton(kind, aero, tau, alpha_e, q, ct, st, lo, hi, x, lo_sign, xtol):
    """qdomain.optimum._safeguarded_newton for one run."""
    for _ in range(_NEWTON_ITERATIONS):
        value, slope = _eval(kind, aero, tau, alpha_e, q, x, ct, st)
        if _sign(value) == lo_sign:
            lo = x
        else:
            hi = x
        new = x - value / slope
        if not (math.isfinite(new) and new > lo and new < hi):
            new = 0.5 * (lo + hi)
        if value == 0.0:
            new = x
        done = abs(new - x) <= xtol
        x = new
        if done:
            break
    return x


@njit(**JIT)
def _golden_max(kind, aero, tau, alpha_e, q, ct, st, lo, hi):
    """qdomain.optimum._golden_max of F (kind _ALONG) or N/F (kind _RATIO) for one run."""
    r = _GOLDEN_R
    c, d = hi - r * (hi - lo), lo + r * (hi - lo)
    fc = _eval(kind, aero, tau, alpha_e, q, c, ct, st)[0]
    fd = _eval(kind, aero, tau, alpha_e, q, d, ct, st)[0]
    for _ in range(_GOLDEN_ITERATIONS):
        if fc > fd:
            hi = d
            new_c, new_d = hi - r * (hi - lo), c
            f_new = _eval(kind, aero, tau, alpha_e, q, new_c, ct, st)[0]
            fc, fd = f_new, fc
        else:
            lo = c
            new_c, new_d = d, lo + r * (hi - lo)
            f_new = _eval(kind, aero, tau, alpha_e, q, new_d, ct, st)[0]
            fc, fd = fd, f_new
        c, d = new_c, new_d
    return 0.5 * (lo + hi)


@njit(**JIT)
def _inside_positive_f(aero, tau, alpha_e, q, ct, st, inner, end):
    """qdomain.optimum._inside_positive_f for one run."""
    if _eval(_ALONG, aero, tau, alpha_e, q, end, ct, st)[0] > 0.0:
        return end
    up = end > inner
    lo, hi = (inner, end) if up else (end, inner)
    return _newton(_ALONG, aero, tau, alpha_e, q, ct, st, lo, hi, 0.5 * (lo + hi), 1.0 if up else -1.0,
                   _ROOT_XTOL_RAD)


@njit(**JIT)
def _grid_ratio(law, tau, q, ct, st, j):
    """N/F at grid angle j (F > 0; else -inf), from the grid's values evaluated once."""
    n = tau * law.grid_sin[j] + law.grid_cl[j] * q - ct
    f = tau * law.grid_cos[j] - law.grid_cd[j] * q - st
    return n / f if f > 0.0 else -np.inf


@njit(**JIT)
def _refine_max(aero, tau, alpha_e, q, ct, st, lo, mid, hi, amin, amax, start):
    """qdomain.optimum._refine_max for one run."""
    has_left, has_right = mid > amin, mid < amax
    s_minus = _eval(_RATIO_SLOPE, aero, tau, alpha_e, q, mid - _ONE_SIDE_RAD if has_left else mid, ct, st)[0]
    s_plus = _eval(_RATIO_SLOPE, aero, tau, alpha_e, q, mid + _ONE_SIDE_RAD if has_right else mid, ct, st)[0]
    rising = has_right and s_plus > 0.0
    falling = (not rising) and has_left and s_minus < 0.0
    if not (rising or falling):
        return mid
    b_lo = mid if rising else lo
    b_hi = hi if rising else mid
    b_lo = _inside_positive_f(aero, tau, alpha_e, q, ct, st, mid, b_lo)
    b_hi = _inside_positive_f(aero, tau, alpha_e, q, ct, st, mid, b_hi)
    s_lo = s_plus if rising else _eval(_RATIO_SLOPE, aero, tau, alpha_e, q, b_lo + _ONE_SIDE_RAD, ct, st)[0]
    s_hi = _eval(_RATIO_SLOPE, aero, tau, alpha_e, q, b_hi - _ONE_SIDE_RAD, ct, st)[0] if rising else s_minus
    if rising and b_hi == amax and s_hi >= 0.0:  # still rising at alpha_max
        return b_hi
    if s_lo > 0.0 and s_hi < 0.0:
        guess = start if (math.isfinite(start) and start > b_lo and start < b_hi) else 0.5 * (b_lo + b_hi)
        return _newton(_RATIO_SLOPE, aero, tau, alpha_e, q, ct, st, b_lo, b_hi, guess, 1.0, _ROOT_XTOL_RAD)
    return _golden_max(_RATIO, aero, tau, alpha_e, q, ct, st, b_lo, b_hi)


@njit(**JIT)
def _parabola_vertex(x0, x1, x2, y0, y1, y2):
    f01 = (y1 - y0) / (x1 - x0)
    f012 = ((y2 - y1) / (x2 - x1) - f01) / (x2 - x0)
    return 0.5 * (x0 + x1) - f01 / (2.0 * f012)


@njit(**JIT)
def _best_ratio_alpha(law, aero, tau, alpha_e, q, ct, st):
    """qdomain.optimum._best_ratio_alpha for one run (NaN where F <= 0 at every alpha)."""
    best, best_ratio = 0, _grid_ratio(law, tau, q, ct, st, 0)
    for j in range(1, law.grid_rad.size):
        r = _grid_ratio(law, tau, q, ct, st, j)
        if r > best_ratio:
            best, best_ratio = j, r
    return _best_ratio_from(law, aero, tau, alpha_e, q, ct, st, best, best_ratio)


@njit(**JIT)
def _best_ratio_from(law, aero, tau, alpha_e, q, ct, st, best, best_ratio):
    """_best_ratio_alpha from the best grid sample on (index ``best``, N/F ``best_ratio``)."""
    grid = law.grid_rad
    m = grid.size
    amin, amax = law.alpha_min_rad, law.alpha_max_rad
    if not math.isfinite(best_ratio):  # no sample has F > 0: F > 0 may hold on a narrower interval
        a_f = _golden_max(_ALONG, aero, tau, alpha_e, q, ct, st, amin, amax)
        if not _eval(_ALONG, aero, tau, alpha_e, q, a_f, ct, st)[0] > 0.0:
            return np.nan
        lo = _inside_positive_f(aero, tau, alpha_e, q, ct, st, a_f, amin)
        hi = _inside_positive_f(aero, tau, alpha_e, q, ct, st, a_f, amax)
        return _golden_max(_RATIO, aero, tau, alpha_e, q, ct, st, lo, hi)
    mid = grid[best]
    if mid == amax:  # the usual answer: N/F still rising into alpha_max
        n = tau * law.max_sin + law.max_cl * q - ct
        f = tau * law.max_cos - law.max_cd * q - st
        dn = tau * law.max_cos + law.max_cl_slope * q
        df = -tau * law.max_sin - law.max_cd_slope * q
        if dn * f - n * df >= 0.0:
            return amax
    count = 0
    for j in range(m):
        if grid[j] <= mid:
            count += 1
    lo, hi = grid[max(best - 1, 0)], grid[min(count, m - 1)]
    c = min(max(best, 1), m - 2)
    start = _parabola_vertex(grid[c - 1], grid[c], grid[c + 1], _grid_ratio(law, tau, q, ct, st, c - 1),
                             _grid_ratio(law, tau, q, ct, st, c), _grid_ratio(law, tau, q, ct, st, c + 1))
    return _refine_max(aero, tau, alpha_e, q, ct, st, lo, mid, hi, amin, amax, start)


@njit(**JIT)
def optimum_alpha_1(law, aero, tau, alpha_e, q, theta):
    """qdomain.optimum.optimum_alpha for one run: the alpha (rad), NaN where F <= 0 at every alpha."""
    st, ct = sincos(theta)
    amin, amax = law.alpha_min_rad, law.alpha_max_rad
    n_hi = tau * law.max_sin + law.max_cl * q - ct
    if n_hi >= 0.0:  # level flight may be possible: N = 0 at some alpha <= alpha_max, if F > 0 there
        if _eval(_NORMAL, aero, tau, alpha_e, q, amin, ct, st)[0] >= 0.0:
            a = amin
        else:
            a = _newton(_NORMAL, aero, tau, alpha_e, q, ct, st, amin, amax, amax, -1.0, _LEVEL_XTOL_RAD)
        if _eval(_ALONG, aero, tau, alpha_e, q, a, ct, st)[0] > 0.0:
            return a
    return _best_ratio_alpha(law, aero, tau, alpha_e, q, ct, st)


# ---- the optimum-alpha law over a block of runs (vector loops) ----------------------------------------------
# optimum_alpha_1's algorithm for the lanes of a block, phase by phase, each phase a loop over the lanes that
# vectorises: the common paths (trimmed; level flight by the safeguarded Newton on N, each lane frozen when it
# has converged, the loop ending when none is left; N/F still rising into alpha_max at the best grid sample)
# in vector loops, the rare rest (refining a maximum inside the grid, no sample with F > 0) per run with the
# scalar functions above. Each lane does optimum_alpha_1's arithmetic in its order, so the results are its own.

_OA_ST, _OA_CT, _OA_X, _OA_LO, _OA_HI, _OA_MODE, _OA_BEST, _OA_BEST_RATIO = range(8)
OA_SCRATCH_ROWS = 8
"""Rows of the work array the block solve uses from its ``scratch`` row on."""
_TRIMMED, _NEWTON, _LEVEL_FOUND, _RATIO_SEARCH, _DONE = 0.0, 1.0, 2.0, 3.0, 4.0  # a lane's phase (row _OA_MODE)

_path_v = njit(**INLINE)(_path.py_func)
_sign_v = njit(**INLINE)(_sign.py_func)


@njit(**INLINE)
def _normal_v(aero, tau, alpha_e, q, a, ct, st):
    """_eval(_NORMAL, ...), inlined."""
    sn, cs = sincos(a + alpha_e)
    cl, _ = aero_coefficients(aero, a)
    return tau * sn + cl * q - ct, tau * cs + aero_slopes(aero, a)[0] * q


def optimum_alpha_rows(law, aero, alpha_e, w, n, lanes, tau_row, q_row, theta_row, q_trim_row, out_row, scratch):
    """``_OptimumAlpha.flown_alpha`` for lanes [0, n) of the work array w (row r of lane i is w[r * lanes + i]):
    reads the rows tau_row, q_row, theta_row, q_trim_row, writes out_row, uses OA_SCRATCH_ROWS rows from
    ``scratch`` on."""
    st_r, ct_r, x_r, lo_r = (scratch + _OA_ST) * lanes, (scratch + _OA_CT) * lanes, (scratch + _OA_X) * lanes, \
        (scratch + _OA_LO) * lanes
    hi_r, mode_r = (scratch + _OA_HI) * lanes, (scratch + _OA_MODE) * lanes
    best_r, ratio_r = (scratch + _OA_BEST) * lanes, (scratch + _OA_BEST_RATIO) * lanes
    tau_o, q_o, th_o, qt_o, out_o = tau_row * lanes, q_row * lanes, theta_row * lanes, q_trim_row * lanes, \
        out_row * lanes
    amin, amax = law.alpha_min_rad, law.alpha_max_rad
    sn_min, _ = sincos(amin + alpha_e)
    cl_min = aero_coefficients(aero, amin)[0]
    newton = 0
    for i in range(n):  # trimmed, or level flight possible (Newton from alpha_max, or alpha_min), or N/F
        tau, q, theta = w[tau_o + i], w[q_o + i], w[th_o + i]
        st, ct = sincos(theta)
        w[st_r + i], w[ct_r + i] = st, ct
        n_hi = tau * law.max_sin + law.max_cl * q - ct
        trimmed = q >= w[qt_o + i]
        level = n_hi >= 0.0
        at_min = (tau * sn_min + cl_min * q - ct) >= 0.0
        use_newton = (not trimmed) & level & (not at_min)
        mode = _TRIMMED if trimmed else (_NEWTON if use_newton else (_LEVEL_FOUND if level else _RATIO_SEARCH))
        w[mode_r + i] = mode
        w[x_r + i] = amax if use_newton else amin
        w[lo_r + i], w[hi_r + i] = amin, amax
        w[out_o + i] = min(max(law.alpha_trim_rad - theta, amin), amax)  # trimmed: the trim attitude held
        newton += 1 if use_newton else 0
    for _ in range(_NEWTON_ITERATIONS):  # _newton(_NORMAL, ..., amin, amax, amax, -1.0, _LEVEL_XTOL_RAD), lane by lane
        if newton == 0:
            break
        newton = 0
        for i in range(n):
            active = w[mode_r + i] == _NEWTON
            x, lo, hi = w[x_r + i], w[lo_r + i], w[hi_r + i]
            value, slope = _normal_v(aero, w[tau_o + i], alpha_e, w[q_o + i], x, w[ct_r + i], w[st_r + i])
            same = _sign_v(value) == -1.0
            lo = x if same else lo
            hi = hi if same else x
            new = x - value / slope
            new = new if (math.isfinite(new) & (new > lo) & (new < hi)) else 0.5 * (lo + hi)
            new = x if value == 0.0 else new
            done = abs(new - x) <= _LEVEL_XTOL_RAD
            w[x_r + i] = new if active else x
            w[lo_r + i] = lo if active else w[lo_r + i]
            w[hi_r + i] = hi if active else w[hi_r + i]
            w[mode_r + i] = (_LEVEL_FOUND if done else _NEWTON) if active else w[mode_r + i]
            newton += 1 if (active & (not done)) else 0
    search = 0
    for i in range(n):  # the level alpha is the choice where F > 0 there
        mode = w[mode_r + i]
        found = (mode == _LEVEL_FOUND) | (mode == _NEWTON)  # converged, or out of iterations
        f = _path_v(aero, w[tau_o + i], alpha_e, w[q_o + i], w[x_r + i], w[ct_r + i], w[st_r + i])[1]
        ok = found & (f > 0.0)
        w[out_o + i] = w[x_r + i] if ok else w[out_o + i]
        mode = _DONE if ok else (_RATIO_SEARCH if found else mode)
        w[mode_r + i] = mode
        search += 1 if mode == _RATIO_SEARCH else 0
    if search == 0:
        return
    g_sin, g_cos, g_cl, g_cd = law.grid_sin[0], law.grid_cos[0], law.grid_cl[0], law.grid_cd[0]
    for i in range(n):  # the best N/F on the grid (the first of equal values)
        tau, q = w[tau_o + i], w[q_o + i]
        n_j = tau * g_sin + g_cl * q - w[ct_r + i]
        f_j = tau * g_cos - g_cd * q - w[st_r + i]
        w[best_r + i] = 0.0
        w[ratio_r + i] = n_j / f_j if f_j > 0.0 else -np.inf
    last = law.grid_rad.size - 1
    while last > 0 and law.grid_rad[last - 1] == amax:  # best is at alpha_max if it is here or later (the grid
        last -= 1  # ends at alpha_max, kinks clipped to it may repeat it, and equal samples give equal N/F)
    for j in range(1, law.grid_rad.size):
        g_sin, g_cos, g_cl, g_cd = law.grid_sin[j], law.grid_cos[j], law.grid_cl[j], law.grid_cd[j]
        for i in range(n):  # _grid_ratio at sample j
            tau, q = w[tau_o + i], w[q_o + i]
            n_j = tau * g_sin + g_cl * q - w[ct_r + i]
            f_j = tau * g_cos - g_cd * q - w[st_r + i]
            r = n_j / f_j if f_j > 0.0 else -np.inf
            better = r > w[ratio_r + i]
            w[best_r + i] = float(j) if better else w[best_r + i]
            w[ratio_r + i] = r if better else w[ratio_r + i]
    rest = 0
    for i in range(n):  # N/F still rising into alpha_max at the best sample: alpha_max exactly
        tau, q, ct, st = w[tau_o + i], w[q_o + i], w[ct_r + i], w[st_r + i]
        n_max = tau * law.max_sin + law.max_cl * q - ct
        f_max = tau * law.max_cos - law.max_cd * q - st
        dn = tau * law.max_cos + law.max_cl_slope * q
        df = -tau * law.max_sin - law.max_cd_slope * q
        at_max = (w[best_r + i] >= float(last)) & math.isfinite(w[ratio_r + i])
        rising = at_max & (dn * f_max - n_max * df >= 0.0)
        searching = w[mode_r + i] == _RATIO_SEARCH
        w[out_o + i] = amax if (searching & rising) else w[out_o + i]
        w[mode_r + i] = _DONE if (searching & rising) else w[mode_r + i]
        rest += 1 if (searching & (not rising)) else 0
    if rest == 0:
        return
    for i in range(n):  # the rest, run by run
        if w[mode_r + i] == _RATIO_SEARCH:
            a = _best_ratio_from(law, aero, w[tau_o + i], alpha_e, w[q_o + i], w[ct_r + i], w[st_r + i],
                                 int(w[best_r + i]), w[ratio_r + i])
            w[out_o + i] = amax if a != a else a


_OptimumAlpha.flown_alpha_rows = optimum_alpha_rows
