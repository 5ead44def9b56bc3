"""International Standard Atmosphere (troposphere) with a temperature offset.

Only density matters to the fly-out: it turns the nondimensional dynamic pressure Q into an
airspeed. A hot or cold day is modelled the usual way: the pressure follows the standard
pressure altitude, the temperature is the standard one plus the offset, density from the gas law.
"""

from dataclasses import dataclass

import numpy as np

from .checks import number as check_number
from .constants import LAPSE_K_PER_FT, PRESSURE_EXPONENT, RHO_SL_SLUG_FT3, T_SL_K, TROPOPAUSE_FT
from .errors import InputError

ALTITUDE_MIN_FT = -1000.0
TEMP_OFFSET_LIMIT_C = 60.0


def density_slug_ft3(altitude_ft, temp_offset_c):
    """Air density, slug/ft^3, elementwise (no range checks: see Atmosphere for those)."""
    t_std = T_SL_K - LAPSE_K_PER_FT * np.asarray(altitude_ft, dtype=float)
    pressure_ratio = (t_std / T_SL_K) ** PRESSURE_EXPONENT
    return RHO_SL_SLUG_FT3 * pressure_ratio * T_SL_K / (t_std + temp_offset_c)


class AtmosphereError(InputError):
    """An altitude or temperature offset outside the model's range."""


@dataclass(frozen=True)
class Atmosphere:
    """Air at one altitude (ft, pressure altitude) with a temperature offset (deg C = K)."""

    altitude_ft: float = 0.0
    temp_offset_c: float = 0.0

    def __post_init__(self):
        try:
            check_number("altitude_ft", self.altitude_ft, ALTITUDE_MIN_FT, round(TROPOPAUSE_FT), unit="ft",
                          how_to_ask="the troposphere model ends at the tropopause")
            check_number("temp_offset_c", self.temp_offset_c, -TEMP_OFFSET_LIMIT_C, TEMP_OFFSET_LIMIT_C, unit="C")
        except InputError as exc:
            raise AtmosphereError(str(exc)) from None
        if self.temperature_k <= 150.0:
            raise AtmosphereError(f"temperature {self.temperature_k:.1f} K is not physical here")

    @property
    def standard_temperature_k(self) -> float:
        return T_SL_K - LAPSE_K_PER_FT * self.altitude_ft

    @property
    def temperature_k(self) -> float:
        return self.standard_temperature_k + self.temp_offset_c

    @property
    def pressure_ratio(self) -> float:
        """p / p_sl (dimensionless)."""
        return (self.standard_temperature_k / T_SL_K) ** PRESSURE_EXPONENT

    @property
    def density_slug_ft3(self) -> float:
        """Air density, slug/ft^3."""
        return float(density_slug_ft3(self.altitude_ft, self.temp_offset_c))

    @property
    def density_ratio(self) -> float:
        """sigma = rho / rho_sl (dimensionless)."""
        return self.density_slug_ft3 / RHO_SL_SLUG_FT3


SEA_LEVEL = Atmosphere()
