"""The time-domain launch speed: the smallest exit speed whose fly-out sinks no more than allowed.

With no sink allowed the criterion is the smallest flight-path angle of the fly-out (it must stay
>= 0, the report's "inflection at a trimmed condition"): a smooth function of exit speed, so its
root is found to any precision. With a sink allowed, it is the sink itself against the allowance
(``sim.monitor.pass_margin``). The search is ``qdomain.search.lowest_passing``, with several exit
speeds per case and round flown at once on the batch engine (and several cases at once: one per
T/W given).
"""

import math
from dataclasses import dataclass, fields, replace

import numpy as np

from aircraft import SEA_LEVEL, Atmosphere, InputError, checks
from aircraft.constants import fps_to_kt, kt_to_fps
from aircraft.defaults import (
    DT_S,
    ENGINE,
    FASTER_EXITS,
    FASTER_EXITS_TOP,
    MAX_SINK_LIMIT_FT,
    SEARCH_REL_TOL,
    SPEEDS_PER_ROUND,
    V_EXIT_MAX_KT,
    V_SEARCH_KT,
)
from aircraft.progress import bar as progress_bar
from qdomain import Bracketing, QCase, airspeed_from_q, lowest_passing, q_from_airspeed, solve_batch

from .dynamics import Plant
from .engine import fly_batch, resolve_engine
from .monitor import pass_margin
from .reference import fly_dop853
from .results import OUTCOMES, Metrics, Outcome
from .setup import Flyout, Runs

METHODS = ("rk4", "dop853")


@dataclass(frozen=True)
class LaunchSpeed:
    flyout: Flyout
    tw: float
    weight_lb: float
    atmosphere: Atmosphere
    max_sink_ft: float
    found: bool
    v_launch_kt: float
    q_launch: float
    bracket_kt: tuple[float, float]
    flyouts: int  # fly-outs flown by the search (shared by the cases searched together)
    reason: str = ""

    def summary(self) -> dict:
        return {"method": "time", "aircraft": self.flyout.aircraft.name, "law": self.flyout.law.name,
                "controller": self.flyout.controller.name, "tw": self.tw, "ramp_deg": None, "found": self.found,
                "v_launch_kt_sim": self.v_launch_kt, "q_launch": self.q_launch, "max_sink_ft": self.max_sink_ft,
                "bracket_kt": list(self.bracket_kt), "flyouts": self.flyouts, "reason": self.reason}


def launch_speeds(flyout: Flyout, tw, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL,
                  max_sink_ft: float = 0.0, method: str = "rk4", dt: float = DT_S, rel_tol: float = SEARCH_REL_TOL,
                  speeds_per_round: int = SPEEDS_PER_ROUND, rho=None, guess_kt=None,
                  engine: str = ENGINE, progress: bool = False) -> list[LaunchSpeed]:
    """Time-domain launch speeds of ``flyout`` for each T/W in ``tw``, searched together.

    Parameters
    ----------
    flyout : Flyout
        Aircraft, ramp, law and controller shared by the cases.
    tw : float or array of float
        Thrust/weight of each case.
    weight_lb, rho : float or array, optional
        Weight (lb) and air density (slug/ft^3) of each case; default the aircraft's and the atmosphere's.
    max_sink_ft : float
        Allowed sink, ft (0: theta never below zero).
    method : {"rk4", "dop853"}
        The batch RK4 engine (step ``dt``, s) or the DOP853 reference.
    rel_tol : float
        Relative width of the last bracket.
    guess_kt : array of float, optional
        One first guess per case, kt; by default the Q-domain launch speed.
    engine : {"compiled", "numpy"}
        The RK4 engine (``sim.engine.resolve_engine``).
    progress : bool
        Fly-outs flown and their rate on stderr (``aircraft.progress``), a round of the search at a time.

    Returns
    -------
    list of LaunchSpeed
        One per case, speeds in kt.
    """
    checks.number("max_sink_ft", max_sink_ft, 0.0, MAX_SINK_LIMIT_FT, unit="ft")
    checks.number("rel_tol", rel_tol, 1e-14, 0.1)
    if method == "rk4":
        checks.time_step(dt, flyout.t_max_s)
    if method not in METHODS:
        raise InputError(f"method {method!r}: allowed {', '.join(METHODS)}")
    ac = flyout.aircraft
    tw = np.atleast_1d(np.asarray(tw, dtype=float))
    n = tw.size
    weight = np.broadcast_to(np.asarray(ac.weight_lb if weight_lb is None else weight_lb, dtype=float), (n,))
    rho = np.broadcast_to(np.asarray(atmosphere.density_slug_ft3 if rho is None else rho, dtype=float), (n,))
    search = replace(flyout, max_sink_ft=max_sink_ft)  # the search's criterion decides
    engine = resolve_engine(engine) if method == "rk4" else engine

    top_kt, top_outcome = np.full(n, -np.inf), np.full(n, -1)  # each case's fastest fly-out so far: its outcome

    def evaluate(case_index, v_kt):
        runs = Runs(kt_to_fps(v_kt), tw[case_index], weight[case_index], rho[case_index])
        met = fly_batch(search, runs, dt=dt, engine=engine) if method == "rk4" else fly_dop853(search, runs).metrics
        _keep_fastest(top_kt, top_outcome, np.asarray(case_index), np.asarray(v_kt, dtype=float), met.outcome)
        bar.update(len(v_kt))
        return pass_margin(met, max_sink_ft)

    if guess_kt is None:
        qs = solve_batch([QCase(ac, t, flyout.ramp_rad, flyout.law, atmosphere, w)
                          for t, w in zip(tw, weight, strict=True)])
        # where the Q domain has no launch speed, start at its trim speed: an exit there starts trimmed in speed,
        # and a search started far above it meets only the long phugoids of fast exits, which time out
        guess = np.array([(q.v_launch_kt if q.feasible else q.v_trim_kt if np.isfinite(q.v_trim_kt) and
                           q.v_trim_kt > 0 else 0.5 * sum(V_SEARCH_KT)) * math.sqrt(atmosphere.density_slug_ft3 / r)
                          for q, r in zip(qs, rho, strict=True)])
    else:
        guess = np.broadcast_to(np.asarray(guess_kt, dtype=float), (n,)).copy()
    with progress_bar(None, "launch-speed search", "fly-outs", progress) as bar:
        found = lowest_passing(evaluate, guess, Bracketing(), rel_tol, speeds_per_round)
    # F at the law's trim point (the exit speed does not enter it): below zero no fly-out can complete
    trim_along_g = Plant.of(search, Runs(np.full(n, kt_to_fps(V_SEARCH_KT[0])), tw, weight, rho)).trim_along_g
    out = []
    for k in range(n):
        reason = found.reason[k]
        if not found.found[k]:
            reason += (f" (thrust below drag at the trim point: {trim_along_g[k]:.4g} g along the path in level "
                       "flight at the trim speed, so the trimmed condition cannot be held)" if trim_along_g[k] < 0
                       else f" (at {top_kt[k]:g} kt, the fastest flown, it {_failed_how(top_outcome[k], search)})")
        v = float(found.value[k])
        q = float(q_from_airspeed(kt_to_fps(v), rho[k], weight[k] / ac.wing_area_ft2)) if found.found[k] else math.nan
        out.append(LaunchSpeed(flyout, float(tw[k]), float(weight[k]), atmosphere, max_sink_ft, bool(found.found[k]),
                               v, q, (float(found.low[k]), float(found.high[k])), found.evaluations, reason))
    return out


def _keep_fastest(top_kt, top_outcome, case_index, v_kt, outcome) -> None:
    """Where a case's speed in ``v_kt`` is its fastest yet, keep it in ``top_kt`` and its outcome in ``top_outcome``
    (per case; a call may fly several speeds of one case)."""
    if case_index.size == 0:
        return
    order = np.lexsort((v_kt, case_index))  # by case, then speed: each case's fastest last
    last = order[np.r_[case_index[order][1:] != case_index[order][:-1], True]]
    faster = v_kt[last] >= top_kt[case_index[last]]
    top_kt[case_index[last][faster]] = v_kt[last][faster]
    top_outcome[case_index[last][faster]] = np.asarray(outcome)[last][faster]


def _failed_how(outcome: int, flyout: Flyout) -> str:
    """What a fly-out that fails the search's criterion did, in words (an ``Outcome``)."""
    if outcome == Outcome.TIMEOUT:
        return (f"times out: it has not completed by `t_max_s` {flyout.t_max_s:g} s (a later end of time may let "
                "it; an aircraft that never settles into a climb does not)")
    return {Outcome.STALL: "stalls (alpha above the stall limit)",
            Outcome.IMPACT: f"comes down to the surface {flyout.exit_height_ft:g} ft below the ramp exit",
            Outcome.DIVERGED: "diverges (the state stopped being finite)"}.get(
        outcome, "sinks: theta goes below zero" if flyout.max_sink_ft == 0 else
        f"sinks more than the {flyout.max_sink_ft:g} ft allowed")


def launch_speed(flyout: Flyout, tw: float | None = None, **kwargs) -> LaunchSpeed:
    """The time-domain launch speed of one case (T/W default: the aircraft's nominal); see ``launch_speeds``."""
    return launch_speeds(flyout, flyout.aircraft.nominal_tw if tw is None else tw, **kwargs)[0]


@dataclass(frozen=True)
class FasterExits:
    """Exits faster than a launch speed, flown with the same law, controller and criterion.

    A launch speed is the lowest exit speed that passes; that every faster exit passes too is what a user reads
    into it, and it holds only where the law flies every faster exit away. It need not: where no alpha keeps the
    aircraft accelerating (a steep climb at low thrust) the optimum-alpha law holds alpha_max, and with an
    alpha_trim below alpha_max exits between the launch and the trim speed may pull up, bleed their speed and
    sink where a slower exit flies away. This is the check, on a sample of speeds (kt).
    """

    v_exit_kt: np.ndarray
    outcome: np.ndarray  # Outcome per speed
    passes: np.ndarray  # bool per speed: the launch-speed criterion met
    min_theta_rad: np.ndarray
    controller: str

    @property
    def all_pass(self) -> bool:
        return bool(np.all(self.passes))

    @property
    def v_pass_above_kt(self) -> float:
        """The fastest failing speed checked (NaN if none fails): every speed checked above it passes."""
        failing = self.v_exit_kt[~self.passes]
        return float(failing.max()) if failing.size else math.nan

    def summary(self) -> dict:
        failing = self.v_exit_kt[~self.passes]
        counts = {name: int(np.sum(self.outcome[~self.passes] == o)) for o, name in zip(Outcome, OUTCOMES,
                                                                                        strict=True)}
        return {"checked": int(self.v_exit_kt.size), "v_exit_kt_low": float(self.v_exit_kt.min()),
                "v_exit_kt_high": float(self.v_exit_kt.max()), "controller": self.controller,
                "all_fly_away": self.all_pass, "failing": int(failing.size),
                "v_fail_kt_low": float(failing.min()) if failing.size else None,
                "v_fail_kt_high": None if self.all_pass else self.v_pass_above_kt,
                "failing_outcomes": {k: v for k, v in counts.items() if v}}


def faster_exits(flyout: Flyout, tw: float, v_launch_kt: float, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL,
                 max_sink_ft: float = 0.0, method: str = "rk4", dt: float = DT_S, engine: str = ENGINE,
                 count: int = FASTER_EXITS, progress: bool = False) -> FasterExits:
    """``count`` exits evenly spaced above ``v_launch_kt`` (kt) up to FASTER_EXITS_TOP times the larger of it and
    the law's trim speed, flown as a launch-speed search flies them (``launch_speeds``' arguments): which pass.
    ``progress``: fly-outs flown on stderr (the DOP853 reference flies them one at a time, seconds each).

    Returns
    -------
    FasterExits
        The speeds (kt), their outcomes and whether each passes the launch-speed criterion.
    """
    checks.number("v_launch_kt", v_launch_kt, 0.0, V_EXIT_MAX_KT, low_open=True, unit="kt")
    checks.integer("count", count, 1, 10_000)
    ac = flyout.aircraft
    search = replace(flyout, max_sink_ft=max_sink_ft)
    weight = ac.weight_lb if weight_lb is None else float(weight_lb)
    q_trim = float(Plant.of(search, Runs.nominal(search, [v_launch_kt], tw, weight, atmosphere)).q_trim[0])
    with np.errstate(invalid="ignore"):  # NaN where the law has no trim speed
        v_trim_kt = float(fps_to_kt(airspeed_from_q(q_trim, atmosphere.density_slug_ft3, weight / ac.wing_area_ft2)))
    top = FASTER_EXITS_TOP * max(v_launch_kt, v_trim_kt if math.isfinite(v_trim_kt) else v_launch_kt)
    top = min(top, V_EXIT_MAX_KT)
    v = np.linspace(v_launch_kt, top, count + 1)[1:]
    runs = Runs.nominal(search, v, tw, weight, atmosphere)
    with progress_bar(count, "faster exits", "fly-outs", progress) as bar:
        if method == "rk4":
            met = fly_batch(search, runs, dt=dt, engine=resolve_engine(engine))
            bar.update(count)
        else:
            parts = []
            for i in range(count):
                parts.append(fly_dop853(search, runs.take([i])).metrics)
                bar.update(1)
            met = Metrics(*(np.concatenate([getattr(p, f.name) for p in parts]) for f in fields(Metrics)))
    return FasterExits(v, np.asarray(met.outcome), pass_margin(met, max_sink_ft) >= 0, np.asarray(met.min_theta_rad),
                       flyout.controller.name)
