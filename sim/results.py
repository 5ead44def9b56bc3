"""What a fly-out produces: per-run metrics (arrays) and, for chosen runs, time histories."""

import enum
from dataclasses import dataclass, fields

import numpy as np
import pandas as pd

from aircraft.constants import DEG


class Outcome(enum.IntEnum):
    """How a fly-out ended, named by the criterion that decided (the rules: sim.monitor).

    flyaway: complete (past trim speed, climbing, theta >= 0, accelerating, held) within the allowed sink.
    sink: lost more height than allowed (theta went below zero, by default) and did not hit the surface.
    impact: came down to the surface below the ramp exit. stall: alpha above the stall limit.
    timeout: not complete by the end of time, within the allowed sink. diverged: the state stopped being finite.
    """

    FLYAWAY = 0
    SINK = 1
    STALL = 2
    TIMEOUT = 3
    DIVERGED = 4
    IMPACT = 5


OUTCOMES = tuple(o.name.lower() for o in Outcome)
"""Outcome names by code: flyaway, sink, stall, timeout, diverged."""


@dataclass(frozen=True, eq=False)
class Metrics:
    """One element per run. Angles in radians; sink and drop in ft; times in s."""

    outcome: np.ndarray
    min_theta_rad: np.ndarray
    sink_ft: np.ndarray  # height lost below the highest point reached so far
    drop_below_exit_ft: np.ndarray  # lowest height below the ramp exit (0 if never below)
    max_alpha_rad: np.ndarray
    max_nz_g: np.ndarray  # largest load factor normal to the flight path
    t_trim_s: np.ndarray  # first time at the trim speed (NaN if never)
    x_trim_ft: np.ndarray  # horizontal distance from the ramp exit at that time
    t_end_s: np.ndarray
    saturation_s: np.ndarray  # time the effector could not give what was asked

    def __len__(self):
        return self.outcome.size

    def take(self, idx) -> "Metrics":
        return Metrics(*(getattr(self, f.name)[idx] for f in fields(self)))

    def put(self, idx, part: "Metrics") -> None:
        """Write ``part`` into runs ``idx``."""
        for f in fields(self):
            getattr(self, f.name)[idx] = getattr(part, f.name)

    def to_frame(self) -> pd.DataFrame:
        """One row per run, units in the column names (degrees at this edge)."""
        return pd.DataFrame([self.summary(i) for i in range(len(self))])

    def summary(self, i: int = 0) -> dict:
        """Run i with units in the names, degrees at this edge."""
        return {
            "outcome": OUTCOMES[int(self.outcome[i])],
            "min_theta_deg": float(self.min_theta_rad[i] / DEG),
            "sink_ft": float(self.sink_ft[i]),
            "drop_below_exit_ft": float(self.drop_below_exit_ft[i]) + 0.0,
            "max_alpha_deg": float(self.max_alpha_rad[i] / DEG),
            "max_nz_g": float(self.max_nz_g[i]),
            "t_trim_s": float(self.t_trim_s[i]),
            "x_trim_ft": float(self.x_trim_ft[i]),
            "t_end_s": float(self.t_end_s[i]),
            "saturation_s": float(self.saturation_s[i]),
        }

    @staticmethod
    def empty(n: int) -> "Metrics":
        nan = np.full(n, np.nan)
        return Metrics(np.full(n, Outcome.TIMEOUT, dtype=np.int8), np.full(n, np.inf), np.zeros(n), np.zeros(n),
                       np.full(n, -np.inf), np.full(n, -np.inf), nan.copy(), nan.copy(), nan.copy(), np.zeros(n))


HISTORY_COLUMNS = ("t_s", "x_ft", "h_ft", "v_kt", "q_nd", "theta_deg", "alpha_deg", "psi_deg", "q_deg_s",
                   "delta_deg", "delta_cmd_deg", "accel_along_g", "accel_normal_g", "nz_g", "saturated")


@dataclass(frozen=True, eq=False)
class History:
    """One run's time history (columns as HISTORY_COLUMNS, units in the names)."""

    frame: pd.DataFrame

    @classmethod
    def of(cls, rows) -> "History":
        """The history of a run's samples (rows of HISTORY_COLUMNS, as floats): ``saturated`` as True/False, as
        every other yes-or-no column the project writes."""
        frame = pd.DataFrame(np.vstack(rows), columns=HISTORY_COLUMNS)
        frame["saturated"] = frame["saturated"] != 0.0
        return cls(frame)
