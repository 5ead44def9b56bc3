"""Laws set by the pitch effector: the aircraft's own pitching moment decides alpha (report section 2.4).

With these laws the pilot does not hold an attitude or an alpha: the effector is held at a setting
from the ramp exit (``StickFixed``, the Harrier technique) or moved as a function of Q
(``Scheduled``), and alpha follows from the pitching-moment equation (2.28) integrated with (2.21)
in the Q domain (``qdomain.pitch``) or from eq 2.4 in time (``sim.control.HeldEffector``). Both read
the effector position from the same ``effector_rad(q)``.

The exit pitch attitude and rate are inputs of these laws (``alpha_exit_rad``: alpha at the exit, so
psi_exit = ramp + alpha_exit; ``q_exit_rad_s``: the nose-up rate the ramp gives). The trim alpha of
the law is the stable moment trim C_m(alpha, delta_trim, 0) = 0 of the aircraft's pitch model
(``moment_trim_alpha``), found when the law is bound to an aircraft (``bind``).
"""

import csv
import math
from collections import namedtuple
from dataclasses import dataclass, replace
from pathlib import Path
from typing import ClassVar

import numpy as np
from scipy.optimize import brentq

from aircraft import Aircraft, InputError, checks
from aircraft.constants import DEG, deg_out
from aircraft.defaults import ALPHA_EXIT_LIMIT_DEG, Q_EXIT_LIMIT_DEG_S

# How each effector law describes itself to the compiled fly-out kernel (sim.kernel), as the other laws do
# (qdomain.laws): one named tuple class per law, its parameters in radians. The kernel reads the effector
# position and its slope in Q from them, as ``effector_rad`` and ``effector_slope`` compute them.
StickFixedModel = namedtuple("StickFixedModel", "delta_rad")
ScheduledModel = namedtuple("ScheduledModel", "q_points delta_points_rad slopes")

MOMENT_TRIM_SAMPLES = 601  # alpha samples over the aerodynamic range when looking for C_m = 0
SCHEDULE_MAX_ROWS = 10_000


def check_pitch_data(aircraft: Aircraft, law_name: str) -> None:
    """InputError naming what is missing when the aircraft has no pitch model or no pitch inertia."""
    missing = [what for what, absent in (("[pitch] section", aircraft.pitch is None),
                                         ("mass.iyy_slug_ft2", aircraft.iyy_slug_ft2 is None)) if absent]
    if missing:
        raise InputError(f"law {law_name} needs the aircraft's pitching moment: {aircraft.name} has no "
                         f"{' and no '.join(missing)} (add {'them' if len(missing) > 1 else 'it'} to its aircraft "
                         "file)")


def moment_trim_alpha(aircraft: Aircraft, delta_rad: float) -> float:
    """The lowest alpha (rad) inside the aerodynamic data where C_m(alpha, delta, 0) = 0 with C_m falling
    through zero (a statically stable trim); NaN when there is none."""
    aero, moment = aircraft.aero, aircraft.pitch.moment
    alpha = np.linspace(aero.alpha_min_rad, aero.alpha_max_rad, MOMENT_TRIM_SAMPLES)
    cm = np.asarray(moment.cm(alpha, np.full_like(alpha, delta_rad), 0.0), dtype=float)
    if cm[0] == 0.0 and cm[1] < 0.0:
        return float(alpha[0])
    down = np.nonzero((cm[:-1] > 0.0) & (cm[1:] <= 0.0))[0]
    if down.size == 0:
        return math.nan
    k = int(down[0])
    if cm[k + 1] == 0.0:
        return float(alpha[k + 1])
    return float(brentq(lambda a: float(moment.cm(a, delta_rad, 0.0)), alpha[k], alpha[k + 1], xtol=1e-15,
                        rtol=4 * np.finfo(float).eps))


def _not_alpha(name):
    raise InputError(f"law {name} sets the pitch effector, not alpha: fly it with the effector held "
                     "(controller held-effector), no pitch controller")


def _check_exit(law, aircraft: Aircraft) -> None:
    checks.angle("alpha_exit_rad", law.alpha_exit_rad, -ALPHA_EXIT_LIMIT_DEG, ALPHA_EXIT_LIMIT_DEG,
                 low_open=True, high_open=True)
    aero = aircraft.aero  # alpha is free from the exit on: it starts inside the data its moment trim is found in
    checks.angle("alpha_exit_rad", law.alpha_exit_rad, aero.alpha_min_rad / DEG, aero.alpha_max_rad / DEG,
                 how_to_ask=f"alpha at the exit must lie inside {aircraft.name}'s aerodynamic data")
    checks.number("q_exit_rad_s", law.q_exit_rad_s, -Q_EXIT_LIMIT_DEG_S, Q_EXIT_LIMIT_DEG_S, unit="deg/s",
                  scale=1.0 / DEG)


def _check_travel(aircraft, name, delta_rad, what):
    eff = aircraft.pitch.effector
    lo, hi = eff.delta_min_rad / DEG, eff.delta_max_rad / DEG
    d = np.atleast_1d(np.asarray(delta_rad, dtype=float))
    bad = d[(d < eff.delta_min_rad - 1e-12) | (d > eff.delta_max_rad + 1e-12) | ~np.isfinite(d)]
    if bad.size:
        raise InputError(f"`{name}` {bad[0] / DEG:g} deg{what} is outside {aircraft.name}'s effector travel: "
                         f"allowed [{lo:g}, {hi:g}] deg")


def _take(value, idx):
    return value if np.ndim(value) == 0 else np.asarray(value)[idx]


class _EffectorLaw:
    """What the two effector laws share (not a law by itself)."""

    pitch_dynamics: ClassVar[bool] = True

    def exit_conditions(self) -> tuple[float, float]:
        return self.alpha_exit_rad, self.q_exit_rad_s

    def trim_alpha(self, ramp_rad: float = 0.0) -> float:
        if self.alpha_trim_rad is None:
            raise InputError(f"law {self.name} is not bound to an aircraft (its trim alpha comes from the "
                             "aircraft's pitch model)")
        return self.alpha_trim_rad

    def option_values(self, ramp_rad: float) -> dict:
        return {k: v for k, v in self.summary(ramp_rad).items() if k in self.options}

    def held_attitude(self, ramp_rad: float) -> None:
        return None

    def max_alpha(self, ramp_rad: float) -> float:
        return math.inf  # alpha is free: the stall is watched along the path

    def choose(self, aero, tau, alpha_e, q, theta):
        _not_alpha(self.name)

    def flown_alpha(self, aero, tau, alpha_e, q, theta, ramp_rad, q_trim):
        _not_alpha(self.name)

    def attitude_command(self, aero, tau, alpha_e, q, theta, theta_dot, ramp_rad, q_trim):
        _not_alpha(self.name)

    def _exit_text(self) -> str:
        return f"alpha_exit {self.alpha_exit_rad / DEG:g} deg, q_exit {self.q_exit_rad_s / DEG:g} deg/s"


@dataclass(frozen=True)
class StickFixed(_EffectorLaw):
    """The effector held at ``delta_rad`` from the ramp exit to trim (+ trailing edge down, as the pitch
    model). ``alpha_trim_rad`` is set by ``bind``: the moment trim at delta (NaN: none)."""

    delta_rad: float
    alpha_exit_rad: float = 0.0
    q_exit_rad_s: float = 0.0
    alpha_trim_rad: float | None = None
    name: ClassVar[str] = "stick-fixed"
    options: ClassVar[tuple[str, ...]] = ("elevator_deg", "alpha_exit_deg", "q_exit_deg_s")

    @classmethod
    def from_options(cls, elevator_deg: float | None = None, alpha_exit_deg: float | None = None,
                     q_exit_deg_s: float | None = None) -> "StickFixed":
        if elevator_deg is None:
            raise InputError("law stick-fixed needs `elevator_deg`: the effector setting held from the exit, deg")
        return cls(float(elevator_deg) * DEG, (alpha_exit_deg or 0.0) * DEG, (q_exit_deg_s or 0.0) * DEG)

    def check(self, aircraft: Aircraft, ramp_rad: float) -> None:
        check_pitch_data(aircraft, self.name)
        _check_travel(aircraft, "elevator_deg", self.delta_rad, "")
        _check_exit(self, aircraft)

    def bind(self, aircraft: Aircraft) -> "StickFixed":
        if self.alpha_trim_rad is not None or aircraft.pitch is None or np.ndim(self.delta_rad):
            return self
        return replace(self, alpha_trim_rad=moment_trim_alpha(aircraft, self.delta_rad))

    def with_delta(self, delta_rad: float) -> "StickFixed":
        """The same law at another setting (unbound)."""
        return replace(self, delta_rad=float(delta_rad), alpha_trim_rad=None)

    def effector_rad(self, q) -> np.ndarray:
        """The effector position (rad) at Q: the held setting."""
        return np.asarray(self.delta_rad) + np.zeros(np.shape(q))

    def effector_slope(self, q) -> np.ndarray:
        """d delta / dQ, rad per unit Q."""
        return np.zeros(np.shape(q))

    def kernel_model(self, aircraft: Aircraft, ramp_rad: float) -> StickFixedModel:
        """This law for the compiled kernel (sim.kernel): the held setting, rad."""
        return StickFixedModel(float(self.delta_rad))

    def describe(self, ramp_rad: float | None) -> str:
        return f"stick fixed, elevator {self.delta_rad / DEG:g} deg from the exit, {self._exit_text()}"

    def summary(self, ramp_rad: float) -> dict:
        return {"elevator_deg": deg_out(self.delta_rad), "alpha_exit_deg": deg_out(self.alpha_exit_rad),
                "q_exit_deg_s": deg_out(self.q_exit_rad_s)}

    @classmethod
    def stack(cls, laws, ramps_rad) -> "StickFixed":
        arr = {f: np.array([getattr(law, f) for law in laws], dtype=float)
               for f in ("delta_rad", "alpha_exit_rad", "q_exit_rad_s", "alpha_trim_rad")}
        return cls(**arr)

    def take(self, idx) -> "StickFixed":
        return StickFixed(_take(self.delta_rad, idx), _take(self.alpha_exit_rad, idx),
                          _take(self.q_exit_rad_s, idx), _take(self.alpha_trim_rad, idx))


def read_schedule(path) -> tuple[np.ndarray, np.ndarray]:
    """(Q, delta rad) from a CSV file with the header ``q,delta_deg``: at least two rows, finite, Q > 0
    and strictly increasing. InputError naming the file and the row otherwise."""
    p = Path(path)
    try:
        with p.open(newline="") as fh:
            rows = [r for r in csv.reader(line for line in fh if line.strip() and not line.startswith("#"))]
    except OSError as exc:
        raise InputError(f"`elevator_schedule` '{p}' cannot be read: {exc.strerror}") from None
    except (UnicodeDecodeError, csv.Error):
        raise InputError(f"`elevator_schedule` '{p}' is not a CSV text file (UTF-8)") from None
    if not rows or [c.strip() for c in rows[0]] != ["q", "delta_deg"]:
        raise InputError(f"`elevator_schedule` '{p}': the first line must be the header q,delta_deg")
    body = rows[1:]
    if not 2 <= len(body) <= SCHEDULE_MAX_ROWS:
        raise InputError(f"`elevator_schedule` '{p}': {len(body)} rows; allowed 2 to {SCHEDULE_MAX_ROWS:,}")
    try:
        data = np.array([[float(c) for c in r] for r in body], dtype=float)
    except ValueError:
        raise InputError(f"`elevator_schedule` '{p}': every row must be two numbers q,delta_deg") from None
    if data.ndim != 2 or data.shape[1] != 2:
        raise InputError(f"`elevator_schedule` '{p}': every row must be two numbers q,delta_deg")
    if not np.all(np.isfinite(data)):
        k = int(np.nonzero(~np.all(np.isfinite(data), axis=1))[0][0])
        raise InputError(f"`elevator_schedule` '{p}': row {k + 1} is not finite; allowed finite numbers")
    q, delta_deg = data[:, 0], data[:, 1]
    if not q[0] > 0:
        raise InputError(f"`elevator_schedule` '{p}': q must be > 0 (first row has {q[0]:g})")
    steps = np.diff(q)
    if np.any(steps <= 0):
        k = int(np.nonzero(steps <= 0)[0][0])
        raise InputError(f"`elevator_schedule` '{p}': q must be strictly increasing (row {k + 2}: "
                         f"{q[k + 1]:g} after {q[k]:g})")
    return q, delta_deg * DEG


@dataclass(frozen=True, eq=False)
class Scheduled(_EffectorLaw):
    """The effector at delta(Q), linear between the table's rows, held at its end values outside them; the
    trimmed setting is the table's last (the aircraft trims at the moment trim there). The path must lie
    inside the table (checked by the solver: its first Q at or below the launch Q, its last at or above the
    trim Q)."""

    q_points: np.ndarray
    delta_points_rad: np.ndarray
    alpha_exit_rad: float = 0.0
    q_exit_rad_s: float = 0.0
    source: str = ""
    alpha_trim_rad: float | None = None
    name: ClassVar[str] = "scheduled"
    options: ClassVar[tuple[str, ...]] = ("elevator_schedule", "alpha_exit_deg", "q_exit_deg_s")

    @classmethod
    def from_options(cls, elevator_schedule=None, alpha_exit_deg: float | None = None,
                     q_exit_deg_s: float | None = None) -> "Scheduled":
        if elevator_schedule is None:
            raise InputError("law scheduled needs `elevator_schedule`: a CSV file q,delta_deg")
        q, delta = read_schedule(elevator_schedule)
        return cls(q, delta, (alpha_exit_deg or 0.0) * DEG, (q_exit_deg_s or 0.0) * DEG, str(elevator_schedule))

    @property
    def q_range(self) -> tuple[float, float]:
        return float(self.q_points[0]), float(self.q_points[-1])

    def check(self, aircraft: Aircraft, ramp_rad: float) -> None:
        check_pitch_data(aircraft, self.name)
        _check_travel(aircraft, "elevator_schedule", self.delta_points_rad, f" in '{self.source}'")
        _check_exit(self, aircraft)

    def bind(self, aircraft: Aircraft) -> "Scheduled":
        if self.alpha_trim_rad is not None or aircraft.pitch is None:
            return self
        return replace(self, alpha_trim_rad=moment_trim_alpha(aircraft, float(self.delta_points_rad[-1])))

    def effector_rad(self, q) -> np.ndarray:
        return np.interp(q, self.q_points, self.delta_points_rad)

    def effector_slope(self, q) -> np.ndarray:
        slopes = self._slopes()
        k = np.searchsorted(self.q_points, q, side="right") - 1
        inside = (k >= 0) & (k < slopes.size)
        return np.where(inside, slopes[np.clip(k, 0, slopes.size - 1)], 0.0)

    def _slopes(self) -> np.ndarray:
        """d delta / dQ of each segment of the table, rad per unit Q (as np.interp forms them)."""
        return np.diff(self.delta_points_rad) / np.diff(self.q_points)

    def kernel_model(self, aircraft: Aircraft, ramp_rad: float) -> ScheduledModel:
        """This law for the compiled kernel (sim.kernel): the table (Q, rad) and its segment slopes."""
        return ScheduledModel(np.ascontiguousarray(self.q_points, dtype=float),
                              np.ascontiguousarray(self.delta_points_rad, dtype=float),
                              np.ascontiguousarray(self._slopes(), dtype=float))

    def describe(self, ramp_rad: float | None) -> str:
        lo, hi = self.q_range
        return (f"scheduled effector delta(Q) from '{Path(self.source).name}' (Q {lo:g} to {hi:g}, "
                f"{self.delta_points_rad[0] / DEG:g} to {self.delta_points_rad[-1] / DEG:g} deg), {self._exit_text()}")

    def summary(self, ramp_rad: float) -> dict:
        return {"elevator_deg": None, "elevator_schedule": self.source,
                "elevator_trim_deg": deg_out(float(self.delta_points_rad[-1])),
                "alpha_exit_deg": deg_out(self.alpha_exit_rad), "q_exit_deg_s": deg_out(self.q_exit_rad_s)}

    @classmethod
    def stack(cls, laws, ramps_rad) -> "_ScheduleStack":
        return _ScheduleStack.of(laws)

    def take(self, idx) -> "Scheduled":
        return self


@dataclass(frozen=True, eq=False)
class _ScheduleStack:
    """Scheduled laws of a batch: the distinct laws (their tables differ in length) and each member's index
    into them (a search flies one law at many exit speeds: one interpolation per distinct law)."""

    laws: tuple
    which: np.ndarray

    @classmethod
    def of(cls, laws) -> "_ScheduleStack":
        distinct = list({id(law): law for law in laws}.values())
        where = {id(law): j for j, law in enumerate(distinct)}
        return cls(tuple(distinct), np.array([where[id(law)] for law in laws], dtype=int))

    @property
    def alpha_exit_rad(self):
        return np.array([law.alpha_exit_rad for law in self.laws])[self.which]

    @property
    def q_exit_rad_s(self):
        return np.array([law.q_exit_rad_s for law in self.laws])[self.which]

    def take(self, idx) -> "_ScheduleStack":
        return _ScheduleStack(self.laws, self.which[np.atleast_1d(idx)])

    def effector_rad(self, q) -> np.ndarray:
        q = np.asarray(q, dtype=float)
        if len(self.laws) == 1:
            return self.laws[0].effector_rad(q)
        out = np.empty(q.shape)
        for j, law in enumerate(self.laws):
            sel = self.which == j
            out[sel] = law.effector_rad(q[sel])
        return out
