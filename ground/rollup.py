"""Brake release -> deck -> ramp -> fly-out, in one call, and the shortest deck run that flies out.

The ground run (ground.run) ends when the last wheel leaves the ramp; its state (airspeed, flight-path
angle, pitch attitude and rate, alpha, height, the effector where it was held) starts the existing
fly-out (sim) unchanged: ``Flyout(theta_exit_rad=..., alpha_exit_rad=..., q_exit_rad_s=...,
delta_exit_rad=...)``, its height reference at the CG's exit height, the surface below the deck
``deck_height_ft`` lower. The fly-out's law and controller take over at the exit.
"""

import math
from dataclasses import dataclass, field

import numpy as np

from aircraft import SEA_LEVEL, Atmosphere, InputError, checks
from aircraft.constants import DEG, G0_FT_S2, kt_to_fps
from aircraft.defaults import (
    DECK_RUN_MAX_FT,
    DT_S,
    EXIT_HEIGHT_FT,
    EXIT_HEIGHT_MAX_FT,
    GROUND_DT_S,
    MAX_SINK_LIMIT_FT,
    SPEEDS_PER_ROUND,
    T_MAX_S,
)
from aircraft.progress import bar as progress_bar
from qdomain import Bracketing, ConstantPitch, Law, QCase, lowest_passing, solve
from sim import Controller, Flyout, FlyoutResult, PitchController, Runs, fly, pass_margin

from .run import ENDS, EXIT, LIFTED, GroundCases, GroundResult, GroundRun, run_ground

DECK_SEARCH_REL_TOL = 1e-3
"""Relative width of the last bracket of the deck-run search (0.5 ft on 500 ft; the answer is interpolated
inside it)."""
DECK_RUN_MIN_FT = 1.0
"""The shortest deck run the search tries, ft."""


@dataclass(frozen=True)
class Rollup:
    """A ground run and the fly-out after it: law, controller and the fly-out's criteria."""

    ground: GroundRun
    law: Law = field(default_factory=ConstantPitch)
    controller: Controller = field(default_factory=PitchController)
    deck_height_ft: float = EXIT_HEIGHT_FT  # the deck above the surface below it (the sea), ft
    max_sink_ft: float = 0.0
    t_max_s: float = T_MAX_S  # of the fly-out

    def __post_init__(self):
        checks.number("deck_height_ft", self.deck_height_ft, 0.0, EXIT_HEIGHT_MAX_FT, low_open=True, unit="ft")
        checks.number("max_sink_ft", self.max_sink_ft, 0.0, MAX_SINK_LIMIT_FT, unit="ft")
        self.law.check(self.ground.aircraft, self.ground.profile.exit_rad)
        self.controller.check(self.ground.aircraft)

    def flyout(self, ground: GroundResult, i: int) -> Flyout:
        """The fly-out that starts from run i's exit state."""
        g = self.ground
        s = ground.state[:, i]
        theta = math.atan2(s[3], s[2])
        return Flyout(g.aircraft, g.profile.exit_rad, self.law, self.controller, float(s[4] - theta), float(s[5]),
                      g.propulsion, self.t_max_s, self.max_sink_ft, self.deck_height_ft + float(s[1]),
                      theta_exit_rad=theta, delta_exit_rad=g.elevator_rad)


@dataclass(frozen=True, eq=False)
class RollupResult:
    """The ground runs and, for each run that left the ramp, its fly-out (None otherwise)."""

    rollup: Rollup
    ground: GroundResult
    flyouts: list  # FlyoutResult or None, one per run

    def outcome(self, i: int = 0) -> str:
        f = self.flyouts[i]
        return ENDS[int(self.ground.end[i])] if f is None else f.metrics.summary(0)["outcome"]

    def inputs(self, i: int = 0) -> dict:
        """What run i was asked for (units in the names, degrees at this edge)."""
        ro, g, c = self.rollup, self.rollup.ground, self.ground.cases
        return {"aircraft": g.aircraft.name, "tw": float(c.tw[i]), "weight_lb": float(c.weight_lb[i]),
                "density_slug_ft3": float(c.rho[i]), **g.profile.summary(), "deck_run_ft": float(c.deck_run_ft[i]),
                "elevator_deg": round(g.elevator_rad / DEG, 10), "law": ro.law.name,
                **ro.law.summary(g.profile.exit_rad), "controller": ro.controller.name,
                "deck_height_ft": ro.deck_height_ft, "max_sink_ft": ro.max_sink_ft, "t_max_s": ro.t_max_s,
                "stall_alpha_deg": round(g.aircraft.alpha_stall_rad / DEG, 10), "integrator": self.ground.method}

    def frame(self, i: int = 0):
        """Run i's whole history, brake release to the fly-out's end: the ground run's columns (loads, strokes)
        then the fly-out's, with time, x and h continued from the exit (``phase`` says which)."""
        import pandas as pd
        ground = self.ground.histories[i].assign(phase="ground")
        f = self.flyouts[i]
        if f is None or i not in f.histories:
            return ground
        s = self.ground.state[:, i]
        fly = f.histories[0].frame.copy()
        fly["t_s"] += float(self.ground.t_end_s[i])
        fly["x_ft"] += float(s[0])
        fly["h_ft"] += float(s[1])
        return pd.concat([ground, fly.assign(phase="flyout")], ignore_index=True)

    def summary(self, i: int = 0) -> dict:
        """Run i: exit state, gear loads, the fly-out's metrics and the outcome (units in the names)."""
        out = self.ground.exit_summary(i)
        f = self.flyouts[i]
        if f is not None:
            out.update({f"flyout_{k}": v for k, v in f.metrics.summary(0).items() if k != "outcome"})
        out["outcome"] = self.outcome(i)
        return out


def _cases(ground: GroundRun, deck_run_ft, tw, weight_lb, atmosphere: Atmosphere) -> GroundCases:
    ac = ground.aircraft
    deck = np.atleast_1d(np.asarray(deck_run_ft, dtype=float))
    return GroundCases(deck, ac.nominal_tw if tw is None else tw, ac.weight_lb if weight_lb is None else weight_lb,
                       atmosphere.density_slug_ft3)


def fly_rollup(rollup: Rollup, deck_run_ft, tw=None, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL,
               method: str = "rk4", ground_dt_s: float = GROUND_DT_S, flyout_dt_s: float = DT_S,
               record=()) -> RollupResult:
    """Brake release to the fly-out's outcome for each deck run.

    Parameters
    ----------
    rollup : Rollup
        The ground run (aircraft, ramp, effector held) and the fly-out's law, controller and criteria.
    deck_run_ft : float or array of float
        Deck run before the ramp, ft (one run each).
    tw, weight_lb : float, optional
        T/W and weight (lb); default the aircraft's nominal.
    method : {"rk4", "dop853"}
        Both phases with RK4 (steps ``ground_dt_s`` and ``flyout_dt_s``, s) or with DOP853.
    record : iterable of int
        Runs whose histories to keep (ground and fly-out).

    Returns
    -------
    RollupResult
    """
    cases = _cases(rollup.ground, deck_run_ft, tw, weight_lb, atmosphere)
    ground = run_ground(rollup.ground, cases, method, ground_dt_s, record)
    flyouts = []
    for i in range(len(cases)):
        if int(ground.end[i]) not in (EXIT, LIFTED):
            flyouts.append(None)
            continue
        s = ground.state[:, i]
        flyout = rollup.flyout(ground, i)
        runs = Runs(np.array([math.hypot(s[2], s[3])]), cases.tw[i], cases.weight_lb[i], cases.rho[i])
        flyouts.append(fly(flyout, runs, method=method, dt=flyout_dt_s, record=[0] if i in set(record) else ()))
    return RollupResult(rollup, ground, flyouts)


def flyout_margin(result: RollupResult, max_sink_ft: float) -> np.ndarray:
    """>= 0 where the whole run flies out (sim.monitor.pass_margin of its fly-out); -inf where it never left
    the ramp."""
    out = np.full(len(result.flyouts), -np.inf)
    for i, f in enumerate(result.flyouts):
        if f is not None:
            out[i] = float(pass_margin(f.metrics, max_sink_ft)[0])
    return out


@dataclass(frozen=True)
class DeckRun:
    """The shortest deck run that flies out (ft), its bracket, and the run at it."""

    found: bool
    deck_run_ft: float
    bracket_ft: tuple[float, float]
    runs: int
    reason: str
    at: RollupResult | None

    def summary(self) -> dict:
        out = {"found": self.found, "deck_run_min_ft": self.deck_run_ft, "bracket_ft": list(self.bracket_ft),
               "rollups": self.runs, "reason": self.reason}
        if self.at is not None:
            out.update({k: v for k, v in self.at.summary(0).items() if k != "deck_run_ft"})
        return out


def deck_run_guess_ft(rollup: Rollup, tw: float, weight_lb: float, atmosphere: Atmosphere) -> float:
    """A first guess: the distance to reach the Q-domain launch speed at T/W less the rolling friction."""
    ac = rollup.ground.aircraft
    sol = solve(QCase(ac, tw, rollup.ground.profile.exit_rad, rollup.law, atmosphere, weight_lb))
    v = kt_to_fps(sol.v_launch_kt if sol.feasible else 100.0)
    accel = G0_FT_S2 * max(tw - ac.gear.main.rolling_friction, 0.05)
    return float(min(max(v * v / (2.0 * accel), 50.0), 0.5 * DECK_RUN_MAX_FT))


def shortest_deck_run(rollup: Rollup, tw=None, weight_lb=None, atmosphere: Atmosphere = SEA_LEVEL,
                      method: str = "rk4", ground_dt_s: float = GROUND_DT_S, flyout_dt_s: float = DT_S,
                      rel_tol: float = DECK_SEARCH_REL_TOL, per_round: int = SPEEDS_PER_ROUND,
                      progress: bool = False) -> DeckRun:
    """The shortest deck run (ft) whose rollup flies out: the time-domain launch-speed search
    (qdomain.search.lowest_passing) driven by the deck run, ``per_round`` deck runs flown together;
    ``progress``: rollups flown on stderr."""
    checks.number("rel_tol", rel_tol, 1e-8, 0.1)
    ac = rollup.ground.aircraft
    tw = ac.nominal_tw if tw is None else float(tw)
    weight = ac.weight_lb if weight_lb is None else float(weight_lb)
    if method not in ("rk4", "dop853"):
        raise InputError(f"integrator {method!r}: allowed rk4, dop853")
    flown = [0]

    def evaluate(case_index, deck_ft):
        res = fly_rollup(rollup, deck_ft, tw, weight, atmosphere, method, ground_dt_s, flyout_dt_s)
        flown[0] += len(deck_ft)
        bar.update(len(deck_ft))
        return flyout_margin(res, rollup.max_sink_ft)

    guess = deck_run_guess_ft(rollup, tw, weight, atmosphere)
    with progress_bar(None, "deck-run search", "rollups", progress) as bar:
        found = lowest_passing(evaluate, [guess], Bracketing(limits=(DECK_RUN_MIN_FT, DECK_RUN_MAX_FT)), rel_tol,
                               per_round, quantity="deck run", unit="ft")
    ok = bool(found.found[0])
    at = None
    if ok:
        # The answer is the bracket's passing end, a deck run that was flown and flies out; the search's root
        # estimate inside the bracket (where a launch speed is reported) may lie just on the failing side.
        at = fly_rollup(rollup, [float(found.high[0])], tw, weight, atmosphere, method, ground_dt_s, flyout_dt_s,
                        record=[0])
    reason = found.reason[0] + ("" if ok else " (it does not fly out from any deck run up to the limit)")
    return DeckRun(ok, float(found.high[0]) if ok else math.nan, (float(found.low[0]), float(found.high[0])),
                   flown[0], reason, at)


__all__ = ["DeckRun", "FlyoutResult", "Rollup", "RollupResult", "fly_rollup", "flyout_margin", "shortest_deck_run"]
