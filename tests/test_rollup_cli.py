"""``skijump rollup``: the command line of the ground run and its fly-out."""

import json

import pandas as pd
import pytest

from ground import ENDS, shipped_profiles
from sim import OUTCOMES
from skijump.cli import main

BASE = ["rollup", "--aircraft", "F-16", "--tw", "0.9", "--ramp", "12", "--radius-ft", "600"]


def _run(capsys, argv):
    try:
        code = main(argv)
    except SystemExit as exc:
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err


def test_rollup_json_csv_and_plot(capsys, tmp_path):
    csv, png = tmp_path / "h.csv", tmp_path / "h.png"
    code, out, _ = _run(capsys, [*BASE, "--deck-run-ft", "500", "--json", "--csv", str(csv), "--plot", str(png)])
    assert code == 0
    s = json.loads(out)
    for key in ("v_exit_kt", "theta_exit_deg", "q_exit_deg_s", "alpha_exit_deg", "peak_nose_load_lb",
                "peak_main_load_lb", "peak_load_ratio_main", "outcome"):
        assert key in s
    assert (s["aircraft"], s["tw"], s["ramp_deg"], s["radius_ft"], s["deck_run_ft"]) == ("F-16", 0.9, 12.0, 600.0, 500)
    assert s["outcome"] in OUTCOMES + ENDS
    assert s["peak_load_ratio_main"] == pytest.approx(s["peak_main_load_lb"] / s["static_main_load_lb"])
    frame = pd.read_csv(csv)
    assert set(frame["phase"]) == {"ground", "flyout"}
    assert frame["t_s"].is_monotonic_increasing
    assert png.stat().st_size > 1000


def test_rollup_table_profile_text(capsys):
    path = shipped_profiles()["rising_curvature_12deg"]
    code, out, _ = _run(capsys, ["rollup", "--aircraft", "F-16", "--tw", "0.9", "--ramp-profile", str(path),
                                 "--deck-run-ft", "500"])
    assert code == 0
    assert "ramp table 12 deg" in out and "fly-out:" in out and "peak / static" in out


def test_a_ramp_profile_that_falls_at_its_end_is_refused(capsys, tmp_path):
    """The reviewer's profile: it climbs to 8 ft at 60 ft, then falls to 3 ft at 120 ft; the spline's end condition
    gave it an exit angle of 8.03 deg up. A ramp climbs: refused, one line naming the row."""
    table = tmp_path / "falls.csv"
    table.write_text("distance_ft,height_ft\n0,0\n30,2\n60,8\n90,5\n120,3\n")
    code, out, err = _run(capsys, ["rollup", "--aircraft", "F-16", "--ramp-profile", str(table), "--deck-run-ft",
                                   "300"])
    assert code == 2 and out == "" and len(err.strip().splitlines()) == 1, err
    assert "height_ft must increase strictly" in err and "row 4: 5 ft after 8 ft" in err


@pytest.mark.parametrize("argv, message", [
    ([*BASE[:6], "60", "--radius-ft", "600", "--deck-run-ft", "300"], "--ramp 60 deg is not allowed"),
    ([*BASE, "--deck-run-ft", "-5"], "--deck-run-ft -5 ft is not allowed"),
    ([*BASE[:-2], "--radius-ft", "5", "--deck-run-ft", "300"], "--radius-ft 5 ft is not allowed"),
    (BASE, "give --deck-run-ft L, or --find-deck-run"),
    ([*BASE, "--deck-run-ft", "300", "--find-deck-run"], "give --deck-run-ft L, or --find-deck-run"),
    ([*BASE, "--deck-run-ft", "300", "--elevator-deg", "40"], "--elevator-deg 40 deg is not allowed"),
    (["rollup", "--aircraft", "F-16", "--ramp", "12", "--deck-run-ft", "300"], "--radius-ft` or|--radius-ft or"),
    (["rollup", "--aircraft", "F-16", "--ramp-profile", "nope.csv", "--deck-run-ft", "300"], "cannot be read"),
])
def test_rollup_bad_input(capsys, argv, message):
    code, _, err = _run(capsys, argv)
    assert code == 2
    assert any(m in err for m in message.split("|")), err
    assert "Traceback" not in err


@pytest.mark.slow
def test_shortest_deck_run_is_the_boundary(capsys):
    """--find-deck-run: at the deck run found the rollup flies away; 1 % shorter it does not."""
    code, out, _ = _run(capsys, [*BASE, "--find-deck-run", "--json"])
    assert code == 0
    s = json.loads(out)
    assert s["outcome"] == "flyaway"
    shorter = 0.99 * s["deck_run_min_ft"]
    code, out, _ = _run(capsys, [*BASE, "--deck-run-ft", f"{shorter:.3f}", "--json"])
    assert code == 0 and json.loads(out)["outcome"] != "flyaway"


@pytest.mark.slow
def test_the_shortest_deck_run_reported_flies_out_when_flown_again(capsys):
    """The deck run reported is one that was flown and flew out (the bracket's passing end), not the search's
    root estimate inside the bracket: flown again from the command line, exactly as printed in the JSON, it flies
    away, and the bracket's failing end does not (a case whose root estimate sank by 3e-7 deg)."""
    code, out, _ = _run(capsys, [*BASE, "--find-deck-run", "--json"])
    assert code == 0
    s = json.loads(out)
    low, high = s["bracket_ft"]
    assert s["deck_run_min_ft"] == high and s["outcome"] == "flyaway"
    for deck_ft, flies in ((s["deck_run_min_ft"], True), (low, False)):
        code, out, _ = _run(capsys, [*BASE, "--deck-run-ft", repr(deck_ft), "--json"])
        assert code == 0 and (json.loads(out)["outcome"] == "flyaway") == flies, (deck_ft, out)
