"""A Monte Carlo study: the nominal fly-out, the errors around it, and how its runs are drawn.

Errors are normal and 1-sigma: thrust and weight as fractions of nominal, exit speed in knots,
temperature in deg C (it changes the air density; in Q and T/W the rest follows). Runs are drawn
in fixed seed blocks of SEED_BLOCK runs, block b from numpy's SeedSequence([seed, b]): run i's
inputs depend only on the seed and i, never on how runs are chunked, on how many workers fly
them or on which scheduler.
"""

from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Atmosphere, InfeasibleError, InputError, checks
from aircraft.atmosphere import density_slug_ft3
from aircraft.constants import kt_to_fps
from aircraft.defaults import DT_S, RUNS_MAX, TW_MAX, V_EXIT_MAX_KT, WEIGHT_MAX_LB
from qdomain import QCase, solve
from sim import Flyout, Runs

SEED_BLOCK = 4096
SPEED_SIGMAS_TO_ZERO = 8.0  # the nominal exit speed must be this many speed sigmas above zero
ERROR_NAMES = ("thrust_error", "weight_error", "speed_error_kt", "temp_error_c")


@dataclass(frozen=True)
class ErrorModel:
    """1-sigma errors: thrust and weight as fractions of nominal, exit speed in kt, temperature in C."""

    thrust_sigma: float = 0.0
    weight_sigma: float = 0.0
    speed_sigma_kt: float = 0.0
    temp_sigma_c: float = 0.0

    def __post_init__(self):
        checks.number("thrust_sigma", self.thrust_sigma, 0.0, 0.3, how_to_ask="a fraction of the nominal thrust")
        checks.number("weight_sigma", self.weight_sigma, 0.0, 0.3, how_to_ask="a fraction of the nominal weight")
        checks.number("speed_sigma_kt", self.speed_sigma_kt, 0.0, 50.0, unit="kt")
        checks.number("temp_sigma_c", self.temp_sigma_c, 0.0, 20.0, unit="C")

    @property
    def sigma_array(self) -> np.ndarray:
        return np.array([self.thrust_sigma, self.weight_sigma, self.speed_sigma_kt, self.temp_sigma_c])

    def sigmas(self) -> dict:
        """Error name (a run's column) -> its 1 sigma."""
        return dict(zip(ERROR_NAMES, self.sigma_array.tolist(), strict=True))


@dataclass(frozen=True)
class Study:
    """Everything a run needs; a pure description, so a worker can fly any range of runs."""

    flyout: Flyout  # aircraft, ramp, law, controller; max_sink_ft is the failure criterion
    tw: float
    weight_lb: float
    atmosphere: Atmosphere
    v_exit_kt: float  # nominal exit speed
    errors: ErrorModel = field(default_factory=ErrorModel)
    runs: int = 1000
    seed: int = 0
    dt_s: float = DT_S

    def __post_init__(self):
        checks.integer("runs", self.runs, 1, RUNS_MAX, how_to_ask="for more, run several studies with different "
                       "seeds")
        checks.integer("seed", self.seed, 0, 2**63 - 1)
        checks.number("v_exit_kt", self.v_exit_kt, 0.0, V_EXIT_MAX_KT, low_open=True, unit="kt")
        checks.number("tw", self.tw, 0.0, TW_MAX, low_open=True)
        checks.number("weight_lb", self.weight_lb, 0.0, WEIGHT_MAX_LB, low_open=True, unit="lb")
        checks.time_step(self.dt_s, self.flyout.t_max_s)
        if self.errors.speed_sigma_kt > self.v_exit_kt / SPEED_SIGMAS_TO_ZERO:
            raise InputError(f"`speed_sigma_kt` {self.errors.speed_sigma_kt:g} kt is not allowed with a nominal exit "
                             f"speed of {self.v_exit_kt:g} kt: it must be at most 1/{SPEED_SIGMAS_TO_ZERO:g} of it, so "
                             "that no drawn exit speed is at or below zero")


def nominal_study(flyout: Flyout, tw: float, errors: ErrorModel, runs: int, seed: int, *,
                  margin_kt: float | None = None, v_exit_kt: float | None = None, weight_lb: float | None = None,
                  atmosphere: Atmosphere = SEA_LEVEL, dt_s: float = DT_S) -> tuple[Study, float]:
    """A study around the nominal case, and that case's Q-domain launch speed V_q (kt).

    Parameters
    ----------
    flyout : Flyout
        Aircraft, ramp, law, controller; its ``max_sink_ft`` is the failure criterion.
    tw : float
        Nominal thrust/weight.
    errors : ErrorModel
        1-sigma errors of thrust, weight, exit speed and temperature.
    runs, seed : int
        Number of runs and the seed they are drawn from.
    margin_kt, v_exit_kt : float, optional
        Nominal exit speed: V_q + ``margin_kt``, or ``v_exit_kt`` (kt); neither: V_q itself.
    weight_lb : float, optional
        Nominal weight, lb (default the aircraft's).

    Returns
    -------
    (Study, float)
        The study and V_q in kt (None where the Q domain has none and ``v_exit_kt`` is given). Raises
        InfeasibleError when the nominal case has no Q-domain launch speed and the exit speed is relative to it.
    """
    if margin_kt is not None and v_exit_kt is not None:
        raise InputError("give `margin_kt` or `v_exit_kt`, not both")
    if v_exit_kt is not None:
        checks.number("v_exit_kt", v_exit_kt, 0.0, V_EXIT_MAX_KT, low_open=True, unit="kt")
    if margin_kt is not None:
        checks.number("margin_kt", margin_kt, -V_EXIT_MAX_KT, V_EXIT_MAX_KT, unit="kt")
    q = solve(QCase(flyout.aircraft, tw, flyout.ramp_rad, flyout.law, atmosphere, weight_lb))
    if not q.feasible and v_exit_kt is None:  # at an exit speed given, the runs are flown whatever V_q is
        raise InfeasibleError(f"the nominal case is infeasible: {q.reason}")
    if not q.feasible:
        return Study(flyout, tw, q.case.weight, atmosphere, v_exit_kt, errors, runs, seed, dt_s), None
    v = v_exit_kt if v_exit_kt is not None else q.v_launch_kt + (margin_kt or 0.0)
    if margin_kt is not None and not 0.0 < v <= V_EXIT_MAX_KT:
        raise InputError(f"`margin_kt` {margin_kt:g} kt is not allowed: V_q + margin must be in (0, "
                         f"{V_EXIT_MAX_KT:g}] kt, and V_q is {q.v_launch_kt:.2f} kt")
    return Study(flyout, tw, q.case.weight, atmosphere, v, errors, runs, seed, dt_s), q.v_launch_kt


def draw(study: Study, start: int, stop: int) -> pd.DataFrame:
    """The sampled inputs of runs [start, stop): errors and the resulting T/W, weight, speed, density."""
    if not 0 <= start <= stop <= study.runs:
        raise InputError(f"run range [{start}, {stop}) outside 0..{study.runs}")
    z = np.empty((4, 0))
    if stop > start:
        first, last = start // SEED_BLOCK, (stop - 1) // SEED_BLOCK
        blocks = [np.random.default_rng(np.random.SeedSequence([study.seed, b])).standard_normal((4, SEED_BLOCK))
                  for b in range(first, last + 1)]
        z = np.concatenate(blocks, axis=1)[:, start - first * SEED_BLOCK: stop - first * SEED_BLOCK]
    e = z * study.errors.sigma_array[:, None] + 0.0  # + 0.0: a zero sigma gives 0, never -0 (a negative draw)
    thrust_error, weight_error, speed_error, temp_error = e
    weight = study.weight_lb * (1.0 + weight_error)
    tw = study.tw * (1.0 + thrust_error) / (1.0 + weight_error)
    atm = study.atmosphere
    return pd.DataFrame({
        "run": np.arange(start, stop), "thrust_error": thrust_error, "weight_error": weight_error,
        "speed_error_kt": speed_error, "temp_error_c": temp_error, "tw": tw, "weight_lb": weight,
        "v_exit_kt": study.v_exit_kt + speed_error,
        "density_slug_ft3": density_slug_ft3(atm.altitude_ft, atm.temp_offset_c + temp_error),
    })


def runs_of(inputs: pd.DataFrame) -> Runs:
    """The simulator's per-run inputs from drawn inputs (an exit speed at or below zero is an error)."""
    v = inputs["v_exit_kt"].to_numpy()
    if np.any(v <= 0):
        raise InputError("a drawn exit speed is <= 0 kt: the speed error is too large for the nominal speed")
    return Runs(kt_to_fps(v), inputs["tw"].to_numpy(), inputs["weight_lb"].to_numpy(),
                inputs["density_slug_ft3"].to_numpy())
