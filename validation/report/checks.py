"""The report page's checks: a measured value, its allowed range, and a mark computed from the two.

Marks: *pass* (the value is inside its range), *differs, explained* (a known disagreement with the report,
its explanation attached, and the solver still gives the value the explanation was written for), *FAIL*
(anything else: outside the range, NaN, or a known disagreement whose number has moved). Every range
lives in one table, ``DEFAULT_TOLERANCES`` (keyed by the check's key; a key missing from the table is a
FAIL, not a pass), so that a test can tighten each one and watch its mark flip.
"""

import math
from collections.abc import Mapping
from dataclasses import dataclass

PASS, DIFFERS, FAIL = "pass", "differs, explained", "FAIL"
RECORDED_REL = 1e-6  # a known disagreement is explained for the solver value recorded with it, to this much

DEFAULT_TOLERANCES: dict[str, tuple[float | None, float | None]] = {
    # time domain against Q domain (relative differences of launch speeds)
    "time.ideal_vs_q": (None, 1e-5),
    "time.turning_ideal_vs_q": (None, 1e-6),
    "time.default_psi_gap_low": (-1e-6, None),  # a controller cannot beat the law flown exactly
    "time.default_psi_gap_high": (None, 5e-3),
    "time.default_opt_gap_low": (0.0, None),  # the Q domain's optimum alpha is a bound no controller beats
    "time.default_opt_gap_high": (None, 0.25),  # seen 1.8-18.4 % (validation/notes/time-vs-q.md)
    # JSBSim (relative launch-speed differences; the theta difference over JSBSim's own error estimate)
    "jsbsim.launch_vs_sim": (None, 5e-4),  # seen <= 1.1e-4 at JSBSim's 1/120 s (first order in its step)
    "jsbsim.launch_vs_q_low": (-1e-4, None),
    "jsbsim.launch_vs_q_high": (None, 5e-3),
    "jsbsim.opt_launch_vs_q_low": (0.0, None),  # the Q domain's optimum alpha is a bound JSBSim cannot beat
    "jsbsim.opt_launch_vs_q_high": (None, 0.25),  # as the time domain's controller gap
    "jsbsim.theta_over_own_error": (None, 1.5),
    # the ground run (validation/jsbsim/ground.py: measured 3e-4 at rest, 1e-5 and 2.5e-3 in the roll)
    "ground.deck_run_found": (1.0, None),
    "ground.load_falls_with_radius": (None, 0.0),
    "ground.jsbsim_static_loads": (None, 1e-3),
    "ground.jsbsim_roll_distance": (None, 0.02),
    "ground.jsbsim_roll_loads": (None, 0.02),
    # optimal control (relative launch-speed differences; counts of cases)
    "optimal.not_found": (0.0, 0.0),
    "optimal.vs_bound": (-1e-6, None),  # the Q domain's unlimited authority is a bound
    "optimal.vs_constant_psi": (0.0, None),
    "optimal.vs_controller": (-1e-3, None),  # seen -8.5e-5 (F-16 12 deg: the controller's alpha 15.6 deg)
    "optimal.open_loop": (0.0, 0.0),
    "optimal.reference_following": (None, 5e-3),  # the 0.5 %; seen <= 6e-4
    # stick fixed: eq 2.28 in the Q domain (relative differences; validation/notes/pitch-q-domain.md)
    "stick.time_vs_q": (None, 1e-6),  # the 1e-6; seen ~1e-9 at RK4 0.004 s
    "stick.time_to_trim_vs_q": (None, 1e-6),  # seen ~1e-9
    "stick.best_vs_family": (-1e-9, None),  # the best setting's launch speed is below every setting of the family
    "stick.stiff_trend": (None, 0.5),  # each 10x in C_mq cuts the gap to constant psi; seen ratios 0.37, 0.13
    "stick.stiff_gap": (None, 0.01),  # the gap at C_mq x100; seen 0.47 %
    "stick.short_period": (None, 0.01),  # frozen speed against a path whose speed changes ~4 % a period; seen 4e-4
    "stick.jsbsim_vs_q": (None, 5e-4),  # the 0.05 % (shown when JSBSim's stick-fixed rows are given)
    # Monte Carlo (per aircraft keys are added by the section: montecarlo.<aircraft>.*)
    # figures (figures.<n>: plotted data against a fresh solve, relative)
}
MONTECARLO_MISMATCHES = (0.0, 0.0)
FIGURE_AGAINST_SOLVER = (None, 1e-9)


@dataclass(frozen=True)
class Explanation:
    """Why a number differs from the report, and the solver value the explanation was written for."""

    note: str
    recorded: float
    current: float

    @property
    def applies(self) -> bool:
        return abs(self.current - self.recorded) <= RECORDED_REL * max(abs(self.recorded), 1e-12)


@dataclass(frozen=True)
class Check:
    """One check: ``value`` (in ``unit``) against the range ``tolerances[key]`` = (low, high), either end
    None for unbounded. ``name`` says in words what is compared."""

    section: str
    key: str
    name: str
    value: float
    unit: str = ""
    explanation: Explanation | None = None

    def result(self, tolerances: Mapping) -> str:
        if self.key not in tolerances or self.value is None or (isinstance(self.value, float)
                                                                and math.isnan(self.value)):
            return FAIL
        low, high = tolerances[self.key]
        inside = (low is None or self.value >= low) and (high is None or self.value <= high)
        if inside:
            return PASS
        return DIFFERS if self.explanation is not None and self.explanation.applies else FAIL

    def row(self, tolerances: Mapping) -> dict:
        low, high = tolerances.get(self.key, (math.nan, math.nan))
        return {"section": self.section, "check": self.name, "value": self.value, "allowed": allowed(low, high),
                "unit": self.unit, "result": self.result(tolerances),
                "explanation": self.explanation.note if self.explanation is not None else "", "key": self.key}


def allowed(low, high) -> str:
    """The range in words: '<= 1e-05', '>= 0', 'in [-0.0001, 0.005]', '== 0'."""
    if low is not None and high is not None:
        return f"== {low:g}" if low == high else f"in [{low:g}, {high:g}]"
    if high is not None:
        return f"<= {high:g}"
    return f">= {low:g}" if low is not None else "any"


def headline(rows) -> str:
    """'18 pass, 8 differ with explanation, 0 fail'."""
    n = {mark: sum(r["result"] == mark for r in rows) for mark in (PASS, DIFFERS, FAIL)}
    return f"{n[PASS]} pass, {n[DIFFERS]} differ with explanation, {n[FAIL]} fail"
