"""Monte Carlo runs: determinism, an independent Q-domain prediction, executors, margins, bad input."""

import json
import math
from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from aircraft import DEG, SEA_LEVEL, Atmosphere
from montecarlo import ErrorModel, Study, failure_curve, margin_study, required_margin, run_study, wilson_interval
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve, solve_batch
from sim import Flyout, Ideal, PitchController, Runs, fly_rk4
from sim.results import OUTCOMES
from tests.cli import run_in_process

ERRORS = ErrorModel(thrust_sigma=0.04, weight_sigma=0.03, speed_sigma_kt=4.0, temp_sigma_c=8.0)


def study(ac, controller, runs, errors=ERRORS, margin_kt=2.0, law=None, seed=7):
    law = law or ConstantPitch()
    v_q = solve(QCase(ac, ac.nominal_tw, 15 * DEG, law)).v_launch_kt
    fo = Flyout(ac, 15 * DEG, law, controller, max_sink_ft=0.0)
    return Study(fo, ac.nominal_tw, ac.weight_lb, SEA_LEVEL, v_q + margin_kt, errors, runs, seed)


def test_zero_errors_every_run_is_the_deterministic_flyout(f16):
    st = study(f16, PitchController(), 300, errors=ErrorModel(), margin_kt=0.7)
    table = run_study(st, chunk_runs=128, workers=1, keep_table=True).table
    single = fly_rk4(st.flyout, Runs.nominal(st.flyout, [st.v_exit_kt])).metrics
    assert table["thrust_error"].eq(0).all() and table["v_exit_kt"].eq(st.v_exit_kt).all()
    for col, attr, unit in (("sink_ft", "sink_ft", 1.0), ("min_theta_deg", "min_theta_rad", DEG),
                            ("max_alpha_deg", "max_alpha_rad", DEG), ("max_nz_g", "max_nz_g", 1.0),
                            ("t_trim_s", "t_trim_s", 1.0), ("x_trim_ft", "x_trim_ft", 1.0)):
        np.testing.assert_array_equal(table[col].to_numpy(), np.full(300, getattr(single, attr)[0] / unit))
    assert set(table["outcome"]) == {OUTCOMES[single.outcome[0]]}


def test_failures_are_exactly_the_runs_below_their_own_q_domain_speed(f16):
    """Constant psi, ideal controller: a run fails exactly when its exit speed is below the Q-domain
    launch speed at its own T/W, weight and air density; the Monte Carlo failure probability then
    matches the probability predicted that way, well inside its interval."""
    st = study(f16, Ideal(), 3000, margin_kt=1.0)
    res = run_study(st, workers=2, keep_table=True)
    t = res.table
    cases = [QCase(f16, tw, 15 * DEG, ConstantPitch(), Atmosphere(0.0, dt), w)
             for tw, w, dt in zip(t["tw"], t["weight_lb"], t["temp_error_c"], strict=True)]
    v_q = np.array([s.v_launch_kt for s in solve_batch(cases)])
    predicted = t["v_exit_kt"].to_numpy() < v_q
    clear = np.abs(t["v_exit_kt"].to_numpy() / v_q - 1) > 1e-6  # the boundary itself is measure zero
    np.testing.assert_array_equal(t["failed"].to_numpy()[clear], predicted[clear])
    p_pred = predicted.mean()
    s = res.summary
    assert 0.05 < s["p_fail"] < 0.95 and s["ci_low"] <= p_pred <= s["ci_high"]
    assert abs(s["p_fail"] - p_pred) <= 1.0 / len(t)


@pytest.mark.slow
def test_same_seed_same_runs_whatever_workers_and_chunks(f16):
    st = study(f16, PitchController(), 2500, law=OptimumAlpha(15 * DEG), margin_kt=4.0)
    a = run_study(st, chunk_runs=2500, workers=1, keep_table=True).table
    b = run_study(st, chunk_runs=333, workers=2, keep_table=True).table
    c = run_study(st, chunk_runs=1024, workers=3, keep_table=True).table
    pd.testing.assert_frame_equal(a, b)
    pd.testing.assert_frame_equal(a, c)
    other = run_study(replace(st, seed=8), chunk_runs=2500, workers=1, keep_table=True).table
    assert not np.array_equal(a["thrust_error"], other["thrust_error"])


@pytest.mark.slow
def test_dask_local_cluster_gives_the_same_table(f16):
    from distributed import LocalCluster
    st = study(f16, PitchController(), 1500)
    local = run_study(st, chunk_runs=500, workers=2, keep_table=True).table
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        remote = run_study(st, chunk_runs=400, scheduler=cluster.scheduler_address, keep_table=True)
    pd.testing.assert_frame_equal(local, remote.table)
    assert remote.summary["scheduler"] == cluster.scheduler_address


def test_wilson_interval_textbook_values():
    lo, hi = wilson_interval(0, 10)
    assert lo == 0.0 and hi == pytest.approx(1.959964 ** 2 / (10 + 1.959964 ** 2), rel=1e-6)
    lo, hi = wilson_interval(5, 10)
    assert (lo, hi) == (pytest.approx(0.23659, abs=1e-5), pytest.approx(0.76341, abs=1e-5))
    # no failure: the lower end is 0 exactly at any number of runs (rounding left 8.7e-19 at 400 runs, and a
    # non-zero end at 933 of the first 5,000 counts); every run failing: the upper end is 1 (was 1 - 1.1e-16)
    for n in (3, 400, 10_000, 38_411, 10**8):
        assert wilson_interval(0, n)[0] == 0.0 and wilson_interval(n, n)[1] == 1.0
    lo, hi = wilson_interval(np.array([0, 3, 10_000]), 10_000)
    assert lo[0] == 0.0 and 0 < lo[1] < 3e-4 < hi[1] and hi[2] == 1.0


@pytest.mark.slow
def test_margin_curve_matches_runs_flown_at_that_margin(f16):
    """The margin for p_fail <= 5 % from per-run critical margins, checked by flying the same
    runs (same seed) at that margin: each fails exactly when its critical margin is above it."""
    st = study(f16, PitchController(), 1200, margin_kt=0.0)
    m = margin_study(st, 0.05, workers=2)
    crit = m.table["critical_margin_kt"].to_numpy()
    assert m.summary["ci_high"] <= 0.05
    just_below = m.margin_kt - 1e-3
    _, hi = wilson_interval(np.sum(crit > just_below), crit.size)
    assert hi > 0.05 or m.margin_kt == 0.0  # the smallest such margin
    flown = run_study(replace(st, v_exit_kt=st.v_exit_kt + m.margin_kt), workers=2, keep_table=True).table
    clear = np.abs(crit - m.margin_kt) > 2e-3
    np.testing.assert_array_equal(flown["failed"].to_numpy()[clear], (crit > m.margin_kt)[clear])
    curve = failure_curve(crit, np.array([0.0, m.margin_kt]))
    assert curve["p_fail"].iloc[1] == pytest.approx(flown["failed"].mean(), abs=2.0 / crit.size)


def test_required_margin_counts():
    crit = np.array([-1.0, 0.5, 2.0, 3.0] + [-5.0] * 396)
    m = required_margin(crit, 0.02)  # Wilson upper bound <= 2 % allows 2 failures in 400
    assert np.sum(crit > m) <= 2 and wilson_interval(np.sum(crit > m), crit.size)[1] <= 0.02
    assert m == 0.5


run_cli = run_in_process


MC = ["montecarlo", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi"]


def test_montecarlo_cli_json_and_out(tmp_path):
    out = tmp_path / "runs.parquet"
    r = run_cli(*MC, "--margin-kt", "3", "--runs", "3000", "--seed", "2", "--thrust-error-sigma", "0.03",
                "--speed-error-sigma-kt", "3", "--json", "--out", str(out), "--workers", "2")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert {"runs", "failures", "p_fail", "ci_low", "ci_high", "v_exit_kt_nominal", "elapsed_s"} <= set(s)
    assert s["runs"] == 3000 and s["ci_low"] <= s["p_fail"] <= s["ci_high"]
    table = pd.read_parquet(out)
    assert len(table) == 3000 and table["failed"].sum() == s["failures"]
    assert {"thrust_error", "speed_error_kt", "outcome", "sink_ft", "min_theta_deg", "max_alpha_deg", "max_nz_g",
            "t_trim_s", "x_trim_ft"} <= set(table.columns)
    assert not list(tmp_path.glob(".*part"))


@pytest.mark.parametrize("extra, status, message", [
    (["--v-exit-kt", "110", "--runs", "0", "--seed", "1"], 2, "--runs 0 is not allowed: it must be in [1, 100000000]"),
    (["--v-exit-kt", "110", "--runs", "10", "--seed", "1", "--thrust-error-sigma", "-0.1"], 2,
     "--thrust-error-sigma -0.1 is not allowed: it must be in [0, 0.3]"),
    (["--v-exit-kt", "-5", "--runs", "10", "--seed", "1"], 2, "--v-exit-kt -5 kt is not allowed"),
    (["--v-exit-kt", "110", "--runs", "10", "--seed", "1", "--scheduler", "tcp://127.0.0.1:9"], 2,
     "cannot reach the Dask scheduler"),
])
def test_montecarlo_bad_input(tmp_path, extra, status, message):
    out = tmp_path / "runs.csv"
    r = run_cli(*MC, *extra, "--out", str(out))
    assert r.returncode == status and message in r.stderr, r.stderr
    assert len(r.stderr.strip().splitlines()) == 1 and "Traceback" not in r.stderr
    assert not out.exists() and not list(tmp_path.iterdir())


def test_infeasible_nominal_case():
    r = run_cli("montecarlo", "--aircraft", "A-10", "--tw", "0.34", "--ramp", "26", "--law", "constant-psi",
                "--margin-kt", "2", "--runs", "10", "--seed", "1", "--json")
    assert r.returncode == 3 and "the nominal case is infeasible" in json.loads(r.stdout)["error"]


@pytest.mark.slow
def test_margin_cli(tmp_path):
    csv, png = tmp_path / "curve.csv", tmp_path / "curve.png"
    r = run_cli("margin", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--p-fail", "0.05", "--runs", "400", "--speed-error-sigma-kt", "3", "--json", "--csv", str(csv),
                "--plot", str(png), "--workers", "2")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["margin_kt"] > 0 and s["ci_high"] <= 0.05
    curve = pd.read_csv(csv)
    assert list(curve.columns) == ["margin_kt", "runs", "failures", "p_fail", "ci_low", "ci_high"]
    assert curve["p_fail"].is_monotonic_decreasing and png.stat().st_size > 10000
    r = run_cli("margin", "--aircraft", "F-16", "--tw", "0.57", "--ramp", "15", "--law", "constant-psi",
                "--p-fail", "0.001", "--runs", "100")
    assert r.returncode == 2 and "use at least 3838 runs" in r.stderr
    assert math.isfinite(s["v_exit_kt"])


def test_an_error_with_no_sigma_is_zero_not_negative_zero(f16):
    """A zero sigma times a negative draw is -0.0 in IEEE arithmetic: the drawn errors are +0 (the Parquet table
    keeps the sign of zero; the CSV writer would hide it)."""
    from montecarlo.study import draw
    table = draw(study(f16, Ideal(), 500, errors=ErrorModel(thrust_sigma=0.03)), 0, 500)
    for column in ("weight_error", "speed_error_kt", "temp_error_c"):
        values = table[column].to_numpy()
        assert np.all(values == 0.0) and not np.signbit(values).any(), column
    assert np.signbit(table["thrust_error"].to_numpy()).any()  # the drawn one does go negative
