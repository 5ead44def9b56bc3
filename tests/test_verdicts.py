"""Verdicts that are true of the physics (issue: outcomes, feasibility through the Q domain's turning
point, one default controller). Each numbered case of the issue, from its own command line."""

import json
import re
from dataclasses import replace

import numpy as np
import pytest

from aircraft import DEG
from aircraft.defaults import COMPLETION_HOLD_S, EXIT_HEIGHT_FT
from qdomain import ConstantPitch, OptimumAlpha, QCase, path_accels_g, solve, solve_batch
from sim import OUTCOMES, Flyout, Ideal, PitchController, Runs, faster_exits, fly_batch, fly_rk4, launch_speeds
from skijump.output import launch_speed_text
from tests.cli import run_in_process
from tests.reference_q import REPORT_AERO, solve_reference

run = run_in_process


F4_100KT = ["simulate", "--aircraft", "F-4", "--tw", "0.6", "--ramp", "12", "--law", "constant-psi",
            "--v-exit-kt", "100"]


def test_case1_an_aircraft_below_the_deck_is_not_flying_away():
    """Case 1: 174 ft below the ramp exit used to print flyaway. It comes down to the surface (60 ft below the
    exit by default): impact; with the surface far below, it sinks (theta below zero), which the sink column
    and the verdict both say."""
    for extra in ([], ["--max-sink-ft", "0"]):
        r = run(*F4_100KT, *extra, "--json")
        s = json.loads(r.stdout)
        assert r.returncode == 0 and s["outcome"] == "impact", r.stderr
        assert s["drop_below_exit_ft"] >= EXIT_HEIGHT_FT and s["min_theta_deg"] < -6
    s = json.loads(run(*F4_100KT, "--exit-height-ft", "5000", "--json").stdout)
    assert s["outcome"] == "sink" and s["sink_ft"] > 100 and s["drop_below_exit_ft"] > 100
    text = run(*F4_100KT).stdout
    assert "impact: came down to the surface 60 ft below the ramp exit" in text


def test_case1_the_sink_column_is_never_zero_beside_a_sink():
    """Just below the launch speed the sink is a few thousandths of a foot: printed as such, not as 0.00."""
    v_l = solve(QCase(*_f16_case())).v_launch_kt
    r = run("simulate", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
            "--controller", "ideal", "--v-exit-kt", f"{v_l - 0.01:.4f}")
    row = r.stdout.splitlines()[4].split()
    assert row[0] == "sink" and row[2] != "0.00" and float(row[2]) > 0, r.stdout
    assert "theta went below 0" in r.stdout


def _f16_case():
    from aircraft import load_aircraft
    return load_aircraft("F-16"), 0.57, 15 * DEG


@pytest.mark.slow
def test_case2_the_q_domain_goes_through_its_turning_point():
    """Case 2: the A-10 at T/W 0.34 on an 18 deg ramp decelerates after the exit; the Q domain used to call it
    infeasible while the time domain flew it out. Its launch speed exists, agrees with the ideal time domain
    to 1e-6 (18 and 20 deg), and the independent reference (theta as the independent variable there) to 1e-9."""
    q = run("launch-speed", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "18", "--law", "constant-psi", "--method",
            "q", "--json")
    assert q.returncode == 0, q.stderr
    v_q = json.loads(q.stdout)["v_launch_kt_q"]
    t = json.loads(run("launch-speed", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "18", "--law", "constant-psi",
                       "--method", "time", "--controller", "ideal", "--json").stdout)
    assert t["v_launch_kt_sim"] == pytest.approx(v_q, rel=1e-6) and v_q == pytest.approx(98.11, abs=0.01)
    sim = json.loads(run("simulate", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "18", "--law", "constant-psi",
                         "--controller", "ideal", "--v-exit-kt", "98.2", "--json").stdout)
    assert sim["min_theta_deg"] >= 0 and sim["outcome"] == "flyaway"


STEEP_LOW_TW = {"F-4": [(0.3, 20), (0.35, 24), (0.4, 24)], "A-10": [(0.34, 18), (0.34, 20), (0.3, 16)],
                "F-15": [(0.3, 20), (0.35, 24), (0.4, 28)], "F-16": [(0.3, 16), (0.35, 20), (0.4, 24)]}
"""Cases that decelerate after the exit, each with psi = ramp below the aircraft's stall limit."""


@pytest.mark.slow
@pytest.mark.parametrize("name", sorted(STEEP_LOW_TW))
def test_steep_ramp_low_thrust_grid_agrees_with_the_time_domain(fleet, name):
    """Steep ramps at low T/W, where the aircraft decelerates first: Q domain (through the turning point)
    against the ideal time domain (RK4 at 0.01 s) to 1e-6, and against the independent reference to 1e-9."""
    ac = fleet[name]
    for tw, ramp in STEEP_LOW_TW[name]:
        sol = solve(QCase(ac, tw, ramp * DEG, ConstantPitch()))
        assert sol.feasible and sol.path.turning and sol.accel_along_g < 0, (name, tw, ramp, sol.reason)
        ref = solve_reference(REPORT_AERO[name], tw, ramp, "constant-psi")
        assert sol.q_launch == pytest.approx(ref["q_launch"], rel=1e-9)
        assert -sol.s_launch_nd == pytest.approx(ref["s_nd"], rel=1e-8)
        found = launch_speeds(Flyout(ac, ramp * DEG, ConstantPitch(), Ideal()), [tw], dt=0.01, rel_tol=1e-10)[0]
        assert found.v_launch_kt == pytest.approx(sol.v_launch_kt, rel=1e-6), (name, tw, ramp)


@pytest.mark.slow
def test_optimum_alpha_through_the_turning_point_converges_to_the_q_domain(fleet):
    """Optimum alpha through a turning point: its alpha jumps where F first turns positive for some alpha, so
    RK4 converges to first order there. Flown at the Q-domain launch speed, the smallest theta goes to zero as
    dt halves (about halving), and the independent reference gives the same launch Q to 5e-6. The fly-outs are
    the compiled kernel's (held to the numpy engine by tests/test_kernel.py; numpy takes ~2 min for these three)."""
    ac = fleet["A-10"]
    sol = solve(QCase(ac, 0.34, 18 * DEG, OptimumAlpha()))
    assert sol.feasible and sol.path.turning
    # rtol 1e-10: the reference's launch Q moves 7e-9 (relative) from rtol 1e-9 to 1e-10, far inside 5e-6 (its
    # default 1e-12 takes ~2 min through the optimum law's alpha jump)
    ref = solve_reference(REPORT_AERO["A-10"], 0.34, 18, "optimum-alpha", rtol=1e-10)
    assert sol.q_launch == pytest.approx(ref["q_launch"], rel=5e-6)
    fo = Flyout(ac, 18 * DEG, OptimumAlpha(), Ideal(), t_max_s=14.0)
    runs = Runs.nominal(fo, [sol.v_launch_kt], 0.34)
    err = [abs(fly_batch(fo, runs, dt=dt, engine="compiled").min_theta_rad[0]) for dt in (0.01, 0.005, 0.0025)]
    assert err[2] < err[1] < err[0] and err[2] < 1e-4, err


def test_optimum_alpha_trimmed_below_alpha_max_flies_level_where_alpha_max_drags_more(fleet):
    """alpha_trim below alpha_max (the report's case (5) of 3.2.3 has 15 and 20 deg): between the two trim speeds
    the law flies level (SPEC 2: some alpha <= alpha_max gives N >= 0), though at alpha_max the drag exceeds the
    thrust there. The law once took F > 0 at alpha_max as a condition of level flight, sent such points to its N/F
    search, whose maximum is at F = 0+, and the F-15 below never got past its trim point (qsolve ran for ever).
    Checked against the independent reference (its own law from the SPEC) and the time domain (ideal controller)."""
    ac, tau = fleet["F-15"], 0.71
    law = OptimumAlpha(20 * DEG, 5 * DEG)
    q_trim = (1 - tau * np.sin(5 * DEG)) / ac.aero.coefficients(5 * DEG)[0]  # Q_trim at alpha_trim (theta 0, N 0)
    n_max, f_max = path_accels_g(ac.aero, tau, 0.0, q_trim, 20 * DEG, 0.0)
    assert n_max > 0 and f_max < 0  # alpha_max: lift to spare, drag above the thrust
    choice = law.choose(ac.aero, tau, 0.0, np.array([q_trim, 0.8 * q_trim]), np.zeros(2))
    assert choice.level.all() and choice.alpha_rad[0] == pytest.approx(5 * DEG, abs=1e-12)
    np.testing.assert_allclose(choice.normal_g, 0.0, atol=1e-12)
    assert (choice.along_g > 0.4).all()
    sol = solve(QCase(ac, tau, 15 * DEG, law))
    assert sol.feasible, sol.reason
    ref = solve_reference(REPORT_AERO["F-15"], tau, 15, "optimum-alpha", alpha_max_deg=20, alpha_trim_deg=5,
                          rtol=1e-10)
    assert sol.q_launch == pytest.approx(ref["q_launch"], rel=1e-6) and sol.q_trim == pytest.approx(ref["q_trim"])
    found = launch_speeds(Flyout(ac, 15 * DEG, law, Ideal()), [tau], dt=0.005, rel_tol=1e-7, engine="compiled")[0]
    assert found.found and found.v_launch_kt == pytest.approx(sol.v_launch_kt, rel=1e-4), (found, sol.v_launch_kt)


def test_case3_thrust_below_drag_never_flies_away():
    """Case 3: with T/W 0.01 the trim point cannot be held (thrust below drag); the completion test used to fire
    on the first step above trim speed. Now the fly-out is not a flyaway, the time domain finds no launch
    speed and the Q domain says why."""
    base = ["--aircraft", "F-16", "--tw", "0.01", "--ramp", "15", "--law", "constant-psi"]
    s = json.loads(run("simulate", *base, "--v-exit-kt", "150", "--controller", "ideal", "--json").stdout)
    assert s["outcome"] != "flyaway" and s["t_end_s"] > 1.0
    t = run("launch-speed", *base, "--method", "time", "--controller", "ideal")
    assert t.returncode == 3 and "no exit speed" in t.stderr, t.stderr
    q = run("launch-speed", *base, "--method", "q")
    assert q.returncode == 3 and "thrust below drag" in q.stderr


def test_completion_holds_for_the_stated_time(fleet):
    """A flyaway ends only after its conditions of completion (past trim speed, theta >= 0, climbing and
    accelerating) held for COMPLETION_HOLD_S: over that last stretch of the history they hold at every step."""
    ac = fleet["F-16"]
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    v = 1.03 * solve(QCase(ac, 0.57, 15 * DEG)).v_launch_kt
    res = fly_rk4(fo, Runs.nominal(fo, [v], 0.57), record=[0])
    m, h = res.metrics, res.histories[0].frame
    assert OUTCOMES[m.outcome[0]] == "flyaway"
    last = h[h["t_s"] >= m.t_end_s[0] - COMPLETION_HOLD_S + 1e-9]
    q_trim = solve(QCase(ac, 0.57, 15 * DEG)).q_trim
    assert (last["q_nd"] >= q_trim).all() and (last["theta_deg"] >= 0).all() and (last["accel_along_g"] >= 0).all()
    assert m.t_end_s[0] - m.t_trim_s[0] >= COMPLETION_HOLD_S - 1e-9


@pytest.mark.parametrize("engine", ["numpy", "compiled"])
def test_a_faster_exit_does_not_do_worse_with_optimum_alpha(fleet, engine):
    """Energy, not the method: an aircraft that leaves the ramp faster than its launch speed, with the same law,
    flies away too. Past its trim speed the optimum-alpha law used to hold alpha_trim at any theta: from well
    above the launch speed that pulled hard, zoomed and sank (the A-10 at T/W 0.34 off 18 deg: flyaway at 110
    kt, sink from about 121 kt, theta down to -12.8 deg at 150 kt). It now holds the trim point's pitch
    attitude, as constant psi does. Every aircraft at its nominal T/W off 12 and 18 deg, the law flown exactly,
    from just above the Q domain's launch speed to 1.6 times it, and the A-10 off 18 deg with the default
    controller."""
    a10 = fleet["A-10"]
    if engine == "compiled":
        cases = [QCase(fleet[name], tw, ramp * DEG, OptimumAlpha())
                 for name, tw in (("F-4", 0.52), ("A-10", 0.34), ("F-15", 0.71), ("F-16", 0.57)) for ramp in (12, 18)]
        for case, sol in zip(cases, solve_batch(cases), strict=True):
            _all_fly_away(Flyout(case.aircraft, case.ramp_rad, OptimumAlpha(), Ideal()),
                          sol.v_launch_kt * np.array([1.002, 1.05, 1.1, 1.2, 1.4, 1.6]), case.tw, engine)
    else:  # the reference is slower: the A-10 alone, around its 108.29 kt launch speed (the Q domain's)
        _all_fly_away(Flyout(a10, 18 * DEG, OptimumAlpha(), Ideal()), [108.5, 121.0, 150.0], 0.34, engine)
    _all_fly_away(Flyout(a10, 18 * DEG, OptimumAlpha()), [121.0, 150.0], 0.34, engine)


def _all_fly_away(flyout, v_exit_kt, tw, engine):
    met = fly_batch(flyout, Runs.nominal(flyout, v_exit_kt, tw), engine=engine)
    outcomes = [OUTCOMES[o] for o in met.outcome]
    assert outcomes == ["flyaway"] * len(outcomes) and np.all(met.min_theta_rad >= 0), (flyout, v_exit_kt, outcomes)


A10_STEEP_OA = ["--aircraft", "A-10", "--tw", "0.34", "--ramp", "18", "--law", "optimum-alpha", "--alpha-max", "18",
                "--alpha-trim", "10"]


def test_a_launch_speed_says_when_faster_exits_fail(fleet):
    """A launch speed is the lowest exit that passes; that faster exits pass too must be checked, not assumed. The
    A-10 at T/W 0.34 off 18 deg, optimum alpha with alpha_max 18 and alpha_trim 10 deg: the Q domain's launch speed
    (99.80 kt) is right, but from 130 kt the law holds alpha_max where no alpha accelerates, pulls up to theta 21.6
    deg, bleeds its speed and sinks to theta -9.6 deg (flown exactly, also at a step four times finer than the
    check's); from 1.25 times the trim speed it flies away. The command says so, with the default controller too;
    with the default law (alpha_trim = alpha_max) every faster exit passes."""
    summary = json.loads(run("launch-speed", *A10_STEEP_OA, "--method", "q", "--json").stdout)
    fe = summary["faster_exits"]
    assert not fe["all_fly_away"] and fe["controller"] == "ideal", fe
    assert fe["v_fail_kt_low"] < 130.0 < fe["v_fail_kt_high"] < fe["v_exit_kt_high"] and fe["failing"] >= 5
    assert "WARNING: faster exits fail" in launch_speed_text(summary)
    flyout = Flyout(fleet["A-10"], 18 * DEG, OptimumAlpha(18 * DEG, 10 * DEG), Ideal())
    met = fly_batch(flyout, Runs.nominal(flyout, [130.0, fe["v_exit_kt_high"]], 0.34), dt=0.005)
    assert [OUTCOMES[o] for o in met.outcome] == ["sink", "flyaway"] and met.min_theta_rad[0] < -5 * DEG
    # the default controller's launch speed (118.51 kt, launch-speed --method time): 130-141 kt sink there too
    controlled = faster_exits(replace(flyout, controller=PitchController()), 0.34, 118.51)
    assert not controlled.all_pass and controlled.v_pass_above_kt > 130.0
    default_law = Flyout(fleet["A-10"], 18 * DEG, OptimumAlpha(), Ideal())
    assert faster_exits(default_law, 0.34, solve(QCase(fleet["A-10"], 0.34, 18 * DEG, OptimumAlpha())).v_launch_kt
                        ).all_pass


def test_the_faster_exit_check_and_the_search_limit_at_high_thrust():
    """A launch speed below the search's 20 kt (the F-16 at T/W 2 off 30 deg: 8.57 kt in the Q domain) is checked
    like any other; at T/W 3 off 30 deg the time-domain search passes at its lowest speed, 20 kt, and says so
    rather than calling 20 kt the launch speed of slower exits it never flew."""
    q = json.loads(run("qsolve", "--aircraft", "F-16", "--tw", "2", "--ramp", "30", "--law", "optimum-alpha",
                       "--json").stdout)
    assert q["v_launch_kt_q"] < 20 and q["faster_exits"]["all_fly_away"], q["faster_exits"]
    assert q["v_launch_kt_q"] < q["faster_exits"]["v_exit_kt_low"] < 20
    r = run("launch-speed", "--aircraft", "F-16", "--tw", "3", "--ramp", "30", "--law", "optimum-alpha", "--method",
            "time", "--quiet")
    assert r.returncode == 0 and "20.00 kt is the lowest exit speed the search flies, and it passes" in r.stdout


def test_case5_one_default_controller_for_every_command_that_flies():
    base = ["--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi"]
    cmds = [["launch-speed", *base, "--method", "time"], ["simulate", *base, "--v-exit-kt", "110"],
            ["montecarlo", *base, "--margin-kt", "5", "--runs", "50", "--seed", "1", "--workers", "1"],
            ["margin", *base, "--p-fail", "0.1", "--runs", "40", "--workers", "1"]]
    for cmd in cmds:
        r = run(*cmd, "--json")
        assert r.returncode == 0 and json.loads(r.stdout)["controller"] == "default", (cmd, r.stderr)
        assert "the default of every command that flies" in " ".join(run(cmd[0], "--help").stdout.split())
    r = run("launch-speed", *base, "--method", "q", "--controller", "ideal")
    assert r.returncode == 2 and "--controller belongs to --method time" in r.stderr


def test_families_no_longer_drop_decelerating_cases(fleet):
    """Every family and figure used to leave out the cases that decelerate first: the report's ramp family of
    the A-10 (6 to 20 deg at its nominal T/W) is now whole for constant psi, and whole to 18 deg for optimum
    alpha. From 20 deg optimum alpha has no Q-domain launch speed: going back from trim it holds level flight
    where it can, and its path never climbs past 18.55 deg. That rules out the exits on that path, not the
    others, and the time domain answers for them: flying the law exactly, no exit below the trim speed flies
    away and one just above it does (it starts trimmed in speed); with the default controller, which rotates
    from alpha 0, about 111 kt does. Its search used to start at 310 kt, where fast exits climb on a long
    phugoid and time out, and found none up to 600 kt; it now starts at the trim speed. The command's answer
    says all this."""
    ac = fleet["A-10"]
    psi = solve_batch([QCase(ac, 0.34, r * DEG, ConstantPitch()) for r in range(6, 21, 2)])
    opt = solve_batch([QCase(ac, 0.34, r * DEG, OptimumAlpha()) for r in range(6, 21, 2)])
    assert all(s.feasible for s in psi) and all(s.feasible for s in opt[:-1])
    assert not opt[-1].feasible and opt[-1].misses_ramp and "at most theta = 18.55" in opt[-1].reason
    v_trim = opt[-1].v_trim_kt
    r = run("launch-speed", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "20", "--law", "optimum-alpha",
            "--method", "q")
    found = re.search(r"flown exactly in the time domain .* the lowest exit that flies away is ([0-9.]+) kt", r.stderr)
    assert r.returncode == 3 and r.stderr.count("no Q-domain launch speed") == 1 and found, r.stderr
    assert v_trim < float(found.group(1)) < 1.01 * v_trim, (found.group(1), v_trim)
    ideal = Flyout(ac, 20 * DEG, OptimumAlpha(), Ideal())
    met = fly_batch(ideal, Runs.nominal(ideal, [0.98 * v_trim, 0.995 * v_trim, 1.02 * v_trim, 1.2 * v_trim], 0.34),
                    dt=0.005)  # at a step of its own: below the trim speed none flies away, above it they do
    assert [OUTCOMES[o] == "flyaway" for o in met.outcome] == [False, False, True, True], met.outcome
    controlled = launch_speeds(Flyout(ac, 20 * DEG, OptimumAlpha(), PitchController()), [0.34])[0]
    assert controlled.found and 105 < controlled.v_launch_kt < v_trim, controlled.v_launch_kt


def _trim_along_g_closed_form(ac, tw, psi_rad):
    """F at the constant-psi trim point from the report's analytic polar, written out: level flight (theta 0,
    alpha = psi), Q_trim = (1 - tau sin(psi + alpha_e)) / C_L(psi), F = tau cos(psi + alpha_e) - C_D(psi) Q_trim."""
    a = ac.aero
    cl = a.cl_alpha_per_deg * (psi_rad / DEG - a.alpha_zero_lift_deg)
    cd = a.cd0 + a.k_induced * cl * cl
    ae = ac.thrust_angle_rad
    q_trim = (1.0 - tw * np.sin(psi_rad + ae)) / cl
    return tw * np.cos(psi_rad + ae) - cd * q_trim


@pytest.mark.parametrize("engine", ["numpy", "compiled"])
def test_no_flyaway_where_the_trim_point_cannot_be_held(fleet, engine):
    """The F-16 at T/W 0.238 on a 15 deg ramp, constant psi: thrust is just below drag at the trim point
    (F_trim = -0.00063 g, written out from the report's polar; the Q domain calls it infeasible). Launched above
    the trim speed it looks for seconds like a steady climb (|F|, |N| small, T > D at its momentary alpha),
    which used to complete as a flyaway; flown on, it settles into a shallow descent. No exit speed flies it away,
    and the launch-speed search says why."""
    ac, tw = fleet["F-16"], 0.238
    f_trim = _trim_along_g_closed_form(ac, tw, 15 * DEG)
    assert -1e-3 < f_trim < 0
    sol = solve(QCase(ac, tw, 15 * DEG, ConstantPitch()))
    assert not sol.feasible and "thrust below drag" in sol.reason
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), Ideal(), t_max_s=120.0)
    met = fly_batch(fo, Runs.nominal(fo, [146.1, 160.0, 200.0], tw), engine=engine)
    outcomes = [OUTCOMES[o] for o in met.outcome]
    assert "flyaway" not in outcomes, outcomes
    # near the trim speed it does come down within the 2 minutes: the verdict is the physics, not the rule
    assert outcomes[:2] == ["sink", "sink"] and np.all(met.min_theta_rad[:2] < 0)
    found = launch_speeds(Flyout(ac, 15 * DEG, ConstantPitch(), Ideal()), [tw, 0.57], engine=engine)
    assert not found[0].found and "thrust below drag at the trim point" in found[0].reason
    assert found[1].found  # the rule does not touch a case that trims


@pytest.mark.parametrize("engine", ["numpy", "compiled"])
def test_with_no_sink_allowed_flyaway_means_theta_never_below_zero(fleet, engine):
    """With no sink allowed (the report's criterion: theta never below zero) the outcome and the pass mark are one
    rule: a fly-out whose theta dips below zero for too short a time to lose a measurable height (the F-16 at
    106.26039 kt, theta down to -1.2e-6 deg) is a sink, not a flyaway. Runs straddling the launch speed."""
    ac = fleet["F-16"]
    fo = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    v = np.concatenate([[106.26039], np.linspace(106.0, 106.6, 61)])
    met = fly_batch(fo, Runs.nominal(fo, v, 0.57), engine=engine)
    flyaway = np.array([OUTCOMES[o] == "flyaway" for o in met.outcome])
    assert 0 < flyaway.sum() < v.size
    assert met.min_theta_rad[0] < 0 and not flyaway[0]
    np.testing.assert_array_equal(flyaway, met.min_theta_rad >= 0)
