"""The compiled batch RK4 fly-out: blocks of runs in a flat work array, the time loop outside, the four RK4
stages fused into one vectorised loop over the block per step, the monitor's plain samples in that loop and its
events in a scalar loop over the block.

Layout: a group of runs (a contiguous range, one thread's unit of work) is flown ``lanes`` runs at a time. The
work array ``w`` holds one row of ``lanes`` values per quantity, rows at constant offsets (row r of lane i is
``w[r * lanes + i]``): one array with fixed strides is what lets LLVM vectorise the loop (many separate arrays
make it give up; every row index in a loop must be a constant where it is compiled). A lane whose run ends
takes the next run of the group (its own step count, so runs need not start together), so the vector lanes
stay full until the group's runs run out; then the active lanes are packed to the front and the loop
shortens. Threads fly disjoint groups (``fly_groups``, no interpreter lock).

A law solved per run (``models.LAWS[...].per_run``, the optimum-alpha law) splits each stage into a vectorised
loop (kinematics), the law over the block (``models.flown_alpha_rows``: vector loops in which each run
iterates to its own convergence) and a vectorised loop (forces, controller, RK4 combination). A closed-form
law is fused.

The monitor restates ``sim.monitor.FlyoutMonitor.observe`` for one run of an engine with rates: ``watch``, in
the vectorised loop, applies its rules to a sample where nothing is located inside the step and nothing can
end (as selects) and marks the others, which ``observe`` takes in full, the same rules in the same order; the
completion margin (computed in the vectorised loop, with sin and cos of theta from the velocity) and the
Hermite cubic are compiled from sim.monitor's own functions; tests/test_kernel.py holds the two together
(outcomes identical, metrics to 1e-10, theta_min to 1e-13 rad)."""

import math

import numpy as np
from numba import njit
from numba.extending import overload

from aircraft.constants import G0_FT_S2
from aircraft.defaults import KERNEL_LANES

from ..monitor import _cubic as _monitor_cubic
from ..monitor import completion_margin_of
from ..results import Outcome
from .fastmath import atan2, sincos
from .models import (
    INLINE,
    JIT,
    LAWS,
    OA_SCRATCH_ROWS,
    _clip,
    alpha_of,
    flown_alpha,
    flown_alpha_rows,
    pitch_rates,
    thrust_lb,
)
from .models import aero_coefficients as _coefficients

_completion_margin = njit(**INLINE)(completion_margin_of)
_cubic = njit(**JIT)(_monitor_cubic)
_FLYAWAY, _SINK, _STALL, _TIMEOUT, _DIVERGED, _IMPACT = (int(o) for o in (
    Outcome.FLYAWAY, Outcome.SINK, Outcome.STALL, Outcome.TIMEOUT, Outcome.DIVERGED, Outcome.IMPACT))

# Rows of the work array. State (sim.dynamics order), per-run constants, the sample of stage 1 (what the
# monitor reads), and for the split stages the kinematics, the law's alpha and the RK4 partial sums.
X, H, VX, VY, PSI, QR, DELTA = range(7)
RHO_S, WEIGHT, MASS, THRUST, Q_TRIM, TRIM_ALONG = range(7, 13)
N_PLANT = TRIM_ALONG - RHO_S + 1  # the per-run constants' rows (sim.compiled.kernel_inputs, in this order)
P_THETA, P_THETA_DOT, P_ALPHA, P_Q, P_NZ, P_MARGIN, P_SAT, P_H, P_X, P_VY, P_DELTA = range(13, 24)
K_V2, K_V, K_INV_V, K_THETA, K_COS, K_SIN, K_QBAR_S, K_Q, K_THRUST, K_TAU, K_LAW = range(24, 35)
S0 = 35  # 7 rows: the stage's state
D1 = 42  # 7 rows: stage 1 rates
D23 = 49  # 7 rows: stage 2 rates, then stages 2 + 3
# Per-run monitor and metrics, the lane's step count and whether its sample needs the full rules (an event).
M_H_MAX, M_SANK, M_OK_SINCE, M_ENDED = range(56, 60)
M_PREV_THETA, M_PREV_THETA_DOT, M_PREV_H, M_PREV_VY, M_PREV_Q, M_PREV_X = range(60, 66)
M_MIN_THETA, M_MAX_SINK, M_DROP, M_MAX_ALPHA, M_MAX_NZ, M_T_TRIM, M_X_TRIM, M_T_END, M_SATURATION = range(66, 75)
STEP, EVENT = 75, 76
LAW_SCRATCH = 77  # OA_SCRATCH_ROWS rows: the law's block solve (models.optimum_alpha_rows)
N_ROWS = LAW_SCRATCH + OA_SCRATCH_ROWS
M_FIRST, N_MON = M_H_MAX, 19
METRICS = M_MIN_THETA  # the metric rows, in sim.results.Metrics field order after the outcome
N_METRICS = 9
LANES = KERNEL_LANES  # a compile-time constant: rows a known distance apart is what lets LLVM vectorise

# Settings (one float array): alpha_e, dt, steps, exit height, stall alpha, allowed sink, hold, stop when done.
C_ALPHA_E, C_DT, C_STEPS, C_EXIT_HEIGHT, C_STALL, C_MAX_SINK, C_HOLD, C_STOP = range(8)
N_SETTINGS = 8


@njit(**INLINE)
def kinematics(prop, vx, vy, rho_s, weight, thrust_nom):
    """sim.dynamics.rates up to the law: v^2, v, 1/v, theta, cos and sin of theta, qbar S, Q, T, T/W."""
    v2 = vx * vx + vy * vy
    v = math.sqrt(v2)
    inv_v = 1.0 / v
    theta = atan2(vy, vx)
    qbar_s = rho_s * v2
    thrust = thrust_lb(prop, thrust_nom, v)
    return v2, v, inv_v, theta, vx * inv_v, vy * inv_v, qbar_s, qbar_s / weight, thrust, thrust / weight


@njit(**INLINE)
def dynamics(ctl, law, aero, alpha_e, law_alpha, x, vx, vy, psi, q, delta, rho_s, weight, mass, v2, inv_v, theta,
             cos_t, sin_t, qbar_s, q_nd, thrust):
    """sim.dynamics.rates from the law's alpha on: (x', h', vx', vy', psi', q', delta') and the sample."""
    alpha, thrust_dir = alpha_of(ctl, law_alpha, psi, theta, alpha_e)
    cl, cd = _coefficients(aero, alpha)
    lift, drag = cl * qbar_s, cd * qbar_s
    s_td, c_td = sincos(thrust_dir)
    tx, ty = thrust * c_td, thrust * s_td
    inv_m = 1.0 / mass
    ax = (tx - drag * cos_t - lift * sin_t) * inv_m
    ay = (ty + lift * cos_t - drag * sin_t - weight) * inv_m
    theta_dot = (vx * ay - vy * ax) / v2
    q_dot = 2.0 * rho_s * (vx * ax + vy * ay) / weight  # dQ/dt from V dV/dt (sim.control.HeldEffector's)
    d_psi, d_q, d_delta, delta_cmd, saturated = pitch_rates(ctl, law, law_alpha, x, vx, psi, q, delta, alpha, theta,
                                                            theta_dot, qbar_s, inv_v, q_nd, q_dot)
    s_load = s_td * cos_t - c_td * sin_t  # sin(alpha + alpha_e): thrust_dir - theta is alpha + alpha_e
    load_factor = (lift + thrust * s_load) / weight
    along = (ax * cos_t + ay * sin_t) * (1.0 / G0_FT_S2)
    return vx, vy, ax, ay, d_psi, d_q, d_delta, theta_dot, alpha, load_factor, along, saturated


@njit(**JIT)
def fused_step(ctl, law, aero, prop, settings, w, n):
    """One RK4 step of lanes [0, n) of w: the sample at the current state into the P_ rows, the state advanced."""
    lanes = LANES  # the compile-time constant (see LANES)
    alpha_e, dt = settings[C_ALPHA_E], settings[C_DT]
    half, sixth = 0.5 * dt, dt / 6.0
    for i in range(n):
        rho_s, weight, mass = w[RHO_S * lanes + i], w[WEIGHT * lanes + i], w[MASS * lanes + i]
        thrust_nom, q_trim = w[THRUST * lanes + i], w[Q_TRIM * lanes + i]
        s0 = (w[X * lanes + i], w[H * lanes + i], w[VX * lanes + i], w[VY * lanes + i], w[PSI * lanes + i],
              w[QR * lanes + i], w[DELTA * lanes + i])
        # stage 1 (and the sample)
        v2, v, inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust, tau = kinematics(prop, s0[2], s0[3], rho_s, weight,
                                                                                 thrust_nom)
        la = flown_alpha(law, aero, tau, alpha_e, q_nd, theta, q_trim)
        r1 = dynamics(ctl, law, aero, alpha_e, la, s0[0], s0[2], s0[3], s0[4], s0[5], s0[6], rho_s, weight, mass, v2,
                      inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust)
        w[P_THETA * lanes + i], w[P_THETA_DOT * lanes + i], w[P_ALPHA * lanes + i] = theta, r1[7], r1[8]
        w[P_Q * lanes + i], w[P_NZ * lanes + i] = q_nd, r1[9]
        margin = _completion_margin(theta, sin_t, cos_t, r1[7], q_nd, q_trim, r1[10], r1[9], w[TRIM_ALONG * lanes + i])
        w[P_MARGIN * lanes + i] = margin
        w[P_SAT * lanes + i], w[P_H * lanes + i], w[P_X * lanes + i] = 1.0 if r1[11] else 0.0, s0[1], s0[0]
        w[P_VY * lanes + i], w[P_DELTA * lanes + i] = s0[3], s0[6]
        finite = math.isfinite(theta) & math.isfinite(s0[6]) & math.isfinite(s0[1])
        watch(w, i, w[STEP * lanes + i], theta, r1[7], r1[8], q_nd, r1[9], margin, r1[11], s0[1], s0[3], finite,
              settings)
        # stages 2, 3, 4
        a = (s0[0] + half * r1[0], s0[1] + half * r1[1], s0[2] + half * r1[2], s0[3] + half * r1[3],
             s0[4] + half * r1[4], s0[5] + half * r1[5], s0[6] + half * r1[6])
        v2, v, inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust, tau = kinematics(prop, a[2], a[3], rho_s, weight,
                                                                                 thrust_nom)
        la = flown_alpha(law, aero, tau, alpha_e, q_nd, theta, q_trim)
        r2 = dynamics(ctl, law, aero, alpha_e, la, a[0], a[2], a[3], a[4], a[5], a[6], rho_s, weight, mass, v2,
                      inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust)
        b = (s0[0] + half * r2[0], s0[1] + half * r2[1], s0[2] + half * r2[2], s0[3] + half * r2[3],
             s0[4] + half * r2[4], s0[5] + half * r2[5], s0[6] + half * r2[6])
        v2, v, inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust, tau = kinematics(prop, b[2], b[3], rho_s, weight,
                                                                                 thrust_nom)
        la = flown_alpha(law, aero, tau, alpha_e, q_nd, theta, q_trim)
        r3 = dynamics(ctl, law, aero, alpha_e, la, b[0], b[2], b[3], b[4], b[5], b[6], rho_s, weight, mass, v2,
                      inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust)
        c = (s0[0] + dt * r3[0], s0[1] + dt * r3[1], s0[2] + dt * r3[2], s0[3] + dt * r3[3],
             s0[4] + dt * r3[4], s0[5] + dt * r3[5], s0[6] + dt * r3[6])
        v2, v, inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust, tau = kinematics(prop, c[2], c[3], rho_s, weight,
                                                                                 thrust_nom)
        la = flown_alpha(law, aero, tau, alpha_e, q_nd, theta, q_trim)
        r4 = dynamics(ctl, law, aero, alpha_e, la, c[0], c[2], c[3], c[4], c[5], c[6], rho_s, weight, mass, v2,
                      inv_v, theta, cos_t, sin_t, qbar_s, q_nd, thrust)
        w[X * lanes + i] = s0[0] + sixth * (r1[0] + 2.0 * (r2[0] + r3[0]) + r4[0])
        w[H * lanes + i] = s0[1] + sixth * (r1[1] + 2.0 * (r2[1] + r3[1]) + r4[1])
        w[VX * lanes + i] = s0[2] + sixth * (r1[2] + 2.0 * (r2[2] + r3[2]) + r4[2])
        w[VY * lanes + i] = s0[3] + sixth * (r1[3] + 2.0 * (r2[3] + r3[3]) + r4[3])
        w[PSI * lanes + i] = s0[4] + sixth * (r1[4] + 2.0 * (r2[4] + r3[4]) + r4[4])
        w[QR * lanes + i] = s0[5] + sixth * (r1[5] + 2.0 * (r2[5] + r3[5]) + r4[5])
        w[DELTA * lanes + i] = s0[6] + sixth * (r1[6] + 2.0 * (r2[6] + r3[6]) + r4[6])


@njit(**JIT)
def split_step(ctl, law, aero, prop, settings, w, n):
    """fused_step for a law solved per run: per stage, kinematics (vector loop), the law over the block
    (``flown_alpha_rows``: vector loops, each run to its own convergence), the rest (vector loop). The same
    arithmetic as fused_step. The stages are written out (constant rows: what lets each loop vectorise)."""
    _split_stage(ctl, law, aero, prop, settings, w, n, 0, X)
    _split_stage(ctl, law, aero, prop, settings, w, n, 1, S0)
    _split_stage(ctl, law, aero, prop, settings, w, n, 2, S0)
    _split_stage(ctl, law, aero, prop, settings, w, n, 3, S0)


@njit(**INLINE)
def _advance(w, i, stage, j, rate, half, dt, sixth):
    """Stage ``stage``'s rate of state row j into the RK4 sums and the next stage's state."""
    lanes = LANES
    s = w[(X + j) * lanes + i]
    if stage == 0:
        w[(D1 + j) * lanes + i] = rate
        w[(S0 + j) * lanes + i] = s + half * rate
    elif stage == 1:
        w[(D23 + j) * lanes + i] = rate
        w[(S0 + j) * lanes + i] = s + half * rate
    elif stage == 2:
        w[(D23 + j) * lanes + i] = w[(D23 + j) * lanes + i] + rate
        w[(S0 + j) * lanes + i] = s + dt * rate
    else:
        w[(X + j) * lanes + i] = s + sixth * (w[(D1 + j) * lanes + i] + 2.0 * w[(D23 + j) * lanes + i] + rate)


@njit(**INLINE)
def _split_stage(ctl, law, aero, prop, settings, w, n, stage, src):
    """One RK4 stage of split_step from the state rows at ``src`` (both arguments constants where called)."""
    lanes = LANES  # the compile-time constant (see LANES)
    alpha_e, dt = settings[C_ALPHA_E], settings[C_DT]
    half, sixth = 0.5 * dt, dt / 6.0
    for i in range(n):
        k = kinematics(prop, w[(src + 2) * lanes + i], w[(src + 3) * lanes + i], w[RHO_S * lanes + i],
                       w[WEIGHT * lanes + i], w[THRUST * lanes + i])
        w[K_V2 * lanes + i], w[K_V * lanes + i], w[K_INV_V * lanes + i], w[K_THETA * lanes + i] = k[0], k[1], k[2], k[3]
        w[K_COS * lanes + i], w[K_SIN * lanes + i], w[K_QBAR_S * lanes + i] = k[4], k[5], k[6]
        w[K_Q * lanes + i], w[K_THRUST * lanes + i], w[K_TAU * lanes + i] = k[7], k[8], k[9]
    flown_alpha_rows(law, aero, alpha_e, w, n, lanes, K_TAU, K_Q, K_THETA, Q_TRIM, K_LAW, LAW_SCRATCH)
    for i in range(n):
        r = dynamics(ctl, law, aero, alpha_e, w[K_LAW * lanes + i], w[src * lanes + i], w[(src + 2) * lanes + i],
                     w[(src + 3) * lanes + i], w[(src + 4) * lanes + i], w[(src + 5) * lanes + i],
                     w[(src + 6) * lanes + i], w[RHO_S * lanes + i], w[WEIGHT * lanes + i], w[MASS * lanes + i],
                     w[K_V2 * lanes + i], w[K_INV_V * lanes + i], w[K_THETA * lanes + i], w[K_COS * lanes + i],
                     w[K_SIN * lanes + i], w[K_QBAR_S * lanes + i], w[K_Q * lanes + i], w[K_THRUST * lanes + i])
        if stage == 0:
            w[P_THETA * lanes + i], w[P_THETA_DOT * lanes + i] = w[K_THETA * lanes + i], r[7]
            w[P_ALPHA * lanes + i], w[P_Q * lanes + i] = r[8], w[K_Q * lanes + i]
            w[P_NZ * lanes + i] = r[9]
            theta, q_nd, h = w[K_THETA * lanes + i], w[K_Q * lanes + i], w[H * lanes + i]
            margin = _completion_margin(theta, w[K_SIN * lanes + i], w[K_COS * lanes + i], r[7], q_nd,
                                        w[Q_TRIM * lanes + i], r[10], r[9], w[TRIM_ALONG * lanes + i])
            w[P_MARGIN * lanes + i] = margin
            w[P_SAT * lanes + i] = 1.0 if r[11] else 0.0
            w[P_H * lanes + i], w[P_X * lanes + i] = h, w[X * lanes + i]
            w[P_VY * lanes + i], w[P_DELTA * lanes + i] = w[VY * lanes + i], w[DELTA * lanes + i]
            finite = math.isfinite(theta) & math.isfinite(w[DELTA * lanes + i]) & math.isfinite(h)
            watch(w, i, w[STEP * lanes + i], theta, r[7], r[8], q_nd, r[9], margin, r[11], h, w[VY * lanes + i],
                  finite, settings)
        _advance(w, i, stage, 0, r[0], half, dt, sixth)
        _advance(w, i, stage, 1, r[1], half, dt, sixth)
        _advance(w, i, stage, 2, r[2], half, dt, sixth)
        _advance(w, i, stage, 3, r[3], half, dt, sixth)
        _advance(w, i, stage, 4, r[4], half, dt, sixth)
        _advance(w, i, stage, 5, r[5], half, dt, sixth)
        _advance(w, i, stage, 6, r[6], half, dt, sixth)


def step(ctl, law, aero, prop, settings, w, n):
    """One RK4 step of lanes [0, n): ``split_step`` for a law solved per run, else ``fused_step``."""


@overload(step, jit_options={"error_model": "numpy"}, inline="always")
def _step(ctl, law, aero, prop, settings, w, n):
    chosen = split_step if LAWS[law.instance_class].per_run else fused_step

    def impl(ctl, law, aero, prop, settings, w, n):
        chosen(ctl, law, aero, prop, settings, w, n)
    return impl


@njit(**JIT)
def hermite_min(y0, d0, y1, d1, h):
    """sim.monitor.hermite_min for one run (restated: the numpy one selects with np.where)."""
    a, b, c, e = _cubic(y0, d0, y1, d1, h)
    best = min(y0, y1) if (y0 == y0 and y1 == y1) else np.nan
    disc = math.sqrt(max(c * c - 3.0 * e * b, 0.0))
    for k in range(3):
        if k == 0:
            root = (-c + disc) / (3.0 * e)
        elif k == 1:
            root = (-c - disc) / (3.0 * e)
        else:
            root = -b / (2.0 * c) if e == 0.0 else np.nan
        if math.isfinite(root) and root > 0.0 and root < 1.0:
            value = a + root * (b + root * (c + root * e))
            best = best if value != value else min(best, value)
    return best


@njit(**JIT)
def _fmax(a, b):
    return b if a != a else (a if b != b else max(a, b))


@njit(**JIT)
def _fmin(a, b):
    return b if a != a else (a if b != b else min(a, b))


@njit(**INLINE)
def observe(w, i, k, settings, outcome):
    """sim.monitor.FlyoutMonitor.observe for the run in lane i at step k (restated per run, rules in the same
    order); returns whether the run goes on (``keep``). ``outcome[i]`` is the lane's outcome code."""
    lanes = LANES
    dt = settings[C_DT]
    steps = int(settings[C_STEPS])
    t = k * dt
    dt_after = dt if k < steps else 0.0
    theta, h, x = w[P_THETA * lanes + i], w[P_H * lanes + i], w[P_X * lanes + i]
    q_nd, alpha, nz = w[P_Q * lanes + i], w[P_ALPHA * lanes + i], w[P_NZ * lanes + i]
    theta_dot, vy = w[P_THETA_DOT * lanes + i], w[P_VY * lanes + i]
    qt = w[Q_TRIM * lanes + i]
    finite = math.isfinite(theta) and math.isfinite(w[P_DELTA * lanes + i]) and math.isfinite(h)
    theta_low, h_low, h_high = theta, h, h
    if k > 0:
        p_theta, p_theta_dot = w[M_PREV_THETA * lanes + i], w[M_PREV_THETA_DOT * lanes + i]
        p_h, p_vy = w[M_PREV_H * lanes + i], w[M_PREV_VY * lanes + i]
        p_q, p_x = w[M_PREV_Q * lanes + i], w[M_PREV_X * lanes + i]
        if p_theta_dot < 0 and theta_dot >= 0:
            theta_low = hermite_min(p_theta, p_theta_dot, theta, theta_dot, dt)
        if p_vy < 0 and vy >= 0:
            h_low = hermite_min(p_h, p_vy, h, vy, dt)
        if p_vy > 0 and vy <= 0:
            h_high = -hermite_min(-p_h, -p_vy, -h, -vy, dt)
        if q_nd >= qt and p_q < qt and w[M_T_TRIM * lanes + i] != w[M_T_TRIM * lanes + i]:
            frac = _clip((qt - p_q) / (q_nd - p_q), 0.0, 1.0)
            w[M_T_TRIM * lanes + i] = t - dt + frac * dt
            w[M_X_TRIM * lanes + i] = p_x + frac * (x - p_x)
    elif q_nd >= qt:  # launched at or above the trim speed
        w[M_T_TRIM * lanes + i], w[M_X_TRIM * lanes + i] = 0.0, 0.0
    w[M_H_MAX * lanes + i] = _fmax(w[M_H_MAX * lanes + i], h_high)
    w[M_MAX_ALPHA * lanes + i] = _fmax(w[M_MAX_ALPHA * lanes + i], alpha)
    w[M_MAX_NZ * lanes + i] = _fmax(w[M_MAX_NZ * lanes + i], nz)
    w[M_MIN_THETA * lanes + i] = _fmin(w[M_MIN_THETA * lanes + i], _fmin(theta_low, theta))
    w[M_MAX_SINK * lanes + i] = _fmax(w[M_MAX_SINK * lanes + i], w[M_H_MAX * lanes + i] - h_low)
    w[M_DROP * lanes + i] = _fmax(w[M_DROP * lanes + i], -h_low)
    if dt_after > 0 and w[P_SAT * lanes + i] != 0.0:
        w[M_SATURATION * lanes + i] += dt_after

    impact = finite and h_low <= -settings[C_EXIT_HEIGHT]
    stalled = finite and not impact and alpha > settings[C_STALL]
    if finite and (w[M_MAX_SINK * lanes + i] > settings[C_MAX_SINK]
                   or (settings[C_MAX_SINK] == 0.0 and w[M_MIN_THETA * lanes + i] < 0.0)):
        w[M_SANK * lanes + i] = 1.0
    holding = finite and w[P_MARGIN * lanes + i] >= 0
    if holding:
        if w[M_OK_SINCE * lanes + i] != w[M_OK_SINCE * lanes + i]:
            w[M_OK_SINCE * lanes + i] = t
    else:
        w[M_OK_SINCE * lanes + i] = np.nan
    done = holding and (t - w[M_OK_SINCE * lanes + i] >= settings[C_HOLD] - 1e-9)
    stop = (not finite) or impact or stalled or done
    ended = w[M_ENDED * lanes + i] != 0.0
    stop_when_done = settings[C_STOP] != 0.0
    if not stop_when_done:
        stop = stop and not ended
    if stop:
        cause = _FLYAWAY if done else _TIMEOUT
        if w[M_SANK * lanes + i] != 0.0:
            cause = _SINK
        if not finite:
            cause = _DIVERGED
        elif impact:
            cause = _IMPACT
        elif stalled:
            cause = _STALL
        outcome[i] = cause
        w[M_T_END * lanes + i] = t
        w[M_ENDED * lanes + i] = 1.0
        ended = True
    w[M_PREV_THETA * lanes + i], w[M_PREV_THETA_DOT * lanes + i], w[M_PREV_H * lanes + i] = theta, theta_dot, h
    w[M_PREV_VY * lanes + i], w[M_PREV_Q * lanes + i], w[M_PREV_X * lanes + i] = vy, q_nd, x
    return (not ended) if stop_when_done else finite


@njit(**INLINE)
def watch(w, i, k, theta, theta_dot, alpha, q_nd, nz, margin, saturated, h, vy, finite, settings):
    """The monitor of one sample without an event, in the vectorised loop: the rules of ``observe`` where
    nothing can end and nothing is located inside the step (no turning point of theta, no trough or peak of
    height, no trim crossing, the first and the last sample, not finite, at or below the surface, past the stall
    or complete unless the run has ended already and flies on), written as selects. A sample with an event is
    marked (row EVENT) and left to ``observe``."""
    lanes = LANES
    dt = settings[C_DT]
    t = k * dt
    p_theta_dot, p_vy = w[M_PREV_THETA_DOT * lanes + i], w[M_PREV_VY * lanes + i]
    p_q, qt = w[M_PREV_Q * lanes + i], w[Q_TRIM * lanes + i]
    ok = w[M_OK_SINCE * lanes + i]
    holding = finite & (margin >= 0)
    ok_new = (t if ok != ok else ok) if holding else np.nan
    done = holding & (t - ok_new >= settings[C_HOLD] - 1e-9)
    ending = (h <= -settings[C_EXIT_HEIGHT]) | (alpha > settings[C_STALL]) | done
    ended = w[M_ENDED * lanes + i] != 0.0  # flown on after its end (a fixed workload): it cannot end again
    event = ((k == 0.0) | (k >= settings[C_STEPS]) | ((p_theta_dot < 0) & (theta_dot >= 0)) | ((p_vy < 0) & (vy >= 0))
             | ((p_vy > 0) & (vy <= 0)) | ((q_nd >= qt) & (p_q < qt)) | (not finite) | (ending & (not ended)))
    h_max = _fmax(w[M_H_MAX * lanes + i], h)
    sink = _fmax(w[M_MAX_SINK * lanes + i], h_max - h)
    keep = 1.0 if event else 0.0
    go = 1.0 - keep
    w[EVENT * lanes + i] = keep
    w[STEP * lanes + i] = k + go
    w[M_H_MAX * lanes + i] = w[M_H_MAX * lanes + i] if event else h_max
    w[M_MAX_SINK * lanes + i] = w[M_MAX_SINK * lanes + i] if event else sink
    w[M_MAX_ALPHA * lanes + i] = w[M_MAX_ALPHA * lanes + i] if event else _fmax(w[M_MAX_ALPHA * lanes + i], alpha)
    w[M_MAX_NZ * lanes + i] = w[M_MAX_NZ * lanes + i] if event else _fmax(w[M_MAX_NZ * lanes + i], nz)
    min_theta = _fmin(w[M_MIN_THETA * lanes + i], theta)
    w[M_MIN_THETA * lanes + i] = w[M_MIN_THETA * lanes + i] if event else min_theta
    w[M_DROP * lanes + i] = w[M_DROP * lanes + i] if event else _fmax(w[M_DROP * lanes + i], -h)
    w[M_SATURATION * lanes + i] += dt * go if saturated else 0.0
    sank = (sink > settings[C_MAX_SINK]) | ((settings[C_MAX_SINK] == 0.0) & (min_theta < 0.0))
    w[M_SANK * lanes + i] = 1.0 if (not event) & sank else w[M_SANK * lanes + i]
    w[M_OK_SINCE * lanes + i] = ok if event else ok_new
    w[M_PREV_THETA * lanes + i] = w[M_PREV_THETA * lanes + i] if event else theta
    w[M_PREV_THETA_DOT * lanes + i] = p_theta_dot if event else theta_dot
    w[M_PREV_H * lanes + i] = w[M_PREV_H * lanes + i] if event else h
    w[M_PREV_VY * lanes + i] = p_vy if event else vy
    w[M_PREV_Q * lanes + i] = p_q if event else q_nd
    w[M_PREV_X * lanes + i] = w[M_PREV_X * lanes + i] if event else w[P_X * lanes + i]


@njit(**JIT)
def _load(w, i, run, init, plant):
    """Lane i takes run ``run``: its exit state and constants; its monitor and metrics as new."""
    lanes = LANES
    for r in range(7):
        w[(X + r) * lanes + i] = init[r, run]
    for r in range(N_PLANT):
        w[(RHO_S + r) * lanes + i] = plant[r, run]
    for r in range(M_FIRST, M_FIRST + N_MON):
        w[r * lanes + i] = 0.0
    w[M_OK_SINCE * lanes + i] = np.nan
    w[M_MIN_THETA * lanes + i] = np.inf
    w[M_MAX_ALPHA * lanes + i], w[M_MAX_NZ * lanes + i] = -np.inf, -np.inf
    w[M_T_TRIM * lanes + i], w[M_X_TRIM * lanes + i], w[M_T_END * lanes + i] = np.nan, np.nan, np.nan
    w[STEP * lanes + i] = 0.0


@njit(**JIT)
def _move(w, src, dst):
    for r in range(N_ROWS):
        w[r * LANES + dst] = w[r * LANES + src]


@njit(**JIT)
def fly_group(ctl, law, aero, prop, settings, init, plant, metrics, outcomes, first, stop):
    """Fly runs [first, stop) to their outcomes, LANES at a time; write their metrics and outcomes."""
    lanes = LANES
    n_lanes = min(lanes, stop - first)
    w = np.zeros(N_ROWS * lanes)
    run = np.empty(lanes, dtype=np.int64)
    code = np.empty(lanes, dtype=np.int8)
    cfg = (settings[0], settings[1], settings[2], settings[3], settings[4], settings[5], settings[6], settings[7])
    steps = int(cfg[C_STEPS])
    for i in range(n_lanes):
        run[i] = first + i
        _load(w, i, first + i, init, plant)
        code[i] = _TIMEOUT
    nxt = first + n_lanes
    n = n_lanes
    while n > 0:
        step(ctl, law, aero, prop, cfg, w, n)
        i = 0
        while i < n:
            if w[EVENT * lanes + i] == 0.0:  # watch() has done the monitor's work
                i += 1
                continue
            k = int(w[STEP * lanes + i])
            keep = observe(w, i, k, cfg, code)
            if keep and k < steps:
                w[STEP * lanes + i] = k + 1
                i += 1
                continue
            r = run[i]  # the run leaves: its metrics (finish: those still flying time out, or sank)
            if w[M_ENDED * lanes + i] == 0.0:
                w[M_T_END * lanes + i] = steps * cfg[C_DT]
                if w[M_SANK * lanes + i] != 0.0:
                    code[i] = _SINK
            for m in range(N_METRICS):
                metrics[m, r] = w[(METRICS + m) * lanes + i]
            outcomes[r] = code[i]
            if nxt < stop:  # the lane takes the next run
                run[i], code[i] = nxt, _TIMEOUT
                _load(w, i, nxt, init, plant)
                nxt += 1
                i += 1
            else:  # no run left: the last active lane moves here and the loop shortens
                n -= 1
                if i < n:
                    _move(w, n, i)
                    run[i], code[i] = run[n], code[n]


@njit(**JIT)
def fly_groups(ctl, law, aero, prop, settings, init, plant, metrics, outcomes, first, stop, group):
    """Runs [first, stop), group after group, in the calling thread (the interpreter lock released: threads
    fly disjoint ranges side by side)."""
    for g0 in range(first, stop, group):
        fly_group(ctl, law, aero, prop, settings, init, plant, metrics, outcomes, g0, min(stop, g0 + group))
