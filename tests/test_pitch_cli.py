"""The command line with the laws that set the effector (stick-fixed, scheduled): keys, the time domain
flying the same law, and bad input (exit 2) or an infeasible case (exit 3) in one line."""

import json

import pytest

from tests.cli import run_in_process

BASE = ("--aircraft", "F-15", "--tw", "0.71", "--ramp", "15")
LAW = ("--law", "stick-fixed", "--elevator-deg", "-10", "--q-exit", "3")


run = run_in_process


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
    # qfamily's sink allowance: its own error (not one of a member of --values), before any member is solved
    (("qfamily", "--aircraft", "F-15", "--law", "stick-fixed", "--vary", "elevator", "--values", "-10",
      "--max-sink-ft", "-1"), 2, "error: --max-sink-ft -1 ft is not allowed: it must be in [0, 10000] ft"),
    (("qfamily", "--aircraft", "F-15", "--law", "constant-psi", "--vary", "tw", "--values", "0.7",
      "--max-sink-ft", "5"), 2, "error: --max-sink-ft 5 ft: law constant-psi's Q-domain solution runs back"),
    (("qfamily", "--aircraft", "F-15", "--law", "stick-fixed", "--vary", "elevator", "--values", "-10",
      "--max-sink-ft", "inf"), 2, "not a finite number"),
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


SCHEDULES = {  # a schedule file, and what the one-line refusal says is allowed
    "q,delta_deg\n0.3,-5\n0.3,-5\n": "q must be strictly increasing (row 2: 0.3 after 0.3)",
    "q,delta_deg\n0.5,-5\n0.3,-5\n": "q must be strictly increasing (row 2: 0.3 after 0.5)",
    "q,delta_deg\n0.3,nan\n0.5,-5\n": "row 1 is not finite; allowed finite numbers",
    "q,delta_deg\n0.3,-5\ninf,-5\n": "row 2 is not finite; allowed finite numbers",
    "q,delta_deg\n-0.1,-5\n0.5,-5\n": "q must be > 0",
    "q,delta_deg\n0.1,-5\n": "1 rows; allowed 2 to 10,000",
    "q,d\n0.1,-5\n0.5,-5\n": "the first line must be the header q,delta_deg",
    "q,delta_deg\n0.1,-5,3\n0.5,-5\n": "every row must be two numbers q,delta_deg",
    "q,delta_deg\n0.01,-5\n5.0,-40\n": "-40 deg in '{}' is outside F-15's effector travel: allowed [-26, 15] deg",
}


def _main(capsys, argv):
    from skijump.cli import main
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    return code, capsys.readouterr().err


@pytest.mark.parametrize("text", list(SCHEDULES))
def test_bad_schedule_is_refused(capsys, tmp_path, text):
    """Each bad --elevator-schedule: exit 2, one line naming the file and what is allowed, before any solve."""
    f = tmp_path / "s.csv"
    f.write_text(text)
    code, err = _main(capsys, ["qsolve", *BASE, "--law", "scheduled", "--elevator-schedule", str(f)])
    assert code == 2 and SCHEDULES[text].format(f) in err and len(err.strip().splitlines()) == 1, err


@pytest.mark.parametrize(("args", "says"), [
    (("--law", "scheduled", "--elevator-schedule", "missing.csv"), "'missing.csv' cannot be read"),
    (("--law", "stick-fixed", "--elevator-deg", "-27"), "-27 deg is outside F-15's effector travel: allowed [-26, 15]"),
    (("--law", "stick-fixed", "--elevator-deg", "inf"), "'inf' is not a finite number"),
    (("--law", "stick-fixed", "--elevator-deg", "-10", "--q-exit", "nan"), "'nan' is not a finite number"),
    (("--law", "stick-fixed", "--elevator-deg", "-10", "--q-exit", "200"), "must be in [-100, 100] deg/s"),
    (("--law", "stick-fixed", "--elevator-deg", "-10", "--alpha-exit", "-20"),
     "must be in [-10, 30] deg; alpha at the exit must lie inside F-15's aerodynamic data"),
])
def test_bad_effector_input_is_refused(capsys, args, says):
    code, err = _main(capsys, ["qsolve", *BASE, *args])
    assert code == 2 and says in err and len(err.strip().splitlines()) == 1, err


def test_qfamily_with_a_sink_allowed_matches_rk4():
    """qfamily --max-sink-ft: each member's launch speed is bracketed to 1e-6 by the RK4 fly-out with the same
    allowance (the held effector, dt 0.004 s: 1e-6 below fails, 1e-6 above passes), its path sinks the allowed
    5 ft, and it is below the no-sink family's; the table says the criterion and shows each sink."""
    from aircraft import DEG, load_aircraft
    from qdomain.effector import StickFixed
    from sim import Flyout, HeldEffector, Runs, fly
    from sim.monitor import pass_margin

    family = ("qfamily", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law", "stick-fixed", "--q-exit", "3",
              "--vary", "elevator", "--values", "-9", "-7")
    sink, plain = (run(*family, *extra, "--json") for extra in (("--max-sink-ft", "5"), ()))
    assert sink.returncode == 0 and plain.returncode == 0, sink.stderr + plain.stderr
    rows, no_sink = json.loads(sink.stdout)["rows"], json.loads(plain.stdout)["rows"]
    assert [r["elevator_deg"] for r in rows] == [-9.0, -7.0] and all(r["feasible"] for r in rows)
    ac = load_aircraft("F-4")
    for row, base in zip(rows, no_sink, strict=True):
        assert row["sink_ft"] == pytest.approx(5.0, abs=1e-6) and row["v_launch_kt_q"] < base["v_launch_kt_q"]
        law = StickFixed(row["elevator_deg"] * DEG, 0.0, 3 * DEG)
        flyout = Flyout(ac, 15 * DEG, law, HeldEffector(), 0.0, 3 * DEG, t_max_s=40.0, max_sink_ft=5.0)
        v = row["v_launch_kt_q"]
        m = fly(flyout, Runs.nominal(flyout, [v * (1 - 1e-6), v * (1 + 1e-6)], 0.52), dt=0.004).metrics
        assert list(pass_margin(m, 5.0) >= 0) == [False, True], (m.outcome, m.sink_ft)
    text = run(*family, "--max-sink-ft", "5")
    assert text.returncode == 0 and "sink at most 5 ft" in text.stdout and "sink (ft)" in text.stdout
