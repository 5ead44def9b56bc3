"""Aircraft definitions, aerodynamic and propulsion models, the standard atmosphere, and what every
layer shares: the project's errors (``errors``), its defaults and ranges (``defaults``) and atomic
file writing (``files``).

The bottom layer of skijump: it depends on nothing else in the project.
Angles are radians in code and degrees in files and at the command line.
"""

from . import checks, defaults
from .aero import AnalyticAero, LinearPitch, TabulatedAero, TabulatedPitch
from .atmosphere import SEA_LEVEL, Atmosphere, AtmosphereError
from .constants import DEG, FT_S_PER_KT, G0_FT_S2, RHO_SL_SLUG_FT3, fps_to_kt, kt_to_fps
from .errors import InfeasibleError, InputError, RuntimeFailure, SkijumpError
from .files import (
    AtomicFile,
    AtomicFolder,
    OutputSet,
    jsonable,
    output_set,
    write_atomic,
    write_csv_atomic,
    write_frame_csv,
    write_text_atomic,
)
from .gear import GearUnit, LandingGear
from .loader import (
    AircraftFileError,
    UnknownAircraftError,
    load_aircraft,
    load_aircraft_file,
    shipped_aircraft_files,
    shipped_aircraft_names,
)
from .model import Aircraft, PitchData, PitchEffector, ThrustTable
from .propulsion import THRUST_MODELS, ConstantThrust, Propulsion, TabulatedThrust, make_propulsion

__all__ = [
    "Aircraft", "AircraftFileError", "AnalyticAero", "Atmosphere", "AtmosphereError", "AtomicFile", "AtomicFolder",
    "ConstantThrust", "DEG", "FT_S_PER_KT", "G0_FT_S2", "GearUnit", "LandingGear", "InfeasibleError", "InputError",
    "LinearPitch", "OutputSet",
    "PitchData", "PitchEffector", "Propulsion", "RHO_SL_SLUG_FT3", "RuntimeFailure", "SEA_LEVEL", "SkijumpError",
    "TabulatedAero", "TabulatedPitch", "TabulatedThrust", "THRUST_MODELS", "ThrustTable", "UnknownAircraftError",
    "checks", "defaults", "fps_to_kt", "jsonable", "kt_to_fps", "load_aircraft", "load_aircraft_file",
    "make_propulsion", "output_set", "shipped_aircraft_files", "shipped_aircraft_names", "write_atomic",
    "write_csv_atomic", "write_frame_csv", "write_text_atomic",
]
