"""The pitching-moment equation (2.28) in the Q domain (qdomain.pitch) against independent evidence:
the time domain flying the same law with the effector held (RK4 and DOP853 integrate eq 2.4 in time, a
different independent variable and different equations), the constant-psi solution as the stiff-pitch
limit, and the closed-form short period of the linear pitch model."""

import math
import re
from dataclasses import replace

import numpy as np
import pytest

from aircraft import DEG, InputError, load_aircraft
from aircraft.aero import LinearPitch
from aircraft.constants import G0_FT_S2, kt_to_fps
from aircraft.model import PitchData
from qdomain import ConstantPitch, QCase, make_law, solve, solve_batch
from qdomain.effector import StickFixed, moment_trim_alpha
from sim import Flyout, Runs, fly
from sim.control import HeldEffector
from sim.monitor import Outcome, pass_margin

# (aircraft, T/W, ramp deg, elevator settings deg, exit pitch rates deg/s): settings that trim below the
# stall and fly away. The A-10 at its nominal T/W 0.34 decelerates off any ramp (F <= 0: see
# test_decelerating_exit_is_infeasible), so it flies at T/W 0.45 from a 12 deg ramp.
CASES = {
    "F-4": (0.52, 15.0, (-7.0, -5.0), (0.0, 3.0)),
    "A-10": (0.45, 12.0, (-6.0, -3.0), (0.0, 3.0)),
    "F-15": (0.71, 15.0, (-15.0, -10.0), (0.0, 3.0)),
    "F-16": (0.57, 15.0, (-2.2, -2.0), (0.0, 3.0)),
}
REL = 1e-6  # the agreement: launch speed, time and distance to trim (relative)
ANGLE_TOL_RAD = 1e-6  # theta, psi, alpha along the path
DT_S = 0.004  # RK4 step (its error at this step is ~1e-9 rad here; 0.002 s changes the results by less)


def _solutions(name):
    tw, ramp, settings, rates = CASES[name]
    ac = load_aircraft(name)
    cases = [QCase(ac, tw, ramp * DEG, StickFixed(d * DEG, 0.0, r * DEG)) for d in settings for r in rates]
    return ac, tw, ramp, solve_batch(cases, record_path=True)


def _flyout(ac, ramp, law):
    return Flyout(ac, ramp * DEG, law, HeldEffector(), law.alpha_exit_rad, law.q_exit_rad_s, t_max_s=40.0)


def _along_path_errors(sol, history):
    """Largest |difference| (rad) of theta, psi, alpha between the time history and the Q-domain path at the
    same Q, from the exit to the trim Q."""
    frame = history.frame
    q = frame["q_nd"].to_numpy()
    keep = (q <= sol.q_trim) & (q >= sol.q_launch)
    dense = sol.path.dense(q[keep])
    theta_q, psi_q = dense[:, 0], dense[:, 1]
    theta_t = frame["theta_deg"].to_numpy()[keep] * DEG
    psi_t = frame["psi_deg"].to_numpy()[keep] * DEG
    alpha_t = frame["alpha_deg"].to_numpy()[keep] * DEG
    return (np.max(np.abs(theta_t - theta_q)), np.max(np.abs(psi_t - psi_q)),
            np.max(np.abs(alpha_t - (psi_q - theta_q))))


@pytest.mark.parametrize("name", list(CASES))
def test_q_domain_matches_rk4(name):
    """Each setting and exit rate: the Q-domain launch speed brackets the RK4 one to 1e-6 (a fly-out 1e-6
    slower sinks, one 1e-6 faster flies away with theta >= 0), and at the launch speed the fly-out's theta,
    psi, alpha (against Q), time and horizontal distance to trim agree with the Q-domain path."""
    ac, tw, ramp, sols = _solutions(name)
    for sol in sols:
        assert sol.feasible, sol.reason
        law = sol.case.law
        flyout = _flyout(ac, ramp, law)
        v = sol.v_launch_kt
        res = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL), v], tw), dt=DT_S, record=[2])
        m = res.metrics
        assert m.min_theta_rad[0] < 0, (law, m.min_theta_rad[0])
        assert m.min_theta_rad[1] >= 0 and m.outcome[1] == 0, (law, m.min_theta_rad[1], m.outcome[1])
        assert m.t_trim_s[2] == pytest.approx(sol.time_to_trim_s, rel=REL)
        assert m.x_trim_ft[2] == pytest.approx(sol.horizontal_distance_to_trim_ft, rel=REL)
        errors = _along_path_errors(sol, res.histories[2])
        assert max(errors) < ANGLE_TOL_RAD, (law, errors)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["F-15", "F-16"])
def test_q_domain_matches_dop853(name):
    """The same against the DOP853 reference (solve_ivp, events located): one setting, nose-up exit rate; the
    F-15's pitch model is a table, the F-16's linear and nearly neutral."""
    tw, ramp, settings, rates = CASES[name]
    ac = load_aircraft(name)
    sol = solve(QCase(ac, tw, ramp * DEG, StickFixed(settings[0] * DEG, 0.0, rates[1] * DEG)))
    law = sol.case.law
    flyout = _flyout(ac, ramp, law)
    v = sol.v_launch_kt
    res = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL), v], tw), method="dop853", record=[2])
    m = res.metrics
    assert m.min_theta_rad[0] < 0 <= m.min_theta_rad[1] and m.outcome[1] == 0
    assert m.t_trim_s[2] == pytest.approx(sol.time_to_trim_s, rel=REL)
    assert m.x_trim_ft[2] == pytest.approx(sol.horizontal_distance_to_trim_ft, rel=REL)
    # DOP853 history at its 0.01 s samples; the Q-domain path at the same Q
    assert max(_along_path_errors(sol, res.histories[2])) < ANGLE_TOL_RAD


def _with_pitch(ac, moment):
    return replace(ac, pitch=PitchData(moment, ac.pitch.effector))


@pytest.mark.slow
def test_stiff_pitch_tends_to_constant_psi():
    """A pitch model trimmed at alpha = ramp angle (C_m = C_ma (alpha - ramp)) with ever stronger pitch damping
    C_mq holds psi ever closer to its exit value psi = ramp: the stick-fixed launch speed tends to the
    constant-psi launch speed, monotonically, the gap falling by about the damping factor."""
    ac0 = load_aircraft("F-4")
    ramp = 15 * DEG
    cma = -0.3  # per rad (the F-4's own -0.29)
    v_cpsi = solve(QCase(ac0, 0.52, ramp, ConstantPitch())).v_launch_kt
    gaps = []
    for factor in (1.0, 10.0, 100.0):  # measured: 9.9 %, 3.7 %, 0.47 % (and 0.049 % at 1000: 40 s, not run)
        ac = _with_pitch(ac0, LinearPitch(-cma * ramp, cma, -18.0 * factor, -0.64))
        sol = solve(QCase(ac, 0.52, ramp, StickFixed(0.0)), record_path=False)
        assert sol.feasible, sol.reason
        assert sol.case.alpha_trim_rad == pytest.approx(ramp, abs=1e-12)  # trimmed at psi = ramp when theta = 0
        gaps.append(abs(sol.v_launch_kt - v_cpsi) / v_cpsi)
    assert gaps[0] > gaps[1] > gaps[2], gaps
    assert gaps[2] < 0.2 * gaps[1] and gaps[2] < 0.01, gaps


def test_short_period_frequency():
    """The linear model's short period at frozen speed (alpha' = q - (g/V) N_alpha alpha, I q' = q S c (C_ma alpha
    + C_mq q c / 2V)): omega_n^2 = -M_a - a M_q, 2 zeta omega_n = a - M_q with a = g N_alpha / V. A stiffened F-4
    (C_ma x 20, period about 1 s) leaves the ramp at alpha 0 and oscillates about its trim alpha; the period
    between the first two alpha maxima of the Q-domain path (time by quadrature) matches the closed form at
    the Q of their midpoint (measured 0.04 %; allowed 1 %: the speed changes by some 4 % over one period)."""
    ac0 = load_aircraft("F-4")
    lin = ac0.pitch.moment
    cma = 20 * lin.cm_alpha_per_rad
    ac = _with_pitch(ac0, replace(lin, cm_alpha_per_rad=cma, cm0=-cma * 8 * DEG))  # trimmed at alpha 8 deg
    delta = 0.0
    sol = solve(QCase(ac, 0.52, 15 * DEG, StickFixed(delta)))
    assert sol.feasible, sol.reason
    p, case = sol.path, sol.case
    q = np.linspace(p.q[0], p.q[-1], 20001)
    y = p.dense(q)
    alpha = y[:, 1] - y[:, 0]
    t = y[:, 4] * case.time_scale_s
    peaks = np.nonzero((alpha[1:-1] > alpha[:-2]) & (alpha[1:-1] >= alpha[2:]))[0] + 1
    assert peaks.size >= 2
    period = t[peaks[1]] - t[peaks[0]]
    k = (peaks[0] + peaks[1]) // 2
    qm, a_m = q[k], moment_trim_alpha(ac, delta)
    v = float(kt_to_fps(case.v_kt(qm)))
    w, c, iyy = case.weight, ac.mean_chord_ft, ac.iyy_slug_ft2
    m_a = qm * w * c * ac.pitch.moment.cm_alpha_per_rad / iyy
    m_q = qm * w * c * ac.pitch.moment.cm_q_per_rad * c / (2 * v * iyy)
    n_alpha = case.tw * math.cos(a_m + ac.thrust_angle_rad) + float(ac.aero.lift_slope(a_m)) * qm
    a = G0_FT_S2 * n_alpha / v
    wn2 = -m_a - a * m_q
    zeta_wn = 0.5 * (a - m_q)
    period_closed = 2 * math.pi / math.sqrt(wn2 - zeta_wn ** 2)
    assert period == pytest.approx(period_closed, rel=0.01), (period, period_closed)


def test_scheduled_constant_is_stick_fixed(tmp_path):
    """A schedule holding one setting is the stick-fixed law: the same launch speed."""
    ac = load_aircraft("F-16")
    f = tmp_path / "s.csv"
    f.write_text("q,delta_deg\n0.01,-2.0\n5.0,-2.0\n")
    sched = solve(QCase(ac, 0.57, 15 * DEG, make_law("scheduled", elevator_schedule=f)), record_path=False)
    fixed = solve(QCase(ac, 0.57, 15 * DEG, StickFixed(-2.0 * DEG)), record_path=False)
    assert sched.v_launch_kt == pytest.approx(fixed.v_launch_kt, rel=1e-12)


def test_scheduled_flies_the_same_in_time(tmp_path):
    """A schedule that moves the effector with Q: the RK4 fly-out with the same delta(Q) brackets the Q-domain
    launch speed to 1e-6 and agrees on the time to trim."""
    ac = load_aircraft("F-4")
    f = tmp_path / "s.csv"
    f.write_text("q,delta_deg\n0.05,-8.0\n0.4,-6.5\n2.0,-5.0\n")
    law = make_law("scheduled", elevator_schedule=f, q_exit_deg_s=2.0)
    sol = solve(QCase(ac, 0.52, 15 * DEG, law))
    assert sol.feasible, sol.reason
    flyout = _flyout(ac, 15.0, sol.case.law)
    v = sol.v_launch_kt
    m = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL)], 0.52), dt=0.002).metrics
    assert m.min_theta_rad[0] < 0 <= m.min_theta_rad[1]
    assert m.t_trim_s[1] == pytest.approx(sol.time_to_trim_s, rel=REL)


def test_bad_inputs_and_infeasible(tmp_path):
    f4 = load_aircraft("F-4")
    with pytest.raises(InputError, match="has no \\[pitch\\] section"):
        QCase(replace(f4, pitch=None), 0.52, 15 * DEG, StickFixed(-5 * DEG))
    with pytest.raises(InputError, match="mass.iyy_slug_ft2"):
        QCase(replace(f4, iyy_slug_ft2=None), 0.52, 15 * DEG, StickFixed(-5 * DEG))
    with pytest.raises(InputError, match="effector travel: allowed \\[-20.05, 17.19\\] deg|effector travel"):
        QCase(f4, 0.52, 15 * DEG, StickFixed(-40 * DEG))
    with pytest.raises(InputError, match="elevator_deg"):
        make_law("stick-fixed")
    bad = tmp_path / "b.csv"
    bad.write_text("q,delta_deg\n0.3,-5\n0.2,-5\n")
    with pytest.raises(InputError, match="strictly increasing"):
        make_law("scheduled", elevator_schedule=bad)
    bad.write_text("q,delta_deg\n0.3,nan\n0.5,-5\n")
    with pytest.raises(InputError, match="not finite"):
        make_law("scheduled", elevator_schedule=bad)
    short = tmp_path / "short.csv"
    short.write_text("q,delta_deg\n0.3,-5\n0.4,-5\n")  # ends below the trim Q
    with pytest.raises(InputError, match="covers Q"):
        solve(QCase(f4, 0.52, 15 * DEG, make_law("scheduled", elevator_schedule=short)))
    # a setting whose moment trim is past the stall: infeasible with the reason (exit 3 on the command line)
    sol = solve(QCase(f4, 0.52, 15 * DEG, StickFixed(-12 * DEG)))
    assert not sol.feasible and "above F-4's stall limit 25 deg" in sol.reason and math.isnan(sol.q_launch)
    # no stable moment trim anywhere in the data at this setting
    sol = solve(QCase(load_aircraft("F-16"), 0.57, 15 * DEG, StickFixed(-15 * DEG)))
    assert not sol.feasible and "no moment trim" in sol.reason


def test_decelerating_exit_is_infeasible():
    """F -> 0: the A-10 at T/W 0.34 off a 15 deg ramp stops accelerating on the way (even from an exit at
    the trim speed), and the F-15 at alpha_exit 20 deg decelerates from the exit itself; the Q-domain path
    needs dQ/ds > 0, so both are infeasible with the Q and theta where it happened."""
    sol = solve(QCase(load_aircraft("A-10"), 0.34, 15 * DEG, StickFixed(-6 * DEG)))
    assert not sol.feasible
    assert "F falls to 0 at Q = " in sol.reason and "theta = " in sol.reason
    sol = solve(QCase(load_aircraft("F-16"), 0.57, 15 * DEG, StickFixed(-2 * DEG, 20 * DEG, 40 * DEG)))
    assert not sol.feasible and "<= 0 at the exit at Q = " in sol.reason and "theta = 15.000 deg" in sol.reason


@pytest.mark.parametrize(("allowed_ft", "decides"), [(2.0, "sink"), (150.0, "surface")])
def test_sink_allowed_matches_rk4(allowed_ft, decides):
    """--max-sink-ft in the Q domain (the height quadrature's peaks and troughs, where theta crosses zero): the RK4
    fly-out with the same allowance (its monitor's sink and impact rules) 1e-6 below the Q-domain launch speed
    fails and 1e-6 above it passes. With 2 ft the sink decides (the Q path loses exactly 2 ft; RK4 loses 2 ft to
    within 1e-3 ft either side); with 150 ft the surface 60 ft below the exit does (the slower fly-out hits it)."""
    ac = load_aircraft("F-4")
    sol = solve(QCase(ac, 0.52, 15 * DEG, StickFixed(-7 * DEG, 0.0, 3 * DEG)), max_sink_ft=allowed_ft,
                record_path=False)
    assert sol.feasible, sol.reason
    law = sol.case.law
    flyout = replace(_flyout(ac, 15.0, law), max_sink_ft=allowed_ft)
    v = sol.v_launch_kt
    m = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL)], 0.52), dt=DT_S).metrics
    assert list(pass_margin(m, allowed_ft) >= 0) == [False, True], (m.outcome, m.sink_ft)
    assert np.all(m.min_theta_rad < 0)  # the allowance is used: theta goes below zero on the way
    if decides == "sink":
        assert sol.sink_ft == pytest.approx(allowed_ft, abs=1e-6)
        assert m.sink_ft == pytest.approx([allowed_ft, allowed_ft], abs=1e-3)
    else:
        assert sol.sink_ft < allowed_ft - 10 and m.outcome[0] == Outcome.IMPACT


@pytest.mark.slow
def test_scheduled_sink_allowed_matches_rk4(tmp_path):
    """The scheduled law with a sink allowed: the RK4 fly-out brackets the Q-domain launch speed to 1e-6."""
    ac = load_aircraft("F-4")
    f = tmp_path / "s.csv"
    f.write_text("q,delta_deg\n0.05,-8.0\n0.4,-6.5\n2.0,-5.0\n")
    sol = solve(QCase(ac, 0.52, 15 * DEG, make_law("scheduled", elevator_schedule=f, q_exit_deg_s=2.0)),
                max_sink_ft=5.0, record_path=False)
    assert sol.feasible and sol.sink_ft == pytest.approx(5.0, abs=1e-6), sol.reason
    flyout = replace(_flyout(ac, 15.0, sol.case.law), max_sink_ft=5.0)
    v = sol.v_launch_kt
    m = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL)], 0.52), dt=DT_S).metrics
    assert list(pass_margin(m, 5.0) >= 0) == [False, True], (m.outcome, m.sink_ft)


def test_sink_needs_a_law_flown_forward():
    """The ideal laws' Q-domain solution runs back from trim: a sink allowance there is refused, saying where it
    is allowed."""
    ac = load_aircraft("F-4")
    with pytest.raises(InputError, match="stick-fixed, scheduled"):
        solve(QCase(ac, 0.52, 15 * DEG, ConstantPitch()), max_sink_ft=5.0)
    with pytest.raises(InputError, match="max_sink_ft"):
        solve(QCase(ac, 0.52, 15 * DEG, StickFixed(-7 * DEG)), max_sink_ft=-1.0)


def test_pitching_past_the_stall_is_infeasible_in_both_domains():
    """The F-4 held at -11 deg (moment trim at alpha 24.2 deg, below its 25 deg stall) leaving the ramp with a nose-up
    rate of 40 deg/s overshoots the stall on the way from every exit speed up to the trim speed: infeasible with
    the reason (the Q and theta of the exit at the trim speed), no NaN in it; RK4 flown from 40 % to 100 % of the
    trim speed stalls at every one, and from the trim speed it crosses the stall alpha at the same Q and theta."""
    ac = load_aircraft("F-4")
    sol = solve(QCase(ac, 0.52, 15 * DEG, StickFixed(-11 * DEG, 0.0, 40 * DEG)), record_path=False)
    assert moment_trim_alpha(ac, -11 * DEG) < ac.alpha_stall_rad
    assert not sol.feasible and "pitches past F-4's stall limit 25 deg at Q = " in sol.reason, sol.reason
    assert "nan" not in sol.reason and math.isnan(sol.q_launch)
    q_stall, theta_stall = (float(v) for v in re.search(r"Q = ([0-9.]+) \(theta = ([0-9.-]+) deg", sol.reason).groups())
    law = sol.case.law
    flyout = _flyout(ac, 15.0, law)
    speeds = list(np.linspace(0.4, 1.0, 7) * sol.v_trim_kt)
    res = fly(flyout, Runs.nominal(flyout, speeds, 0.52), dt=DT_S, record=[6])
    assert np.all(res.metrics.outcome == Outcome.STALL), res.metrics.outcome
    f = res.histories[6].frame
    a = f["alpha_deg"].to_numpy() * DEG - ac.alpha_stall_rad
    i = int(np.nonzero(a > 0)[0][0])  # the first sample past the stall: interpolate back to the crossing
    w = -a[i - 1] / (a[i] - a[i - 1])
    q_t = f["q_nd"].to_numpy()[i - 1:i + 1] @ [1 - w, w]
    theta_t = f["theta_deg"].to_numpy()[i - 1:i + 1] @ [1 - w, w]
    assert q_t == pytest.approx(q_stall, abs=6e-5) and theta_t == pytest.approx(theta_stall, abs=6e-4)


def test_stall_limited_launch_matches_rk4():
    """At -11 deg with 10 deg/s the slower exits overshoot the stall and the faster ones fly away with theta well above
    zero: the launch speed is where the alpha overshoot just reaches the stall (the margin jumps there). Alpha's
    maxima are events, so one above the stall inside a step is seen; RK4 1e-6 below the launch speed stalls and
    1e-6 above it flies away."""
    ac = load_aircraft("F-4")
    sol = solve(QCase(ac, 0.52, 15 * DEG, StickFixed(-11 * DEG, 0.0, 10 * DEG)))
    assert sol.feasible, sol.reason
    assert ac.alpha_stall_rad - 1e-4 * DEG < np.max(sol.path.alpha_rad) <= ac.alpha_stall_rad
    flyout = _flyout(ac, 15.0, sol.case.law)
    v = sol.v_launch_kt
    m = fly(flyout, Runs.nominal(flyout, [v * (1 - REL), v * (1 + REL)], 0.52), dt=DT_S).metrics
    assert list(m.outcome) == [Outcome.STALL, Outcome.FLYAWAY] and m.min_theta_rad[1] > 0.05


def test_exit_above_the_stall_is_infeasible():
    """alpha at the exit above the stall limit: the aircraft leaves the ramp stalled (infeasible, with the numbers),
    as the RK4 fly-out says (outcome stall) at the speed the Q domain would have taken it to trim."""
    ac = load_aircraft("F-4")
    sol = solve(QCase(ac, 0.52, 15 * DEG, StickFixed(-7 * DEG, 26 * DEG, 0.0)), record_path=False)
    assert not sol.feasible and "alpha at the exit 26 deg is above F-4's stall limit 25 deg" in sol.reason
    flyout = _flyout(ac, 15.0, sol.case.law)
    m = fly(flyout, Runs.nominal(flyout, [sol.v_trim_kt], 0.52), dt=DT_S).metrics
    assert m.outcome[0] == Outcome.STALL


def test_the_trimmable_settings_are_found_to_their_edges():
    """--elevator-deg best reports the settings whose moment trim lies below the stall; the best setting of the
    F-16 (-2.65 deg, trimming at 24.99 deg, a hair below its 25 deg stall) lies inside them. Each edge is where
    the trim alpha, written out from the linear pitch model (C_m0 + C_m_alpha alpha + C_m_delta delta = 0),
    reaches the stall or the end of the travel."""
    from qdomain.best import best_stick_fixed
    ac = load_aircraft("F-16")
    best = best_stick_fixed(QCase(ac, 0.57, 15 * DEG, make_law("stick-fixed", elevator_deg=0.0)))
    lo, hi = best.trimmable_rad
    assert lo <= best.delta_rad <= hi
    m, eff = ac.pitch.moment, ac.pitch.effector
    trim_alpha = [-(m.cm0 + m.cm_delta_per_rad * d) / m.cm_alpha_per_rad for d in (lo, hi)]
    for edge, alpha, end in zip((lo, hi), trim_alpha, (eff.delta_min_rad, eff.delta_max_rad), strict=True):
        assert alpha == pytest.approx(ac.alpha_stall_rad, abs=1e-8) or edge == end or alpha == pytest.approx(
            ac.aero.alpha_min_rad, abs=1e-8), (edge / DEG, alpha / DEG)
