"""Propulsion models behind one interface: the thrust at an airspeed, as a ratio of its nominal value.

``ConstantThrust`` is the report's model (thrust = T/W times the weight, whatever the speed);
``TabulatedThrust`` follows the aircraft file's ``thrust_table`` (thrust ratio against true airspeed,
linear interpolation, held at the ends). Adding a model means one class and one line in
``THRUST_MODELS``.
"""

from collections import namedtuple
from dataclasses import dataclass
from typing import ClassVar, Protocol

import numpy as np

from .constants import fps_to_kt
from .errors import InputError
from .model import Aircraft, ThrustTable

# How each model describes itself to the compiled fly-out kernel (sim.kernel), as in aircraft.aero.
ConstantThrustModel = namedtuple("ConstantThrustModel", "")
ThrustTableModel = namedtuple("ThrustTableModel", "airspeed_kt thrust_ratio")


class Propulsion(Protocol):
    """Thrust against airspeed. ``thrust_lb(nominal_lb, v_fps)`` is elementwise."""

    name: ClassVar[str]

    def ratio(self, airspeed_kt) -> np.ndarray: ...

    def thrust_lb(self, nominal_lb, v_fps) -> np.ndarray: ...


@dataclass(frozen=True)
class ConstantThrust:
    """The report's thrust: its nominal value at every airspeed."""

    name: ClassVar[str] = "constant"

    def ratio(self, airspeed_kt):
        return np.ones_like(np.asarray(airspeed_kt, dtype=float))

    def thrust_lb(self, nominal_lb, v_fps):
        return nominal_lb

    def kernel_model(self) -> ConstantThrustModel:
        """This model for the compiled kernel (sim.kernel)."""
        return ConstantThrustModel()

    @classmethod
    def of(cls, aircraft: Aircraft) -> "ConstantThrust":
        return cls()


@dataclass(frozen=True, eq=False)
class TabulatedThrust:
    """Thrust as the nominal value times the aircraft file's thrust ratio at the true airspeed."""

    table: ThrustTable
    name: ClassVar[str] = "table"

    def ratio(self, airspeed_kt):
        return self.table.ratio(airspeed_kt)

    def thrust_lb(self, nominal_lb, v_fps):
        return nominal_lb * self.table.ratio(fps_to_kt(v_fps))

    def kernel_model(self) -> ThrustTableModel:
        """This model for the compiled kernel (sim.kernel): the table, airspeed in kt."""
        return ThrustTableModel(*(np.ascontiguousarray(a, dtype=float) for a in (self.table.airspeed_kt,
                                                                                 self.table.thrust_ratio)))

    @classmethod
    def of(cls, aircraft: Aircraft) -> "TabulatedThrust":
        if aircraft.thrust_table is None:
            raise InputError(f"{aircraft.name} has no propulsion.thrust_table: use the constant thrust model")
        return cls(aircraft.thrust_table)


THRUST_MODELS = {ConstantThrust.name: ConstantThrust, TabulatedThrust.name: TabulatedThrust}


def make_propulsion(name: str, aircraft: Aircraft) -> Propulsion:
    """The propulsion model ``name`` (a key of THRUST_MODELS) for ``aircraft``."""
    if name not in THRUST_MODELS:
        raise InputError(f"thrust model {name!r} is not known: allowed {', '.join(THRUST_MODELS)}")
    return THRUST_MODELS[name].of(aircraft)
