"""Aerodynamic models behind one interface.

Lift and drag: ``coefficients(alpha_rad) -> (C_L, C_D)`` and ``lift_slope(alpha_rad)`` (per rad),
elementwise on numpy arrays. Two implementations: the report's analytic form (eqs 2.29-2.30,
parameters per degree as the report gives them) and tables read from CSV.

Pitching moment: ``cm(alpha_rad, delta_rad, qhat)`` with qhat = q c / (2 V) the nondimensional
pitch rate; again analytic (linear) or a table C_m(alpha, delta) plus a damping derivative.
Sign convention (as JSBSim): the pitch effector deflection delta is positive trailing edge down,
so a stable aircraft has C_m_alpha < 0 and C_m_delta < 0.

Tables are interpolated linearly by default (what JSBSim does with the same table), or with a
not-a-knot cubic spline; outside their range they are held at the end values (also as JSBSim).
"""

from collections import namedtuple
from dataclasses import dataclass, field
from typing import ClassVar, Protocol

import numpy as np
from scipy.interpolate import CubicSpline

from .constants import DEG
from .errors import InputError

INTERPOLATIONS = ("linear", "cubic")


def describe_themselves(parts) -> bool:
    """Whether every one of ``parts`` (models, laws, controllers) describes itself to the compiled kernels
    (sim.kernel, sim.qkernel) with a ``kernel_model`` method: where one does not, the numpy code flies it."""
    return all(callable(getattr(part, "kernel_model", None)) for part in parts)


# How each model describes itself to the compiled fly-out kernel (sim.kernel): a named tuple of its
# parameters, one tuple class per model; the kernel's dispatch on the tuple's class is the compiled
# counterpart of calling the model's methods. Angles in radians, slopes per radian.
AnalyticAeroModel = namedtuple("AnalyticAeroModel", "cl_alpha_per_rad cl_offset cl_alpha_per_deg cd0 k_induced")
LinearTableAeroModel = namedtuple("LinearTableAeroModel", "alpha_rad cl cd cl_slope cd_slope")
CubicTableAeroModel = namedtuple("CubicTableAeroModel", "alpha_rad cl_coef cd_coef")
LinearPitchModel = namedtuple("LinearPitchModel", "cm0 cm_alpha_per_rad cm_q_per_rad cm_delta_per_rad")
TabulatedPitchModel = namedtuple("TabulatedPitchModel", "alpha_rad delta_rad cm_grid cm_q_per_rad step_rad")


class LiftDragModel(Protocol):
    """C_L, C_D and their first and second derivatives (per rad) at alpha (rad), elementwise;
    a derivative that does not vary with alpha may come back as a scalar (it broadcasts).

    ``take(indices)`` serves batches that stack several aircraft: a stacked model holds one
    parameter set per batch member and ``take`` selects members; a plain model returns itself.
    Models with equal ``stack_key`` can be stacked into one by ``type(model).stack(models)``.
    """

    alpha_min_rad: float
    alpha_max_rad: float
    breakpoints_rad: np.ndarray  # where the derivatives may jump (table rows); empty if smooth

    def coefficients(self, alpha_rad) -> tuple[np.ndarray, np.ndarray]: ...

    def lift_slope(self, alpha_rad) -> np.ndarray: ...

    def drag_slope(self, alpha_rad) -> np.ndarray: ...

    def lift_curvature(self, alpha_rad) -> np.ndarray: ...

    def drag_curvature(self, alpha_rad) -> np.ndarray: ...

    def take(self, indices) -> "LiftDragModel": ...

    @property
    def stack_key(self): ...


@dataclass(frozen=True)
class AnalyticAero:
    """C_L = C_La (alpha - alpha_0L), C_D = C_D0 + K C_L^2 (report eqs 2.29, 2.30).

    ``cl_alpha_per_deg`` and ``alpha_zero_lift_deg`` are per degree, as in the report; the
    methods take radians. ``alpha_min_rad``/``alpha_max_rad`` bound where the model is used
    (the optimum-alpha search stays inside them).
    """

    cl_alpha_per_deg: float
    alpha_zero_lift_deg: float
    cd0: float
    k_induced: float
    alpha_min_rad: float = -10 * DEG
    alpha_max_rad: float = 30 * DEG

    breakpoints_rad: ClassVar[np.ndarray] = np.empty(0)

    def lift(self, alpha_rad):
        slope = np.asarray(self.cl_alpha_per_deg) / DEG  # per rad
        return slope * alpha_rad - self.cl_alpha_per_deg * self.alpha_zero_lift_deg

    def coefficients(self, alpha_rad):
        cl = self.lift(alpha_rad)
        return cl, self.k_induced * (cl * cl) + self.cd0

    def lift_slope(self, alpha_rad):
        return np.asarray(self.cl_alpha_per_deg) / DEG

    def drag_slope(self, alpha_rad):
        return 2.0 * self.k_induced * self.lift(alpha_rad) * self.cl_alpha_per_deg / DEG

    def lift_curvature(self, alpha_rad):
        return 0.0

    def drag_curvature(self, alpha_rad):
        return 2.0 * np.asarray(self.k_induced) * (np.asarray(self.cl_alpha_per_deg) / DEG) ** 2

    def take(self, indices) -> "AnalyticAero":
        """Members ``indices`` of a stacked model (see ``stack``); a scalar model is itself."""
        if np.ndim(self.cd0) == 0:
            return self
        return AnalyticAero(*(np.asarray(getattr(self, f))[indices] for f in _ANALYTIC_FIELDS))

    @property
    def stack_key(self) -> str:
        """Every analytic model stacks with every other."""
        return "analytic"

    @classmethod
    def stack(cls, models) -> "AnalyticAero":
        """One model whose parameters are arrays, element i those of ``models[i]``: batches of
        several aircraft then evaluate in one set of numpy operations."""
        return cls(*(np.array([getattr(m, f) for m in models], dtype=float) for f in _ANALYTIC_FIELDS))

    def kernel_model(self) -> AnalyticAeroModel:
        """This model for the compiled kernel (sim.kernel): C_L = cl_alpha_per_rad alpha - cl_offset."""
        if np.ndim(self.cd0) != 0:
            raise ValueError("a stacked model has no single kernel description")
        cla = self.cl_alpha_per_deg
        return AnalyticAeroModel(float(cla / DEG), float(cla * self.alpha_zero_lift_deg), float(cla), float(self.cd0),
                                 float(self.k_induced))

    def tabulate(self, alpha_deg) -> "TabulatedAero":
        """The same model as a table at the given angles of attack (degrees)."""
        alpha = np.asarray(alpha_deg, dtype=float) * DEG
        cl, cd = self.coefficients(alpha)
        return TabulatedAero(alpha, cl, cd)


_ANALYTIC_FIELDS = ("cl_alpha_per_deg", "alpha_zero_lift_deg", "cd0", "k_induced", "alpha_min_rad", "alpha_max_rad")


class _StacksWithItself:
    """For a table: a batch stacks it only with itself (its arrays are not stacked member by member)."""

    @property
    def stack_key(self) -> int:
        return id(self)

    @classmethod
    def stack(cls, models):
        first = models[0]
        if any(m is not first for m in models):
            raise ValueError("tables stack only with themselves: group members by stack_key")
        return first

    def take(self, indices):
        return self


@dataclass(frozen=True, eq=False)
class TabulatedAero(_StacksWithItself):
    """C_L(alpha), C_D(alpha) from a table (alpha strictly increasing, radians)."""

    alpha_rad: np.ndarray
    cl_table: np.ndarray
    cd_table: np.ndarray
    interpolation: str = "linear"
    _splines: tuple = field(init=False, repr=False)

    def __post_init__(self):
        alpha = np.asarray(self.alpha_rad, dtype=float)
        if alpha.ndim != 1 or alpha.size < 2 or np.any(np.diff(alpha) <= 0):
            raise InputError("table alpha must be a strictly increasing list of at least 2 values")
        if self.interpolation not in INTERPOLATIONS:
            raise InputError(f"interpolation must be one of {', '.join(INTERPOLATIONS)}")
        if self.interpolation == "cubic" and alpha.size < 4:
            raise InputError("cubic interpolation needs at least 4 table rows")
        splines = ()
        if self.interpolation == "cubic":
            splines = (CubicSpline(alpha, self.cl_table), CubicSpline(alpha, self.cd_table))
        object.__setattr__(self, "_splines", splines)

    @property
    def breakpoints_rad(self) -> np.ndarray:
        """Linear tables have kinks at their rows; a cubic spline is smooth (C2)."""
        return np.empty(0) if self._splines else np.asarray(self.alpha_rad, dtype=float)

    @property
    def alpha_min_rad(self) -> float:
        return float(self.alpha_rad[0])

    @property
    def alpha_max_rad(self) -> float:
        return float(self.alpha_rad[-1])

    def _clip(self, alpha_rad):
        return np.clip(alpha_rad, self.alpha_rad[0], self.alpha_rad[-1])

    def coefficients(self, alpha_rad):
        a = self._clip(alpha_rad)
        if self._splines:
            return self._splines[0](a), self._splines[1](a)
        return np.interp(a, self.alpha_rad, self.cl_table), np.interp(a, self.alpha_rad, self.cd_table)

    def lift_slope(self, alpha_rad):
        a = self._clip(alpha_rad)
        if self._splines:
            return self._splines[0](a, 1)
        return self._segment_slope(self.cl_table, a)

    def drag_slope(self, alpha_rad):
        a = self._clip(alpha_rad)
        if self._splines:
            return self._splines[1](a, 1)
        return self._segment_slope(self.cd_table, a)

    def lift_curvature(self, alpha_rad):
        """Second derivative, per rad^2: zero inside the segments of a linear table."""
        if self._splines:
            return self._splines[0](self._clip(alpha_rad), 2)
        return 0.0

    def drag_curvature(self, alpha_rad):
        if self._splines:
            return self._splines[1](self._clip(alpha_rad), 2)
        return 0.0

    def _segment_slope(self, table, a):
        slopes = np.diff(table) / np.diff(self.alpha_rad)
        seg = np.clip(np.searchsorted(self.alpha_rad, a, side="right") - 1, 0, slopes.size - 1)
        return slopes[seg]


    def kernel_model(self) -> LinearTableAeroModel | CubicTableAeroModel:
        """This table for the compiled kernel (sim.kernel): the rows and their segment slopes (linear), or
        the spline's polynomial coefficients per segment (cubic, scipy's PPoly layout)."""
        alpha = np.ascontiguousarray(self.alpha_rad, dtype=float)
        if self._splines:
            return CubicTableAeroModel(alpha, *(np.ascontiguousarray(s.c, dtype=float) for s in self._splines))
        cl, cd = (np.ascontiguousarray(t, dtype=float) for t in (self.cl_table, self.cd_table))
        return LinearTableAeroModel(alpha, cl, cd, np.diff(cl) / np.diff(alpha), np.diff(cd) / np.diff(alpha))


class PitchMomentModel(Protocol):
    def cm(self, alpha_rad, delta_rad, qhat) -> np.ndarray: ...

    def cm_delta(self, alpha_rad, delta_rad) -> np.ndarray: ...


@dataclass(frozen=True)
class LinearPitch:
    """C_m = C_m0 + C_ma alpha + C_mq qhat + C_md delta (radians; qhat = q c / 2V)."""

    cm0: float
    cm_alpha_per_rad: float
    cm_q_per_rad: float
    cm_delta_per_rad: float

    def cm(self, alpha_rad, delta_rad, qhat):
        return (self.cm_alpha_per_rad * alpha_rad + self.cm0) + (self.cm_q_per_rad * qhat
                                                                + self.cm_delta_per_rad * delta_rad)

    def kernel_model(self) -> LinearPitchModel:
        """This model for the compiled kernel (sim.kernel)."""
        return LinearPitchModel(float(self.cm0), float(self.cm_alpha_per_rad), float(self.cm_q_per_rad),
                                float(self.cm_delta_per_rad))

    def cm_delta(self, alpha_rad, delta_rad):
        return np.full(np.broadcast(np.asarray(alpha_rad), np.asarray(delta_rad)).shape,
                       self.cm_delta_per_rad)

    @property
    def stack_key(self) -> str:
        """Every linear model stacks with every other."""
        return "linear"

    @classmethod
    def stack(cls, models) -> "LinearPitch":
        """One model whose parameters are arrays, element i those of ``models[i]`` (as ``AnalyticAero.stack``)."""
        return cls(*(np.array([getattr(m, f) for m in models], dtype=float) for f in _LINEAR_PITCH_FIELDS))

    def take(self, indices) -> "LinearPitch":
        """Members ``indices`` of a stacked model; a scalar model is itself."""
        if np.ndim(self.cm0) == 0:
            return self
        return LinearPitch(*(np.asarray(getattr(self, f))[indices] for f in _LINEAR_PITCH_FIELDS))


_LINEAR_PITCH_FIELDS = ("cm0", "cm_alpha_per_rad", "cm_q_per_rad", "cm_delta_per_rad")


@dataclass(frozen=True, eq=False)
class TabulatedPitch(_StacksWithItself):
    """C_m(alpha, delta) on a full grid (radians, bilinear, held at the edges) + C_mq qhat."""

    alpha_rad: np.ndarray
    delta_rad: np.ndarray
    cm_grid: np.ndarray  # shape (len(alpha), len(delta))
    cm_q_per_rad: float
    _axes: tuple = field(init=False, repr=False)  # (alpha, delta, the grid row by row, len(delta))

    def __post_init__(self):
        grid = np.asarray(self.cm_grid, dtype=float)
        if grid.shape != (len(self.alpha_rad), len(self.delta_rad)):
            raise InputError("C_m grid shape does not match its alpha and delta axes")
        for name in ("alpha_rad", "delta_rad"):
            axis = np.asarray(getattr(self, name), dtype=float)
            if axis.ndim != 1 or axis.size < 2 or np.any(np.diff(axis) <= 0):
                raise InputError(f"C_m table {name.split('_')[0]} must be a strictly increasing list of at least "
                                 "2 values")
        ax, dx = np.asarray(self.alpha_rad, dtype=float), np.asarray(self.delta_rad, dtype=float)
        object.__setattr__(self, "_axes", (ax, dx, np.ascontiguousarray(grid).ravel(), dx.size))

    def kernel_model(self) -> TabulatedPitchModel:
        """This table for the compiled kernel (sim.kernel): its axes, grid, damping and the half-step of the
        central difference that gives C_m_delta."""
        return TabulatedPitchModel(np.ascontiguousarray(self.alpha_rad, dtype=float),
                                   np.ascontiguousarray(self.delta_rad, dtype=float),
                                   np.ascontiguousarray(self.cm_grid, dtype=float), float(self.cm_q_per_rad),
                                   self._cm_delta_step())

    def _cm_delta_step(self) -> float:
        return 0.5 * float(np.min(np.diff(self.delta_rad)))

    def _grid(self, alpha_rad, delta_rad):
        """The bilinear interpolant of the grid at (alpha, delta), each clipped to its axis (held at the edges),
        elementwise with one search per axis for the whole array (the Q-domain integrator calls this at every
        stage of every step). The terms are summed in scipy's RegularGridInterpolator order, so the values are
        that interpolator's to the last bit; the compiled kernel's ``_bilinear`` pairs them (last-bit
        differences)."""
        ax, dx, flat, nd = self._axes
        a = np.minimum(np.maximum(alpha_rad, ax[0]), ax[-1])
        d = np.minimum(np.maximum(delta_rad, dx[0]), dx[-1])
        i = np.searchsorted(ax[1:-1], a, side="right")  # the cell: 0 to len - 2, the last closed
        j = np.searchsorted(dx[1:-1], d, side="right")
        ta = (a - ax[i]) / (ax[i + 1] - ax[i])
        td = (d - dx[j]) / (dx[j + 1] - dx[j])
        k = i * nd + j
        ua, ud = 1.0 - ta, 1.0 - td
        return (flat.take(k) * ua * ud + flat.take(k + 1) * ua * td
                + flat.take(k + nd) * ta * ud + flat.take(k + nd + 1) * ta * td)

    def cm(self, alpha_rad, delta_rad, qhat):
        a, d = np.asarray(alpha_rad, float), np.asarray(delta_rad, float)
        if a.shape != d.shape:
            a, d = np.broadcast_arrays(a, d)
        return self._grid(a, d) + self.cm_q_per_rad * np.asarray(qhat)

    def cm_delta(self, alpha_rad, delta_rad):
        """Local dC_m/d delta (per rad): a central difference across the grid spacing, taken inside
        the table (beyond its ends the table is held, which would give zero)."""
        step = self._cm_delta_step()
        d = np.clip(delta_rad, self.delta_rad[0] + step, self.delta_rad[-1] - step)
        return (self.cm(alpha_rad, d + step, 0.0) - self.cm(alpha_rad, d - step, 0.0)) / (2 * step)


