"""The command line, run as a user runs it: a subprocess, its output, its exit status."""

import json

import pandas as pd
import pytest

from aircraft import shipped_aircraft_files
from tests.cli import run_in_process
from tests.keys import not_in_vocabulary

run = run_in_process


QSOLVE_KEYS = {"aircraft", "law", "tw", "ramp_deg", "q_trim", "q_launch", "v_trim_kt", "v_launch_kt_q",
               "alpha_launch_deg", "accel_along_g", "accel_normal_g", "dtheta_dq"}


def test_qsolve_json_and_csv(tmp_path):
    out = tmp_path / "path.csv"
    r = run("qsolve", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "optimum-alpha", "--json",
            "--csv", str(out))
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert QSOLVE_KEYS <= set(data)
    assert data["alpha_launch_deg"] == 15.0 and data["ramp_deg"] == 15.0
    assert 0.26 < data["q_launch"] < 0.28
    path = pd.read_csv(out)
    assert {"q_nd", "v_kt", "theta_deg", "alpha_deg", "psi_deg", "accel_along_g", "accel_normal_g", "dtheta_dq",
            "distance_ft", "x_ft", "h_ft", "t_s"} <= set(path.columns)
    assert path["theta_deg"].iloc[0] == pytest.approx(15.0) and path["theta_deg"].iloc[-1] == 0.0
    assert path["q_nd"].iloc[0] == pytest.approx(data["q_launch"], rel=1e-9)  # CSV keeps 10 digits
    # measured from the launch, the launch row is at the origin exactly (it read 1e-13 ft, the launch point's
    # interpolated position against its own row)
    assert (path[["distance_ft", "x_ft", "h_ft", "t_s"]].iloc[0] == 0.0).all()
    assert path["distance_ft"].iloc[-1] == pytest.approx(data["distance_to_trim_ft"], rel=1e-9)
    assert not list(tmp_path.glob("*.part"))


def test_qsolve_text_has_units():
    r = run("qsolve", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "12", "--law", "constant-psi",
            "--altitude-ft", "3000", "--temp-offset-c", "15", "--weight-lb", "30000")
    assert r.returncode == 0, r.stderr
    for unit in ("TAS (kt)", "alpha (deg)", "(g)", "dtheta/dQ (rad)", "ft", " s"):
        assert unit in r.stdout
    assert "weight 30,000 lb" in r.stdout and "ISA+15 C" in r.stdout


def test_qfamily_tw_and_ramp(tmp_path):
    out = tmp_path / "fam.csv"
    r = run("qfamily", "--aircraft", "A-10", "--law", "constant-psi", "--vary", "ramp", "--values", "6:20:2",
            "--csv", str(out))
    assert r.returncode == 0, r.stderr
    fam = pd.read_csv(out)
    assert list(fam["ramp_deg"]) == [6, 8, 10, 12, 14, 16, 18, 20]
    # The A-10 at T/W 0.34 decelerates after an 18 or 20 deg ramp before it accelerates to trim: the exact
    # solution goes through that turning point (F < 0 at launch) instead of calling the case infeasible.
    assert fam["feasible"].all()
    assert (fam["accel_along_g"][fam["ramp_deg"] >= 18] < 0).all() and (fam["accel_along_g"][:6] > 0).all()
    r = run("qfamily", "--aircraft", "A-10", "--law", "constant-psi", "--vary", "ramp", "--values", "20", "22")
    assert "above A-10's stall limit 20 deg" in r.stdout  # a case that truly cannot fly out: a row with its reason
    r = run("qfamily", "--aircraft", "F-15", "--law", "constant-psi", "--vary", "tw", "--values", "0.2", "0.3")
    assert "thrust below drag" in r.stdout
    r = run("qfamily", "--aircraft", "F-15", "--law", "optimum-alpha", "--vary", "tw", "--values", "0.6", "1.0",
            "2.0", "--json")
    rows = json.loads(r.stdout)["rows"]
    assert [row["tw"] for row in rows] == [0.6, 1.0, 2.0] and all(row["ramp_deg"] == 15 for row in rows)
    assert rows[0]["q_launch"] > rows[1]["q_launch"] > rows[2]["q_launch"]


def test_demo_prints_the_headline_table():
    r = run("demo", "--no-report")  # the report it then writes is tested in test_report.py
    assert r.returncode == 0, r.stderr
    for name in ("F-4", "A-10", "F-15", "F-16"):
        assert name in r.stdout
    assert "TAS launch (kt)" in r.stdout and r.stdout.count("  optimum-alpha  ") == 4


@pytest.fixture
def broken_file(tmp_path):
    path = tmp_path / "broken.toml"
    path.write_text(shipped_aircraft_files()["f16"].read_text().replace("cd0 = { value = 0.070,",
                                                                         "cd0 = { value = -1,"))
    return str(path)


BASE = ["qsolve", "--tw", "0.7", "--ramp", "15", "--law", "constant-psi"]


@pytest.mark.parametrize("args, status, message", [
    (["qsolve", "--aircraft", "F-22", "--tw", "0.7", "--ramp", "15", "--law", "constant-psi"], 2,
     "unknown aircraft 'F-22'"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0", "--ramp", "15", "--law", "constant-psi"], 2,
     "--tw 0 is not allowed: it must be in (0, 10]"),
    (["qsolve", "--aircraft", "F-15", "--tw", "-0.5", "--ramp", "15", "--law", "constant-psi"], 2,
     "--tw -0.5 is not allowed"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.7", "--ramp", "60", "--law", "constant-psi"], 2,
     "--ramp 60 deg is not allowed: it must be in (0, 60) deg"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.7", "--ramp", "0", "--law", "constant-psi"], 2,
     "--ramp 0 deg is not allowed"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.7", "--ramp", "15", "--law", "optimum-alpha", "--alpha-trim",
      "18"], 2, "--alpha-trim 18 deg is above --alpha-max 15 deg"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.2", "--ramp", "15", "--law", "constant-psi"], 3,
     "(thrust below drag): the aircraft cannot accelerate to trim"),
    (["qsolve", "--aircraft", "F-15", "--tw", "abc", "--ramp", "15", "--law", "constant-psi"], 2,
     "--tw: 'abc' is not a number (see skijump qsolve --help)"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.7", "--ramp", "15", "--law", "fast"], 2,
     "--law: invalid choice: 'fast'"),
    (["qsolve", "--aircraft", "F-15", "--tw", "0.7", "--ramp", "15", "--law", "constant-psi", "--alpha-max", "20"],
     2, "--alpha-max belongs to --law optimum-alpha"),
    (["qfamily", "--aircraft", "F-15", "--law", "constant-psi", "--vary", "tw", "--values", "1:0:0.1"], 2,
     "needs STEP > 0 and STOP >= START"),
])
def test_bad_input_one_line_and_status(args, status, message):
    for as_json in (False, True):
        r = run(*args, *(["--json"] if as_json else []))
        assert r.returncode == status, (args, r.stderr)
        lines = r.stderr.strip().splitlines()
        assert len(lines) == 1 and message in lines[0], r.stderr
        assert "Traceback" not in r.stderr
        if as_json:
            assert message in json.loads(r.stdout)["error"]
        else:
            assert r.stdout == ""


def test_broken_aircraft_file_names_the_field(broken_file, tmp_path):
    out = tmp_path / "never.csv"
    r = run("qsolve", "--aircraft", broken_file, "--tw", "0.7", "--ramp", "15", "--law", "constant-psi", "--json",
            "--csv", str(out))
    assert r.returncode == 2
    assert "aero.cd0: value -1 out of range: allowed >= 0" in json.loads(r.stdout)["error"]
    assert not out.exists()


def test_infeasible_case_writes_no_csv(tmp_path):
    out = tmp_path / "never.csv"
    r = run("qsolve", "--aircraft", "F-15", "--tw", "0.2", "--ramp", "15", "--law", "constant-psi", "--csv", str(out))
    assert r.returncode == 3 and not out.exists() and not list(tmp_path.iterdir())


SIM_KEYS = {"min_theta_deg", "sink_ft", "max_alpha_deg", "max_nz_g", "t_trim_s", "outcome"}


def test_simulate_json_csv_plot(tmp_path):
    csv, png = tmp_path / "h.csv", tmp_path / "h.png"
    r = run("simulate", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
            "--v-exit-kt", "110", "--json", "--csv", str(csv), "--plot", str(png))
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert SIM_KEYS <= set(data) and data["outcome"] == "flyaway" and data["min_theta_deg"] > 0
    hist = pd.read_csv(csv)
    assert {"t_s", "h_ft", "theta_deg", "alpha_deg", "psi_deg", "v_kt", "accel_along_g", "accel_normal_g"} <= set(
        hist.columns)
    assert hist["theta_deg"].iloc[0] == pytest.approx(15.0)
    assert png.stat().st_size > 20000 and png.read_bytes()[:4] == b"\x89PNG"
    r = run("simulate", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "optimum-alpha",
            "--v-exit-kt", "95", "--controller", "ideal", "--integrator", "dop853")
    assert r.returncode == 0 and "sink (ft)" in r.stdout and "sink" in r.stdout


@pytest.mark.slow
def test_launch_speed_q_and_time():
    base = ["launch-speed", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi", "--json"]
    q = json.loads(run(*base, "--method", "q").stdout)
    t = json.loads(run(*base, "--method", "time", "--controller", "ideal").stdout)
    d = json.loads(run(*base, "--method", "time").stdout)  # the default controller, as every command that flies
    for data in (q, t, d):
        assert {"method", "q_launch"} <= set(data)
    assert q["method"] == "q" and t["method"] == "time" and d["controller"] == "default"
    assert t["v_launch_kt_sim"] == pytest.approx(q["v_launch_kt_q"], rel=1e-6)
    assert 0 < d["v_launch_kt_sim"] / q["v_launch_kt_q"] - 1 < 5e-3
    sink = json.loads(run(*base, "--method", "time", "--max-sink-ft", "5").stdout)
    assert sink["v_launch_kt_sim"] < t["v_launch_kt_sim"]


@pytest.fixture
def no_pitch_file(tmp_path):
    text = shipped_aircraft_files()["f16"].read_text()
    path = tmp_path / "nopitch.toml"
    path.write_text(text[:text.index("[pitch]")])
    return str(path)


@pytest.mark.parametrize("extra, message", [
    (["--v-exit-kt", "0"], "--v-exit-kt 0 kt is not allowed: it must be in (0, 1000] kt"),
    (["--v-exit-kt", "-20"], "--v-exit-kt -20 kt is not allowed"),
    (["--v-exit-kt", "100", "--controller", "pid"], "skijump: error: --controller: invalid choice: 'pid'"),
    (["--v-exit-kt", "100", "--dt", "0.5"], "--dt 0.5 s is not allowed: it must be in [0.0001, 0.1] s"),
    (["--v-exit-kt", "100", "--thrust-model", "table", "--aircraft", "F-15"], "has no propulsion.thrust_table"),
])
def test_simulate_bad_input(extra, message):
    r = run("simulate", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi", *extra)
    assert r.returncode == 2 and message in r.stderr and len(r.stderr.strip().splitlines()) == 1
    assert "Traceback" not in r.stderr


def test_default_controller_needs_pitch_data(no_pitch_file):
    r = run("simulate", "--aircraft", no_pitch_file, "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
            "--v-exit-kt", "110", "--json")
    assert r.returncode == 2
    assert "has no pitch data" in json.loads(r.stdout)["error"] and "use the ideal controller" in r.stderr
    ok = run("simulate", "--aircraft", no_pitch_file, "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
             "--v-exit-kt", "110", "--controller", "ideal")
    assert ok.returncode == 0, ok.stderr


def test_launch_speed_bad_combinations():
    base = ["launch-speed", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi"]
    r = run(*base, "--method", "q", "--max-sink-ft", "3")
    assert r.returncode == 2 and "runs back from its trim point" in r.stderr
    assert "launch-speed --method time" in r.stderr
    r = run(*base, "--method", "time", "--max-sink-ft", "-1")
    assert r.returncode == 2 and "--max-sink-ft -1 ft is not allowed: it must be in [0, 10000] ft" in r.stderr


FLY = ["--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi"]


@pytest.mark.parametrize("argv, message", [
    (["simulate", *FLY, "--v-exit-kt", "110", "--integrator", "dop853", "--dt", "0.05"],
     "--integrator dop853 chooses its own steps (adaptive, to a tolerance): --dt is the RK4 step and conflicts"),
    (["launch-speed", *FLY, "--method", "time", "--integrator", "dop853", "--dt", "0.01"],
     "--integrator dop853 chooses its own steps"),
    (["montecarlo", *FLY, "--margin-kt", "5", "--runs", "20", "--seed", "1", "--integrator", "dop853"],
     "--integrator dop853: montecarlo flies its runs in RK4 batches (step --dt)"),
    (["margin", *FLY, "--p-fail", "0.1", "--runs", "40", "--integrator", "dop853"],
     "--integrator dop853: margin flies its runs in RK4 batches"),
    (["qfamily", "--aircraft", "F-16", "--law", "stick-fixed", "--vary", "elevator", "--values=-5:5:5",
      "--elevator-deg", "3"], "--vary elevator takes its settings from --values; do not give --elevator-deg"),
    (["qfamily", "--aircraft", "F-16", "--law", "stick-fixed", "--vary", "elevator", "--values=-5:5:5",
      "--elevator-deg", "best"], "do not give --elevator-deg"),
])
def test_contradictory_flags_are_refused(argv, message):
    """A flag the command would drop (the RK4 step beside the adaptive DOP853; a setting beside the settings
    varied) or a DOP853 asked of a command that flies RK4 batches (and would echo dop853): exit 2, one line."""
    r = run(*argv, "--json")
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and message in r.stderr, r.stderr
    assert set(json.loads(r.stdout)) == {"error"}


@pytest.mark.parametrize("integrator", ["rk4", "dop853"])
def test_no_launch_speed_names_what_the_fastest_fly_out_did(integrator):
    """An end of time too early for any fly-out to complete: the search's reason says the fastest one timed out
    (as simulate says of that speed), not that it stalls or sinks."""
    base = ["--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "optimum-alpha", "--t-max", "0.5",
            "--integrator", integrator]
    sim = run("simulate", *base, "--v-exit-kt", "600", "--json")
    assert sim.returncode == 0 and json.loads(sim.stdout)["outcome"] == "timeout", sim.stderr
    r = run("launch-speed", *base, "--method", "time", "--quiet")  # the error line alone (no progress)
    assert r.returncode == 3 and r.stderr.strip().splitlines() == [
        "skijump: error: no exit speed up to 600 kt meets the criterion (at 600 kt, the fastest flown, it times out: "
        "it has not completed by --t-max 0.5 s (a later end of time may let it; an aircraft that never settles into "
        "a climb does not))"], r.stderr


def negative_zeros(text: str) -> list[str]:
    """Every number in ``text`` written with a minus sign whose value is zero (-0, -0.0, -0.00)."""
    import re
    found = re.findall(r"(?<![\d.])-\d[\d,]*(?:\.\d*)?(?:e[-+]?\d+)?", text)
    return [t for t in found if float(t.replace(",", "")) == 0]


@pytest.mark.parametrize("argv", [
    ["qsolve", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "constant-psi", "--altitude-ft", "-0",
     "--temp-offset-c", "-0"],
    ["qsolve", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "1e-300", "--law", "constant-psi"],
    ["qfamily", "--aircraft", "F-15", "--law", "constant-psi", "--vary", "tw", "--values", "0.7", "-0",
     "--altitude-ft", "-0", "--temp-offset-c", "-0"],
    ["qsolve", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "-0", "--law", "constant-psi"],
])
def test_no_negative_zero_is_printed(argv):
    """-0 given, or a result that rounds to zero from below (a 1e-300 deg ramp's path is -1e-300 ft long): shown
    as 0 in the tables, the summary lines, the error lines and the JSON."""
    assert negative_zeros("x -0 ft, ISA-0 C, -0.00 s, -1.5, -0.01, 10-0") == ["-0", "-0", "-0.00"]  # the finder
    for extra in ([], ["--json"]):
        r = run(*argv, *extra)
        assert not negative_zeros(r.stdout + r.stderr), (r.stdout, r.stderr)
        assert r.returncode in (0, 2) and "Traceback" not in r.stderr

def test_figures_command(tmp_path):
    r = run("figures", "--out", str(tmp_path), "--numbers", "3", "29")
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in tmp_path.iterdir()) == ["fig03.png", "fig29.png"]
    r = run("figures", "--out", str(tmp_path), "--numbers", "0", "34")
    assert r.returncode == 2 and "the report has figures 1 to 33" in r.stderr


@pytest.mark.slow
def test_crosscheck_jsbsim_json_and_errors(tmp_path):
    png = tmp_path / "cc.png"
    r = run("crosscheck", "jsbsim", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
            "--json", "--plot", str(png), "--quiet")
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    assert {"v_launch_kt_q", "v_launch_kt_sim", "v_launch_kt_jsbsim", "max_dtheta_deg", "max_dv_kt",
            "max_dh_ft"} <= set(data)
    assert abs(data["v_launch_kt_jsbsim"] / data["v_launch_kt_q"] - 1) < 5e-3 and data["max_dtheta_deg"] < 0.1
    assert r.stderr == "" and png.stat().st_size > 20000  # JSBSim itself printed nothing
    assert not_in_vocabulary(data) == []  # the world studies' and JSBSim's settings' keys too
    r = run("crosscheck", "jsbsim", "--aircraft", "F-15", "--tw", "0.71", "--ramp", "15", "--law", "constant-psi",
            "--stock")
    assert r.returncode == 2 and "use --aircraft F-16" in r.stderr
    r = run("crosscheck", "jsbsim", "--aircraft", "F-15", "--tw", "0.2", "--ramp", "15", "--law", "constant-psi")
    assert r.returncode == 3 and "thrust below drag" in r.stderr
