"""The compiled launch-search flights of the Q-domain pitch solution (sim.qkernel) against qdomain.pitch's numpy
flights, the reference: the same margins for every trial exit (stalls, F falling to zero, sinks, completions
alike), the same launch speeds and verdicts, on every shipped aircraft, both laws that set the effector, with and
without a sink allowance; and the numpy fallback."""

import json
import warnings

import numpy as np
import pytest

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import QCase, solve_batch
from qdomain import pitch as qpitch
from qdomain.effector import Scheduled, StickFixed
from sim import engine as engine_module
from sim import pitch_engine
from sim.qkernel import PitchSearchKernel
from validation.benchmarks.bench_pitch import trimmable_settings

from .cli import run_in_process

ANALYTIC_ABS_RAD = 1e-12  # analytic pitch models: the two engines take the same steps (seen: identical)
TIGHT_RTOL, TIGHT_ATOL = 1e-11, 1e-13  # a reference flight 100x tighter than the search's
EXITS = np.linspace(0.15, 1.0, 12)  # trial exit Q / trim Q: from flights that stall or sink to completions


def _cases(name, kind, settings=5):
    """Stick fixed at ``settings`` settings across the aircraft's trimmable range (or schedules that move the
    effector up to 3 deg nose-up to them as Q rises), ramps 12 and 15 deg, exit pitch rates 0 and 3 deg/s, at
    the nominal T/W."""
    ac = load_aircraft(name)
    low = ac.pitch.effector.delta_min_rad
    out = []
    for d in trimmable_settings(ac, settings):
        for ramp in (12.0, 15.0):
            for rate in (0.0, 3.0):
                schedule = np.maximum(low, d - np.array([3.0, 1.5, 0.0]) * DEG)
                law = (StickFixed(float(d), 0.0, rate * DEG) if kind == "stick-fixed" else
                       Scheduled(np.array([0.05, 0.5, 3.0]), schedule, 0.0, rate * DEG))
                out.append(QCase(ac, ac.nominal_tw, ramp * DEG, law))
    return out


def _margins(cases, max_sink_ft=0.0):
    """(numpy margins at the search's tolerance, compiled margins, numpy margins 100x tighter or None for an
    analytic pitch model) at EXITS of every case that trims (as ``solve_pitch_batch`` keeps them)."""
    cases = [c for c in cases if not qpitch._trim_reason(c)[1]]
    group = qpitch._Group.of(cases, [qpitch._trim_reason(c)[0] for c in cases], max_sink_ft)
    k = np.repeat(np.arange(len(cases)), EXITS.size)
    q_exit = np.tile(EXITS, len(cases)) * group.q_trim[k]
    rtol, atol = qpitch.SEARCH_RTOL, 1e-12
    ref = qpitch._fly(group, k, q_exit, rtol, atol, False).margin
    tabulated = type(cases[0].aircraft.pitch.moment).__name__ != "LinearPitch"
    tight = qpitch._fly(group, k, q_exit, TIGHT_RTOL, TIGHT_ATOL, False).margin if tabulated else None
    compiled = PitchSearchKernel().margins(qpitch.SearchFlights.of(group), k, q_exit, rtol, atol, qpitch.MAX_STEPS)
    return ref, compiled, tight


def _assert_margins_agree(ac, ref, compiled, tight):
    fails = ~np.isfinite(ref)
    assert np.array_equal(fails, ~np.isfinite(compiled)), "a trial exit fails on one engine only"
    assert 0 < fails.sum() < ref.size, "the trial exits should hold failing and completing flights"
    diff = np.abs(compiled[~fails] - ref[~fails])
    if type(ac.pitch.moment).__name__ == "LinearPitch":
        assert diff.max() <= ANALYTIC_ABS_RAD
    else:
        # The F-15's C_m is a bilinear table: its kinks make the step accepted or refused on last-bit differences
        # (the two engines sum the interpolant's four terms in different order), so the engines differ by the
        # integration error at the search's tolerance (a few 1e-8 rad here). Each must be as close to a flight
        # 100x tighter as the other (within 10 %), and far inside the launch search's 1e-6.
        both = ~fails & np.isfinite(tight)
        err_ref = np.abs(ref[both] - tight[both]).max()
        err_compiled = np.abs(compiled[both] - tight[both]).max()
        assert err_compiled <= 1.1 * err_ref + ANALYTIC_ABS_RAD
        assert diff.max() <= 1e-6


@pytest.mark.parametrize("kind", ["stick-fixed", "scheduled"])
@pytest.mark.parametrize("name", shipped_aircraft_names())
def test_compiled_search_flights_give_numpy_margins(name, kind):
    cases = _cases(name, kind)
    _assert_margins_agree(cases[0].aircraft, *_margins(cases))


@pytest.mark.parametrize("name", ["F-4", "F-15"])
def test_compiled_search_flights_give_numpy_sink_margins(name):
    cases = _cases(name, "stick-fixed")
    ref, compiled, tight = _margins(cases, max_sink_ft=5.0)
    _assert_margins_agree(cases[0].aircraft, ref, compiled, tight)


@pytest.mark.parametrize("max_sink_ft", [0.0, 5.0])
def test_solutions_and_verdicts_are_the_numpy_engines(max_sink_ft):
    """Whole solutions, the launch paths flown by the kernel too (dense output and events): launch speed, time
    and distance to trim, sink, theta along the path, and the reasons of the infeasible members."""
    cases = [c for name in shipped_aircraft_names() for c in _cases(name, "stick-fixed", settings=3)]
    ref = solve_batch(cases, max_sink_ft=max_sink_ft, record_path=True)
    compiled = solve_batch(cases, max_sink_ft=max_sink_ft, record_path=True, engine=pitch_engine("compiled"))
    assert [s.feasible for s in ref] == [s.feasible for s in compiled]
    assert 0 < sum(s.feasible for s in ref) < len(ref)
    for a, b in zip(ref, compiled, strict=True):
        analytic = type(a.case.aircraft.pitch.moment).__name__ == "LinearPitch"
        if not a.feasible:
            assert b.reason == a.reason if analytic else b.reason.split(" at ")[0] == a.reason.split(" at ")[0]
            continue
        # analytic pitch models: the same numbers (seen: identical). The F-15: the search ends on a 1e-6 bracket,
        # the margins differ by the integration error at the search's tolerance (above), which moves the
        # interpolated root by that over the margin's slope (seen 4e-9 relative, 5e-8 rad along the path)
        rel = 1e-12 if analytic else 1e-7
        assert b.v_launch_kt == pytest.approx(a.v_launch_kt, rel=rel)
        assert (b.time_to_trim_s, b.distance_to_trim_ft) == pytest.approx((a.time_to_trim_s, a.distance_to_trim_ft),
                                                                          rel=rel)
        assert (b.sink_ft is None) == (max_sink_ft == 0) and (a.sink_ft is None) == (max_sink_ft == 0)
        if max_sink_ft:
            assert b.sink_ft == pytest.approx(a.sink_ft, abs=1e-6)
        q = np.linspace(max(a.q_launch, b.q_launch), min(a.q_trim, b.q_trim), 50)
        assert np.max(np.abs(b.path.dense(q)[:, :3] - a.path.dense(q)[:, :3])) <= (1e-12 if analytic else 5e-7)


def test_qsolve_engines_agree_from_the_command_line():
    args = ["qsolve", "--aircraft", "F-4", "--tw", "0.52", "--ramp", "15", "--law", "stick-fixed",
            "--elevator-deg", "-7", "--q-exit", "3", "--json"]
    runs = {e: run_in_process(*args, "--engine", e) for e in ("numpy", "compiled")}
    assert all(r.returncode == 0 for r in runs.values()), runs
    out = {e: json.loads(r.stdout) for e, r in runs.items()}
    assert out["compiled"]["inputs"]["engine"] == "compiled"
    assert out["compiled"]["v_launch_kt_q"] == pytest.approx(out["numpy"]["v_launch_kt_q"], rel=1e-12)


def test_pitch_engine_falls_back_to_numpy_with_one_warning(monkeypatch):
    assert isinstance(pitch_engine("compiled"), PitchSearchKernel)
    monkeypatch.setattr(engine_module, "_numba_missing", lambda: "ImportError: No module named 'numba'")
    with pytest.warns(RuntimeWarning, match="needs numba") as seen:
        assert pitch_engine("compiled") is None  # qdomain's own numpy flights
    assert len(seen) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert pitch_engine("numpy") is None
