"""The compiled kernel (sim.kernel, sim.compiled) against the numpy engine, its reference.

The bound: the kernel's atan2, sin and cos (sim.kernel.fastmath) are within MAX_ULP units in the last place of
numpy's (tested here on dense samples); everything else is the numpy engine's arithmetic in the same order
(IEEE, no fused multiply-add), the optimum-alpha law's iterative solve included (each run stops iterating at
its own convergence in both engines, not when the whole batch has). A few ulp in theta at
each of a fly-out's 3,000 stage evaluations (|theta| < 1.6 rad: 4 ulp is under 1e-15 rad) do not grow in
this stable flight; theta_min is held to 1e-13 rad, every other metric to 1e-10 relative, and every
outcome must be the same (10,000 runs drawn around the launch speed, about half failing, per aircraft
and law; fewer for the other models, the controllers and the study).
"""

import subprocess
import sys
import warnings
from dataclasses import replace

import numpy as np
import pytest

from aircraft import (
    DEG,
    SEA_LEVEL,
    InputError,
    TabulatedAero,
    TabulatedPitch,
    TabulatedThrust,
    ThrustTable,
    make_propulsion,
)
from montecarlo import ErrorModel, Study, margin_study, run_study
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve
from qdomain.effector import Scheduled, StickFixed
from qdomain.optimum import optimum_alpha
from sim import Flyout, Ideal, PitchController, Runs, fly, fly_batch, fly_rk4, launch_speed, resolve_engine
from sim import engine as engine_module
from sim.compiled import kernel_supports
from sim.control import EffectorHistory, HeldEffector, ReferenceFollowing
from sim.kernel.fastmath import MAX_ULP, atan2, sincos
from tests.conftest import NAMES

THETA_TOL_RAD = 1e-13
REL_TOL = 1e-10
FIELDS = ("sink_ft", "drop_below_exit_ft", "max_alpha_rad", "max_nz_g", "t_trim_s", "x_trim_ft", "t_end_s",
          "saturation_s")


def ulp_error(got, want):
    return np.max(np.abs(got - want) / np.spacing(np.maximum(np.abs(want), np.finfo(float).tiny)))


def test_fastmath_within_its_bound_of_numpy():
    rng = np.random.default_rng(3)
    y = rng.standard_normal(200_000) * np.exp(rng.uniform(-15, 15, 200_000))
    x = rng.standard_normal(200_000) * np.exp(rng.uniform(-15, 15, 200_000))
    edges = np.array([0.0, 1.0, -1.0, 1e-300, -1e-300])
    y, x = np.concatenate([y, np.repeat(edges, 5)]), np.concatenate([x, np.tile(edges, 5)])
    keep = ~((x == 0) & (y == 0))
    got = np.array([atan2(a, b) for a, b in zip(y[keep][:20000], x[keep][:20000], strict=True)])
    assert ulp_error(got, np.arctan2(y[keep][:20000], x[keep][:20000])) <= MAX_ULP
    angles = np.concatenate([rng.uniform(-4, 4, 10000), rng.uniform(-1000, 1000, 5000), rng.uniform(-1e-6, 1e-6, 500),
                             np.arange(-8, 9) * (np.pi / 4)])
    s, c = np.array([sincos(a) for a in angles]).T
    # ulp of the result, except near a zero of sin or cos, where the absolute error is what the reduction gives
    for got, want in ((s, np.sin(angles)), (c, np.cos(angles))):
        big = np.abs(want) > 1e-3
        assert ulp_error(got[big], want[big]) <= MAX_ULP
        assert np.max(np.abs(got - want)) <= 4e-16
    assert np.isnan(atan2(np.nan, 1.0)) and np.isnan(sincos(np.nan)[0])


def agree(flyout, runs, dt=0.02):
    """The kernel's metrics against the numpy engine's: outcomes identical, theta_min and the rest in bounds."""
    assert kernel_supports(flyout)  # else fly_batch would fly numpy against itself
    ref = fly_rk4(flyout, runs, dt=dt).metrics
    got = fly_batch(flyout, runs, dt=dt, engine="compiled")
    bad = np.nonzero(ref.outcome != got.outcome)[0]
    assert bad.size == 0, f"outcomes differ at runs {bad[:10]}: {ref.outcome[bad[:10]]} vs {got.outcome[bad[:10]]}"
    np.testing.assert_allclose(got.min_theta_rad, ref.min_theta_rad, rtol=0, atol=THETA_TOL_RAD)
    for f in FIELDS:
        np.testing.assert_allclose(getattr(got, f), getattr(ref, f), rtol=REL_TOL, atol=0, err_msg=f)
    return ref


def around_launch(flyout, tw, n, seed=0, engine="compiled", **search):
    """n runs drawn around the time-domain launch speed (exit speed 3 %, T/W 2 % 1-sigma, the speed searched by
    ``engine``, ``search`` as launch_speed's options): about half fail. Where the draw is centred does not enter
    the comparison, only that it straddles the launch speed (check_around_launch asserts that from the numpy
    engine's outcomes), so the kernel's search finds it, to 1e-4."""
    v = launch_speed(flyout, tw, **{"rel_tol": 1e-4, **search}, engine=engine).v_launch_kt
    rng = np.random.default_rng(seed)
    return Runs.nominal(flyout, v * (1 + 0.03 * rng.standard_normal(n)), tw * (1 + 0.02 * rng.standard_normal(n)))


def check_around_launch(flyout, tw, n, search_engine="compiled", **search):
    ref = agree(flyout, around_launch(flyout, tw, n, engine=search_engine, **search))
    failing = np.mean(ref.outcome != 0)
    assert 0.2 < failing < 0.8, failing  # the draw straddles the launch speed


@pytest.mark.parametrize("law", [ConstantPitch(), OptimumAlpha()], ids=["constant-psi", "optimum-alpha"])
def test_kernel_agrees_quick(fleet, law):
    ac = fleet["F-16"]
    check_around_launch(Flyout(ac, 15 * DEG, law, PitchController()), ac.nominal_tw, 400)


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("law", [ConstantPitch(), OptimumAlpha()], ids=["constant-psi", "optimum-alpha"])
def test_kernel_agrees_on_10000_runs(fleet, name, law):
    ac = fleet[name]
    check_around_launch(Flyout(ac, 15 * DEG, law, PitchController()), ac.nominal_tw, 10_000)


# The laws that set the effector, flown by the held effector (sim.control.HeldEffector): per aircraft the T/W,
# ramp (deg) and a setting (deg) that trims below the stall and flies away (tests/test_pitch_qdomain.py's cases;
# the A-10 decelerates off any ramp at its nominal T/W 0.34), from an exit alpha and nose-up rate of their own.
EFFECTOR_CASES = {"F-4": (0.52, 15.0, -5.0), "A-10": (0.45, 12.0, -3.0), "F-15": (0.71, 15.0, -10.0),
                  "F-16": (0.57, 15.0, -2.0)}
ALPHA_EXIT_DEG, Q_EXIT_DEG_S = 1.0, 3.0


def effector_law(name, kind):
    """Stick fixed at the case's setting, or a schedule that moves the effector 3 deg nose-up to it as Q rises
    (three rows: two segments and the held ends), with the exit alpha and rate."""
    _, _, setting = EFFECTOR_CASES[name]
    exit_conditions = (ALPHA_EXIT_DEG * DEG, Q_EXIT_DEG_S * DEG)
    if kind == "stick-fixed":
        return StickFixed(setting * DEG, *exit_conditions)
    return Scheduled(np.array([0.1, 0.5, 2.0]), np.array([setting - 3.0, setting - 1.5, setting]) * DEG,
                     *exit_conditions)


def effector_flyout(ac, kind, **kwargs):
    tw, ramp, _ = EFFECTOR_CASES[ac.name]
    law = effector_law(ac.name, kind)
    return Flyout(ac, ramp * DEG, law, HeldEffector(), law.alpha_exit_rad, law.q_exit_rad_s, **kwargs), tw


EFFECTOR_RUNS = 10_000
"""Runs per aircraft and effector law, the issue's number: a test takes 4-6 s (stick fixed) and 7-14 s (scheduled)
on this 2-core machine shared at a load of 4-5, nearly all of it the numpy engine's (the effector laws' flights
are long: they end up to 18 s after the exit)."""
EFFECTOR_SEARCH = {"search_engine": "compiled", "guess_kt": 120.0, "rel_tol": 1e-4}
"""Where the effector laws' draws are centred: the kernel's launch speed from one first guess for every aircraft
(the Q-domain solution of eq 2.28, the search's own first guess, takes longer than the fly-outs compared; where
the draw is centred does not enter the comparison, only that it straddles the launch speed)."""


@pytest.mark.slow
@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("kind", ["stick-fixed", "scheduled"])
def test_kernel_agrees_with_the_effector_laws_on_every_aircraft(fleet, name, kind):
    """Every shipped aircraft (linear and tabulated pitch models), each law that sets the effector."""
    flyout, tw = effector_flyout(fleet[name], kind)
    check_around_launch(flyout, tw, EFFECTOR_RUNS, **EFFECTOR_SEARCH)


@pytest.mark.parametrize("kind", ["stick-fixed", "scheduled"])
def test_kernel_agrees_with_the_effector_laws_quick(fleet, kind):
    """The F-15 (its pitch model a table), and the F-16 on its thrust table."""
    f15, f16 = fleet["F-15"], fleet["F-16"]
    check_around_launch(*effector_flyout(f15, kind), 500, **EFFECTOR_SEARCH)
    check_around_launch(*effector_flyout(f16, kind, propulsion=make_propulsion("table", f16)), 500,
                        **EFFECTOR_SEARCH)


# The replay controllers (sim.control.EffectorHistory, ReferenceFollowing), which fly an optimal control's
# histories scheduled against distance. Their schedules here are the recorded history of the default controller's
# constant-psi fly-out 10 % above its launch speed: a physically consistent flight, as an optimum is, without
# solving one. The law is optimum alpha's (its only part is the trim point: the kernel is given no law).
REPLAY_RUNS = 2_000
"""Runs per aircraft and replay controller: fewer than the laws' 10,000 (these controllers fly one optimum at a
time, not studies); the numpy engine flies them at about 600 a second, no alpha solve."""


def replay_flyout(ac, kind):
    base = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController())
    v_kt = 1.1 * launch_speed(base, ac.nominal_tw, rel_tol=1e-4).v_launch_kt
    frame = fly_rk4(base, Runs.nominal(base, [v_kt], ac.nominal_tw), record=[0]).histories[0].frame
    x_ft = frame["x_ft"].to_numpy()
    keep = np.append(True, np.diff(x_ft) > 0)
    x_ft = x_ft[keep] - x_ft[0]
    eff = ac.pitch.effector
    delta = np.clip(frame["delta_deg"].to_numpy()[keep] * DEG, eff.delta_min_rad, eff.delta_max_rad)
    if kind == "effector-history":
        controller = EffectorHistory(x_ft, delta)
    else:
        controller = ReferenceFollowing(x_ft, frame["psi_deg"].to_numpy()[keep] * DEG,
                                        frame["q_deg_s"].to_numpy()[keep] * DEG, delta)
    return Flyout(ac, 15 * DEG, OptimumAlpha(), controller)


@pytest.mark.parametrize("name", NAMES)
@pytest.mark.parametrize("kind", ["effector-history", "reference-following"])
def test_kernel_agrees_with_the_replay_controllers(fleet, name, kind):
    """Every shipped aircraft, each replay controller: the schedule's interpolation, its rate fed forward and
    the servo's saturation as the numpy engine's."""
    ac = fleet[name]
    flyout = replay_flyout(ac, kind)
    check_around_launch(flyout, ac.nominal_tw, REPLAY_RUNS, guess_kt=120.0)


def tabulated_variants(ac):
    """The aircraft with its aerodynamics as linear and as cubic tables, and its pitch model as a table, built from
    its own models (so the fly-outs are close to the analytic ones), and a thrust table."""
    alpha_deg = np.arange(-10.0, 30.01, 2.5)
    linear = ac.aero.tabulate(alpha_deg)
    cubic = TabulatedAero(linear.alpha_rad, linear.cl_table, linear.cd_table, "cubic")
    moment = ac.pitch.moment
    a_rad, d_rad = np.arange(-10.0, 31.0, 5.0) * DEG, np.arange(-25.0, 26.0, 5.0) * DEG
    grid = np.array([[moment.cm(a, d, 0.0) for d in d_rad] for a in a_rad])
    pitch = replace(ac.pitch, moment=TabulatedPitch(a_rad, d_rad, grid, moment.cm_q_per_rad))
    table = ThrustTable(np.array([0.0, 100.0, 200.0, 400.0]), np.array([1.05, 1.0, 0.93, 0.85]))
    return {"linear-table aero": replace(ac, aero=linear), "cubic-table aero": replace(ac, aero=cubic),
            "table pitch": replace(ac, pitch=pitch), "thrust table": replace(ac, thrust_table=table)}


@pytest.mark.parametrize("variant", ["linear-table aero", "cubic-table aero", "table pitch", "thrust table"])
@pytest.mark.parametrize("law", [ConstantPitch(), OptimumAlpha()], ids=["constant-psi", "optimum-alpha"])
def test_kernel_agrees_for_every_model(fleet, variant, law):
    ac = tabulated_variants(fleet["F-16"])[variant]
    prop = TabulatedThrust.of(ac) if variant == "thrust table" else Flyout(ac, 15 * DEG).propulsion
    check_around_launch(Flyout(ac, 15 * DEG, law, PitchController(), propulsion=prop), ac.nominal_tw, 600)


@pytest.mark.parametrize("law", [ConstantPitch(), OptimumAlpha()], ids=["constant-psi", "optimum-alpha"])
def test_kernel_agrees_with_the_ideal_controller_and_other_criteria(fleet, law):
    ac = fleet["F-15"]  # its pitch model is a table
    # the optimum law flown exactly: its alpha enters the flight directly, so a solve that stopped elsewhere
    # would show (qdomain.optimum._safeguarded_newton: each element stops at its own convergence, as the kernel)
    check_around_launch(Flyout(ac, 12 * DEG, law, Ideal()), ac.nominal_tw, 600)
    fo = Flyout(ac, 15 * DEG, law, PitchController(), max_sink_ft=2.0, exit_height_ft=10.0, t_max_s=6.0)
    ref = agree(fo, Runs.nominal(fo, np.linspace(60.0, 110.0, 300)))
    assert len(set(ref.outcome)) >= 3  # impacts, sinks, flyaways (and timeouts) all met
    fixed = Flyout(ac, 15 * DEG, law, PitchController(), t_max_s=8.0)
    runs = Runs.nominal(fixed, np.linspace(70.0, 110.0, 200))
    ref = fly_rk4(fixed, runs, stop_when_done=False).metrics
    got = fly_batch(fixed, runs, stop_when_done=False)
    assert np.array_equal(ref.outcome, got.outcome)
    np.testing.assert_allclose(got.t_end_s, ref.t_end_s, rtol=REL_TOL)
    np.testing.assert_allclose(got.min_theta_rad, ref.min_theta_rad, rtol=0, atol=THETA_TOL_RAD)


def test_optimum_alpha_of_a_point_does_not_depend_on_its_batch(fleet):
    """The numpy solve of the optimum-alpha law, lock step over a batch, gives each point what it gives that
    point alone (what the kernel computes, run by run): points drawn over the law's regimes (level flight,
    N/F rising into alpha_max, a maximum inside, F > 0 only on a narrow interval)."""
    ac = fleet["A-10"]
    rng = np.random.default_rng(11)
    n = 1000
    tau, q, theta = rng.uniform(0.25, 0.8, n), rng.uniform(0.05, 3.0, n), rng.uniform(-0.4, 0.6, n)
    alpha_e = ac.thrust_angle_rad
    together = optimum_alpha(ac.aero, tau, alpha_e, q, theta, OptimumAlpha().alpha_max_rad).alpha_rad
    alone = np.array([optimum_alpha(ac.aero, tau[i:i + 1], alpha_e, q[i:i + 1], theta[i:i + 1],
                                    OptimumAlpha().alpha_max_rad).alpha_rad[0] for i in range(n)])
    np.testing.assert_array_equal(together, alone)


def test_threads_and_groups_do_not_change_results(f16):
    from sim.compiled import fly_compiled
    fo = Flyout(f16, 15 * DEG, ConstantPitch())
    runs = Runs.nominal(fo, np.linspace(95.0, 125.0, 1500))
    a = fly_compiled(fo, runs, threads=1)
    b = fly_compiled(fo, runs, threads=2, group=100)
    for f in ("outcome", "min_theta_rad", *FIELDS):
        np.testing.assert_array_equal(getattr(a, f), getattr(b, f))


def test_monte_carlo_tables_agree(f16):
    """A seeded study flown by both engines: the drawn inputs, the outcomes, the failures and everything the
    summary derives from them (failure probability, its interval, outcome counts, sensitivity) are identical;
    the metrics (and their percentiles) differ by what sin, cos and atan2 allow: theta_min within 1e-13 rad,
    the rest within 1e-10."""
    fo = Flyout(f16, 15 * DEG, ConstantPitch(), PitchController())
    study = Study(fo, 0.57, f16.weight_lb, SEA_LEVEL, 111.26,
                  ErrorModel(0.03, 0.02, 3.0, 5.0), 3000, seed=4)
    ra = run_study(study, workers=2, keep_table=True, engine="compiled")
    rb = run_study(study, workers=1, keep_table=True, engine="numpy")
    a, b = ra.table, rb.table
    assert a.columns.equals(b.columns)
    flown = ("sink_ft", "drop_below_exit_ft", "min_theta_deg", "max_alpha_deg", "max_nz_g", "t_trim_s",
             "x_trim_ft", "t_end_s", "saturation_s")
    for col in a.columns:
        if col not in flown:  # the inputs, the outcome and the failure: identical
            assert a[col].equals(b[col]), col
            continue
        tol = {"atol": THETA_TOL_RAD / DEG, "rtol": 0} if col == "min_theta_deg" else {"rtol": REL_TOL, "atol": 0}
        np.testing.assert_allclose(a[col].to_numpy(float), b[col].to_numpy(float), err_msg=col, **tol)
    assert 0 < ra.summary["failures"] < study.runs
    run_only = ("elapsed_s", "runs_per_s", "workers", "percentiles")
    assert {k: v for k, v in ra.summary.items() if k not in run_only} == \
        {k: v for k, v in rb.summary.items() if k not in run_only}
    for metric, at in ra.summary["percentiles"].items():
        tol = THETA_TOL_RAD / DEG if metric == "min_theta_deg" else 0.0
        for p, value in at.items():
            assert value == pytest.approx(rb.summary["percentiles"][metric][p], rel=REL_TOL, abs=tol), (metric, p)


def test_margin_tables_agree(f16):
    """The margin study's launch-speed searches decide on the sign of each fly-out's margin (the lowest passing
    speed, bracket by bracket), and no margin flown comes within the engines' difference of zero: the brackets
    are the same and so is how many runs fail at each margin. The last step interpolates linearly in the two
    margins of the bracket's ends, theta_min, so each needed speed carries the engines' 1e-16-rad difference:
    an ulp or so of the speed."""
    fo = Flyout(f16, 15 * DEG, ConstantPitch(), PitchController())
    v_q = solve(QCase(f16, 0.57, 15 * DEG, fo.law)).v_launch_kt
    study = Study(fo, 0.57, f16.weight_lb, SEA_LEVEL, v_q, ErrorModel(0.03, 0.02, 3.0, 5.0), 40, seed=5)
    a = margin_study(study, 0.2, workers=1, engine="compiled")
    b = margin_study(study, 0.2, workers=1, engine="numpy")
    searched = ("v_needed_kt", "critical_margin_kt")
    for col in a.table.columns.drop(list(searched)):
        assert a.table[col].equals(b.table[col]), col
    assert np.isfinite(a.table["critical_margin_kt"]).all()
    np.testing.assert_allclose(a.table["v_needed_kt"], b.table["v_needed_kt"], rtol=1e-13, atol=0)
    np.testing.assert_allclose(a.table["critical_margin_kt"], b.table["critical_margin_kt"], rtol=0, atol=1e-11)
    assert a.curve["p_fail"].equals(b.curve["p_fail"]) and 0 < a.curve["p_fail"].iloc[0] < 1
    assert a.margin_kt == pytest.approx(b.margin_kt, rel=1e-13, abs=1e-11)


def test_fly_keeps_histories_from_the_numpy_engine(f16):
    fo = Flyout(f16, 15 * DEG, ConstantPitch())
    runs = Runs.nominal(fo, [100.0, 110.0, 120.0])
    compiled, ref = fly(fo, runs, record=[2], engine="compiled"), fly(fo, runs, record=[2], engine="numpy")
    assert compiled.engine == "compiled" and ref.engine == "numpy" and set(compiled.histories) == {2}
    assert compiled.histories[2].frame.equals(ref.histories[2].frame)
    assert np.array_equal(compiled.metrics.outcome, ref.metrics.outcome)


def test_engine_falls_back_to_numpy_with_one_warning(monkeypatch):
    monkeypatch.setattr(engine_module, "_numba_missing", lambda: "ImportError: No module named 'numba'")
    with pytest.warns(RuntimeWarning, match="needs numba") as seen:
        assert resolve_engine("compiled") == "numpy"
    assert len(seen) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert resolve_engine("numpy") == "numpy"
    with pytest.raises(InputError, match="engine"):
        resolve_engine("fortran")


@pytest.mark.parametrize("module, constant, stamp", [
    ("aircraft.defaults", "KERNEL_LANES", "sim.kernel._STAMP"), ("aircraft.constants", "G0_FT_S2", "sim.kernel._STAMP"),
    ("aircraft.defaults", "STEADY_G", "sim.kernel._STAMP"), ("qdomain.batch_ivp", "SAFETY", "sim.qkernel._STAMP_Q")])
def test_the_compile_cache_is_stamped_with_the_constants_compiled_in(module, constant, stamp):
    """numba's cache sees a change of the kernel's own files only; a value the kernel takes in as a constant from
    another file changed (here by 1 %, before the kernel is imported) must change the stamp, or a stale kernel would
    be read back."""
    def stamp_with(factor):
        where, name = stamp.rsplit(".", 1)
        code = (f"import importlib, {module} as m; m.{constant} = type(m.{constant})(m.{constant} * {factor}); "
                f"print(getattr(importlib.import_module('{where}'), '{name}'))")
        return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert stamp_with(1) != stamp_with(1.01 if constant != "KERNEL_LANES" else 2)


def test_the_kernel_reads_every_per_run_constant_it_is_given():
    """sim.compiled hands the kernel the Plant's fields PLANT_ROWS; the kernel loads N_PLANT rows of them into its
    rows RHO_S.. (a row added on one side only would be read as another or not at all)."""
    from sim.compiled import PLANT_ROWS
    from sim.kernel import flight
    assert len(PLANT_ROWS) == flight.N_PLANT
    assert flight.P_THETA == flight.RHO_S + flight.N_PLANT  # the next rows start after them


def test_cache_writers_side_by_side_keep_every_entry(tmp_path):
    """Processes compiling the kernel at once (sim.warm's compilers, pytest-xdist's workers) save into one cache
    index. sim.kernel's locked save keeps every entry, each naming its own data: here 64 writers at once (threads,
    each opening and locking the lock file for itself, as processes do). numba's own unlocked save loses entries
    this way (checked by hand: 62 of the 64 lost or wrong)."""
    from concurrent.futures import ThreadPoolExecutor

    from numba.core import caching

    import sim.kernel  # noqa: F401  (installs the locked save)
    cache = caching.IndexDataCacheFile(str(tmp_path), "kernel", "stamp")
    keys = [(f"signature {i}", "codegen") for i in range(64)]
    with ThreadPoolExecutor(16) as pool:
        list(pool.map(lambda key: cache.save(key, ("code of", key)), keys))
    assert [cache.load(key) for key in keys] == [("code of", key) for key in keys]
