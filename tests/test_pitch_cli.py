"""The command line with the laws that set the effector (stick-fixed, scheduled): keys, the time domain
flying the same law, and bad input (exit 2) or an infeasible case (exit 3) in one line."""

import json
import subprocess
import sys

import pytest

BASE = ("--aircraft", "F-15", "--tw", "0.71", "--ramp", "15")
LAW = ("--law", "stick-fixed", "--elevator-deg", "-10", "--q-exit", "3")


def run(*args):
    return subprocess.run([sys.executable, "-m", "skijump.cli", *args], capture_output=True, text=True, timeout=300)


@pytest.mark.slow
def test_qsolve_and_launch_speed_time_agree():
    """qsolve --json has the law's keys; launch-speed --method time (the held effector, RK4 at 0.004 s) finds
    the same launch speed to 1e-6."""
    r = run("qsolve", *BASE, *LAW, "--json")
    assert r.returncode == 0, r.stderr
    q = json.loads(r.stdout)
    assert q["elevator_deg"] == -10.0 and q["q_exit_deg_s"] == 3.0 and q["psi_launch_deg"] == 15.0
    assert q["law"] == "stick-fixed" and q["feasible"]
    r = run("launch-speed", *BASE, *LAW, "--method", "time", "--dt", "0.004", "--json")
    assert r.returncode == 0, r.stderr
    t = json.loads(r.stdout)
    assert t["controller"] == "held-effector" and t["elevator_deg"] == -10.0 and t["q_exit_deg_s"] == 3.0
    assert t["v_launch_kt_sim"] == pytest.approx(q["v_launch_kt_q"], rel=1e-6)


@pytest.mark.parametrize(("args", "code", "says"), [
    (("qsolve", *BASE, "--law", "stick-fixed", "--elevator-deg", "30"), 2, "outside F-15's effector travel"),
    (("qsolve", *BASE, "--law", "stick-fixed"), 2, "needs --elevator-deg"),
    (("qsolve", *BASE, "--law", "stick-fixed", "--elevator-deg", "nan"), 2, "not a finite number"),
    (("qsolve", *BASE, "--law", "constant-psi", "--q-exit", "3"), 2, "--q-exit belongs to --law"),
    (("qsolve", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law", "stick-fixed", "--elevator-deg", "-12"),
     3, "no trim below the stall"),
    (("qsolve", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "15", "--law", "stick-fixed", "--elevator-deg", "-6"),
     3, "F falls to 0 at Q = "),
    (("simulate", *BASE, *LAW, "--controller", "ideal", "--v-exit-kt", "120"), 2, "no controller"),
    (("qfamily", "--aircraft", "F-15", "--law", "stick-fixed", "--elevator-deg", "best", "--vary", "tw",
      "--values", "0.7"), 2, "give a number"),
    (("launch-speed", *BASE, "--law", "constant-psi", "--method", "q", "--max-sink-ft", "5"), 2,
     "a sink is allowed in the Q domain for the laws that set the effector (stick-fixed, scheduled)"),
    (("qsolve", *BASE, *LAW, "--max-sink-ft", "-1"), 2, "--max-sink-ft"),
    (("qsolve", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law", "stick-fixed", "--elevator-deg", "-11",
      "--q-exit", "40"), 3, "pitches past F-4's stall limit 25 deg at Q = "),
])
def test_errors(args, code, says):
    r = run(*args)
    assert r.returncode == code, (r.returncode, r.stderr)
    assert says in r.stderr and len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert code != 3 or "nan" not in r.stderr.lower()  # an infeasible case's numbers are numbers


def test_schedule_errors(tmp_path):
    f = tmp_path / "s.csv"
    f.write_text("q,delta_deg\n0.5,-10\n0.4,-10\n")
    r = run("qsolve", *BASE, "--law", "scheduled", "--elevator-schedule", str(f))
    assert r.returncode == 2 and "strictly increasing" in r.stderr
    f.write_text("q,delta_deg\n0.3,-10\n0.5,-10\n")
    r = run("qsolve", *BASE, "--law", "scheduled", "--elevator-schedule", str(f))
    assert r.returncode == 2 and "covers Q 0.3 to 0.5" in r.stderr


def test_qfamily_over_exit_rate_and_setting():
    """qfamily --vary q-exit: a nose-up exit rate lowers the F-4's stick-fixed launch speed (the aircraft starts
    rotating towards its trim alpha at once); --vary elevator: members as the single solves."""
    r = run("qfamily", "--aircraft", "F-4", "--law", "stick-fixed", "--elevator-deg", "-7", "--vary", "q-exit",
            "--values", "0", "3", "--json")
    assert r.returncode == 0, r.stderr
    rows = json.loads(r.stdout)["rows"]
    assert [row["q_exit_deg_s"] for row in rows] == [0.0, 3.0]
    assert rows[1]["v_launch_kt_q"] < rows[0]["v_launch_kt_q"]
    r = run("qfamily", "--aircraft", "F-4", "--law", "stick-fixed", "--vary", "elevator", "--values=-7", "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["rows"][0]["v_launch_kt_q"] == pytest.approx(rows[0]["v_launch_kt_q"], rel=1e-12)
    r = run("qfamily", "--aircraft", "F-4", "--law", "constant-psi", "--vary", "elevator", "--values", "1")
    assert r.returncode == 2 and "--law stick-fixed" in r.stderr


def test_launch_speed_q_with_a_sink_allowed():
    """launch-speed --method q --max-sink-ft for stick-fixed: the launch path loses the allowed height (its sink_ft
    key; the time domain's agreement: tests/test_pitch_qdomain.py::test_sink_allowed_matches_rk4)."""
    r = run("launch-speed", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law", "stick-fixed",
            "--elevator-deg", "-7", "--method", "q", "--max-sink-ft", "5", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["method"] == "q" and s["max_sink_ft"] == 5.0 and s["sink_ft"] == pytest.approx(5.0, abs=1e-6)
    assert "sink_ft" not in json.loads(run("qsolve", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law",
                                           "constant-psi", "--json").stdout)
