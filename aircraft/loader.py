"""Read and validate aircraft files (TOML), shipped or the user's own.

Every number in a file is written ``{ value = ..., source = "..." }``: the loader refuses a number
without a source. Any problem is raised as :class:`AircraftFileError` naming the file and the field.
"""

import csv
import math
import tomllib
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from .aero import INTERPOLATIONS, AnalyticAero, LinearPitch, TabulatedAero, TabulatedPitch
from .constants import DEG, G0_FT_S2
from .defaults import TW_MAX, WEIGHT_MAX_LB
from .errors import InputError
from .gear import GearUnit, LandingGear
from .model import Aircraft, PitchData, PitchEffector, ThrustTable

SCHEMA_VERSION = 1


class AircraftFileError(InputError):
    """A broken aircraft file: the message names the file, the field and what is allowed."""


class UnknownAircraftError(InputError):
    """A name that is neither a shipped aircraft nor a readable file."""


@dataclass(frozen=True)
class _Num:
    """How one numeric field is checked: bounds, open or closed, and whether it may be absent."""

    low: float = -math.inf
    high: float = math.inf
    low_open: bool = False
    high_open: bool = False
    required: bool = True

    def allowed(self) -> str:
        lo = "" if self.low == -math.inf else f"{'>' if self.low_open else '>='} {self.low:g}"
        hi = "" if self.high == math.inf else f"{'<' if self.high_open else '<='} {self.high:g}"
        return " and ".join(p for p in (lo, hi) if p) or "any number"

    def ok(self, x: float) -> bool:
        above = x > self.low if self.low_open else x >= self.low
        below = x < self.high if self.high_open else x <= self.high
        return above and below


POSITIVE = _Num(0.0, low_open=True)
NONNEG = _Num(0.0)
ANGLE = _Num(-90.0, 90.0)

# Physical ranges, wide enough for any fixed-wing aircraft this tool flies, narrow enough that a typo (a
# weight of 1e300 lb, an inertia of 1e-300) is caught here rather than ending as inf in a table.
_SECTIONS: dict[str, dict[str, _Num]] = {
    "mass": {"weight_lb": _Num(0.0, WEIGHT_MAX_LB, low_open=True),
             "iyy_slug_ft2": _Num(0.0, 1e9, low_open=True, required=False)},
    "geometry": {"wing_area_ft2": _Num(0.0, 1e5, low_open=True), "mean_chord_ft": _Num(0.0, 1e3, low_open=True)},
    "propulsion": {"thrust_lb": _Num(0.0, 1e7, low_open=True), "thrust_angle_deg": _Num(-45.0, 45.0),
                   "nominal_tw": _Num(0.0, TW_MAX, low_open=True, required=False)},
    "limits": {"alpha_stall_deg": _Num(0.0, 90.0, low_open=True)},
}
_ANALYTIC = {
    "cl_alpha_per_deg": _Num(0.0, 1.0, low_open=True), "alpha_zero_lift_deg": ANGLE, "cd0": _Num(0.0, 1.0),
    "k_induced": _Num(0.0, 10.0), "alpha_min_deg": ANGLE, "alpha_max_deg": ANGLE,
}
_LINEAR_PITCH = {"cm0": _Num(-1.0, 1.0), "cm_alpha_per_deg": _Num(-1.0, 1.0),
                 "cm_delta_per_deg": _Num(-1.0, 0.0, high_open=True), "cmq_per_rad": _Num(-1000.0, 0.0)}
_EFFECTOR = {"delta_min_deg": _Num(-90.0, 0.0), "delta_max_deg": _Num(0.0, 90.0),
             "delta_rate_deg_s": _Num(0.0, 1000.0, low_open=True)}
GYRATION_CHORDS = (0.05, 10.0)
"""The pitch radius of gyration sqrt(Iyy g / W) allowed, in mean chords (fighters: about 0.5)."""
TABLE_LIMITS = {"cl": (-10.0, 10.0), "cd": (0.0, 10.0), "cm": (-10.0, 10.0), "thrust_ratio": (0.0, 10.0),
                "airspeed_kt": (0.0, 3000.0)}
"""Ranges of the tabulated columns (C_D and the thrust ratio must be positive: see the readers; a true airspeed
is not negative, and 3,000 kt is beyond any fighter's)."""
TEXT_LIMITS = {"name": 80, "description": 500}
_TOP_KEYS = {"schema", "name", "description", "mass", "geometry", "propulsion", "limits", "aero", "pitch", "gear"}
_GEAR_UNIT = {
    "x_ft": _Num(-200.0, 200.0), "z_ft": _Num(0.0, 50.0, low_open=True), "count": _Num(1.0, 20.0),
    "preload_lb": _Num(0.0, 1e7), "stiffness_lb_ft": _Num(0.0, 1e9, low_open=True),
    "damping_lb_s_ft": _Num(0.0, 1e8), "stroke_ft": _Num(0.0, 20.0, low_open=True),
    "rolling_friction": _Num(0.0, 1.0), "tyre_lb_ft": _Num(0.0, 1e9, low_open=True, required=False),
}
"""Fields of [gear.nose] and [gear.main] (aircraft.gear: body axes, x forward of the CG, z below it)."""


class _Reader:
    """Field access with messages that name the file and the field."""

    def __init__(self, path: Path, doc: dict):
        self.path, self.doc = path, doc
        self.sources: dict[str, str] = {}
        self.data_files: dict[str, Path] = {}

    def fail(self, field: str, problem: str):
        raise AircraftFileError(f"aircraft file '{self.path}': {field}: {problem}")

    def table(self, name: str, required: bool = True) -> dict | None:
        sec = self.doc.get(name)
        if sec is None:
            if required:
                self.fail(name, "section missing")
            return None
        if not isinstance(sec, dict):
            self.fail(name, "must be a table ([section])")
        return sec

    def unknown(self, section: str, sec: dict, allowed: set[str]):
        for key in sec:
            if key not in allowed:
                self.fail(f"{section}.{key}", f"unknown field; allowed: {', '.join(sorted(allowed))}")

    def number(self, section: str, sec: dict, key: str, rule: _Num) -> float | None:
        name = f"{section}.{key}"
        if key not in sec:
            if rule.required:
                self.fail(name, "missing (write it as { value = ..., source = \"...\" })")
            return None
        entry = sec[key]
        if not isinstance(entry, dict) or set(entry) != {"value", "source"}:
            self.fail(name, "must be { value = <number>, source = \"<where the number comes from>\" }")
        value, source = entry["value"], entry["source"]
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            self.fail(name, f"value must be a finite number, got {value!r}")
        if not isinstance(source, str) or not source.strip():
            self.fail(name, "source must be a non-empty string saying where the number comes from")
        if not rule.ok(float(value)):
            self.fail(name, f"value {value!r} out of range: allowed {rule.allowed()}")
        self.sources[name] = source
        return float(value)

    def numbers(self, section: str, sec: dict, rules: dict[str, _Num]) -> dict[str, float | None]:
        return {key: self.number(section, sec, key, rule) for key, rule in rules.items()}

    def choice(self, section: str, sec: dict, key: str, options, default=None) -> str:
        value = sec.get(key, default)
        if value not in options:
            self.fail(f"{section}.{key}", f"got {value!r}; allowed: {', '.join(map(str, options))}")
        return value

    def data_file(self, section: str, sec: dict, key: str) -> Path:
        name = f"{section}.{key}"
        entry = sec.get(key)
        if not isinstance(entry, dict) or set(entry) != {"file", "source"}:
            self.fail(name, "must be { file = \"<csv next to this file, or shipped:NAME>\", source = \"...\" }")
        if not isinstance(entry["source"], str) or not entry["source"].strip():
            self.fail(name, "source must be a non-empty string")
        file = str(entry["file"])
        # "shipped:NAME" is one of the project's own data files, so that a copy of a shipped aircraft file
        # (edited elsewhere) still finds its tables; any other name is read beside the aircraft file.
        if file.startswith(SHIPPED_PREFIX):
            target = Path(str(resources.files("aircraft") / "data" / file[len(SHIPPED_PREFIX):]))
        else:
            target = (self.path.parent / file).resolve()
        if not target.is_file():
            self.fail(name, f"data file '{target}' not found")
        self.sources[name] = entry["source"]
        self.data_files[name] = target
        return target

    def csv_columns(self, field: str, path: Path, columns: list[str]) -> dict[str, np.ndarray]:
        try:
            with path.open(newline="") as fh:
                rows = [r for r in csv.reader(line for line in fh if not line.lstrip().startswith("#")) if r]
        except OSError as exc:
            self.fail(field, f"cannot read '{path}': {exc.strerror}")
        except (UnicodeDecodeError, csv.Error):
            self.fail(field, f"'{path.name}' is not a CSV text file (UTF-8)")
        if not rows or [c.strip() for c in rows[0]] != columns:
            self.fail(field, f"'{path.name}' must start with the header {','.join(columns)}")
        try:
            data = np.array([[float(c) for c in r] for r in rows[1:]], dtype=float)
        except ValueError:
            self.fail(field, f"'{path.name}' has a cell that is not a number")
        if data.ndim != 2 or data.shape[0] < 2 or data.shape[1] != len(columns):
            self.fail(field, f"'{path.name}' needs at least 2 rows of {len(columns)} numbers")
        if not np.all(np.isfinite(data)):
            self.fail(field, f"'{path.name}' has a value that is not finite")
        out = {c: data[:, i] for i, c in enumerate(columns)}
        for c, (lo, hi) in TABLE_LIMITS.items():
            if c in out and not np.all((out[c] >= lo) & (out[c] <= hi)):
                k = int(np.argmax(~((out[c] >= lo) & (out[c] <= hi))))
                self.fail(field, f"'{path.name}': data row {k + 1}: {c} {out[c][k]:g} is out of range: allowed "
                          f"{lo:g} to {hi:g}")
        return out

    def text(self, key: str, required: bool) -> str:
        """A one-line name or description: printable characters only (no line breaks), and not too long."""
        value = self.doc.get(key, None if required else "")
        if not isinstance(value, str) or (required and not value.strip()):
            self.fail(key, "must be a non-empty string" if required else "must be a string")
        if any(not ch.isprintable() for ch in value.strip()):
            self.fail(key, "must be one line of printable characters (no line breaks or control characters)")
        if len(value.strip()) > TEXT_LIMITS[key]:
            self.fail(key, f"is {len(value.strip())} characters long: at most {TEXT_LIMITS[key]} allowed")
        return value.strip()


def _read_aero(r: _Reader):
    sec = r.table("aero")
    model = r.choice("aero", sec, "model", ("analytic", "table"))
    if model == "analytic":
        r.unknown("aero", sec, {"model", *_ANALYTIC})
        v = r.numbers("aero", sec, _ANALYTIC)
        if v["alpha_min_deg"] >= v["alpha_max_deg"]:
            r.fail("aero.alpha_min_deg", "must be below aero.alpha_max_deg")
        return AnalyticAero(v["cl_alpha_per_deg"], v["alpha_zero_lift_deg"], v["cd0"], v["k_induced"],
                            v["alpha_min_deg"] * DEG, v["alpha_max_deg"] * DEG)
    r.unknown("aero", sec, {"model", "table", "interpolation"})
    interp = r.choice("aero", sec, "interpolation", INTERPOLATIONS, default="linear")
    path = r.data_file("aero", sec, "table")
    cols = r.csv_columns("aero.table", path, ["alpha_deg", "cl", "cd"])
    if np.any(np.diff(cols["alpha_deg"]) <= 0):
        r.fail("aero.table", f"'{path.name}': alpha_deg must increase strictly")
    if interp == "cubic" and cols["alpha_deg"].size < 4:
        r.fail("aero.interpolation", "cubic needs at least 4 table rows")
    return TabulatedAero(cols["alpha_deg"] * DEG, cols["cl"], cols["cd"], interp)


def _read_pitch(r: _Reader) -> PitchData | None:
    sec = r.table("pitch", required=False)
    if sec is None:
        return None
    model = r.choice("pitch", sec, "model", ("linear", "table"))
    if model == "linear":
        r.unknown("pitch", sec, {"model", *_LINEAR_PITCH, *_EFFECTOR})
        v = r.numbers("pitch", sec, _LINEAR_PITCH)
        moment = LinearPitch(v["cm0"], v["cm_alpha_per_deg"] / DEG, v["cmq_per_rad"], v["cm_delta_per_deg"] / DEG)
    else:
        r.unknown("pitch", sec, {"model", "table", "cmq_per_rad", *_EFFECTOR})
        cmq = r.number("pitch", sec, "cmq_per_rad", _LINEAR_PITCH["cmq_per_rad"])
        path = r.data_file("pitch", sec, "table")
        cols = r.csv_columns("pitch.table", path, ["alpha_deg", "delta_deg", "cm"])
        alphas, deltas = np.unique(cols["alpha_deg"]), np.unique(cols["delta_deg"])
        if alphas.size < 2 or deltas.size < 2 or alphas.size * deltas.size != cols["cm"].size:
            r.fail("pitch.table", f"'{path.name}' must hold every (alpha_deg, delta_deg) pair of a full grid once")
        grid = np.full((alphas.size, deltas.size), np.nan)
        grid[np.searchsorted(alphas, cols["alpha_deg"]), np.searchsorted(deltas, cols["delta_deg"])] = cols["cm"]
        if np.isnan(grid).any():
            r.fail("pitch.table", f"'{path.name}' must hold every (alpha_deg, delta_deg) pair of a full grid once")
        moment = TabulatedPitch(alphas * DEG, deltas * DEG, grid, cmq)
    e = r.numbers("pitch", sec, _EFFECTOR)
    effector = PitchEffector(e["delta_min_deg"] * DEG, e["delta_max_deg"] * DEG, e["delta_rate_deg_s"] * DEG)
    return PitchData(moment, effector)


def _read_gear(r: _Reader, weight_lb: float) -> LandingGear | None:
    """[gear.nose] and [gear.main]; checked: nose ahead of the CG, main behind it, whole struts, and the static
    load (the weight split by the CG's position) within each oleo's stroke."""
    sec = r.table("gear", required=False)
    if sec is None:
        return None
    r.unknown("gear", sec, {"nose", "main"})
    units = {}
    for name in ("nose", "main"):
        if name not in sec:
            r.fail(f"gear.{name}", "section missing")
        unit = sec[name]
        if not isinstance(unit, dict):
            r.fail(f"gear.{name}", "must be a table ([gear.{name}])")
        r.unknown(f"gear.{name}", unit, set(_GEAR_UNIT))
        v = r.numbers(f"gear.{name}", unit, _GEAR_UNIT)
        if not float(v["count"]).is_integer():
            r.fail(f"gear.{name}.count", f"{v['count']:g} is not a whole number of struts")
        units[name] = GearUnit(name, v["x_ft"], v["z_ft"], int(v["count"]), v["preload_lb"], v["stiffness_lb_ft"],
                               v["damping_lb_s_ft"], v["stroke_ft"], v["rolling_friction"], v["tyre_lb_ft"])
    if units["nose"].x_ft <= 0.0:
        r.fail("gear.nose.x_ft", f"{units['nose'].x_ft:g} ft: the nose gear must be forward of the CG (> 0)")
    if units["main"].x_ft >= 0.0:
        r.fail("gear.main.x_ft", f"{units['main'].x_ft:g} ft: the main gear must be behind the CG (< 0)")
    gear = LandingGear(units["nose"], units["main"])
    for unit, load in zip(gear.units, gear.static_split_lb(weight_lb), strict=True):
        per_strut = load / unit.count
        stroke = float(unit.stroke_of(per_strut))
        if per_strut > unit.preload_lb + unit.stiffness_lb_ft * unit.stroke_ft:
            r.fail(f"gear.{unit.name}.stroke_ft", f"the static load {per_strut:,.0f} lb per strut (weight "
                   f"{weight_lb:,.0f} lb split by the CG position) bottoms the oleo ({stroke:.3g} ft of "
                   f"{unit.stroke_ft:g} ft): stiffness, preload or stroke too small")
    return gear


def _read_thrust_table(r: _Reader, sec: dict) -> ThrustTable | None:
    if "thrust_table" not in sec:
        return None
    path = r.data_file("propulsion", sec, "thrust_table")
    cols = r.csv_columns("propulsion.thrust_table", path, ["airspeed_kt", "thrust_ratio"])
    if np.any(np.diff(cols["airspeed_kt"]) <= 0) or np.any(cols["thrust_ratio"] <= 0):
        r.fail("propulsion.thrust_table", "airspeed_kt must increase strictly and thrust_ratio be > 0")
    return ThrustTable(cols["airspeed_kt"], cols["thrust_ratio"])


def load_aircraft_file(path: str | Path) -> Aircraft:
    """Load and validate one aircraft file. Raises AircraftFileError naming the bad field."""
    path = Path(path)
    try:
        doc = tomllib.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise AircraftFileError(f"aircraft file '{path}': cannot be read: {exc.strerror}") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise AircraftFileError(f"aircraft file '{path}': not valid TOML: {exc}") from None
    r = _Reader(path, doc)
    r.unknown("(top level)", doc, _TOP_KEYS)
    if doc.get("schema") != SCHEMA_VERSION:
        r.fail("schema", f"must be {SCHEMA_VERSION}, got {doc.get('schema')!r}")
    name = r.text("name", required=True)
    description = r.text("description", required=False)
    values = {}
    for section, rules in _SECTIONS.items():
        sec = r.table(section)
        allowed = set(rules) | ({"thrust_table"} if section == "propulsion" else set())
        r.unknown(section, sec, allowed)
        values.update(r.numbers(section, sec, rules))
    thrust_table = _read_thrust_table(r, doc["propulsion"])
    tw_ratio = values["thrust_lb"] / values["weight_lb"]
    nominal_tw = values["nominal_tw"] if values["nominal_tw"] is not None else tw_ratio
    if abs(nominal_tw / tw_ratio - 1.0) > 0.02:
        r.fail("propulsion.nominal_tw", f"{nominal_tw:g} is not within 2 % of thrust_lb / weight_lb = {tw_ratio:.4f}")
    aero = _read_aero(r)
    pitch = _read_pitch(r)
    gear = _read_gear(r, values["weight_lb"])
    if pitch is not None and values["iyy_slug_ft2"] is None:
        r.fail("mass.iyy_slug_ft2", "required when a [pitch] section is given")
    if values["iyy_slug_ft2"] is not None:
        k_chords = math.sqrt(values["iyy_slug_ft2"] * G0_FT_S2 / values["weight_lb"]) / values["mean_chord_ft"]
        lo, hi = GYRATION_CHORDS
        if not lo <= k_chords <= hi:
            r.fail("mass.iyy_slug_ft2", f"gives a pitch radius of gyration of {k_chords:.3g} mean chords: allowed "
                   f"{lo:g} to {hi:g} (sqrt(iyy g / weight) / mean_chord_ft; fighters have about 0.5)")
    return Aircraft(
        name=name, description=description, weight_lb=values["weight_lb"],
        thrust_lb=values["thrust_lb"], nominal_tw=nominal_tw, thrust_angle_rad=values["thrust_angle_deg"] * DEG,
        wing_area_ft2=values["wing_area_ft2"], mean_chord_ft=values["mean_chord_ft"],
        alpha_stall_rad=values["alpha_stall_deg"] * DEG, aero=aero, iyy_slug_ft2=values["iyy_slug_ft2"],
        pitch=pitch, thrust_table=thrust_table, gear=gear, sources=dict(r.sources), path=path,
        data_files=dict(r.data_files),
    )


SHIPPED_PREFIX = "shipped:"


def _key(name: str) -> str:
    return "".join(ch for ch in name.lower() if ch.isalnum())


def shipped_aircraft_files() -> dict[str, Path]:
    """Shipped aircraft files by their file stem (f4, a10, f15, f16)."""
    data = resources.files("aircraft") / "data"
    return {Path(p.name).stem: Path(str(p)) for p in data.iterdir() if p.name.endswith(".toml")}


def shipped_aircraft_names() -> list[str]:
    """Display names of the shipped aircraft, in the report's order."""
    order = ["f4", "a10", "f15", "f16"]
    files = shipped_aircraft_files()
    stems = [s for s in order if s in files] + sorted(s for s in files if s not in order)
    return [load_aircraft_file(files[s]).name for s in stems]


def load_aircraft(name_or_path: str | Path) -> Aircraft:
    """A shipped aircraft by name or an aircraft file by path.

    Parameters
    ----------
    name_or_path : str or Path
        ``F-15``, ``f15`` (case and dashes ignored), or the path of a ``.toml`` aircraft file.

    Returns
    -------
    Aircraft
        Angles in radians, weights in lb, areas in ft^2; every number's source in ``sources``.

    Raises
    ------
    UnknownAircraftError, AircraftFileError
        Both InputError: the message names the file, the field and what is allowed.
    """
    text = str(name_or_path)
    files = shipped_aircraft_files()
    names = ", ".join(shipped_aircraft_names())
    if not text.strip():  # Path('') is '.', the current folder: say what was given
        raise UnknownAircraftError(f"`aircraft` '{text}' is not allowed: choose one of {names}, or give the path "
                                   "of a .toml file")
    if _key(text) in files and not Path(text).suffix:
        return load_aircraft_file(files[_key(text)])
    path = Path(text)
    if path.suffix == ".toml" or path.exists():
        if path.is_dir():
            raise UnknownAircraftError(f"aircraft file '{path}' is a folder: give the path of a .toml file in it")
        if path.exists() and not path.is_file():
            raise UnknownAircraftError(f"aircraft file '{path}' is not a regular file: give the path of a .toml file")
        if not path.is_file():
            raise UnknownAircraftError(f"aircraft file '{path}' not found")
        return load_aircraft_file(path)
    raise UnknownAircraftError(f"unknown aircraft '{text}': choose one of {names}, or give the path of a .toml file")
