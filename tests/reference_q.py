"""An independent reference for the Q-domain solution, written from SPEC.md alone.

It shares no code with ``qdomain``: its own N and F, scipy's solve_ivp (DOP853, one case at a
time), the optimum-alpha law by scipy's bounded scalar minimizer and brentq. Slow and simple,
it is the second integrator the Q-domain tests compare against.

Through a turning point (F falls to zero before the ramp angle) it goes on with theta as the
independent variable, dQ/dtheta = 2 Q F / N (regular while N < 0): a different formulation from the
solver's arc length, so that the two check each other.
"""

import math

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq, minimize_scalar

D = math.pi / 180.0


class Analytic:
    def __init__(self, cla_deg, a0_deg, cd0, k, alpha_e_deg, alpha_min_deg=-10.0):
        self.cla, self.a0, self.cd0, self.k = cla_deg, a0_deg, cd0, k
        self.ae = alpha_e_deg * D
        self.amin = alpha_min_deg * D

    def cl_cd(self, a):
        cl = self.cla * (a / D - self.a0)
        return cl, self.cd0 + self.k * cl * cl


REPORT_AERO = {  # SPEC section 3
    "F-4": Analytic(0.058, -2.0, 0.092, 0.13, 0.0),
    "A-10": Analytic(0.100, -1.5, 0.098, 0.13, -5.0),
    "F-15": Analytic(0.071, -2.53, 0.064, 0.13, 0.0),
    "F-16": Analytic(0.077, -5.0, 0.070, 0.13, 0.0),
}


def accels(m, tau, q, a, th):
    cl, cd = m.cl_cd(a)
    n = tau * math.sin(a + m.ae) + cl * q - math.cos(th)
    f = tau * math.cos(a + m.ae) - cd * q - math.sin(th)
    return n, f


def best_alpha(m, tau, q, th, amax):
    """(alpha, level) of the optimum law at one point, by brute-force scalar optimisation."""
    n_hi, _ = accels(m, tau, q, amax, th)
    if n_hi >= 0:  # SPEC 2: some alpha <= alpha_max gives N >= 0: level flight, at the alpha with N = 0
        a = m.amin if accels(m, tau, q, m.amin, th)[0] >= 0 else brentq(
            lambda a: accels(m, tau, q, a, th)[0], m.amin, amax, xtol=1e-15, rtol=1e-15)
        if accels(m, tau, q, a, th)[1] > 0:  # (where F <= 0 there the path cannot go on in Q: the search below)
            return a, True

    def neg_ratio(a):
        n, f = accels(m, tau, q, a, th)
        return -n / f if f > 0 else 1e30

    grid = np.linspace(m.amin, amax, 201)
    vals = [neg_ratio(a) for a in grid]
    if min(vals) >= 1e30:  # F <= 0 at every alpha: the law holds alpha_max (SPEC 2: no best dtheta/dQ there)
        return amax, False
    j = int(np.argmin(vals))
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]
    res = minimize_scalar(neg_ratio, bounds=(lo, hi), method="bounded", options={"xatol": 1e-12})
    a = res.x if res.fun <= vals[j] else grid[j]
    return a, False


def solve_reference(m, tau, ramp_deg, law, psi_deg=None, alpha_max_deg=15.0, alpha_trim_deg=None, rtol=1e-12):
    """Launch Q, trim Q and launch-to-trim s~, t~ (nondimensional, as positive numbers) for one case."""
    ramp = ramp_deg * D
    if law == "constant-psi":
        psi = ramp if psi_deg is None else psi_deg * D
        a_trim = psi
    else:
        amax = alpha_max_deg * D
        a_trim = amax if alpha_trim_deg is None else alpha_trim_deg * D
    cl_t, _ = m.cl_cd(a_trim)
    q_trim = (1 - tau * math.sin(a_trim + m.ae)) / cl_t

    def rhs(q, y):
        th = y[0]
        if law == "constant-psi":
            a, level = psi - th, False
        else:
            a, level = best_alpha(m, tau, q, th, amax)
        n, f = accels(m, tau, q, a, th)
        if f <= 0:
            return [np.nan] * 3
        return [0.0 if level else n / (2 * q * f), 1 / f, 1 / (f * math.sqrt(q))]

    def alpha_at(q, th):
        return (psi - th, False) if law == "constant-psi" else best_alpha(m, tau, q, th, amax)

    def hit_ramp(q, y):
        return y[0] - ramp
    hit_ramp.terminal = True

    def slow(q, y):  # F down to F_SWITCH: go on in theta before dtheta/dQ blows up
        a, _ = alpha_at(q, y[0])
        return accels(m, tau, q, a, y[0])[1] - F_SWITCH
    slow.terminal, slow.direction = True, -1.0
    sol = solve_ivp(rhs, [q_trim, 1e-6 * q_trim], [0.0, 0.0, 0.0], method="DOP853", events=[hit_ramp, slow],
                    rtol=rtol, atol=rtol * 1e-2)
    if sol.t_events[0].size:
        y = sol.y_events[0][0]
        return {"q_launch": float(sol.t_events[0][0]), "q_trim": q_trim, "s_nd": -y[1], "t_nd": -y[2]}
    if not sol.t_events[1].size:
        return None
    q0, (th0, s0, t0) = float(sol.t_events[1][0]), sol.y_events[1][0]

    def rhs_theta(th, z):  # z = [Q, s~, t~] against theta
        q = z[0]
        a, _ = alpha_at(q, th)
        n, f = accels(m, tau, q, a, th)
        return [2 * q * f / n, 2 * q / n, 2 * math.sqrt(q) / n] if n < 0 else [np.nan] * 3

    arc = solve_ivp(rhs_theta, [th0, ramp], [q0, s0, t0], method="DOP853", rtol=rtol, atol=rtol * 1e-2)
    if arc.status != 0:
        return None
    q_l, s_l, t_l = arc.y[:, -1]
    return {"q_launch": float(q_l), "q_trim": q_trim, "s_nd": -s_l, "t_nd": -t_l, "turning": True}


F_SWITCH = 0.05  # g: below it the reference integrates in theta
