"""The time-domain simulator against the Q domain, against a second integrator and itself."""

import math
from dataclasses import replace

import numpy as np
import pytest

from aircraft import DEG, G0_FT_S2, PitchEffector, TabulatedThrust
from qdomain import ConstantPitch, OptimumAlpha, QCase, path_accels_g, solve, solve_batch
from sim import Flyout, Ideal, PitchController, Runs, fly_dop853, fly_rk4, launch_speeds
from sim.dynamics import PSI, VX, VY, Plant, rates
from sim.reference import dense_solution
from sim.results import OUTCOMES, Outcome

NAMES = ["F-4", "A-10", "F-15", "F-16"]
RAMPS_DEG = (8.0, 12.0, 16.0)


def tw_values(ac):
    return [ac.nominal_tw, 1.0, 1.6]


def q_speeds(ac, ramp_deg, law, tws):
    sols = solve_batch([QCase(ac, tw, ramp_deg * DEG, law) for tw in tws])
    assert all(s.feasible for s in sols)
    return np.array([s.v_launch_kt for s in sols])


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("law", [ConstantPitch(), OptimumAlpha(15 * DEG)], ids=lambda law: law.name)
@pytest.mark.slow
def test_ideal_controller_launch_speed_equals_q_domain(fleet, name, law):
    """Three ramps x three T/W: the time-domain launch speed with the law flown exactly is the Q
    domain's to 1e-5 (RK4 at 0.05 s; seen at 1e-8 and better)."""
    ac = fleet[name]
    for ramp in RAMPS_DEG:
        tws = tw_values(ac)
        found = launch_speeds(Flyout(ac, ramp * DEG, law, Ideal()), tws, dt=0.05, rel_tol=1e-8)
        v_time = np.array([f.v_launch_kt for f in found])
        np.testing.assert_allclose(v_time, q_speeds(ac, ramp, law, tws), rtol=1e-5)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.slow
def test_default_controller_constant_psi_within_half_percent(fleet, name):
    ac = fleet[name]
    for ramp in RAMPS_DEG:
        tws = tw_values(ac)
        found = launch_speeds(Flyout(ac, ramp * DEG, ConstantPitch(), PitchController()), tws, rel_tol=1e-7)
        v_time = np.array([f.v_launch_kt for f in found])
        v_q = q_speeds(ac, ramp, ConstantPitch(), tws)
        assert np.all(np.abs(v_time / v_q - 1) < 5e-3), (ramp, v_time / v_q - 1)


@pytest.mark.parametrize("name", ["F-16", "F-4"])
@pytest.mark.slow
def test_optimum_alpha_gap_shrinks_as_bandwidth_rises(fleet, name):
    """The real aircraft must rotate from alpha_exit = 0 to the law's alpha; the Q domain assumes it
    is there at launch, so the time-domain launch speed is higher. The gap closes steadily as the
    attitude loop gets faster, here with the effector's travel and rate limits lifted: with them,
    the gap is smallest near the default bandwidth and grows beyond it as the rate-limited effector
    overshoots (validation/notes/time-vs-q.md gives both sweeps and the gap at the default gains)."""
    ac = fleet[name]
    free = replace(ac, pitch=replace(ac.pitch, effector=PitchEffector(-1.5, 1.5, 100.0)))
    law = OptimumAlpha(15 * DEG)
    v_q = q_speeds(ac, 15.0, law, [ac.nominal_tw])[0]
    gaps = []
    for omega in (1.0, 2.0, 4.0, 8.0, 16.0):
        fo = Flyout(free, 15 * DEG, law, PitchController(omega_rad_s=omega))
        gaps.append(launch_speeds(fo, [ac.nominal_tw], rel_tol=1e-6)[0].v_launch_kt / v_q - 1)
    assert all(a > b > 0 for a, b in zip(gaps, gaps[1:], strict=False)), gaps
    assert gaps[-1] < 0.1 * gaps[0], gaps


def test_rates_are_the_q_domain_accelerations(fleet):
    """Eqs 2.2-2.3 in rectangular axes, as the simulator writes them, resolve into the path-axis
    accelerations of eqs 2.22-2.23: x'' = g (F cos theta - N sin theta), y'' = g (F sin theta + N cos theta)."""
    ac = fleet["A-10"]  # alpha_e = -5 deg exercises the thrust angle
    fo = Flyout(ac, 12 * DEG, ConstantPitch(), PitchController())
    rng = np.random.default_rng(1)
    n = 50
    runs = Runs(rng.uniform(150, 300, n), rng.uniform(0.3, 1.5, n), 41000.0, 0.0023769)
    s = np.zeros((7, n))
    theta = rng.uniform(-0.2, 0.4, n)
    v = runs.v_exit_fps
    s[VX], s[VY], s[PSI] = v * np.cos(theta), v * np.sin(theta), theta + rng.uniform(-0.1, 0.3, n)
    d, p = rates(fo, Plant.of(fo, runs), s, with_point=True)
    normal, along = path_accels_g(ac.aero, runs.tw, ac.thrust_angle_rad, p.q_nd, p.alpha, theta)
    np.testing.assert_allclose(d[VX], G0_FT_S2 * (along * np.cos(theta) - normal * np.sin(theta)), rtol=1e-12,
                               atol=1e-10)
    np.testing.assert_allclose(d[VY], G0_FT_S2 * (along * np.sin(theta) + normal * np.cos(theta)), rtol=1e-12,
                               atol=1e-10)


def test_rk4_and_dop853_agree_within_the_derived_bound(fleet):
    """One fly-out (F-16, constant psi, default controller, 2 % above its launch speed). RK4's
    global error is C dt^4; halving dt estimates it (Richardson): e(dt) ~ 16/15 |y(dt) - y(dt/2)|.
    The difference from DOP853 (rtol 1e-10) must lie within twice that, plus DOP853's own
    tolerance, and the two RK4 errors must shrink like dt^4."""
    ac = fleet["F-16"]
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), t_max_s=6.0)
    v = 1.02 * solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
    runs = Runs.nominal(fo, [v], 0.57)
    ref = dense_solution(fo, runs)
    t_common = np.arange(0.0, 4.4, 0.08)
    errs = {}
    for dt in (0.04, 0.02, 0.01):
        hist = fly_rk4(fo, runs, dt=dt, record=[0]).histories[0].frame
        idx = np.searchsorted(hist["t_s"].to_numpy(), t_common - 1e-9)
        cols = ["x_ft", "h_ft", "theta_deg", "psi_deg", "delta_deg"]
        y_rk4 = hist[cols].to_numpy()[idx]
        y_ref = ref.sol(t_common)
        y_ref = np.column_stack([y_ref[0], y_ref[1], np.degrees(np.arctan2(y_ref[3], y_ref[2])),
                                 np.degrees(y_ref[4]), np.degrees(y_ref[6])])
        errs[dt] = (y_rk4, np.abs(y_rk4 - y_ref))
    y02, e02 = errs[0.02]
    y01, _ = errs[0.01]
    bound = 2.0 * (16.0 / 15.0) * np.abs(y02 - y01) + 1e-6 * (1 + np.abs(y02))
    assert np.all(e02 <= bound)
    ratio = errs[0.04][1].max(axis=0) / np.maximum(e02.max(axis=0), 1e-300)
    assert np.all((ratio > 10) & (ratio < 24)), ratio  # 16 for a fourth-order method


def test_launch_at_q_speed_touches_zero_at_the_q_trim_point(fleet):
    """Flown exactly at the Q-domain launch speed (constant psi, ideal), theta falls to zero with
    zero slope where Q reaches the Q-domain trim value, at the Q domain's time and distance."""
    ac = fleet["F-15"]
    q = solve(QCase(ac, 0.71, 15 * DEG))
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), Ideal())
    runs = Runs.nominal(fo, [q.v_launch_kt], 0.71)
    sol = dense_solution(fo, runs)
    plant = Plant.of(fo, runs)
    t_min = sol.events["theta_min"][0]  # theta' = 0 rising: the minimum of theta
    _, p = rates(fo, plant, sol.sol(t_min).reshape(-1, 1), with_point=True)
    assert abs(p.theta[0]) < 1e-8
    assert p.q_nd[0] == pytest.approx(q.q_trim, rel=1e-6)
    met = fly_dop853(fo, runs).metrics
    assert met.t_trim_s[0] == pytest.approx(q.time_to_trim_s, rel=1e-7)
    assert met.x_trim_ft[0] == pytest.approx(q.horizontal_distance_to_trim_ft, rel=1e-7)
    rk = fly_rk4(fo, runs).metrics
    assert abs(rk.min_theta_rad[0]) < 1e-8 and rk.t_trim_s[0] == pytest.approx(q.time_to_trim_s, rel=1e-6)


def test_events_end_runs_with_their_outcome(fleet):
    ac = fleet["F-16"]
    v_l = solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), max_sink_ft=2.0)
    met = fly_rk4(fo, Runs.nominal(fo, [0.75 * v_l, 0.95 * v_l, 1.05 * v_l])).metrics
    assert [OUTCOMES[o] for o in met.outcome] == ["impact", "sink", "flyaway"]
    assert met.drop_below_exit_ft[0] >= fo.exit_height_ft and met.sink_ft[1] > 2.0 and met.sink_ft[2] == 0.0
    assert met.drop_below_exit_ft[1] < fo.exit_height_ft  # sank more than allowed, then flew away above the sea
    low_stall = replace(ac, alpha_stall_rad=12 * DEG)
    met = fly_rk4(replace(fo, aircraft=low_stall), Runs.nominal(fo, [1.05 * v_l])).metrics
    assert met.outcome[0] == Outcome.STALL and met.max_alpha_rad[0] > 12 * DEG
    short = fly_rk4(replace(fo, t_max_s=1.0), Runs.nominal(fo, [1.05 * v_l])).metrics
    assert short.outcome[0] == Outcome.TIMEOUT and short.t_end_s[0] == pytest.approx(1.0)
    ref = fly_dop853(fo, Runs.nominal(fo, [0.75 * v_l, 0.95 * v_l, 1.05 * v_l])).metrics
    assert list(ref.outcome) == [Outcome.IMPACT, Outcome.SINK, Outcome.FLYAWAY]


def test_optimum_alpha_reports_saturation_at_low_dynamic_pressure(fleet):
    """Rotating from alpha 0 to 15 deg just off the ramp is more than the F-15's effector can give
    at 86 kt: the simulator says for how long it could not."""
    ac = fleet["F-15"]
    fo = Flyout(ac, 15 * DEG, OptimumAlpha(15 * DEG), PitchController())
    met = fly_rk4(fo, Runs.nominal(fo, [solve(QCase(ac, 0.71, 15 * DEG, OptimumAlpha(15 * DEG))).v_launch_kt])).metrics
    assert met.saturation_s[0] > 0.5
    assert math.isfinite(met.min_theta_rad[0]) and met.min_theta_rad[0] < 0  # it sinks at the Q-domain speed


def test_thrust_table_against_constant_thrust(fleet):
    """A speed-dependent thrust table that is flat at 0.95 flies exactly the constant-thrust fly-out
    at 0.95 times the T/W; one that falls with speed makes the aircraft slower to trim."""
    from aircraft import ThrustTable
    ac = fleet["F-16"]
    flat = replace(ac, thrust_table=ThrustTable(np.array([0.0, 400.0]), np.array([0.95, 0.95])))
    falling = replace(ac, thrust_table=ThrustTable(np.array([0.0, 400.0]), np.array([1.0, 0.8])))
    v = 1.05 * solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
    table = Flyout(flat, 15 * DEG, ConstantPitch(), PitchController(), propulsion=TabulatedThrust.of(flat))
    constant = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    a = fly_rk4(table, Runs.nominal(table, [v], 0.57)).metrics
    b = fly_rk4(constant, Runs.nominal(constant, [v], 0.57 * 0.95)).metrics
    np.testing.assert_allclose([a.min_theta_rad[0], a.t_trim_s[0], a.x_trim_ft[0]],
                               [b.min_theta_rad[0], b.t_trim_s[0], b.x_trim_ft[0]], rtol=1e-12)
    slow = Flyout(falling, 15 * DEG, ConstantPitch(), PitchController(), propulsion=TabulatedThrust.of(falling))
    c = fly_rk4(slow, Runs.nominal(slow, [v], 0.57)).metrics
    d = fly_rk4(constant, Runs.nominal(constant, [v], 0.57)).metrics
    assert c.t_trim_s[0] > d.t_trim_s[0] and c.min_theta_rad[0] < d.min_theta_rad[0]
