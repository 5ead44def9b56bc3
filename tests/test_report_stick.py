"""The report's stick-fixed section (eq 2.28 in the Q domain) on the quick grid: its tables have the rows they
should, its numbers hold together physically, and every check's mark is computed from its value and range
and flips to FAIL (that mark only) when the range is tightened past it."""

import numpy as np
import pandas as pd
import pytest

from aircraft import load_aircraft, shipped_aircraft_names
from aircraft.constants import DEG
from qdomain.effector import moment_trim_alpha
from validation.report import stick_fixed as sf
from validation.report.checks import DEFAULT_TOLERANCES, FAIL, PASS
from validation.report.page import LONGEST_FIRST, QUICK_FAMILY_SETTINGS, SECTIONS, stick_fixed_section
from validation.report.pitch_family import RAMPS_DEG

pytestmark = pytest.mark.slow

JSBSIM_EXCESS = 2e-4  # the stand-in JSBSim rows' launch speed over the Q domain's


def _jsbsim_stand_in(calls):
    """A stand-in for the JSBSim stick-fixed rows (validation/jsbsim writes the real ones): the time-domain
    case's Q-domain speed, and a 'JSBSim' speed JSBSIM_EXCESS above it."""
    def rows(quick):
        calls.append(quick)
        tw, ramp, elevator, q_exit = sf.TIME_CASES["F-16"]
        return pd.DataFrame([{"aircraft": "F-16", "ramp_deg": ramp, "elevator_deg": elevator, "q_exit_deg_s": q_exit,
                              "v_launch_kt_q": 100.0, "v_launch_kt_jsbsim": 100.0 * (1 + JSBSIM_EXCESS)}])
    return rows


@pytest.fixture(scope="module")
def built():
    calls = []
    sec, checks, ranges = stick_fixed_section(True, jsbsim_rows=_jsbsim_stand_in(calls))
    return sec, checks, {**DEFAULT_TOLERANCES, **ranges}, calls


def _table(sec, csv_name):
    return next(frame for _, frame, name in sec.tables if name == csv_name)


def test_section_is_in_the_report():
    assert "stick" in SECTIONS and "stick" in LONGEST_FIRST and set(LONGEST_FIRST) == set(SECTIONS)


def test_tables_have_their_rows(built):
    sec, _, _, calls = built
    assert calls == [True]  # the JSBSim rows were asked for the quick grid
    names = list(shipped_aircraft_names())
    best = _table(sec, "stick_fixed_best.csv")
    assert sorted(zip(best["aircraft"], best["ramp_deg"], strict=True)) == sorted((n, r) for n in names
                                                                                  for r in RAMPS_DEG)
    a10 = best[best["aircraft"] == "A-10"]  # decelerates at its nominal T/W: no launch speed, and says why
    assert a10["v_launch_kt_q"].isna().all() and (a10["reason"].str.len() > 0).all()
    flies = best[best["v_launch_kt_q"].notna()]
    assert len(flies) == 6 and (flies["reason"] == "").all()
    family = _table(sec, "stick_fixed_family.csv")
    assert len(family) == len(names) * len(RAMPS_DEG) * QUICK_FAMILY_SETTINGS
    timed = _table(sec, "stick_fixed_time_vs_q.csv")
    assert list(timed["aircraft"]) == list(sf.QUICK_TIME_CASES) and timed["v_launch_kt_sim"].notna().all()
    assert list(_table(sec, "stick_fixed_stiff_limit.csv")["cm_q_factor"]) == list(sf.STIFF_FACTORS)
    assert len(_table(sec, "stick_fixed_short_period.csv")) == 1
    assert len(_table(sec, "stick_fixed_jsbsim.csv")) == 1
    assert len(sec.figures) == 1 and sec.figures[0][1].startswith(b"\x89PNG")


def test_the_best_setting_beats_the_ideal_laws_where_it_flies(built):
    """Stick fixed at its best setting trims at a higher alpha than constant psi's (the ramp angle: notes F-15 17.7,
    F-4 24.9 deg) and the aircraft rotates there by itself: it needs less speed than constant psi wherever it
    flies; and the moment trim reported is that of the reported setting, not past the stall."""
    best = _table(built[0], "stick_fixed_best.csv").dropna(subset=["v_launch_kt_q"])
    assert (best["v_launch_kt_q"] < best["v_launch_kt_q_constant_psi"]).all()
    for r in best.itertuples():
        ac = load_aircraft(r.aircraft)
        assert moment_trim_alpha(ac, r.best_elevator_deg * DEG) / DEG == pytest.approx(r.alpha_trim_deg, abs=1e-9)
        assert r.alpha_trim_deg <= ac.alpha_stall_rad / DEG + 1e-9


def test_moment_balance_explains_the_excess(built):
    """Each row needs more speed than constant psi; its held setting's C_m at alpha = ramp has the sign of
    (moment trim - ramp) (C_m falls through zero at the trim: nose down above it), and where its theta bottoms
    out (at 0, the launch criterion) the lift there balances the weight at that speed: C_L Q + T/W sin = 1."""
    sec = built[0]
    rows = _table(sec, "stick_fixed_moment_balance.csv")
    assert len(rows) > 0
    assert (rows["v_launch_kt_q"] > rows["v_launch_kt_q_constant_psi"]).all()
    assert (np.sign(rows["cm_at_ramp_alpha"]) == np.sign(rows["alpha_trim_deg"] - rows["ramp_deg"])).all()
    assert (rows["min_theta_deg"].abs() < 1e-4).all()
    assert any("moment balance" in n and "C_m" in n for n in sec.notes)


def test_checks_pass_and_each_mark_flips(built):
    _, checks, tolerances, _ = built
    assert {c.key for c in checks} == {k for k in DEFAULT_TOLERANCES if k.startswith("stick.")}
    base = {c.key: c.result(tolerances) for c in checks}
    assert all(mark == PASS for mark in base.values()), {c.key: c.value for c in checks}
    for check in checks:
        low, high = tolerances[check.key]
        v = check.value
        tight = {**tolerances, check.key: (None, v - 1.0 - abs(v)) if high is not None else (v + 1.0 + abs(v), None)}
        marks = {c.key: c.result(tight) for c in checks}
        assert marks[check.key] == FAIL, check.key
        assert all(marks[k] == base[k] for k in marks if k != check.key)


def test_check_values_are_the_tables(built):
    sec, checks, _, _ = built
    value = {c.key: c.value for c in checks}
    stiff = _table(sec, "stick_fixed_stiff_limit.csv")["gap_to_constant_psi"].to_numpy()
    assert np.all(np.diff(stiff) < 0)  # the trend, shown
    assert value["stick.stiff_trend"] == pytest.approx(np.max(stiff[1:] / stiff[:-1]), rel=1e-12)
    assert value["stick.jsbsim_vs_q"] == pytest.approx(JSBSIM_EXCESS, rel=1e-9)
    period = _table(sec, "stick_fixed_short_period.csv").iloc[0]
    assert value["stick.short_period"] == pytest.approx(abs(period["period_rel_diff"]), rel=1e-12)
