"""JSBSim as an independent integrator: the generated models against sim/ and the Q domain, the stock f16
against its own extracted data, and the failures that must end in one line.

Bounds on sim-vs-JSBSim differences come from JSBSim itself: its error at dt is estimated from the same
fly-out at dt/2 (both first order here: the command is held over a step and JSBSim integrates the attitude
with Euler's method, so e(dt) ~ 2 |x(dt) - x(dt/2)|); sim's reference (DOP853, rtol 1e-10) is far more
accurate than that.
"""

import re

import numpy as np
import pytest

from aircraft import DEG, InputError, load_aircraft
from aircraft.constants import G0_FT_S2, kt_to_fps
from aircraft.files import jsonable
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve
from sim import Flyout, PitchController
from tests.keys import not_in_vocabulary
from validation.jsbsim.compare import crosscheck, crosscheck_figure
from validation.jsbsim.fly import JsbsimSetup, actuator_step, fly, launch_speed, sim_history
from validation.jsbsim.model import Planet, model_xml
from validation.jsbsim.session import JsbsimError, Session, constant_atmosphere, write_aircraft, write_model
from validation.jsbsim.stock_f16 import (
    LEF_DEPLOYED_RAD,
    LEF_SWITCH_ALPHA_RAD,
    StockRig,
    StockSetup,
    extract_polar,
    fly_stock,
)

pytestmark = pytest.mark.jsbsim

NAMES = ["F-4", "A-10", "F-15", "F-16"]
RICHARDSON_SAFETY = 1.5  # the dt/2 estimate of JSBSim's error, with room for a not yet fully asymptotic order


def self_error(coarse, fine, col):
    """JSBSim's own first-order error estimate at dt: 2 max |x(dt) - x(dt/2)| at the dt sample times."""
    f = fine.set_index(np.round(fine["t_s"], 9))[col]
    c = coarse.set_index(np.round(coarse["t_s"], 9))[col]
    common = c.index.intersection(f.index)
    return 2.0 * float(np.max(np.abs(c[common] - f[common])))


def test_generated_model_evaluates_the_aircraft_functions():
    """JSBSim's own evaluation of the written C_L, C_D and C_m (frozen states) equals aircraft.aero and
    aircraft.pitch at the same alpha, effector and pitch rate: the analytic F-16 and the tabulated F-15."""
    for name in ("F-16", "F-15"):
        ac = load_aircraft(name)
        ses = Session(write_aircraft(ac, Planet.flat()), 1 / 120)
        constant_atmosphere(ses, 0.0023769)
        for alpha_deg, delta_deg, q_deg_s in [(-3.0, 4.0, 0.0), (7.3, -11.0, 2.0), (14.2, -20.0, -5.0),
                                              (23.0, 12.0, 1.0)]:
            ses.set_many({"ic/h-sl-ft": 0.0, "ic/terrain-elevation-ft": -1000.0, "ic/vt-fps": 200.0,
                          "ic/gamma-rad": 0.1, "ic/alpha-rad": alpha_deg * DEG, "ic/q-rad_sec": q_deg_s * DEG,
                          "fcs/skijump-delta-rad": delta_deg * DEG})
            ses.run_ic()
            a = ses.get("aero/alpha-rad")
            qhat = ses.get("velocities/q-aero-rad_sec") * ac.mean_chord_ft / (2 * ses.get("velocities/vt-fps"))
            cl, cd = ac.aero.coefficients(a)
            cm = ac.pitch.moment.cm(a, delta_deg * DEG, qhat)
            q_s = ses.get("aero/qbar-psf") * ac.wing_area_ft2
            assert ses.get("forces/fwz-aero-lbs") / q_s == pytest.approx(float(cl), rel=1e-12, abs=1e-12)
            assert ses.get("forces/fwx-aero-lbs") / q_s == pytest.approx(float(cd), rel=1e-12)
            assert ses.get("moments/m-aero-lbsft") / (q_s * ac.mean_chord_ft) == pytest.approx(float(cm), abs=1e-12)
            # Mass, weight force and thrust line as sim has them.
            assert ses.get("inertia/mass-slugs") == pytest.approx(ac.weight_lb / G0_FT_S2, rel=1e-12)
            assert ses.get("accelerations/gravity-ft_sec2") == pytest.approx(G0_FT_S2, rel=1e-9)


def test_actuator_step_is_the_exact_solution_of_sims_effector():
    """The closed-form step against scipy integrating delta' = clip((cmd - delta) / tau, -rate, rate), over steps
    that stay rate limited, leave the limit part way, or never reach it."""
    from scipy.integrate import solve_ivp
    tau, rate, dt = 0.05, 60 * DEG, 1 / 120
    for delta0, cmd in [(0.0, 0.3), (0.0, 0.0035), (0.1, -0.2), (0.0, rate * (tau + 0.5 * dt)), (0.2, 0.19),
                        (0.1, 0.1 - rate * (tau + 0.25 * dt))]:
        ref = solve_ivp(lambda t, d, c=cmd: np.clip((c - d) / tau, -rate, rate), (0, dt), [delta0], rtol=1e-12,
                        atol=1e-14).y[0, -1]
        assert float(actuator_step(np.array([delta0]), np.array([cmd]), dt, tau, rate)[0]) == pytest.approx(
            ref, abs=1e-11)


def test_planets_give_the_stated_gravity():
    """What JSBSim itself reports at sea level over the two planets: 32.174 (flat) and 32.1466 ft/s^2."""
    ac = load_aircraft("F-16")
    for planet, g in ((Planet.flat(), G0_FT_S2), (Planet.jsbsim_earth(), 14.0764417572e15 / 20925646.32546 ** 2)):
        ses = Session(write_aircraft(ac, planet), 1 / 120)
        ses.set_many({"ic/h-sl-ft": 0.0, "ic/terrain-elevation-ft": -1000.0, "ic/vt-fps": 200.0})
        ses.run_ic()
        assert ses.get("accelerations/gravity-ft_sec2") == pytest.approx(g, rel=1e-9)
    assert 32.146 < g < 32.148


@pytest.fixture(scope="module")
def f16_crosscheck():
    return crosscheck("F-16", 0.57, 15.0, "constant-psi", world_studies=False)


@pytest.mark.slow
def test_f16_constant_psi_fly_outs_agree_within_jsbsims_own_error(f16_crosscheck):
    """At sim's launch speed: |JSBSim - sim| over time is within JSBSim's error estimate from dt/2 (sim's own
    error is 1e-8 deg), the difference halves with dt, and it is far below 0.1 deg / 0.5 %."""
    r, h = f16_crosscheck, f16_crosscheck.histories
    assert {"v_launch_kt_q", "v_launch_kt_sim", "v_launch_kt_jsbsim", "max_dtheta_deg", "max_dv_kt",
            "max_dh_ft"} <= set(r)
    for col, key in (("theta_deg", "max_dtheta_deg"), ("v_kt", "max_dv_kt"), ("h_ft", "max_dh_ft"),
                     ("alpha_deg", "max_dalpha_deg")):
        bound = RICHARDSON_SAFETY * self_error(h["jsbsim"], h["jsbsim_half_dt"], col)
        assert r[key] <= bound, (key, r[key], bound)
        coarse, fine = r["dt_study"]
        assert fine[key] < 0.6 * coarse[key], (key, coarse[key], fine[key])  # first order: about half
    assert r["max_dtheta_deg"] < 0.01 and r["max_dalpha_deg"] < 0.01
    # Launch speed: JSBSim at dt against sim, within JSBSim's own dt/2 estimate (the bisections' brackets are
    # 1e-5 wide and interpolated, well inside it).
    coarse, fine = r["dt_study"]
    bound = RICHARDSON_SAFETY * 2 * abs(coarse["v_launch_kt_jsbsim"] - fine["v_launch_kt_jsbsim"])
    assert abs(r["v_launch_kt_jsbsim"] - r["v_launch_kt_sim"]) <= bound
    assert abs(r["launch_rel_diff_jsbsim_vs_sim"]) < 5e-3 and abs(r["launch_rel_diff_jsbsim_vs_q"]) < 5e-3
    fig = crosscheck_figure(r)
    assert len(fig.axes) == 8  # four panels and their difference axes
    import matplotlib.pyplot as plt
    plt.close(fig)


@pytest.mark.parametrize("name", NAMES)
def test_jsbsim_launch_speed_within_half_percent_of_q_domain(name):
    """Bisection with JSBSim as the integrator (default controller, constant psi, coarse bracket): within
    0.5 % of the Q-domain launch speed for all four aircraft (sim's own gap is up to 0.2 %, time-vs-q.md)."""
    ac = load_aircraft(name)
    law = ConstantPitch()
    v_q = solve(QCase(ac, ac.nominal_tw, 15 * DEG, law)).v_launch_kt
    found = launch_speed(Flyout(ac, 15 * DEG, law, PitchController()), ac.nominal_tw, v_q, rel_tol=2e-3)
    assert found.found and abs(found.v_launch_kt / v_q - 1) < 5e-3, (found, v_q)
    assert found.v_launch_kt >= v_q * (1 - 1e-4)  # a real controller never beats the exactly flown law


def test_optimum_alpha_fly_out_agrees_within_jsbsims_own_error():
    """The optimum-alpha law (effector saturating while the aircraft rotates) at 3 % above the Q-domain launch
    speed: again within JSBSim's own dt/2 error estimate."""
    ac = load_aircraft("F-16")
    law = OptimumAlpha(15 * DEG)
    flyout = Flyout(ac, 15 * DEG, law, PitchController())
    v = 1.03 * solve(QCase(ac, 0.57, 15 * DEG, law)).v_launch_kt
    ref = sim_history(flyout, v, 0.57)
    coarse, fine = (fly(flyout, [v], 0.57, JsbsimSetup(dt_s=dt), record=True)[0].history for dt in (1 / 120, 1 / 240))
    t_end = min(ref["t_s"].iloc[-1], coarse["t_s"].iloc[-1])
    c = coarse[coarse["t_s"] <= t_end]
    for col in ("theta_deg", "alpha_deg", "v_kt", "h_ft"):
        diff = np.max(np.abs(c[col] - np.interp(c["t_s"], ref["t_s"], ref[col])))
        assert diff <= RICHARDSON_SAFETY * self_error(coarse, fine, col), col


def test_jsbsim_prints_nothing_unless_verbose(capfd):
    """At the file-descriptor level (JSBSim writes from C++): a generated model and the stock f16."""
    ac = load_aircraft("A-10")
    fly(Flyout(ac, 12 * DEG, ConstantPitch(), PitchController()), [110.0], 0.34)
    rig = StockRig(StockSetup(0.57, 15 * DEG))
    rig.freeze(200.0, 0.1)
    out, err = capfd.readouterr()
    assert out == "" and err == ""
    fly(Flyout(ac, 12 * DEG, ConstantPitch(), PitchController()), [110.0], 0.34, JsbsimSetup(verbose=True))
    out, _ = capfd.readouterr()
    assert "JSBSim" in out


def test_failures_name_the_model_and_the_step(tmp_path):
    ac = load_aircraft("F-16")
    xml = model_xml(ac)
    cases = {"skijump_noground": xml.replace("<ground_reactions/>", ""), "skijump_cut": xml[:600]}
    for name, text in cases.items():
        with pytest.raises(JsbsimError, match=rf"^JSBSim model '{name}' .*load_model failed") as info:
            Session(write_model(name, text, Planet.flat(), root=tmp_path), 1 / 120)
        assert "\n" not in str(info.value)
    # Zero roll and yaw inertia: JSBSim's state goes NaN on the first step; the run stops there, in one line.
    no_inertia = re.sub(r'<i(xx|zz) unit="SLUG\*FT2">[^<]*</i\1>', r'<i\1 unit="SLUG*FT2"> 0 </i\1>', xml)
    files = write_model("skijump_nan", no_inertia, Planet.flat(), root=tmp_path)
    flyout = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    with pytest.raises(JsbsimError, match=r"^JSBSim model 'skijump_nan' .*non-finite at step 1 \(t = 0\.0083 s"):
        fly(flyout, [110.0], 0.57, files=files)
    with pytest.raises(InputError, match="time step"):
        Session(files, 0.0)


@pytest.fixture(scope="module")
def stock():
    rig = StockRig(StockSetup(0.57, 15 * DEG))
    polar = extract_polar(rig, 128.4)
    return rig, polar


def test_stock_f16_weight_and_thrust_as_asked(stock):
    rig, polar = stock
    assert rig.shipped_weight_lb == pytest.approx(20630.0) and rig.weight_lb == pytest.approx(35000.0)
    assert polar.thrust_lb == pytest.approx(0.57 * 35000.0, abs=0.01)  # JSBSim's engine at the launch condition
    assert 0.5 < polar.throttle < 1.0  # in the afterburner range of the F100 (MIL at 0.5)
    assert polar.mach == pytest.approx(kt_to_fps(128.4) / 1116.45, rel=1e-3)


def test_stock_f16_extracted_lift_matches_jsbsim_in_flight(stock):
    """The extracted C_L(alpha) against JSBSim's lift during the stock fly-out (attitude hold, alpha 0-15 deg,
    through the flap switch): equal within the table's interpolation error, once the small elevator and
    pitch-rate terms (also extracted) are added."""
    rig, polar = stock
    h = fly_stock(rig, polar, 128.4, record=True).history
    alpha = h["alpha_deg"].to_numpy() * DEG
    de = h["delta_deg"].to_numpy() * DEG
    qhat = h["qhat"].to_numpy()
    trimmed = polar.interp("cl_trim", alpha)
    correction = polar.interp("cl_de", alpha) * (de - polar.interp("de_trim_rad", alpha)) + polar.interp(
        "cl_q", alpha) * qhat
    # Linear interpolation of a piecewise-linear table between rows h apart errs by at most |second difference|/4;
    # the rows straddling the flap switch (a step) are left out of that estimate: the table has the step itself.
    rows = np.abs(np.diff(polar.cl_trim, 2))
    rows[np.abs(polar.alpha_rad[1:-1] - LEF_SWITCH_ALPHA_RAD) < 1e-3] = 0.0
    bound = float(np.max(rows)) / 4 + 1e-9
    assert h["alpha_deg"].min() < 1.0 and h["alpha_deg"].max() > 14.0 and (h["lef_rad"] > 0).any()
    # The extraction's flap follows the switch in f16.xml row by row; in flight JSBSim's FCS switches on the
    # alpha of the previous step, so the flap lags by one step at the crossing: there the lift differs by the
    # flap's own step, and only there.
    assert np.array_equal(polar.lef_rad, np.where(polar.alpha_rad > LEF_SWITCH_ALPHA_RAD, LEF_DEPLOYED_RAD, 0.0))
    lagged = h["lef_rad"].to_numpy() != np.where(alpha > LEF_SWITCH_ALPHA_RAD, LEF_DEPLOYED_RAD, 0.0)
    crossing = int(np.argmax(alpha > LEF_SWITCH_ALPHA_RAD))
    assert np.nonzero(lagged)[0].tolist() == [crossing]
    error = np.abs(h["cl"].to_numpy() - (trimmed + correction))
    assert np.max(error[~lagged]) <= bound
    flap_step = polar.interp("cl", LEF_SWITCH_ALPHA_RAD + 1e-7) - polar.interp("cl", LEF_SWITCH_ALPHA_RAD - 1e-7)
    assert error[crossing] == pytest.approx(flap_step, abs=bound)
    assert np.max(np.abs(correction)) < 0.01  # the comparison is of C_L(alpha), not of the corrections


@pytest.mark.slow
def test_stock_crosscheck_gap_sources_agree_with_independent_estimates():
    """The stock F-16 gap study through the public entry point. Each source is measured in JSBSim and held
    against an estimate made another way: the thrust effect (throttle fixed against servoed) against sim
    flying JSBSim's thrust table with the law held exactly; the pitch-dynamics effect against the Q domain
    with the polar trimmed at the end of the fly-out (the quasi-static trim drift); JSBSim with an exact hold
    against the Q domain; the flap-switching effect against the Q domain with the flap locked."""
    r = crosscheck("F-16", 0.57, 15.0, "constant-psi", stock=True, rel_tol=1e-4)
    g = r["gap"]
    assert not_in_vocabulary(jsonable(dict(r))) == []  # what `crosscheck jsbsim --stock --json` prints
    assert {"v_launch_kt_q", "v_launch_kt_sim", "v_launch_kt_jsbsim", "max_dtheta_deg", "max_dv_kt",
            "max_dh_ft"} <= set(r)
    assert g["thrust_change_with_speed_kt"] > 0 and g["thrust_change_with_speed_kt"] == pytest.approx(
        g["thrust_change_with_speed_kt_sim"], rel=0.25)
    assert 0 < g["pitch_dynamics_kt"] <= 1.25 * g["trim_drift_bound_kt"]
    assert abs(g["jsbsim_integration_kt"]) < 1e-4 * r["v_launch_kt_q"]
    # JSBSim's own dt effect on the stock launch speed is 0.0015 kt; the flap effect beyond the Q domain's
    # prediction is a difference of two JSBSim searches at one dt.
    assert abs(g["flap_switching_on_gap_kt"]) < 3 * abs(r["v_launch_kt_jsbsim_half_dt"] - r["v_launch_kt_jsbsim"])
    assert r["flight"]["max_psi_error_deg"] < 0.05 and r["flight"]["elevator_saturation_s"] == 0.0
    with pytest.raises(InputError, match="constant-psi"):
        crosscheck("F-16", 0.57, 15.0, "optimum-alpha", stock=True)
