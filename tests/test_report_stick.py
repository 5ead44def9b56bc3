"""The report's stick-fixed section (eq 2.28 in the Q domain) on the quick grid: its tables have the rows they
should, its numbers hold together physically, and every check's mark is computed from its value and range
and flips to FAIL (that mark only) when the range is tightened past it."""

import numpy as np
import pandas as pd
import pytest

from aircraft import load_aircraft
from aircraft.constants import DEG
from qdomain import QCase
from qdomain.effector import StickFixed, moment_trim_alpha
from validation.report import stick_fixed as sf
from validation.report.checks import DEFAULT_TOLERANCES, FAIL, PASS
from validation.report.page import (
    LONGEST_FIRST,
    QUICK_FAMILY_SETTINGS,
    QUICK_STICK_AIRCRAFT,
    SECTIONS,
    stick_fixed_section,
)
from validation.report.pitch_family import Q_EXITS_DEG_S, RAMPS_DEG

pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("report-stick")]  # one worker builds the section once

JSBSIM_EXCESS = 2e-4  # the stand-in JSBSim rows' launch speed over the Q domain's


def _jsbsim_stand_in(calls):
    """A stand-in for the JSBSim stick-fixed rows (validation/jsbsim writes the real ones): the time-domain
    case's Q-domain speed, and a 'JSBSim' speed JSBSIM_EXCESS above it."""
    def rows(quick):
        calls.append(quick)
        _, ramp, elevator, q_exit = sf.TIME_CASES["F-16"]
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
    names = list(QUICK_STICK_AIRCRAFT)
    family = _table(sec, "stick_fixed_family.csv")
    assert len(family) == len(names) * len(RAMPS_DEG) * QUICK_FAMILY_SETTINGS
    best = _table(sec, "stick_fixed_best.csv")
    assert sorted(zip(best["aircraft"], best["ramp_deg"], strict=True)) == sorted((n, r) for n in names
                                                                                  for r in RAMPS_DEG)
    for b in best.itertuples():  # the quick grid's best is its lowest setting
        part = family[(family["aircraft"] == b.aircraft) & (family["ramp_deg"] == b.ramp_deg)]
        assert b.v_launch_kt_q == part["v_launch_kt_q"].min() and b.best_elevator_deg in set(part["elevator_deg"])
    rates = _table(sec, "stick_fixed_rates.csv")
    assert len(rates) == len(best) * len(Q_EXITS_DEG_S)
    timed = _table(sec, "stick_fixed_time_vs_q.csv")
    assert list(timed["aircraft"]) == names and timed["completes_above"].all()
    assert (timed["min_theta_deg_below"] < 0).all() and (timed["min_theta_deg_above"] >= 0).all()  # it brackets
    assert list(_table(sec, "stick_fixed_stiff_limit.csv")["cm_q_factor"]) == list(sf.QUICK_STIFF_FACTORS)
    assert len(_table(sec, "stick_fixed_short_period.csv")) == 1
    assert len(_table(sec, "stick_fixed_jsbsim.csv")) == 1
    assert len(sec.figures) == 1 and sec.figures[0][1].startswith(b"\x89PNG")


def test_the_best_setting_beats_constant_psi(built):
    """At its best setting on the grid the F-16 trims near its stall (notes: 24.5 deg at 12 deg, 25.0 at 15) and
    rotates there by itself: it needs less speed than constant psi (psi = ramp) on both ramps; the moment trim
    reported is that of the reported setting, not past the stall."""
    best = _table(built[0], "stick_fixed_best.csv")
    assert best["v_launch_kt_q"].notna().all()
    assert (best["v_launch_kt_q"] < best["v_launch_kt_q_constant_psi"]).all()
    for r in best.itertuples():
        ac = load_aircraft(r.aircraft)
        assert moment_trim_alpha(ac, r.best_elevator_deg * DEG) / DEG == pytest.approx(r.alpha_trim_deg, abs=1e-9)
        assert r.alpha_trim_deg <= ac.alpha_stall_rad / DEG + 1e-9


def test_moment_balance_explains_the_excess(built):
    """Each row needs more speed than constant psi; its held setting's C_m at alpha = ramp has the sign of
    (moment trim - ramp) (C_m falls through zero at the trim: nose down above it); where its theta bottoms out
    (at 0: the launch criterion) N = 0, so the speed there is the one at which lift and thrust carry the weight
    at that alpha, Q = (1 - T/W sin(alpha + alpha_e)) / C_L (the trim formula, evaluated independently here)."""
    sec = built[0]
    rows = _table(sec, "stick_fixed_moment_balance.csv")
    assert len(rows) > 0
    assert (rows["v_launch_kt_q"] > rows["v_launch_kt_q_constant_psi"]).all()
    assert (np.sign(rows["cm_at_ramp_alpha"]) == np.sign(rows["alpha_trim_deg"] - rows["ramp_deg"])).all()
    assert (rows["min_theta_deg"].abs() < 1e-3).all()
    for r in rows.itertuples():
        ac = load_aircraft(r.aircraft)
        case = QCase(ac, ac.nominal_tw, r.ramp_deg * DEG, StickFixed(r.elevator_deg * DEG))
        a = r.alpha_at_min_theta_deg * DEG
        cl = float(ac.aero.coefficients(a)[0])
        assert cl == pytest.approx(r.cl_at_min_theta, rel=1e-12)
        q_level = (1 - ac.nominal_tw * np.sin(a + ac.thrust_angle_rad)) / cl
        assert float(case.v_kt(q_level)) == pytest.approx(r.v_at_min_theta_kt, rel=1e-4)
    assert any("moment balance" in n and "C_m" in n for n in sec.notes)


def test_checks_pass_and_each_mark_flips(built):
    _, checks, tolerances, _ = built
    full_only = {"stick.best_vs_family", "stick.stiff_gap"}  # the search and C_mq x100: the full report's
    assert {c.key for c in checks} == {k for k in DEFAULT_TOLERANCES if k.startswith("stick.")} - full_only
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
    stiff = np.abs(_table(sec, "stick_fixed_stiff_limit.csv")["gap_to_constant_psi"].to_numpy())
    assert np.all(np.diff(stiff) < 0)  # the trend, shown
    assert value["stick.stiff_trend"] == pytest.approx(np.max(stiff[1:] / stiff[:-1]), rel=1e-12)
    assert value["stick.jsbsim_vs_q"] == pytest.approx(JSBSIM_EXCESS, rel=1e-9)
    period = _table(sec, "stick_fixed_short_period.csv").iloc[0]
    assert value["stick.short_period"] == pytest.approx(abs(period["period_rel_diff"]), rel=1e-12)
