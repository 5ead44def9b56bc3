"""The report's figures (validation/figures.py): all 33 are written, and what two of them plot is
what the solver (and, for trim and launch, closed forms and the independent reference integrator)
gives, read back from the Figure's Line2D objects."""

import math

import numpy as np
import pytest

from aircraft import DEG, load_aircraft
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve
from tests.reference_q import REPORT_AERO, solve_reference
from validation.report.figures import figure, make_figures

RHO = 0.0023769  # slug/ft^3, standard sea level (SPEC section 3)
FT_S_PER_KT = 1.687810
F15_WEIGHT_LB, F15_WING_FT2 = 56_000.0, 608.0  # SPEC section 3
TW_GRID = [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]  # report section 3.1.1


def kt(q, weight_lb, wing_ft2):
    """V_kt = sqrt(2 W Q / (rho S)) / 1.68781, written out here rather than taken from the code."""
    return np.sqrt(2.0 * weight_lb * np.asarray(q) / (RHO * wing_ft2)) / FT_S_PER_KT


def line(fig, label):
    """The one Line2D in the figure whose legend label is ``label``."""
    found = [ln for ax in fig.axes for ln in ax.get_lines() if ln.get_label() == label]
    assert len(found) == 1, (label, [ln.get_label() for ax in fig.axes for ln in ax.get_lines()])
    return found[0]


@pytest.mark.slow
def test_make_figures_writes_33_pngs(tmp_path):
    paths = make_figures(tmp_path)
    expected = [tmp_path / f"fig{n:02d}.png" for n in range(1, 34)]
    assert paths == expected
    for p in expected:
        data = p.read_bytes()
        assert len(data) > 10_000, p
        assert data[:8] == b"\x89PNG\r\n\x1a\n", p
    assert sorted(tmp_path.iterdir()) == expected  # no temporary files left behind


def test_make_figures_subset_and_bad_number(tmp_path):
    assert make_figures(tmp_path, [7, 3]) == [tmp_path / "fig03.png", tmp_path / "fig07.png"]
    with pytest.raises(ValueError):
        make_figures(tmp_path, [34])


def test_fig03_nominal_curve_is_the_solver_path():
    """Fig 3 (F-15, constant psi 15 deg): the T/W 0.71 curve against an independent solve, its
    end at the closed-form trim Q, its launch marker and the knots axis."""
    fig = figure(3)
    fig.canvas.draw()
    q, theta_deg = (np.asarray(a, float) for a in line(fig, "T/W 0.71 (nominal)").get_data())
    sol = solve(QCase(load_aircraft("F-15"), 0.71, 15 * DEG, ConstantPitch(15 * DEG)))
    assert sol.feasible
    inside = (q >= sol.q_launch) & (q <= sol.q_trim)
    picks = np.flatnonzero(inside)[:: max(1, inside.sum() // 7)]
    assert picks.size >= 5
    assert theta_deg[picks] == pytest.approx(sol.path.theta_at(q[picks]) / DEG, abs=1e-6)
    # Trim: theta = 0 at Q = (1 - tau sin psi) / (C_La (psi - alpha_0L)) with the report's F-15 data.
    q_trim = (1.0 - 0.71 * math.sin(15 * DEG)) / (0.071 * (15.0 + 2.53))
    assert q.max() == pytest.approx(q_trim, rel=1e-9)
    assert theta_deg[np.argmax(q)] == pytest.approx(0.0, abs=1e-9)
    assert theta_deg.max() == pytest.approx(20.0, abs=1e-6)  # continued past the launch point
    # The launch markers include this curve's launch point, at the reference integrator's Q.
    q_ref = solve_reference(REPORT_AERO["F-15"], 0.71, 15, "constant-psi")["q_launch"]
    mq, mth = (np.asarray(a, float) for a in line(fig, r"launch ($\theta$ = $\theta_{ramp}$ = 15$\degree$)").get_data())
    assert np.min(np.abs(mq - q_ref)) < 1e-7
    assert mth == pytest.approx(15.0)
    # Secondary axis in knots: its limits are the parent's Q limits in knots.
    ax = fig.axes[0]
    (sec,) = ax.child_axes
    assert "kt" in sec.get_xlabel()
    assert sec.get_xlim() == pytest.approx(tuple(kt(ax.get_xlim(), F15_WEIGHT_LB, F15_WING_FT2)), rel=1e-9)


def test_fig05_launch_and_trim_speeds_are_the_solver_speeds():
    fig = figure(5)
    for name in ("F-4", "A-10", "F-15", "F-16"):
        ac = load_aircraft(name)
        sols = [solve(QCase(ac, tw, 15 * DEG, ConstantPitch(15 * DEG)), record_path=False) for tw in TW_GRID]
        for end, attr in (("launch", "v_launch_kt"), ("trim", "v_trim_kt")):
            x, v = (np.asarray(a, float) for a in line(fig, f"{name} {end}").get_data())
            assert list(x) == pytest.approx(TW_GRID)
            assert v == pytest.approx([getattr(s, attr) for s in sols], rel=1e-9)
    # One point through the independent integrator and the knots formula.
    x, v = (np.asarray(a, float) for a in line(fig, "F-15 launch").get_data())
    q_ref = solve_reference(REPORT_AERO["F-15"], 1.0, 15, "constant-psi")["q_launch"]
    assert v[TW_GRID.index(1.0)] == pytest.approx(kt(q_ref, F15_WEIGHT_LB, F15_WING_FT2), rel=1e-7)


def test_fig23_optimum_launch_q_is_the_solver_launch_q():
    fig = figure(23)
    x, q = (np.asarray(a, float) for a in line(fig, r"launch, optimum $\alpha \leq$ 15$\degree$").get_data())
    assert list(x) == pytest.approx(TW_GRID[1:])  # the report's 0.6 to 2.0
    ac = load_aircraft("F-15")
    expected = [solve(QCase(ac, tw, 15 * DEG, OptimumAlpha(15 * DEG)), record_path=False).q_launch for tw in x]
    assert q == pytest.approx(expected, rel=1e-9)
    assert q[list(x).index(1.0)] == pytest.approx(
        solve_reference(REPORT_AERO["F-15"], 1.0, 15, "optimum-alpha", alpha_max_deg=15)["q_launch"], rel=1e-6)


def test_fig07_draws_the_turning_point():
    """A-10 at T/W 0.34 from 18 and 20 deg ramps decelerates after the exit: its curves (used to be left out
    as infeasible) go through the turning point, Q falling then rising along the path, to the launch
    point the independent reference finds (theta as the independent variable there)."""
    ac = load_aircraft("A-10")
    fig = figure(7)
    labels = {ln.get_label(): ln for ln in fig.axes[0].get_lines()}
    for ramp in (6, 16, 18, 20):
        q, theta = (np.asarray(a, float) for a in labels[rf"$\theta_{{ramp}}$ = {ramp}$\degree$"].get_data())
        assert q.size > 10
        sol = solve(QCase(ac, 0.34, ramp * DEG, ConstantPitch()))
        assert sol.feasible and sol.path.turning == (ramp >= 18)
        if ramp >= 18:
            assert np.argmin(q) not in (0, q.size - 1)  # Q has its minimum inside the drawn path
            ref = solve_reference(REPORT_AERO["A-10"], 0.34, ramp, "constant-psi")
            assert ref["turning"] and sol.q_launch == pytest.approx(ref["q_launch"], rel=1e-9)
