"""The Q-domain solver against closed forms, its own equations, a second integrator and itself."""

import math
import re

import numpy as np
import pytest

from aircraft import DEG, SEA_LEVEL, Atmosphere, InputError
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve, solve_batch
from tests.reference_q import REPORT_AERO, accels, solve_reference


def grid_cases(fleet):
    cases = []
    for ac in fleet.values():
        for tw in (ac.nominal_tw, 1.0, 1.8):
            for ramp in (8.0, 14.0, 20.0):
                cases.append(QCase(ac, tw, ramp * DEG, ConstantPitch()))
                cases.append(QCase(ac, tw, ramp * DEG, OptimumAlpha(15 * DEG)))
    return cases


def test_trim_q_matches_closed_form(fleet):
    for name, ac in fleet.items():
        m = REPORT_AERO[name]
        for tw in (0.4, 0.9, 1.6):
            for psi in (6.0, 12.0, 20.0):
                sol = solve(QCase(ac, tw, psi * DEG))
                cl = m.cla * (psi - m.a0)
                expected = (1 - tw * math.sin(psi * DEG + m.ae)) / cl
                assert sol.q_trim == pytest.approx(expected, rel=1e-13)


def test_normal_acceleration_is_zero_at_trim(fleet):
    for name, ac in fleet.items():
        for law in (ConstantPitch(), OptimumAlpha(15 * DEG)):
            sol = solve(QCase(ac, 1.0, 15 * DEG, law))
            assert sol.path.q[-1] == sol.q_trim
            assert sol.path.theta_rad[-1] == 0.0
            n, _ = accels(REPORT_AERO[name], 1.0, sol.q_trim, sol.case.alpha_trim_rad, 0.0)
            assert abs(n) < 1e-13
            assert abs(sol.path.accel_normal_g[-1]) < 1e-13


def test_path_slope_is_n_over_2qf(fleet):
    """d theta / dQ of the solved path (differentiated numerically) equals N / (2 Q F) from the
    reference's own formulas at the path's alpha."""
    for name in ("F-15", "A-10"):
        ac = fleet[name]
        for law in (ConstantPitch(), OptimumAlpha(15 * DEG)):
            sol = solve(QCase(ac, ac.nominal_tw, 12 * DEG, law))
            p = sol.path
            inner = slice(3, -3, 7)
            q = p.q[inner]
            h = 1e-6
            slope_fd = (p.theta_at(q + h) - p.theta_at(q - h)) / (2 * h)
            m = REPORT_AERO[name]
            expected = []
            for qi, th, a, lev in zip(q, p.theta_rad[inner], p.alpha_rad[inner], p.level[inner], strict=True):
                n, f = accels(m, ac.nominal_tw, qi, a, th)
                expected.append(0.0 if lev else n / (2 * qi * f))
            np.testing.assert_allclose(slope_fd, expected, rtol=2e-6, atol=1e-8)


def test_results_unchanged_when_tolerance_tightened_tenfold(fleet):
    cases = grid_cases(fleet)
    base = solve_batch(cases)
    tight = solve_batch(cases, rtol=1e-11, atol=1e-13)
    checked = 0
    for a, b in zip(base, tight, strict=True):
        assert a.feasible == b.feasible
        if a.feasible:
            checked += 1
            for attr in ("q_launch", "alpha_launch_rad", "accel_along_g", "accel_normal_g", "dtheta_dq",
                         "distance_to_trim_ft", "time_to_trim_s"):
                x, y = getattr(a, attr), getattr(b, attr)
                assert abs(x - y) <= 1e-8 * max(abs(y), 1e-3), (attr, a.case, x, y)
    assert checked > 60


def test_against_independent_reference_integrator(fleet):
    """Launch Q, trim Q, distance and time against scipy's DOP853 on a separately written model
    (every constant-psi case of the grid; for the slow reference optimum law, one T/W a ramp)."""
    cases = [c for c in grid_cases(fleet) if c.law.name == "constant-psi" or c.tw == 1.0]
    for sol in solve_batch(cases):
        c = sol.case
        law = c.law.name
        ref = solve_reference(REPORT_AERO[c.aircraft.name], c.tw, c.ramp_rad / DEG, law)
        if ref is None:
            assert not sol.feasible
            continue
        assert sol.feasible
        assert sol.q_trim == pytest.approx(ref["q_trim"], rel=1e-12)
        assert sol.q_launch == pytest.approx(ref["q_launch"], rel=1e-8)
        assert -sol.s_launch_nd == pytest.approx(ref["s_nd"], rel=1e-7)
        assert -sol.t_launch_nd == pytest.approx(ref["t_nd"], rel=1e-7)


def test_tabulated_aero_gives_the_same_launch_q(fleet):
    """The analytic model as a table flies the same launch Q: a 0.05 deg linear table (what JSBSim
    would do with it) to 1e-6, a 1 deg cubic-spline table (which reproduces a quadratic exactly)
    to 1e-9. The A-10's optimum path sits inside the alpha range, where a fine linear table puts a
    kink in dtheta/dQ at every row it crosses: slow (seconds), so only its cubic table runs here."""
    from dataclasses import replace
    for name in ("F-15", "A-10"):
        ac = fleet[name]
        fine = replace(ac, aero=ac.aero.tabulate(np.arange(-10.0, 30.0001, 0.05)))
        cubic = replace(ac, aero=replace(ac.aero.tabulate(np.arange(-10.0, 30.0001, 1.0)), interpolation="cubic"))
        for law in (ConstantPitch(), OptimumAlpha(15 * DEG)):
            for ramp in (10.0, 16.0):
                exact = solve(QCase(ac, ac.nominal_tw, ramp * DEG, law))
                assert exact.feasible
                cub = solve(QCase(cubic, ac.nominal_tw, ramp * DEG, law))
                assert cub.q_launch == pytest.approx(exact.q_launch, rel=1e-9)
                if name == "A-10" and law.name == "optimum-alpha":
                    continue
                lin = solve(QCase(fine, ac.nominal_tw, ramp * DEG, law))
                assert lin.q_launch == pytest.approx(exact.q_launch, rel=1e-6)


def test_case5_transition_follows_case4(fleet):
    """Report 3.2.3 (5): from the 15 deg trim the optimum path holds theta = 0 up to alpha 20 deg at
    case (4)'s trim Q, then follows case (4): same launch Q."""
    f15 = fleet["F-15"]
    case4 = solve(QCase(f15, 0.71, 20 * DEG, OptimumAlpha(20 * DEG)))
    case5 = solve(QCase(f15, 0.71, 20 * DEG, OptimumAlpha(20 * DEG, 15 * DEG)))
    assert case5.q_launch == pytest.approx(case4.q_launch, rel=1e-8)
    p = case5.path
    assert np.all(p.theta_rad[p.level] == 0.0)
    assert p.q[p.level].min() >= case4.q_trim
    assert p.q[~p.level].max() <= case4.q_trim
    level_alpha = p.alpha_rad[p.level]
    assert level_alpha.min() >= 15 * DEG - 1e-12 and level_alpha.max() <= 20 * DEG + 1e-12


def test_infeasible_cases_say_why(fleet):
    a10 = fleet["A-10"]
    sol = solve(QCase(a10, 0.34, 26 * DEG))
    assert not sol.feasible and "trims at alpha 26 deg, above A-10's stall limit 20 deg" in sol.reason
    assert math.isnan(sol.q_launch)
    low = solve(QCase(fleet["F-15"], 0.2, 15 * DEG))
    assert not low.feasible and "(thrust below drag): the aircraft cannot accelerate to trim" in low.reason
    no_trim = solve(QCase(fleet["F-16"], 3.0, 25 * DEG))
    assert not no_trim.feasible and "no trim" in no_trim.reason


def test_dimensional_speeds_follow_density_and_weight(fleet):
    f16 = fleet["F-16"]
    sol = solve(QCase(f16, 0.57, 15 * DEG))
    v_fps = math.sqrt(2 * 35000 * sol.q_launch / (0.0023769 * 300))
    assert sol.v_launch_kt == pytest.approx(v_fps / 1.687810, rel=1e-12)
    hot = solve(QCase(f16, 0.57, 15 * DEG, atmosphere=Atmosphere(0.0, 30.0)))
    assert hot.q_launch == pytest.approx(sol.q_launch, rel=1e-14)  # Q and tau are one curve
    sigma = hot.case.rho / SEA_LEVEL.density_slug_ft3
    assert hot.v_launch_kt == pytest.approx(sol.v_launch_kt / math.sqrt(sigma), rel=1e-12)
    heavy = solve(QCase(f16, 0.57, 15 * DEG, weight_lb=42000))
    assert heavy.v_launch_kt == pytest.approx(sol.v_launch_kt * math.sqrt(42000 / 35000), rel=1e-12)


def test_time_and_distance_quadratures_are_consistent(fleet):
    """Distance over time is a mean speed between launch and trim speed; horizontal <= along-path."""
    for law in (ConstantPitch(), OptimumAlpha(15 * DEG)):
        sol = solve(QCase(fleet["F-15"], 0.71, 15 * DEG, law))
        mean_fps = sol.distance_to_trim_ft / sol.time_to_trim_s
        assert sol.v_launch_kt * 1.68781 < mean_fps < sol.v_trim_kt * 1.68781
        assert sol.horizontal_distance_to_trim_ft < sol.distance_to_trim_ft
        assert 0 < sol.height_gain_ft < sol.distance_to_trim_ft * math.sin(15 * DEG)


@pytest.mark.parametrize("kwargs, message", [
    ({"tw": 0.0}, "`tw` 0 is not allowed: it must be in (0, 10]"),
    ({"tw": -1.0}, "`tw` -1 is not allowed"),
    ({"ramp_rad": 0.0}, "`ramp_rad` 0 deg is not allowed: it must be in (0, 60) deg"),
    ({"ramp_rad": 60 * DEG}, "`ramp_rad` 60 deg is not allowed"),
    ({"law": OptimumAlpha(15 * DEG, 20 * DEG)}, "`alpha_trim_rad` 20 deg is above `alpha_max_rad` 15 deg"),
    ({"law": OptimumAlpha(45 * DEG)}, "`alpha_max_rad` 45 deg is not allowed: it must be in (-10, 30] deg"),
    ({"weight_lb": 0.0}, "`weight_lb` 0 lb is not allowed"),
])
def test_case_validation(fleet, kwargs, message):
    base = {"aircraft": fleet["F-15"], "tw": 0.71, "ramp_rad": 15 * DEG}
    with pytest.raises(InputError, match=re.escape(message)):
        QCase(**{**base, **kwargs})
