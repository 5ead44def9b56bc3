"""The margin of safety: how far above the Q-domain launch speed to leave the ramp so that the
failure probability is at most P at 95 % confidence.

For each sampled run (its thrust, weight, air density and exit-speed error) the time-domain
search finds the exit speed it needs; its critical margin is that speed minus the run's exit
speed at zero margin (V_q + its speed error). A run flown at margin M fails exactly when its
critical margin is above M, so one set of searches gives the whole curve p_fail(M), for every M.
"""

import time
from dataclasses import dataclass

import numpy as np
import pandas as pd

from aircraft import InfeasibleError, InputError, checks
from aircraft.constants import deg_out
from aircraft.defaults import ENGINE, MARGIN_CHUNK_RUNS, MARGIN_RUNS_MAX, MARGIN_SEARCH_REL_TOL
from aircraft.progress import bar as progress_bar
from sim import faster_exits, launch_speeds, resolve_engine

from .execute import check_chunk, check_scheduler, check_workers, connect, run_dask, run_local
from .runner import chunk_ranges
from .stats import CI_METHOD, min_runs_to_show, wilson_interval
from .study import Study, draw


def critical_margins(study: Study, bounds: tuple[int, int], engine: str = ENGINE) -> pd.DataFrame:
    """Runs [start, stop): sampled inputs, the exit speed each needs, and its critical margin (kt), searched with
    ``engine``. ``study.v_exit_kt`` is the Q-domain launch speed V_q (margin zero)."""
    start, stop = bounds
    inputs = draw(study, start, stop)
    found = launch_speeds(study.flyout, inputs["tw"].to_numpy(), weight_lb=inputs["weight_lb"].to_numpy(),
                          max_sink_ft=study.flyout.max_sink_ft, dt=study.dt_s, rel_tol=MARGIN_SEARCH_REL_TOL,
                          rho=inputs["density_slug_ft3"].to_numpy(),
                          guess_kt=study.v_exit_kt * np.sqrt(study.atmosphere.density_slug_ft3
                                                             / inputs["density_slug_ft3"].to_numpy()),
                          engine=engine)
    v_needed = np.array([f.v_launch_kt if f.found else np.inf for f in found])
    return inputs.assign(v_needed_kt=v_needed,
                         critical_margin_kt=v_needed - (study.v_exit_kt + inputs["speed_error_kt"].to_numpy()))


class _Margins:
    def __init__(self, study, engine=ENGINE):
        self.study, self.engine = study, engine

    def __call__(self, bounds):
        return critical_margins(self.study, bounds, self.engine)


@dataclass(frozen=True)
class MarginResult:
    study: Study
    p_fail_target: float
    margin_kt: float
    curve: pd.DataFrame  # margin_kt, p_fail, ci_low, ci_high
    table: pd.DataFrame  # per run: inputs, v_needed_kt, critical_margin_kt
    summary: dict


def failure_curve(critical: np.ndarray, margins_kt: np.ndarray) -> pd.DataFrame:
    """p_fail(M) = share of runs whose critical margin is above M, with its Wilson 95 % interval."""
    c = np.sort(critical)
    n = c.size
    failures = n - np.searchsorted(c, margins_kt, side="right")
    lo, hi = wilson_interval(failures, n)
    return pd.DataFrame({"margin_kt": margins_kt, "runs": n, "failures": failures, "p_fail": failures / n,
                         "ci_low": lo, "ci_high": hi})


def check_runs_can_show(runs: int, p_fail: float) -> None:
    """An InputError unless ``runs`` runs with no failure put the Wilson 95 % upper bound at or below ``p_fail``
    (the least any margin study of that size can show): arithmetic, checked before any run is flown."""
    if float(wilson_interval(0, runs)[1]) > p_fail:
        raise InputError(f"{runs} runs cannot show p_fail <= {p_fail:g} at 95 % confidence even with no failure: "
                         f"use at least {min_runs_to_show(p_fail)} runs")


def required_margin(critical: np.ndarray, p_fail: float) -> float:
    """Smallest margin M (kt, >= 0) with the Wilson upper bound of p_fail(M) at most p_fail."""
    n = critical.size
    check_runs_can_show(n, p_fail)  # so that at least k = 0 is allowed (the bound rises with k)
    k = np.arange(n + 1)
    _, hi = wilson_interval(k, n)
    k_max = int(k[hi <= p_fail].max())  # failures that may remain
    c = np.sort(critical)[::-1]  # largest first
    if not np.isfinite(c[k_max]):
        raise InfeasibleError(f"more than {k_max} of {n} runs fail at any exit speed up to the search limit: "
                         f"no margin reaches p_fail <= {p_fail:g}")
    return max(0.0, float(c[k_max]))  # at M = c[k_max] exactly k_max runs remain above M


def margin_study(study: Study, p_fail: float, workers: int | None = None, scheduler: str | None = None,
                 chunk_runs: int = MARGIN_CHUNK_RUNS, progress: bool = False, engine: str = ENGINE) -> MarginResult:
    """The margin of safety for a failure probability, and the whole curve p_fail(margin).

    Parameters
    ----------
    study : Study
        Its ``v_exit_kt`` must be the Q-domain launch speed V_q (margin zero): see ``nominal_study``.
    p_fail : float
        Allowed failure probability, in (0, 1), met by the Wilson 95 % upper bound.
    workers, scheduler, chunk_runs, progress, engine
        As ``run_study`` (progress counts launch-speed searches, one a run).

    Returns
    -------
    MarginResult
        ``margin_kt`` (kt above V_q), ``curve`` (margin_kt, p_fail, ci_low, ci_high), ``table`` (per run: its
        inputs and critical margin, kt), ``summary``.
    """
    checks.number("p_fail", p_fail, 0.0, 1.0, low_open=True, high_open=True)
    checks.integer("runs", study.runs, 1, MARGIN_RUNS_MAX, how_to_ask="each run of a margin study is a launch-speed "
                   "search")
    check_runs_can_show(study.runs, p_fail)
    check_chunk(chunk_runs, MARGIN_CHUNK_RUNS * 64)
    workers = check_workers(workers)
    if scheduler is not None:
        check_scheduler(scheduler)
    ranges = chunk_ranges(study.runs, chunk_runs)
    engine = resolve_engine(engine)
    fun = _Margins(study, engine)
    t0 = time.perf_counter()
    client = connect(scheduler) if scheduler else None
    try:
        parts = []
        with progress_bar(study.runs, "margin: launch-speed searches", "runs", progress) as bar:
            for part in (run_dask(fun, ranges, client) if client is not None
                         else run_local(fun, ranges, workers, threads=engine == "compiled")):
                parts.append(part)
                bar.update(len(part))
    finally:
        if client is not None:
            client.close()
    table = pd.concat(parts, ignore_index=True)
    crit = table["critical_margin_kt"].to_numpy()
    m_req = required_margin(crit, p_fail)
    finite = crit[np.isfinite(crit)]
    top = max(m_req, float(np.max(finite)) if finite.size else 0.0, 1.0) * 1.1
    grid = np.unique(np.concatenate([np.linspace(0.0, top, 221), [m_req]]))
    curve = failure_curve(crit, grid)
    at = failure_curve(crit, np.array([m_req])).iloc[0]
    summary = {
        "aircraft": study.flyout.aircraft.name, "law": study.flyout.law.name,
        "controller": study.flyout.controller.name, "tw": study.tw, "ramp_deg": deg_out(study.flyout.ramp_rad),
        "weight_lb": study.weight_lb, "altitude_ft": study.atmosphere.altitude_ft,
        "temp_offset_c": study.atmosphere.temp_offset_c, "max_sink_ft": study.flyout.max_sink_ft,
        "errors_1sigma": study.errors.sigmas(), "v_launch_kt_q": study.v_exit_kt,
        "p_fail_target": p_fail, "margin_kt": m_req, "v_exit_kt": study.v_exit_kt + m_req,
        "p_fail_at_margin": float(at["p_fail"]), "ci_low": float(at["ci_low"]), "ci_high": float(at["ci_high"]),
        "ci_method": CI_METHOD, "runs": int(table.shape[0]), "seed": study.seed,
        "p_fail_at_zero_margin": float(failure_curve(crit, np.array([0.0])).iloc[0]["p_fail"]),
        "never_fly": int(np.sum(~np.isfinite(crit))), "elapsed_s": time.perf_counter() - t0,
        "critical_margin_percentiles_kt": {f"p{p}": float(np.percentile(crit, p)) if np.all(np.isfinite(crit))
                                           else None for p in (50, 90, 99)},
    }
    summary["faster_exits"] = _nominal_faster_exits(study, engine)
    return MarginResult(study, p_fail, m_req, curve, table, summary)


def _nominal_faster_exits(study: Study, engine: str) -> dict | None:
    """The faster-exit check (``sim.faster_exits``) of the nominal run, at its own time-domain launch speed. A
    run's critical margin is its launch speed less V_q, which takes every faster exit of the run to pass; where
    the nominal run's do not, the margin is not one. None where the nominal run has no launch speed."""
    f = study.flyout
    found = launch_speeds(f, study.tw, study.weight_lb, study.atmosphere, f.max_sink_ft, dt=study.dt_s,
                          engine=engine)[0]
    if not found.found:
        return None
    return faster_exits(f, study.tw, found.v_launch_kt, study.weight_lb, study.atmosphere, f.max_sink_ft,
                        dt=study.dt_s, engine=engine).summary()

