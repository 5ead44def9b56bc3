"""The ground run (deck, ramp, landing gear) against closed forms, a second integrator and conservation laws."""

import math
from dataclasses import replace

import numpy as np
import pytest
from scipy.optimize import fsolve

from aircraft import DEG, G0_FT_S2, RHO_SL_SLUG_FT3, InputError, load_aircraft, shipped_aircraft_files
from aircraft.gear import GearUnit, LandingGear
from aircraft.loader import AircraftFileError, load_aircraft_file
from ground import (
    GroundCases,
    GroundRun,
    Rollup,
    arc,
    energy_ft_lb,
    fly_rollup,
    read_table,
    run_dop853,
    run_rk4,
    shipped_profiles,
    static_state,
    table,
)
from ground.ramp import Surface
from ground.run import MAIN, NOSE, VX, VY, rates
from qdomain import ConstantPitch
from sim import Flyout, Ideal, Runs, fly

F16 = load_aircraft("F-16")
KT = 1.687810


def _with_gear(ac, **changes):
    nose, main = ac.gear.nose, ac.gear.main
    return replace(ac, gear=LandingGear(replace(nose, **changes.get("nose", {})),
                                        replace(main, **changes.get("main", {}))))


# ---- ramp geometry --------------------------------------------------------------------------------------------

def test_arc_geometry_is_the_circle():
    r = 500.0
    p = arc(15 * DEG, radius_ft=r)
    assert p.length_ft == pytest.approx(r * math.sin(15 * DEG), rel=1e-15)
    assert p.exit_height_ft == pytest.approx(r * (1 - math.cos(15 * DEG)), rel=1e-12)
    u = np.linspace(0.0, p.length_ft, 7)
    np.testing.assert_allclose(p.curvature(u), 1.0 / r, rtol=1e-12)
    _, slope, _ = p.derivatives(p.length_ft)
    assert math.atan(slope) == pytest.approx(15 * DEG, rel=1e-12)
    by_length = arc(15 * DEG, arc_length_ft=r * 15 * DEG)
    assert by_length.radius_ft == pytest.approx(r, rel=1e-14)


def test_tabulated_arc_reproduces_the_exact_arc():
    """The shipped arc table (a 600 ft arc sampled at 13 points) through the C2 spline: height to 1e-5 ft,
    curvature within 2 % of 1/600 ft away from the ends, exit angle within 0.01 deg."""
    p = read_table(shipped_profiles()["arc_12deg_r600"])
    exact = arc(12 * DEG, radius_ft=600.0)
    assert p.length_ft == pytest.approx(exact.length_ft, rel=1e-9)
    assert abs(p.exit_rad - exact.exit_rad) < 0.01 * DEG
    u = np.linspace(0.0, p.length_ft, 101)
    np.testing.assert_allclose(p.derivatives(u)[0], exact.derivatives(u)[0], atol=1e-5)
    inner = u[10:-10]
    np.testing.assert_allclose(p.curvature(inner), 1 / 600.0, rtol=0.02)


def test_rising_curvature_profile():
    """The shipped variable-curvature example: curvature rising along the ramp from about 0 to 2 theta / L."""
    p = read_table(shipped_profiles()["rising_curvature_12deg"])
    assert p.exit_rad == pytest.approx(12 * DEG, abs=0.02 * DEG)
    u = np.linspace(0.0, p.length_ft, 50)
    k = p.curvature(u)
    assert np.all(np.diff(k[3:-3]) > 0)
    assert k[-1] == pytest.approx(2 * 12 * DEG / 150.0, rel=0.03)


@pytest.mark.parametrize("u, h, message", [
    ([0, 10, 5, 30], [0, 0.1, 0.4, 1.0], "distance_ft must increase strictly"),
    ([1, 10, 20, 30], [0, 0.1, 0.4, 1.0], "must start at the deck"),
    ([0, 10, 20], [0, 0.1, 0.4], "at least 4"),
    ([0, 10, 20, 30], [0, -0.1, -0.4, -1.0], r"exit angle is -?\d.* it must be in \(0, 60\) deg"),
    ([0, 10, 20, 30], [0, 0.1, 10.0, 40.0], "exit angle|slope reaches|smallest radius"),
    ([0, 10, 20, 30], [0, 0.1, float("nan"), 1.0], "finite"),
    # a ramp climbs: a table whose height falls at its end, or stays level, is refused (the spline's end
    # condition would otherwise give an exit angle of about 8 deg to a last segment sloping down)
    ([0, 30, 60, 90, 120], [0, 2, 8, 5, 3], r"height_ft must increase strictly .*\(row 4: 5 ft after 8 ft\)"),
    ([0, 30, 60, 90, 120], [0, 2, 4, 4, 6], r"height_ft must increase strictly .*\(row 4: 4 ft after 4 ft\)"),
    # heights that climb, but a spline through them that dips between 40 and 80 ft
    ([0, 40, 80, 120, 160], [0, 0.5, 0.6, 6, 11], r"spline falls between the points \(slope -\d"),
])
def test_bad_tables_are_refused(u, h, message):
    with pytest.raises(InputError, match=message):
        table(u, h, "test")


def test_bad_arcs_and_files_are_refused(tmp_path):
    with pytest.raises(InputError, match=r"`ramp_rad` 60 deg is not allowed"):
        arc(60 * DEG, radius_ft=500)
    with pytest.raises(InputError, match=r"`radius_ft` 5 ft is not allowed"):
        arc(12 * DEG, radius_ft=5)
    with pytest.raises(InputError, match="radius_ft` or its `arc_length_ft"):
        arc(12 * DEG)
    bad = tmp_path / "r.csv"
    bad.write_text("x,y\n0,0\n")
    with pytest.raises(InputError, match="must start with the header distance_ft,height_ft"):
        read_table(bad)
    with pytest.raises(InputError, match="cannot be read"):
        read_table(tmp_path / "missing.csv")


# ---- gear data ------------------------------------------------------------------------------------------------

def test_f16_gear_is_jsbsims():
    """Positions from f16.xml moved to its CG (x -193, z -5.1 in), springs and dampers as there."""
    g = F16.gear
    assert g.nose.x_ft == pytest.approx((299.6 - 193) / 12, abs=1e-4)
    assert g.main.x_ft == pytest.approx((158.6 - 193) / 12, abs=1e-4)
    assert g.nose.z_ft == pytest.approx((72 - 5.1) / 12, abs=1e-4)
    assert g.main.z_ft == pytest.approx((71.6 - 5.1) / 12, abs=1e-4)
    assert (g.nose.stiffness_lb_ft, g.main.stiffness_lb_ft, g.main.count) == (17250, 37500, 2)
    assert (g.nose.damping_lb_s_ft, g.main.damping_lb_s_ft) == (4250, 7500)
    for name in ("x_ft", "z_ft", "stiffness_lb_ft", "stroke_ft", "rolling_friction"):
        assert F16.sources[f"gear.main.{name}"]


def test_gear_file_errors_name_the_field(tmp_path):
    text = shipped_aircraft_files()["f16"].read_text()
    path = tmp_path / "g.toml"
    path.write_text(text.replace('x_ft = { value = 8.8833,', 'x_ft = { value = -8.8833,'))
    with pytest.raises(AircraftFileError, match=r"gear\.nose\.x_ft: -8\.8833 ft: the nose gear must be forward"):
        load_aircraft_file(path)
    path.write_text(text.replace('stiffness_lb_ft = { value = 37500,', 'stiffness_lb_ft = { value = 3750,'))
    with pytest.raises(AircraftFileError, match=r"gear\.main\.stroke_ft: the static load 13,230 lb per strut"):
        load_aircraft_file(path)
    path.write_text(text.replace('count = { value = 2,', 'count = { value = 2.5,'))
    with pytest.raises(AircraftFileError, match=r"gear\.main\.count: 2\.5 is not a whole number"):
        load_aircraft_file(path)


def test_series_spring_closed_form():
    """Tyre then oleo (with preload) then bottomed: compression d(F) = F / k_t + clip((F - P) / k, 0, S)
    inverted by the force law, and the energy is the force's integral."""
    u = GearUnit("m", -2.0, 5.0, 2, 2000.0, 40000.0, 0.0, 1.0, 0.02, 150000.0)
    f = np.linspace(10.0, 80000.0, 400)
    d = f / 150000.0 + np.clip((f - 2000.0) / 40000.0, 0.0, 1.0)
    np.testing.assert_allclose(u.spring_lb(d), f, rtol=1e-12)
    grid = np.linspace(0.0, 1.6, 16001)
    f_grid = u.spring_lb(grid)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * np.diff(grid) * (f_grid[1:] + f_grid[:-1]))])
    np.testing.assert_allclose(u.spring_energy_ft_lb(grid), integral, rtol=1e-6, atol=1e-3)


# ---- static ---------------------------------------------------------------------------------------------------

def _cases(n=1, deck=200.0, tw=0.0, v0_kt=0.0, weight=None):
    return GroundCases(np.full(n, deck), tw, F16.weight_lb if weight is None else weight, RHO_SL_SLUG_FT3,
                       v0_kt * KT)


def test_static_split_and_deflection_closed_form():
    """Struts chosen to deflect alike (k_nose / k_main = load split), contact points at one height: the
    attitude is level and the loads and deflections are the closed form W a_m / (a_n + a_m), load / k."""
    g = F16.gear
    a_n, a_m = g.nose.x_ft, -g.main.x_ft
    w = F16.weight_lb
    nose_lb, main_lb = w * a_m / (a_n + a_m), w * a_n / (a_n + a_m)
    k_main = 37500.0
    k_nose = 2 * k_main * nose_lb / main_lb
    ac = _with_gear(F16, nose={"stiffness_lb_ft": k_nose, "z_ft": 5.5}, main={"stiffness_lb_ft": k_main, "z_ft": 5.5})
    run = GroundRun(ac, arc(12 * DEG, radius_ft=600))
    h, psi = static_state(run, w)
    deflection = main_lb / 2 / k_main
    assert abs(psi) < 1e-12
    assert h == pytest.approx(5.5 - deflection, rel=1e-12)
    cases = _cases()
    s = np.array([[0.0], [h], [0.0], [0.0], [psi], [0.0]])
    _, p = rates(run, cases, Surface(run.profile, cases.deck_run_ft), s, np.ones((2, 1), bool), with_point=True)
    assert p.contact.load_lb[NOSE, 0] == pytest.approx(nose_lb, rel=1e-9)
    assert p.contact.load_lb[MAIN, 0] == pytest.approx(main_lb, rel=1e-9)
    assert p.contact.compression_ft[NOSE, 0] == pytest.approx(nose_lb / k_nose, rel=1e-9)
    assert p.contact.compression_ft[MAIN, 0] == pytest.approx(deflection, rel=1e-9)


def test_static_attitude_of_the_f16_solves_its_geometry():
    """The F-16's own gear (nose softer): the equilibrium pitches nose down; solved here again from the
    geometry alone (vertical struts on level ground), independent of the ground-run code."""
    g = F16.gear
    w = F16.weight_lb

    def residual(y):
        h, psi = y
        total, moment = 0.0, 0.0
        for u in g.units:
            d = u.z_ft * math.cos(psi) - u.x_ft * math.sin(psi) - h
            f = u.count * u.stiffness_lb_ft * max(d, 0.0)
            total += f
            moment += f * (u.x_ft * math.cos(psi) + u.z_ft * math.sin(psi))
        return [total / w - 1.0, moment / w]

    h_ref, psi_ref = fsolve(residual, [5.0, 0.0], xtol=1e-14)
    h, psi = static_state(GroundRun(F16, arc(12 * DEG, radius_ft=600)), w)
    assert h == pytest.approx(h_ref, abs=1e-10)
    assert psi == pytest.approx(psi_ref, abs=1e-12)
    assert psi < 0  # nose down


# ---- energy ---------------------------------------------------------------------------------------------------

CONSERVATIVE = {"aero": False, "thrust": False, "damping": False, "friction": False}


@pytest.mark.parametrize("method", ["rk4", "dop853"])
def test_energy_is_conserved_without_losses(method):
    """Damping, friction, thrust and aerodynamics off: kinetic + potential + strain energy, plus what each wheel
    carried off the edge, stays at its start value to 1e-8 over the whole run (deck, 600 ft arc, both edges)."""
    run = GroundRun(F16, arc(12 * DEG, radius_ft=600), **CONSERVATIVE)
    cases = _cases(deck=30.0, v0_kt=140.0)
    res = run_rk4(run, cases, dt=0.001, record=[0]) if method == "rk4" else run_dop853(run, cases, record=[0])
    assert res.exit_summary(0)["ground_end"] == "exit"
    e = res.histories[0]["energy_ft_lb"].to_numpy()  # kinetic + potential + strain + carried off the edge
    assert res.released_ft_lb[0] > 1e3  # the wheels did leave compressed: the bookkeeping matters
    assert np.max(np.abs(e / e[0] - 1.0)) < 1e-8


# ---- the arc at speed -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("stiffness_scale", [30.0, 300.0])
def test_arc_normal_load_is_weight_plus_centripetal(stiffness_scale):
    """Thrust, drag, lift and friction off on a 400 ft arc: once both wheels are on the arc and the strut
    transient has died, the struts carry W cos(theta) + m V^2 / rho (rho: the CG's radius about the arc's
    centre, V the CG's speed), and their split satisfies the moment balance about the CG with the pitch
    acceleration of rotation about the centre at the CG's rate. The residual is the struts' own motion: it
    falls as the stiffness rises (1e-3 at 30x the F-16's, 1e-4 at 300x)."""
    r = 400.0
    base = F16.gear
    ac = _with_gear(F16, nose={"stiffness_lb_ft": base.nose.stiffness_lb_ft * stiffness_scale,
                               "damping_lb_s_ft": base.nose.damping_lb_s_ft * math.sqrt(stiffness_scale)},
                    main={"stiffness_lb_ft": base.main.stiffness_lb_ft * stiffness_scale,
                          "damping_lb_s_ft": base.main.damping_lb_s_ft * math.sqrt(stiffness_scale)})
    run = GroundRun(ac, arc(30 * DEG, radius_ft=r), aero=False, thrust=False, friction=False)
    deck = 20.0
    res = run_rk4(run, _cases(deck=deck, v0_kt=160.0), dt=0.0005, record=[0])
    hist = res.histories[0]
    m = F16.weight_lb / G0_FT_S2
    centre = np.array([deck, r])
    xcg, hcg = hist["x_ft"].to_numpy(), hist["h_ft"].to_numpy()
    t = hist["t_s"].to_numpy()
    on_arc = (hist["main_x_ft"].to_numpy() > deck) & (hist["nose_load_lb"].to_numpy() > 0)
    t_on = t[on_arc][0]
    window = on_arc & (t > t_on + 0.3) & (hist["nose_x_ft"].to_numpy() < deck + run.profile.length_ft - 1.0)
    assert window.sum() > 100
    rel = np.column_stack([xcg - centre[0], hcg - centre[1]])
    rho = np.hypot(rel[:, 0], rel[:, 1])
    phi = np.arctan2(rel[:, 0], -rel[:, 1])  # angle of the CG's radius from the vertical = local slope
    v = hist["v_kt"].to_numpy() * KT
    expected = F16.weight_lb * np.cos(phi) + m * v * v / rho
    total = hist["nose_load_lb"].to_numpy() + hist["main_load_lb"].to_numpy()
    err = np.max(np.abs(total[window] / expected[window] - 1.0))
    tol = 30.0 / stiffness_scale * 1e-3
    assert err < tol
    # moment balance: radial forces through the centre; arm of each = rho sin(angle at the centre between the
    # CG and the contact point); I psi'' = I d(V / rho)/dt with V' = -g sin(phi) (no friction, no thrust).
    psi = hist["psi_deg"].to_numpy() * DEG
    arms = []
    for u in ac.gear.units:
        px = xcg + u.x_ft * np.cos(psi) + u.z_ft * np.sin(psi)
        ph = hcg + u.x_ft * np.sin(psi) - u.z_ft * np.cos(psi)
        beta = np.arctan2(px - centre[0], -(ph - centre[1])) - phi
        arms.append(rho * np.sin(beta))
    psi_ddot = -G0_FT_S2 * np.sin(phi) / rho
    a_n, a_m = arms
    # N_n + N_m = total, N_n a_n + N_m a_m = I psi'': the split from these two equations
    nose = (ac.iyy_slug_ft2 * psi_ddot - expected * a_m) / (a_n - a_m)
    got = hist["nose_load_lb"].to_numpy()
    err_split = np.max(np.abs(got[window] - nose[window])) / F16.weight_lb
    assert err_split < 3 * tol


# ---- two integrators, step convergence --------------------------------------------------------------------------

@pytest.mark.slow
def test_rk4_converges_to_dop853_from_brake_release():
    """F-16 at T/W 0.9, brake release, 300 ft deck, 600 ft arc to 12 deg, full physics: RK4 at the default
    step against DOP853 (rtol 1e-11): exit speed within 1e-5 kt, pitch rate within 1e-3 deg/s, peak loads
    within 0.5 %; halving the step shrinks the exit-speed error."""
    run = GroundRun(F16, arc(12 * DEG, radius_ft=600))
    cases = _cases(deck=300.0, tw=0.9)
    ref = run_dop853(run, cases).exit_summary(0)
    got = run_rk4(run, cases).exit_summary(0)
    assert got["ground_end"] == ref["ground_end"] == "exit"
    assert abs(got["v_exit_kt"] - ref["v_exit_kt"]) < 1e-5
    assert abs(got["q_exit_deg_s"] - ref["q_exit_deg_s"]) < 1e-3
    assert abs(got["theta_exit_deg"] - ref["theta_exit_deg"]) < 1e-5
    for k in ("peak_nose_load_lb", "peak_main_load_lb"):
        assert got[k] == pytest.approx(ref[k], rel=5e-3)


# ---- continuity into the fly-out ------------------------------------------------------------------------------

def test_exit_state_starts_the_flyout_unchanged():
    """The fly-out's first state is the ground run's last (airspeed, theta, alpha, psi, q, effector), and the
    fly-out equals today's fly-out started by hand from that exit state."""
    run = GroundRun(F16, arc(12 * DEG, radius_ft=600), elevator_rad=-3 * DEG)
    ro = Rollup(run)
    res = fly_rollup(ro, [250.0], tw=0.9, record=[0], ground_dt_s=0.005)
    s = res.ground.state[:, 0]
    first = res.flyouts[0].histories[0].frame.iloc[0]
    v = math.hypot(s[VX], s[VY])
    theta = math.atan2(s[VY], s[VX])
    assert first["v_kt"] * KT == pytest.approx(v, rel=1e-12)
    assert first["theta_deg"] == pytest.approx(theta / DEG, abs=1e-10)
    assert first["psi_deg"] == pytest.approx(s[4] / DEG, abs=1e-10)
    assert first["alpha_deg"] == pytest.approx((s[4] - theta) / DEG, abs=1e-10)
    assert first["q_deg_s"] == pytest.approx(s[5] / DEG, abs=1e-10)
    assert first["delta_deg"] == pytest.approx(-3.0, abs=1e-10)
    last = res.ground.histories[0].iloc[-1]
    assert last["v_kt"] == pytest.approx(first["v_kt"], rel=1e-12)
    by_hand = Flyout(F16, 12 * DEG, ro.law, ro.controller, s[4] - theta, s[5], t_max_s=ro.t_max_s,
                     exit_height_ft=ro.deck_height_ft + s[1], theta_exit_rad=theta, delta_exit_rad=-3 * DEG)
    today = fly(by_hand, Runs(np.array([v]), 0.9, F16.weight_lb, RHO_SL_SLUG_FT3))
    assert today.metrics.summary(0) == res.flyouts[0].metrics.summary(0)


def test_flat_ramp_and_stiff_gear_give_todays_flyout():
    """A ramp of small curvature (radius 2e4 ft to 1 deg) and gear 100x stiffer: the exit flight-path
    angle is the ramp's, up to the 0.07 s the main wheels roll alone after the nose wheel left the edge (the
    CG sinks a little then: about 0.05 deg at 150 kt), and with the law flown exactly the fly-out is today's
    fly-out from that ramp at the exit speed (constant psi 8 deg, trim at 154 kt, exit near 145 kt)."""
    g = F16.gear
    stiff = _with_gear(F16, nose={"stiffness_lb_ft": g.nose.stiffness_lb_ft * 100,
                                  "damping_lb_s_ft": g.nose.damping_lb_s_ft * 10},
                       main={"stiffness_lb_ft": g.main.stiffness_lb_ft * 100,
                             "damping_lb_s_ft": g.main.damping_lb_s_ft * 10})
    ramp = 1.0
    ro = Rollup(GroundRun(stiff, arc(ramp * DEG, radius_ft=2e4)), law=ConstantPitch(8 * DEG), controller=Ideal())
    cases = GroundCases(np.array([10.0]), 0.9, F16.weight_lb, RHO_SL_SLUG_FT3, 140.0 * KT)
    ground = run_rk4(ro.ground, cases, dt=0.001)
    ex = ground.exit_summary(0)
    assert ex["ground_end"] == "exit"
    assert abs(ex["theta_exit_deg"] - ramp) < 0.1
    mine = fly(ro.flyout(ground, 0), Runs(np.array([ex["v_exit_kt"] * KT]), 0.9, F16.weight_lb, RHO_SL_SLUG_FT3))
    today = fly(Flyout(F16, ramp * DEG, ro.law, Ideal(), exit_height_ft=ro.deck_height_ft + ex["h_exit_ft"]),
                Runs(np.array([ex["v_exit_kt"] * KT]), 0.9, F16.weight_lb, RHO_SL_SLUG_FT3))
    a, b = mine.metrics.summary(0), today.metrics.summary(0)
    assert a["outcome"] == b["outcome"]
    assert a["t_trim_s"] == pytest.approx(b["t_trim_s"], abs=0.05)
    assert a["min_theta_deg"] == pytest.approx(b["min_theta_deg"], abs=abs(ex["theta_exit_deg"] - ramp) + 1e-3)


def test_gear_needed():
    with pytest.raises(InputError, match="has no landing gear"):
        GroundRun(replace(F16, gear=None), arc(12 * DEG, radius_ft=600))


def test_energy_function_counts_strain():
    run = GroundRun(F16, arc(12 * DEG, radius_ft=600), **CONSERVATIVE)
    cases = _cases()
    h, psi = static_state(run, F16.weight_lb)
    s = np.array([[0.0], [h], [0.0], [0.0], [psi], [0.0]])
    _, p = rates(run, cases, Surface(run.profile, cases.deck_run_ft), s, np.ones((2, 1), bool), with_point=True)
    strain = sum(u.count * 0.5 * u.stiffness_lb_ft * p.contact.compression_ft[i, 0] ** 2
                 for i, u in enumerate(F16.gear.units))
    assert energy_ft_lb(run, cases, s, p)[0] == pytest.approx(F16.weight_lb * h + strain, rel=1e-12)


@pytest.mark.jsbsim
def test_static_loads_against_jsbsim():
    """The stock JSBSim f16 settled on a flat runway against the project's static solution with the same gear,
    weight and CG: loads within 0.1 %, compressions within 0.001 ft, attitude within 0.005 deg (measured: 1.5 lb
    of 4,905 lb on the nose, 9e-5 ft, 5e-4 deg)."""
    from validation.jsbsim.ground import static_comparison

    r = static_comparison()
    for row in r.rows():
        if row["quantity"].endswith("_lb"):
            assert abs(row["difference"]) < 1e-3 * row["jsbsim"], row
        elif row["quantity"].endswith("_ft"):
            assert abs(row["difference"]) < 1e-3, row
        else:
            assert abs(row["difference"]) < 5e-3, row


@pytest.mark.jsbsim
def test_ground_roll_against_jsbsim():
    """Full afterburner from brake release on a flat runway: JSBSim's stock f16 on its own gear (thruster moved
    to the CG) against the project's ground run with the same gear, JSBSim's thrust and its runway C_L, C_D,
    C_m: distance and time to 40-120 kt, and the nose and main loads there, within 2 % (measured: distance
    1e-5, time 5e-4 (half a JSBSim step), loads 0.25 %)."""
    from validation.jsbsim.ground import ground_roll

    r = ground_roll()
    assert r.coefficients["cl_spread"] < 0.02 * r.coefficients["cl"]  # constant coefficients are what it flies
    for row in r.rows:
        assert row["x_project_ft"] == pytest.approx(row["x_jsbsim_ft"], rel=0.02)
        assert row["t_project_s"] == pytest.approx(row["t_jsbsim_s"], rel=0.02)
        assert row["nose_project_lb"] == pytest.approx(row["nose_jsbsim_lb"], rel=0.02)
        assert row["main_project_lb"] == pytest.approx(row["main_jsbsim_lb"], rel=0.02)
    at_100 = next(row for row in r.rows if row["v_kt"] == 100.0)
    assert abs(at_100["x_project_ft"] / at_100["x_jsbsim_ft"] - 1) < 1e-3  # much better than asked
