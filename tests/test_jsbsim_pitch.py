"""JSBSim flies the laws that set the effector (issue 14): the stick-fixed setting (and a schedule in Q) held
in the generated model, no controller and nothing written to the effector during the run, the aircraft's own
pitching moment (eq 2.4) integrated by JSBSim. Its launch speed must be within 0.05 % of the Q-domain solution
of eq 2.28 with (2.21): an independent integrator (JSBSim's own Euler / Adams-Bashforth, at its default step)
of the same equations, in sim's world (flat non-rotating planet with g = 32.174 ft/s^2, constant density).

The 0.05 % is the issue's; the differences seen are given in validation/notes/jsbsim.md. That the check can
fail: the Q domain moves by more than 0.05 % when the setting moves by a quarter degree or the exit rate by
1 deg/s (checked here), so a JSBSim model that held the wrong setting or started at the wrong pitch rate
would not pass.
"""

import json
import re
from dataclasses import replace

import numpy as np
import pytest

from aircraft import DEG, InputError, load_aircraft
from qdomain import QCase, make_law, solve, solve_batch
from qdomain.effector import StickFixed
from tests.cli import run_in_process
from validation.jsbsim.compare import STICK_FIXED_CASES, flyout_of, stick_fixed_rows
from validation.jsbsim.fly import JSBSIM_NEAR_BRACKETING, JsbsimSetup, SessionPool, fly, launch_speed, model_files
from validation.jsbsim.model import DELTA_PROPERTY, Q_PROPERTY, SCHEDULED_DELTA_PROPERTY, Planet

pytestmark = pytest.mark.jsbsim

REL = 5e-4  # the agreement: JSBSim's launch speed within 0.05 % of the Q domain's

CASES = STICK_FIXED_CASES  # two settings and rates on the F-4 and the F-15 (table C_m), the A-10, the F-16
SHIFT_ELEVATOR_DEG = 0.25
SHIFT_Q_EXIT_DEG_S = 1.0


@pytest.fixture(scope="module")
def rows():
    return stick_fixed_rows(CASES)


@pytest.mark.slow
def test_stick_fixed_launch_speed_within_0p05_percent_of_q_domain(rows):
    """Every case: JSBSim's launch speed (effector held in the model) within 0.05 % of the Q domain's."""
    assert list(rows["aircraft"]) == [c.aircraft for c in CASES]
    assert (rows["reason"] == "").all(), rows["reason"].tolist()
    for _, r in rows.iterrows():
        assert abs(r["launch_rel_diff_jsbsim_vs_q"]) < REL, r.to_dict()
        assert r["launch_rel_diff_jsbsim_vs_q"] == pytest.approx(r["v_launch_kt_jsbsim"] / r["v_launch_kt_q"] - 1)


@pytest.mark.slow
def test_the_comparison_can_fail(rows):
    """The check above fails for a JSBSim that integrates less well, or for a wrong setting or exit rate:
    the F-15 case flown with JSBSim's default rectangular Euler for the angular rates and the attitude is
    +5.4e-4 from the Q domain at JSBSim's default step (outside 0.05 %) and half that at half the step (its
    first-order error); and the Q domain a quarter degree or 1 deg/s away is further than 0.05 % from JSBSim's
    launch speed for the F-4 and the F-15 (a model that held another setting or started at another pitch rate
    would fail)."""
    case = CASES[3]
    ac = load_aircraft(case.aircraft)
    row = rows.iloc[3]
    flyout = flyout_of(ac, case.ramp_deg * DEG, StickFixed(case.elevator_deg * DEG, 0.0, case.q_exit_deg_s * DEG))
    euler = [launch_speed(flyout, case.tw, row["v_launch_kt_q"], JsbsimSetup(dt_s=dt), rel_tol=1e-4,
                          bracketing=JSBSIM_NEAR_BRACKETING).v_launch_kt / row["v_launch_kt_q"] - 1
             for dt in (1 / 120, 1 / 240)]
    assert euler[0] > REL > euler[1] > 0, euler
    assert euler[1] == pytest.approx(euler[0] / 2, rel=0.1)
    shifted = []
    for c in (CASES[0], CASES[3]):
        ac = load_aircraft(c.aircraft)
        for d, q in ((SHIFT_ELEVATOR_DEG, 0.0), (0.0, SHIFT_Q_EXIT_DEG_S)):
            shifted.append(QCase(ac, c.tw, c.ramp_deg * DEG, StickFixed((c.elevator_deg + d) * DEG, 0.0,
                                                                        (c.q_exit_deg_s + q) * DEG)))
    v = np.array([s.v_launch_kt for s in solve_batch(shifted)]).reshape(2, 2)
    v_js = rows["v_launch_kt_jsbsim"].to_numpy()[[0, 3], None]
    assert np.all(np.abs(v / v_js - 1) > REL), v / v_js - 1


def test_effector_is_held_in_the_model_and_sessions_are_reused():
    """The F-15 (tabulated C_m) at a setting: after a fly-out JSBSim's effector property is still the setting
    (nothing wrote it), JSBSim's pitching moment in flight is C_m(alpha, delta, qhat) of the aircraft file at
    that setting and at that step's own pitch rate and airspeed, the fly-out started at the exit attitude and
    pitch rate; and a reused JSBSim instance flies the same fly-out as a fresh one, to rounding."""
    ac = load_aircraft("F-15")
    law = StickFixed(-12.0 * DEG, 1.0 * DEG, 2.0 * DEG)
    flyout = flyout_of(ac, 15 * DEG, law)
    pool, setup = SessionPool(), JsbsimSetup.of(flyout)
    first = fly(flyout, [100.0, 104.0], 0.71, setup, record=True, pool=pool)
    again = fly(flyout, [104.0, 100.0], 0.71, setup, record=True, pool=pool)
    assert pool.created == 2
    for a, b in ((first[0], again[1]), (first[1], again[0])):  # the same to rounding (1e-14 seen)
        assert a.steps == b.steps
        scale = a.history.abs().max() + 1.0
        assert ((a.history - b.history).abs().max() / scale).max() < 1e-12
    h = first[1].history
    assert np.all(h["delta_deg"] == -12.0)
    assert h["q_deg_s"].iloc[0] == pytest.approx(2.0, abs=1e-12)
    assert h["psi_deg"].iloc[0] == pytest.approx(16.0, abs=1e-9)
    assert h["theta_deg"].iloc[0] == pytest.approx(15.0, abs=1e-9)
    ses = pool.take(model_files(flyout, Planet.flat()), setup, 1)[0]  # the last one flown
    assert ses.get(DELTA_PROPERTY) == pytest.approx(-12.0 * DEG, abs=0.0)
    # JSBSim's own moment coefficient in flight against the file's model, at the state JSBSim flies
    alpha = ses.get("aero/alpha-rad")
    qhat = ses.get("velocities/q-aero-rad_sec") * ac.mean_chord_ft / (2 * ses.get("velocities/vt-fps"))
    qbar_sc = ses.get("aero/qbar-psf") * ac.wing_area_ft2 * ac.mean_chord_ft
    assert abs(qhat) > 1e-5 and alpha != 0.0
    assert ses.get("moments/m-aero-lbsft") / qbar_sc == pytest.approx(
        float(ac.pitch.moment.cm(alpha, -12.0 * DEG, qhat)), abs=1e-12)


def test_scheduled_effector_follows_q_in_the_model(tmp_path):
    """The F-4 with a schedule in Q: at every step JSBSim's effector is the law's delta(Q) at the Q of JSBSim's
    state to 1e-10 rad (JSBSim's own Q, qbar S / W from its airspeed, differs by rounding), and the JSBSim
    launch speed is within 0.05 % of the Q domain's."""
    f = tmp_path / "s.csv"
    f.write_text("q,delta_deg\n0.05,-8.0\n0.4,-6.5\n2.0,-5.0\n")
    ac = load_aircraft("F-4")
    sol = solve(QCase(ac, 0.52, 15 * DEG, make_law("scheduled", elevator_schedule=f, q_exit_deg_s=2.0)))
    assert sol.feasible, sol.reason
    flyout = flyout_of(ac, 15 * DEG, sol.case.law)
    pool, setup = SessionPool(), JsbsimSetup.of(flyout)
    flight = fly(flyout, [sol.v_launch_kt * 1.001], 0.52, setup, record=True, pool=pool)[0]
    h = flight.history
    want = sol.case.law.effector_rad(h["q_nd"].to_numpy())  # at the Q read back from JSBSim's state
    assert np.max(np.abs(h["delta_deg"].to_numpy() * DEG - want)) < 1e-10
    assert h["delta_deg"].max() - h["delta_deg"].min() > 0.5  # the schedule moved the effector (0.72 deg)
    ses = pool.take(model_files(flyout, Planet.flat()), setup, 1)[0]  # the last one flown
    assert ses.get(Q_PROPERTY) == pytest.approx(h["q_nd"].iloc[-1], rel=1e-9)  # JSBSim: from its airspeed
    assert ses.get(SCHEDULED_DELTA_PROPERTY) == pytest.approx(h["delta_deg"].iloc[-1] * DEG, abs=1e-15)
    found = launch_speed(flyout, 0.52, sol.v_launch_kt, setup, rel_tol=1e-4, bracketing=JSBSIM_NEAR_BRACKETING,
                         pool=pool)
    assert found.found, found.reason
    assert abs(found.v_launch_kt / sol.v_launch_kt - 1) < REL, (found.v_launch_kt, sol.v_launch_kt)


def test_rows_reject_bad_input():
    """No pitch data, a setting outside the travel: InputError naming what is wrong, before JSBSim starts."""
    f4 = load_aircraft("F-4")
    with pytest.raises(InputError, match=r"has no \[pitch\] section"):
        stick_fixed_rows([(replace(f4, pitch=None), -5.0, 0.0)])
    with pytest.raises(InputError, match=r"outside F-4's effector travel: allowed \[-20.05, 17.19\] deg"):
        stick_fixed_rows([("F-4", -40.0, 0.0)])


def _cli(capsys, *argv):
    done = run_in_process(*argv)
    return done.returncode, done.stdout, done.stderr


BASE = ["crosscheck", "jsbsim", "--tw", "0.57", "--ramp", "15", "--quiet"]


def test_cli_bad_input_and_infeasible(capsys, tmp_path):
    """Exit 2 with one line for no pitch data and a setting outside the travel; exit 3 for an infeasible
    case (the F-16 at -15 deg has no moment trim below the stall)."""
    text = (load_aircraft("F-16").path).read_text(encoding="utf-8")
    no_pitch = tmp_path / "nopitch.toml"
    no_pitch.write_text(re.sub(r"\n\[pitch\].*?(?=\n\[gear)", "\n", text, flags=re.S), encoding="utf-8")
    code, out, err = _cli(capsys, *BASE, "--aircraft", str(no_pitch), "--law", "stick-fixed", "--elevator-deg", "-2")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "[pitch]" in err, err
    code, out, err = _cli(capsys, *BASE, "--aircraft", "F-16", "--law", "stick-fixed", "--elevator-deg", "30")
    assert code == 2 and len(err.strip().splitlines()) == 1 and "allowed [-25, 25] deg" in err, err
    code, out, err = _cli(capsys, *BASE, "--aircraft", "F-16", "--law", "constant-psi", "--q-exit", "2")
    assert code == 2 and "--q-exit belongs to --law scheduled or stick-fixed" in err, err
    code, out, err = _cli(capsys, *BASE, "--aircraft", "F-16", "--law", "stick-fixed", "--elevator-deg", "-15")
    assert code == 3 and len(err.strip().splitlines()) == 1 and "infeasible: no moment trim" in err, err


@pytest.mark.slow
def test_cli_stick_fixed_json(capsys):
    """`crosscheck jsbsim --law stick-fixed`: the JSON has the stick-fixed keys and echoes its inputs, and
    JSBSim, sim and the Q domain agree on the launch speed."""
    code, out, err = _cli(capsys, *BASE, "--aircraft", "F-16", "--law", "stick-fixed", "--elevator-deg", "-2.2",
                          "--q-exit", "3", "--alpha-exit", "0.5", "--json")
    assert code == 0, err
    data = json.loads(out)
    assert data["elevator_deg"] == -2.2 and data["q_exit_deg_s"] == 3.0 and data["alpha_exit_deg"] == 0.5
    assert data["psi_launch_deg"] == 15.5
    inputs = data["inputs"]
    assert inputs["elevator_deg"] == "-2.2" and inputs["q_exit_deg_s"] == 3.0 and inputs["alpha_exit_deg"] == 0.5
    assert inputs["law"] == "stick-fixed"
    assert abs(data["launch_rel_diff_jsbsim_vs_q"]) < REL
    assert abs(data["v_launch_kt_sim"] / data["v_launch_kt_q"] - 1) < 1e-6
    assert "the effector is in the JSBSim model" in data["controller"]
    assert data["jsbsim"]["integrators"]["rate/rotational"] == 3  # Adams-Bashforth 2 (PITCH_DYNAMICS_INTEGRATORS)
