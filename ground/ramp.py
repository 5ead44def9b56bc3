"""The surface the aircraft runs on: a flat deck, then the ramp, then nothing (the ramp's edge).

Coordinates: X horizontal (ft) from the main wheels' contact point at brake release, heights (ft) above
the deck. The ramp starts ``deck_run_ft`` ahead (so the deck run is what the main wheels roll before
the ramp), tangent to the deck, and ends at its exit angle; past its end there is no surface.

A profile maps u = X - deck_run_ft (horizontal distance from the ramp's start, ft) to the height above
the deck: a circular arc (radius, or arc length, and exit angle; exact) or a table of (distance, height)
points through a C2 cubic spline whose slope is zero at the start (tangent to the deck) and not-a-knot
at the exit. Slope dh/du, second derivative and curvature kappa = h'' / (1 + h'^2)^(3/2) at every point.
"""

import csv
import math
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline

from aircraft import InputError, checks
from aircraft.constants import DEG
from aircraft.defaults import DECK_RUN_MAX_FT, RAMP_MAX_DEG, RAMP_RADIUS_FT

TABLE_COLUMNS = ["distance_ft", "height_ft"]
CHECK_POINTS = 2001  # where a tabulated profile's slope and curvature are checked
CLIMB_TOL_RAD = 1e-9
"""How far below zero a tabulated profile's slope may go (the rounding of a slope that starts at zero, on the
deck); any more and the ramp dips."""
EDGE_TOL_FT = 1e-6
"""The surface reaches this far past the edge, ft: the ground run lands its step on a wheel's crossing of the
edge (to about 1e-9 ft) and then takes that wheel off; the tolerance keeps the step's last stage on the ramp."""


@dataclass(frozen=True, eq=False)
class RampProfile:
    """A ramp from its start (u = 0, tangent to the deck) to its exit (u = ``length_ft``).

    ``kind`` is "arc" (exact, ``radius_ft``) or "table" (the C2 spline ``spline``); ``exit_rad`` the exit
    angle; ``source`` where the profile comes from."""

    kind: str
    length_ft: float  # horizontal extent of the ramp, ft
    exit_rad: float
    source: str
    radius_ft: float | None = None
    spline: CubicSpline | None = None

    def derivatives(self, u):
        """Height (ft), slope dh/du and d2h/du2 (1/ft) at u (ft from the ramp start, within the ramp)."""
        u = np.asarray(u, dtype=float)
        if self.kind == "arc":
            r = self.radius_ft
            root = np.sqrt(np.maximum(r * r - u * u, 0.0))
            return r - root, u / root, (r * r) / (root * root * root)
        return self.spline(u), self.spline(u, 1), self.spline(u, 2)

    def curvature(self, u):
        """Curvature of the ramp at u, 1/ft (positive: concave up)."""
        _, h1, h2 = self.derivatives(u)
        return h2 / (1.0 + h1 * h1) ** 1.5

    @property
    def exit_height_ft(self) -> float:
        return float(self.derivatives(self.length_ft)[0])

    def summary(self) -> dict:
        return {"ramp_profile": self.kind, "ramp_deg": round(self.exit_rad / DEG, 10),
                "radius_ft": self.radius_ft, "ramp_length_ft": self.length_ft,
                "ramp_height_ft": self.exit_height_ft, "ramp_source": self.source}


def arc(exit_rad: float, radius_ft: float | None = None, arc_length_ft: float | None = None) -> RampProfile:
    """A circular arc from the deck to ``exit_rad``, of ``radius_ft`` or of ``arc_length_ft`` (one of them).

    Parameters
    ----------
    exit_rad : float
        Exit angle, rad, in (0, 60) deg.
    radius_ft, arc_length_ft : float
        The radius (ft), or the length along the arc (ft) from which radius = length / exit angle.
    """
    checks.angle("ramp_rad", exit_rad, 0.0, RAMP_MAX_DEG, low_open=True, high_open=True)
    if (radius_ft is None) == (arc_length_ft is None):
        raise InputError("a circular-arc ramp needs its `radius_ft` or its `arc_length_ft` (one of them)")
    if radius_ft is None:
        checks.number("arc_length_ft", arc_length_ft, 0.0, RAMP_RADIUS_FT[1] * exit_rad, low_open=True, unit="ft")
        radius_ft = arc_length_ft / exit_rad
    checks.number("radius_ft", radius_ft, *RAMP_RADIUS_FT, unit="ft")
    return RampProfile("arc", radius_ft * math.sin(exit_rad), float(exit_rad),
                       f"circular arc, radius {radius_ft:g} ft", radius_ft=float(radius_ft))


def table(distance_ft, height_ft, source: str, name: str = "ramp profile") -> RampProfile:
    """A tabulated profile through a C2 spline, checked.

    Parameters
    ----------
    distance_ft, height_ft : array of float
        Horizontal distance from the ramp start (ft, strictly increasing, from 0) and height above the deck
        (ft, from 0, strictly increasing: a ramp climbs, and the spline through it must not dip between the
        points); at least 4 points.
    source : str
        Where the profile comes from.
    """
    u, h = np.asarray(distance_ft, dtype=float), np.asarray(height_ft, dtype=float)
    if u.ndim != 1 or u.shape != h.shape or u.size < 4:
        raise InputError(f"{name}: needs at least 4 (distance_ft, height_ft) points")
    if not (np.all(np.isfinite(u)) and np.all(np.isfinite(h))):
        raise InputError(f"{name}: every distance and height must be a finite number")
    if u[0] != 0.0 or h[0] != 0.0:
        raise InputError(f"{name}: must start at the deck, distance 0 ft and height 0 ft "
                         f"(got {u[0]:g} ft, {h[0]:g} ft)")
    if np.any(np.diff(u) <= 0.0):
        k = int(np.argmax(np.diff(u) <= 0.0))
        raise InputError(f"{name}: distance_ft must increase strictly (row {k + 2}: {u[k + 1]:g} after {u[k]:g})")
    spline = CubicSpline(u, h, bc_type=((1, 0.0), "not-a-knot"))
    exit_rad = math.atan(float(spline(u[-1], 1)))
    if not 0.0 < exit_rad < RAMP_MAX_DEG * DEG:
        raise InputError(f"{name}: its exit angle is {exit_rad / DEG:.4g} deg: it must be in (0, {RAMP_MAX_DEG:g}) deg")
    if np.any(np.diff(h) <= 0.0):
        k = int(np.argmax(np.diff(h) <= 0.0))
        raise InputError(f"{name}: height_ft must increase strictly with distance, a ramp climbing from the deck to "
                         f"its exit (row {k + 2}: {h[k + 1]:g} ft after {h[k]:g} ft)")
    grid = np.linspace(0.0, u[-1], CHECK_POINTS)
    slope = np.arctan(spline(grid, 1))
    if np.min(slope) < -CLIMB_TOL_RAD:
        j = int(np.argmin(slope))
        raise InputError(f"{name}: its spline falls between the points (slope {slope[j] / DEG:.3g} deg at "
                         f"{grid[j]:.4g} ft): a ramp climbs all the way to its exit; add points where it dips")
    kappa = spline(grid, 2) / (1.0 + spline(grid, 1) ** 2) ** 1.5
    if not np.all(np.isfinite(kappa)):
        raise InputError(f"{name}: its curvature is not finite")
    if np.max(np.abs(slope)) >= RAMP_MAX_DEG * DEG:
        raise InputError(f"{name}: its slope reaches {np.max(np.abs(slope)) / DEG:.4g} deg: it must stay below "
                         f"{RAMP_MAX_DEG:g} deg")
    r_min = 1.0 / max(float(np.max(np.abs(kappa))), 1e-300)
    if r_min < RAMP_RADIUS_FT[0]:
        raise InputError(f"{name}: its smallest radius of curvature is {r_min:.4g} ft: at least "
                         f"{RAMP_RADIUS_FT[0]:g} ft is allowed (a profile with a kink or a noisy point)")
    return RampProfile("table", float(u[-1]), exit_rad, source, spline=spline)


def read_table(path: str | Path) -> RampProfile:
    """A profile from a CSV file: ``#`` comment lines (the source), then the header distance_ft,height_ft."""
    path = Path(path)
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"ramp profile '{path}': cannot be read: {getattr(exc, 'strerror', None) or exc}") from None
    comments = " ".join(line.lstrip("# ").strip() for line in lines if line.lstrip().startswith("#"))
    rows = [r for r in csv.reader(line for line in lines if line.strip() and not line.lstrip().startswith("#"))]
    if not rows or [c.strip() for c in rows[0]] != TABLE_COLUMNS:
        raise InputError(f"ramp profile '{path}': must start with the header {','.join(TABLE_COLUMNS)}")
    try:
        data = np.array([[float(c) for c in r] for r in rows[1:]], dtype=float)
    except ValueError:
        raise InputError(f"ramp profile '{path}': has a cell that is not a number") from None
    if data.ndim != 2 or data.shape[1:] != (2,):
        raise InputError(f"ramp profile '{path}': every row must hold 2 numbers")
    return table(data[:, 0], data[:, 1], comments or f"table {path.name}", name=f"ramp profile '{path}'")


def shipped_profiles() -> dict[str, Path]:
    """The example profiles shipped with the package, by file stem."""
    data = resources.files("ground") / "data"
    return {Path(p.name).stem: Path(str(p)) for p in data.iterdir() if p.name.endswith(".csv")}


@dataclass(frozen=True, eq=False)
class Surface:
    """Deck then ramp: the height, slope and second derivative under any X, and where there is surface.

    ``deck_run_ft`` may be an array (one deck run per run of a batch)."""

    profile: RampProfile
    deck_run_ft: np.ndarray

    def __post_init__(self):
        deck = np.asarray(self.deck_run_ft, dtype=float)
        checks.numbers("deck_run_ft", deck, 0.0, DECK_RUN_MAX_FT, unit="ft")
        object.__setattr__(self, "deck_run_ft", deck)

    @property
    def edge_x_ft(self):
        """X of the ramp's edge (its exit), ft."""
        return self.deck_run_ft + self.profile.length_ft

    def at(self, x_ft):
        """(height, dh/dX, d2h/dX2, present) under X (ft); ``present`` is False past the edge (EDGE_TOL_FT)."""
        u = np.asarray(x_ft) - self.deck_run_ft
        on_ramp = u > 0.0
        uu = np.clip(u, 0.0, self.profile.length_ft)
        h, h1, h2 = self.profile.derivatives(uu)
        return (np.where(on_ramp, h, 0.0), np.where(on_ramp, h1, 0.0), np.where(on_ramp, h2, 0.0),
                u <= self.profile.length_ft + EDGE_TOL_FT)


def profile_of(name_or_path: str, ramp_rad: float | None = None, radius_ft: float | None = None,
               arc_length_ft: float | None = None) -> RampProfile:
    """The ramp profile the command line names: ``arc`` (with the exit angle and radius or arc length) or the
    path of a table file (whose own exit angle ``ramp_rad``, if given, must match within 0.1 deg)."""
    if name_or_path == "arc":
        if ramp_rad is None:
            raise InputError("a circular-arc ramp needs its exit angle `ramp_rad`")
        return arc(ramp_rad, radius_ft, arc_length_ft)
    if radius_ft is not None or arc_length_ft is not None:
        raise InputError("`radius_ft` and `arc_length_ft` belong to the circular arc: a table gives its own profile")
    profile = read_table(name_or_path)
    if ramp_rad is not None and abs(profile.exit_rad - ramp_rad) > 0.1 * DEG:
        raise InputError(f"`ramp_rad` {ramp_rad / DEG:g} deg does not match the profile's exit angle "
                         f"{profile.exit_rad / DEG:.4g} deg (within 0.1 deg; leave it out to use the profile's)")
    return profile
