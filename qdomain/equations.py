"""The fly-out equations in nondimensional form (report section 2, SPEC section 1).

Each formula here is the only copy in the project. Arrays broadcast elementwise; angles in
radians; Q = rho V^2 S / (2 W) is the nondimensional dynamic pressure, tau = T / W.
"""

import numpy as np

from aircraft.constants import G0_FT_S2


def normal_accel_g(tau, q, alpha, theta, alpha_e, cl, *, cos_theta=None):
    """N, acceleration normal to the flight path in g (eq 2.22). ``cos_theta``: cos(theta) where the caller
    has it already (a search over alpha at fixed theta evaluates it once)."""
    return tau * np.sin(alpha + alpha_e) + cl * q - (np.cos(theta) if cos_theta is None else cos_theta)


def along_path_accel_g(tau, q, alpha, theta, alpha_e, cd, *, sin_theta=None):
    """F, acceleration along the flight path in g (eq 2.23). ``sin_theta``: sin(theta) where the caller has
    it already."""
    return tau * np.cos(alpha + alpha_e) - cd * q - (np.sin(theta) if sin_theta is None else sin_theta)


def normal_accel_slope(tau, q, alpha, alpha_e, cl_slope):
    """dN/d alpha at fixed Q and theta, g per rad (cl_slope = dC_L/d alpha per rad)."""
    return tau * np.cos(alpha + alpha_e) + cl_slope * q


def along_path_accel_slope(tau, q, alpha, alpha_e, cd_slope):
    """dF/d alpha at fixed Q and theta, g per rad (cd_slope = dC_D/d alpha per rad)."""
    return -tau * np.sin(alpha + alpha_e) - cd_slope * q


def normal_accel_curvature(tau, q, alpha, alpha_e, cl_curvature):
    """d2N/d alpha2 at fixed Q and theta, g per rad^2."""
    return -tau * np.sin(alpha + alpha_e) + cl_curvature * q


def along_path_accel_curvature(tau, q, alpha, alpha_e, cd_curvature):
    """d2F/d alpha2 at fixed Q and theta, g per rad^2."""
    return -tau * np.cos(alpha + alpha_e) - cd_curvature * q


def path_accels_g(aero, tau, alpha_e, q, alpha, theta):
    """(N, F) for an aerodynamic model at angle of attack alpha and climb angle theta."""
    cl, cd = aero.coefficients(alpha)
    return normal_accel_g(tau, q, alpha, theta, alpha_e, cl), along_path_accel_g(tau, q, alpha, theta, alpha_e, cd)


def trim_q(aero, tau, alpha_e, alpha_trim):
    """Q at the trim point theta = 0, N = 0: (1 - tau sin(alpha_trim + alpha_e)) / C_L(alpha_trim)."""
    cl, _ = aero.coefficients(alpha_trim)
    return (1.0 - tau * np.sin(alpha_trim + alpha_e)) / cl


def dtheta_dq(q, normal_g, along_g):
    """Climb-angle slope in the Q domain, radians per unit Q (eq 2.21: 2Q dtheta/dQ = N / F)."""
    return normal_g / (2.0 * q * along_g)


def q_from_airspeed(v_fps, rho_slug_ft3, wing_loading_psf):
    """Q = rho V^2 / (2 W/S)."""
    return rho_slug_ft3 * np.square(v_fps) / (2.0 * wing_loading_psf)


def airspeed_from_q(q, rho_slug_ft3, wing_loading_psf):
    """True airspeed, ft/s, at nondimensional dynamic pressure Q."""
    return np.sqrt(2.0 * np.asarray(q) * wing_loading_psf / rho_slug_ft3)


def distance_scale_ft(rho_slug_ft3, wing_loading_psf):
    """W / (rho S g), ft: ds = scale * dQ / F (from eq 2.18)."""
    return wing_loading_psf / (rho_slug_ft3 * G0_FT_S2)


def time_scale_s(rho_slug_ft3, wing_loading_psf):
    """sqrt(W / (2 rho S)) / g, s: dt = scale * dQ / (F sqrt(Q))  (dt = ds / V)."""
    return np.sqrt(wing_loading_psf / (2.0 * rho_slug_ft3)) / G0_FT_S2
