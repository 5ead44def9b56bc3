"""The aircraft: frozen dataclasses, built by the loader from a data file."""

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from .aero import LiftDragModel, PitchMomentModel
from .gear import LandingGear


@dataclass(frozen=True)
class PitchEffector:
    """Pitch control effector (elevator or stabilator): travel and rate limits, radians."""

    delta_min_rad: float
    delta_max_rad: float
    rate_max_rad_s: float


@dataclass(frozen=True)
class PitchData:
    """What the time-domain pitch equation needs beyond inertia."""

    moment: PitchMomentModel
    effector: PitchEffector


@dataclass(frozen=True, eq=False)
class ThrustTable:
    """Thrust as a ratio of its nominal value against true airspeed (kt), linear interpolation."""

    airspeed_kt: np.ndarray
    thrust_ratio: np.ndarray

    def ratio(self, airspeed_kt):
        return np.interp(airspeed_kt, self.airspeed_kt, self.thrust_ratio)


@dataclass(frozen=True)
class Aircraft:
    """One aircraft. Angles in radians; the file they came from uses degrees.

    ``nominal_tw`` is the T/W the report flies this aircraft at (its rounded value of thrust/weight).
    ``thrust_angle_rad`` is alpha_e, the thrust line above the fuselage reference line.
    ``iyy_slug_ft2``, ``pitch`` and ``gear`` may be absent (the Q domain needs none of them).
    ``sources`` maps each field (as written in the file, e.g. ``aero.cd0``) to its source; ``path`` is the
    file it was read from and ``data_files`` the tables that file names (field -> path, e.g.
    ``propulsion.thrust_table``).
    """

    name: str
    description: str
    weight_lb: float
    thrust_lb: float
    nominal_tw: float
    thrust_angle_rad: float
    wing_area_ft2: float
    mean_chord_ft: float
    alpha_stall_rad: float
    aero: LiftDragModel
    iyy_slug_ft2: float | None = None
    pitch: PitchData | None = None
    thrust_table: ThrustTable | None = None
    gear: LandingGear | None = None
    sources: Mapping[str, str] = field(default_factory=dict, compare=False, repr=False)
    path: Path | None = field(default=None, compare=False)
    data_files: Mapping[str, Path] = field(default_factory=dict, compare=False, repr=False)

    @property
    def wing_loading_psf(self) -> float:
        return self.weight_lb / self.wing_area_ft2

    def with_weight(self, weight_lb: float) -> "Aircraft":
        return replace(self, weight_lb=float(weight_lb))
