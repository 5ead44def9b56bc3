"""The optimal-control launch speed (optimal/): the transcription against closed-form optima, and the
evidence that the ski-jump optimum is real, on two aircraft with different pitch data (F-16: relaxed
static stability, A-10: a conventional stable aircraft):

(a) the optimal effector history flown open loop in the project's RK4 simulator passes at the optimal exit
    speed (theta_min >= -1e-4 rad) and fails 0.5 % below it;
(b) doubling the mesh moves the minimum by < 1e-4 relative;
(c) ordering: Q-domain optimum alpha <= optimal control <= default controller, and <= constant psi with it;
(d) lifting the pitch authority, the minimum tends to the Q-domain optimum-alpha speed.
"""

import json
import math
import subprocess
import sys
from dataclasses import replace

import casadi as ca
import numpy as np
import pandas as pd
import pytest

from aircraft import DEG, G0_FT_S2, InputError, load_aircraft
from optimal import HISTORY_COLUMNS, Mesh, OptimalCase, collocate, four_speeds, solve_optimal, warm_from, with_authority
from qdomain import OptimumAlpha, QCase, solve
from sim import EffectorHistory, Flyout, PitchController, fly_rk4, pass_margin

AIRCRAFT = ("F-16", "A-10")
RAMP_DEG = 12.0
REPLAY_DT_S = 0.001
JSBSIM_DT_S = 1.0 / 480.0
JSBSIM_SERVO_S = 0.001


def _opti_solve(opti):
    opti.solver("ipopt", {"print_time": False}, {"print_level": 0, "sb": "yes", "tol": 1e-12})
    return opti.solve()


# --- the transcription against closed forms -------------------------------------------------------------

def test_derivative_matrix_is_exact_for_polynomials_of_the_degree():
    """Radau collocation of degree d differentiates polynomials of degree <= d exactly, interval by interval."""
    mesh = Mesh(5, degree=3)
    t = mesh.fractions  # over a unit final time; each interval is 1/5 long
    for power in range(4):
        y = t ** power
        dy = power * t[1:] ** max(power - 1, 0) if power else np.zeros(t.size - 1)
        np.testing.assert_allclose(y @ mesh.derivative_matrix(), dy / mesh.intervals, atol=1e-12)


def test_minimum_launch_speed_of_a_projectile_is_sqrt_g_range():
    """Free launch speed and angle, free final time, to a range R on flat ground, no drag: the least speed is
    sqrt(g R) at 45 deg, the flight sqrt(2 R / g) long."""
    r_ft = 1000.0
    x, u = ca.MX.sym("x", 4), ca.MX.sym("u", 1)
    f = ca.Function("f", [x, u], [ca.vertcat(x[2], x[3], 0 * u, -G0_FT_S2)])
    opti = ca.Opti()
    tr = collocate(opti, f, [1000, 1000, 100, 100], [1.0], 5.0, Mesh(8))
    s = tr.states
    v0 = opti.variable()
    opti.subject_to([s[0, 0] == 0, s[1, 0] == 0, s[2, 0] ** 2 + s[3, 0] ** 2 == (100 * v0) ** 2,
                     s[0, -1] == r_ft, s[1, -1] == 0, tr.t_final >= 0.1, tr.controls == 0, v0 >= 0])
    opti.set_initial(v0, 2.0)
    opti.set_initial(tr.scaled_t_final, 1.0)
    opti.set_initial(tr.scaled_states[2:, :], 1.0)
    opti.minimize(v0)
    sol = _opti_solve(opti)
    assert 100 * sol.value(v0) == pytest.approx(math.sqrt(G0_FT_S2 * r_ft), rel=1e-9)
    assert sol.value(tr.t_final) == pytest.approx(math.sqrt(2 * r_ft / G0_FT_S2), rel=1e-9)
    assert math.atan2(sol.value(s[3, 0]), sol.value(s[2, 0])) == pytest.approx(math.pi / 4, rel=1e-8)


def test_minimum_time_double_integrator_is_bang_bang_in_two_seconds():
    """x'' = u, |u| <= 1, from rest at 0 to rest at 1 in least time: T = 2 s, u = +1 then -1."""
    x, u = ca.MX.sym("x", 2), ca.MX.sym("u", 1)
    f = ca.Function("f", [x, u], [ca.vertcat(x[1], u)])
    opti = ca.Opti()
    tr = collocate(opti, f, [1.0, 1.0], [1.0], 2.0, Mesh(20))
    s = tr.states
    opti.subject_to([s[:, 0] == 0, s[0, -1] == 1, s[1, -1] == 0, opti.bounded(-1, tr.controls, 1),
                     tr.t_final >= 0.1])
    opti.set_initial(tr.scaled_t_final, 1.0)
    opti.minimize(tr.scaled_t_final)
    sol = _opti_solve(opti)
    assert sol.value(tr.t_final) == pytest.approx(2.0, rel=1e-7)
    controls = np.asarray(sol.value(tr.controls)).ravel()
    np.testing.assert_allclose(controls[:10], 1.0, atol=1e-5)
    np.testing.assert_allclose(controls[10:], -1.0, atol=1e-5)


# --- the open-loop controller ---------------------------------------------------------------------------

def test_effector_history_holds_a_constant_schedule_and_refuses_bad_ones():
    ac = load_aircraft("F-16")
    hold = EffectorHistory(np.array([0.0, 1e4]), np.array([-2.0, -2.0]) * DEG)
    flyout = Flyout(ac, RAMP_DEG * DEG, OptimumAlpha(), hold)
    res = fly_rk4(flyout, OptimalCase(flyout, ac.nominal_tw).runs(150.0), record=[0])
    np.testing.assert_allclose(res.histories[0].frame["delta_deg"], -2.0, atol=1e-9)
    with pytest.raises(InputError, match="start at 0 ft"):
        EffectorHistory(np.array([1.0, 2.0]), np.zeros(2))
    with pytest.raises(InputError, match="effector travel"):
        Flyout(ac, RAMP_DEG * DEG, OptimumAlpha(), EffectorHistory(np.array([0.0, 1.0]), np.array([0.0, 40 * DEG])))


# --- the ski-jump optimum -------------------------------------------------------------------------------

# The tests of the optimum share one solve per aircraft: a module fixture, so they run on one xdist worker
# (loadgroup), which solves it once, not once on each.
OPTIMUM = pytest.mark.xdist_group("optimal-speeds")


@pytest.fixture(scope="module", params=AIRCRAFT)
def speeds(request):
    ac = load_aircraft(request.param)
    return four_speeds(OptimalCase(Flyout(ac, RAMP_DEG * DEG, OptimumAlpha()), ac.nominal_tw))


@pytest.mark.slow
@OPTIMUM
def test_a_optimal_history_flies_open_loop_at_the_optimum_and_fails_half_a_percent_below(speeds):
    sol = speeds.optimal
    assert sol.found, sol.reason
    flyout = sol.open_loop_flyout()
    v = sol.v_launch_kt
    res = fly_rk4(flyout, sol.case.runs([v, 0.995 * v]), dt=REPLAY_DT_S)
    margin = pass_margin(res.metrics, 0.0)
    assert res.metrics.min_theta_rad[0] >= -1e-4, res.to_frame().iloc[0].to_dict()
    assert margin[0] >= -1e-4 and np.isfinite(margin[0])  # completed (flyaway), theta within 1e-4 rad of 0
    assert margin[1] < 0, res.to_frame().iloc[1].to_dict()
    # and the simulator followed the optimal trajectory: alpha stays at the limit to within a few hundredths
    assert res.metrics.max_alpha_rad[0] <= sol.case.alpha_limit_rad + 0.05 * DEG


@pytest.mark.slow
@pytest.mark.jsbsim
@OPTIMUM
def test_a_optimal_history_flies_open_loop_in_jsbsim_too(speeds):
    """The same schedule in JSBSim's model generated from the aircraft file (its own integrators, the effector
    stepped from Python at 480 Hz through a 1 ms servo, so the schedule is followed sample by sample)."""
    from validation.jsbsim.fly import JsbsimSetup, fly

    sol = speeds.optimal
    flyout = replace(sol.case.flyout, controller=replace(sol.effector_history(), actuator_tau_s=JSBSIM_SERVO_S))
    at, below = fly(flyout, [sol.v_launch_kt, 0.995 * sol.v_launch_kt], sol.case.tw, JsbsimSetup(dt_s=JSBSIM_DT_S))
    assert at.min_theta_rad >= -1e-4 and at.outcome.name in ("FLYAWAY", "SINK"), (at.outcome, at.min_theta_rad)
    assert math.isfinite(at.t_trim_s)  # it reached the trim speed (SINK: theta dipped below 0 by < 1e-4 rad)
    assert below.min_theta_rad < -1e-4, below.min_theta_rad


@pytest.mark.slow
@pytest.mark.parametrize("speeds", ["A-10"], indirect=True)  # one aircraft: the F-16's sink solve takes ~1,300
@OPTIMUM
def test_a_sink_allowance_lowers_the_optimum_and_the_replay_keeps_to_it(speeds):  # IPOPT iterations
    """With 5 ft of sink allowed (the running maximum of height in the NLP) the optimum is lower, and flown open
    loop it sinks 5 ft (to the collocation's resolution: the constraint holds at its points) and more than
    that 0.5 % below."""
    sol = speeds.optimal
    case = OptimalCase(replace(sol.case.flyout, max_sink_ft=5.0), sol.case.tw)
    sink = solve_optimal(case, warm_from(sol))
    assert sink.found, sink.reason
    assert sink.v_launch_kt < sol.v_launch_kt
    res = fly_rk4(sink.open_loop_flyout(), case.runs([sink.v_launch_kt, 0.995 * sink.v_launch_kt]), dt=REPLAY_DT_S)
    assert abs(res.metrics.sink_ft[0] - 5.0) < 0.05
    assert res.metrics.sink_ft[1] > 5.5


@pytest.mark.slow
@OPTIMUM
def test_b_doubling_the_mesh_moves_the_minimum_by_less_than_1e_4(speeds):
    sol = speeds.optimal
    fine = solve_optimal(OptimalCase(sol.case.flyout, sol.case.tw, Mesh(2 * sol.case.mesh.intervals)),
                         warm_from(sol))
    assert fine.found, fine.reason
    assert abs(fine.v_launch_kt / sol.v_launch_kt - 1) < 1e-4


@pytest.mark.slow
@OPTIMUM
def test_c_ordering_of_the_four_speeds(speeds):
    sol = speeds.optimal
    assert speeds.v_q_optimum_alpha_kt <= sol.v_launch_kt
    assert sol.v_launch_kt <= speeds.v_constant_psi_kt
    # Optimal <= controller over the same alpha limit: the default controller may overshoot the law's
    # alpha_max on its way to it, so the optimum is taken with the limit raised to what the controller used.
    ctl = fly_rk4(replace(sol.case.flyout, controller=PitchController()), sol.case.runs(speeds.v_controller_kt))
    used = max(float(ctl.metrics.max_alpha_rad[0]), sol.case.alpha_limit_rad)
    wide = solve_optimal(OptimalCase(sol.case.flyout, sol.case.tw, sol.case.mesh, alpha_max_rad=used),
                         warm_from(sol))
    assert wide.found, wide.reason
    assert wide.v_launch_kt <= speeds.v_controller_kt * (1 + 1e-6)


@pytest.mark.slow
@OPTIMUM
def test_d_lifting_the_authority_tends_to_the_q_domain_bound(speeds):
    sol = speeds.optimal
    base = sol.case.flyout
    gaps, warm = [sol.v_launch_kt - speeds.v_q_optimum_alpha_kt], warm_from(sol)
    for factor in (4.0, 16.0, 64.0):
        case = OptimalCase(Flyout(with_authority(base.aircraft, factor), base.ramp_rad, base.law), sol.case.tw)
        more = solve_optimal(case, warm)
        assert more.found, more.reason
        gaps.append(more.v_launch_kt - speeds.v_q_optimum_alpha_kt)
        warm = warm_from(more)
    assert all(g > -1e-6 * speeds.v_q_optimum_alpha_kt for g in gaps)  # the bound holds
    assert all(b < a for a, b in zip(gaps, gaps[1:], strict=False)), gaps  # and is approached
    assert gaps[-1] < 0.3 * gaps[0], gaps


@pytest.mark.slow
@OPTIMUM
def test_reference_following_reaches_the_optimum_within_half_a_percent(speeds):
    """The optimum as a technique: its effector history fed forward and the default controller's dynamic
    inversion closed on its attitude, searched in the time domain like any controller."""
    assert abs(speeds.v_reference_following_kt / speeds.optimal.v_launch_kt - 1) < 0.005


@pytest.mark.slow
@OPTIMUM
def test_a_solve_that_does_not_converge_is_a_failed_result_in_words(speeds):
    sol = speeds.optimal
    short = solve_optimal(OptimalCase(sol.case.flyout, sol.case.tw, sol.case.mesh, max_iter=2), sol.warm)
    assert not short.found and math.isnan(short.v_launch_kt)
    assert short.status == "maximum iterations exceeded"
    assert "IPOPT did not converge: maximum iterations exceeded" in short.reason


# --- the command line -----------------------------------------------------------------------------------

def _cli(*args):
    return subprocess.run([sys.executable, "-m", "skijump.cli", *args], capture_output=True, text=True, timeout=300)


OPTIMAL_KEYS = {"v_launch_kt_optimal", "v_launch_kt_q_optimum_alpha", "v_launch_kt_controller",
                "v_launch_kt_constant_psi", "v_launch_kt_reference_following", "iterations",
                "solver_status", "nodes", "aircraft", "tw", "ramp_deg",
                "alpha_exit_deg", "q_exit_deg_s", "max_sink_ft", "alpha_max_deg"}


@pytest.mark.slow
def test_cli_optimal_json_csv_and_plot(tmp_path):
    csv, png = tmp_path / "opt.csv", tmp_path / "opt.png"
    r = _cli("optimal", "--aircraft", "F-16", "--ramp", "12", "--nodes", "40", "--json", "--csv", str(csv),
             "--plot", str(png))
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert OPTIMAL_KEYS <= set(data)
    assert data["nodes"] == 40 and data["solver_status"] == "solve succeeded" and data["tw"] == 0.57
    bound = solve(QCase(load_aircraft("F-16"), 0.57, 12 * DEG, OptimumAlpha())).v_launch_kt
    assert data["v_launch_kt_q_optimum_alpha"] == pytest.approx(bound, rel=1e-12)
    assert bound < data["v_launch_kt_optimal"] < data["v_launch_kt_constant_psi"]
    frame = pd.read_csv(csv)
    assert list(frame.columns) == list(HISTORY_COLUMNS) and len(frame) == 40 * 3 + 1
    assert png.stat().st_size > 10_000


def test_text_says_when_the_law_is_no_bound():
    """The review's A-10 (T/W 0.34, ramp 18 deg, alpha <= 15 deg): optimal control below the optimum-alpha law's
    Q-domain speed is said in words (not "closes 444.8 % of the gap"), and constant psi = 18 deg is said to fly
    above the alpha limit."""
    from skijump.optimal_output import optimal_text
    s = {"aircraft": "A-10", "tw": 0.34, "ramp_deg": 18.0, "alpha_exit_deg": 0.0, "q_exit_deg_s": 0.0,
         "alpha_max_deg": 15.0, "max_sink_ft": 0.0, "v_launch_kt_q_optimum_alpha": 108.29, "v_launch_kt_optimal": 97.5,
         "v_launch_kt_controller": 110.71, "v_launch_kt_constant_psi": 98.11, "v_launch_kt_reference_following": 98.0,
         "solver_status": "Solve_Succeeded", "iterations": 40, "nodes": 60, "controller_max_alpha_deg": 15.0,
         "reachable_share_of_bound": (110.71 - 97.5) / (110.71 - 108.29), "t_final_s": 5.0}
    text = optimal_text(s)
    assert "%" not in text.split("\n")[-1] and "10.79 kt faster than the optimum-alpha law" in text
    assert "alpha up to about 18 deg, above the limit" in text
    s.update(v_launch_kt_optimal=109.0, reachable_share_of_bound=(110.71 - 109.0) / (110.71 - 108.29), ramp_deg=15.0)
    text = optimal_text(s)
    assert "closes 70.7% of the gap" in text and "above the limit" not in text


def test_cli_optimal_refuses_a_mesh_out_of_range_before_any_work():
    r = _cli("optimal", "--aircraft", "F-16", "--ramp", "12", "--nodes", "3")
    assert r.returncode == 2
    assert r.stderr.strip() == "skijump: error: --nodes 3 is not allowed: it must be in [4, 1000]"
