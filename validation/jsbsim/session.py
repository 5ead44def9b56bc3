"""JSBSim sessions and their files: where generated models go, and a quiet FGFDMExec that fails in one line.

Files are written under a cache folder (``cache_root()``: $SKIJUMP_CACHE_DIR, else $XDG_CACHE_HOME/skijump,
else ~/.cache/skijump, else the system temporary folder), in a folder named by the hash of their text, and
moved into place complete (aircraft.files); the package tree is never written.

``Session`` wraps one FGFDMExec: JSBSim's messages are collected (printed only if verbose), and a model that
fails to load or a run that stops being finite raises :class:`JsbsimError` with one line naming the model
and the step.
"""

import contextlib
import hashlib
import math
import os
import re
import shutil
import tempfile
import threading
from dataclasses import dataclass
from pathlib import Path

from aircraft import Aircraft, InputError, RuntimeFailure, write_text_atomic

from .model import Planet, model_name, model_xml, planet_xml


class JsbsimError(RuntimeFailure):
    """A JSBSim model that cannot be loaded, or a run that failed: one line naming the model and the step."""


def cache_root() -> Path:
    """Where generated JSBSim files go (see the module docstring); created if missing."""
    env = os.environ.get("SKIJUMP_CACHE_DIR")
    candidates = [Path(env)] if env else []
    xdg = os.environ.get("XDG_CACHE_HOME")
    candidates += [Path(xdg) / "skijump"] if xdg else []
    candidates += [Path.home() / ".cache" / "skijump", Path(tempfile.gettempdir()) / "skijump-cache"]
    for c in candidates:
        try:
            (c / "jsbsim").mkdir(parents=True, exist_ok=True)
            if os.access(c / "jsbsim", os.W_OK):
                return c / "jsbsim"
        except OSError:
            continue
    raise JsbsimError("no writable cache folder for the generated JSBSim files (set SKIJUMP_CACHE_DIR)")


@dataclass(frozen=True)
class ModelFiles:
    """Where JSBSim finds one model: ``aircraft_dir/name/name.xml`` (``aircraft_dir`` None: a model shipped
    with JSBSim) and the planet file."""

    name: str
    aircraft_dir: Path | None
    planet_path: Path

    @property
    def model_path(self) -> Path | None:
        return None if self.aircraft_dir is None else self.aircraft_dir / self.name / f"{self.name}.xml"

    def describe(self) -> str:
        return f"'{self.name}'" + (f" ({self.model_path})" if self.model_path else " (shipped with JSBSim)")


def write_once(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` unless it holds it already; complete or not at all (rename), so concurrent
    writers of the same content never see a partial file."""
    if path.is_file() and path.read_text(encoding="utf-8") == text:
        return
    write_text_atomic(path, text)


def content_digest(*texts: str) -> str:
    h = hashlib.sha256()
    for t in texts:
        h.update(t.encode("utf-8"))
        h.update(b"\0")
    return h.hexdigest()[:16]


def write_planet(planet: Planet, root: Path | None = None) -> Path:
    """The planet file, under ``root`` (default: the cache) in a folder named by its content."""
    text = planet_xml(planet)
    path = (root or cache_root()) / f"planet-{content_digest(text)}" / "planet.xml"
    write_once(path, text)
    return path


def write_model(name: str, xml_text: str, planet: Planet, root: Path | None = None) -> ModelFiles:
    """Write a model definition and the planet under ``root`` (default: the cache), in a folder named by the
    hash of both texts, and say where JSBSim finds them."""
    root = root or cache_root()
    base = root / f"{name}-{content_digest(xml_text)}"
    write_once(base / "aircraft" / name / f"{name}.xml", xml_text)
    return ModelFiles(name, base / "aircraft", write_planet(planet, root))


def write_aircraft(aircraft: Aircraft, planet: Planet, pitch: str = "model", root: Path | None = None,
                   effector=None) -> ModelFiles:
    """``model_xml(aircraft, pitch, effector)`` written with its planet (see ``write_model``)."""
    return write_model(model_name(aircraft, pitch), model_xml(aircraft, pitch, effector), planet, root)


def shipped_model(name: str, planet: Planet, root: Path | None = None) -> ModelFiles:
    """A model shipped with JSBSim (e.g. 'f16'), flown over ``planet``."""
    return ModelFiles(name, None, write_planet(planet, root))


def variant_of_shipped_model(stock: str, name: str, change: re.Pattern, replacement: str, what: str,
                             planet: Planet) -> ModelFiles:
    """A copy of the model ``stock`` shipped with JSBSim (e.g. 'f16') named ``name``, its main file changed in
    one place: the one match of ``change`` replaced by ``replacement`` (``what`` names the part, for the error
    when the stock file has none or several). Flown over ``planet``; written to the cache in a folder named by
    its content, the stock systems copied beside it (JSBSim looks for them in the model's own folder)."""
    src = Path(import_jsbsim().get_default_root_dir()) / "aircraft" / stock
    text, count = change.subn(replacement, (src / f"{stock}.xml").read_text(encoding="utf-8"))
    if count != 1:
        raise JsbsimError(f"JSBSim model '{stock}': expected one {what}, found {count}")
    base = cache_root() / f"{name}-{content_digest(text)}" / "aircraft"
    write_once(base / name / f"{name}.xml", text)
    for sys_file in (src / "Systems").glob("*.xml"):
        target = base / name / "Systems" / sys_file.name
        if not target.is_file():
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(sys_file, target)
    return ModelFiles(name, base, write_planet(planet))


_LOG_LEVELS = ("BULK", "DEBUG", "INFO", "WARN", "ERROR", "FATAL", "STDOUT")


def import_jsbsim():
    import jsbsim  # imported here: the rest of the project does not need JSBSim
    return jsbsim


_thread_logger = threading.local()


def _collecting_logger(verbose: bool):
    """This thread's JSBSim logger: keeps every record (for error messages), prints them only if verbose."""
    jsbsim = import_jsbsim()
    logger = getattr(_thread_logger, "logger", None)
    if logger is None:
        class Collector(jsbsim.FGLogger):
            def __init__(self):
                super().__init__()
                self.records, self.parts, self.level, self.verbose = [], [], 0, False

            def set_level(self, level):
                self.level, self.parts = int(level), []

            def file_location(self, filename, line):
                self.parts.append(f"{filename}:{line}: ")

            def message(self, message):
                self.parts.append(message)

            def format(self, format):
                pass

            def flush(self):
                text = "".join(self.parts).strip()
                self.parts = []
                if text:
                    self.records.append((self.level, text))
                    del self.records[:-50]  # the last few are what an error message needs
                    if self.verbose:
                        print(f"JSBSim {_LOG_LEVELS[min(self.level, 6)]}: {text}", flush=True)

        logger = Collector()
        _thread_logger.logger = logger
    logger.verbose = verbose
    jsbsim.set_logger(logger)
    return logger


@contextlib.contextmanager
def _debug_level(verbose: bool):
    """JSBSIM_DEBUG is read when an FGFDMExec is created: 0 keeps JSBSim's own console output off."""
    old = os.environ.get("JSBSIM_DEBUG")
    os.environ["JSBSIM_DEBUG"] = "1" if verbose else "0"
    try:
        yield
    finally:
        if old is None:
            os.environ.pop("JSBSIM_DEBUG", None)
        else:
            os.environ["JSBSIM_DEBUG"] = old


class Session:
    """One JSBSim instance of one model (not thread-safe, not picklable: make one per worker).

    ``get``/``set`` read and write properties through cached nodes; ``run_ic``/``step`` raise
    :class:`JsbsimError` naming the model and the step instead of hanging or printing a traceback.
    """

    def __init__(self, files: ModelFiles, dt_s: float, verbose: bool = False):
        if not (dt_s > 0 and math.isfinite(dt_s)):
            raise InputError(f"JSBSim time step {dt_s!r} s is not allowed: it must be > 0")
        self.files, self.dt_s, self.steps = files, float(dt_s), 0
        self.logger = _collecting_logger(verbose)
        self.logger.records.clear()
        jsbsim = import_jsbsim()
        stage = "create"
        try:
            with _debug_level(verbose):
                fdm = jsbsim.FGFDMExec(None)
            stage = "load_planet"
            if not fdm.load_planet(str(files.planet_path), False):
                self._fail(stage, f"planet file {files.planet_path} was not accepted")
            if files.aircraft_dir is not None:
                fdm.set_aircraft_path(str(files.aircraft_dir))
            stage = "load_model"
            if not fdm.load_model(files.name):
                self._fail(stage, "load_model returned False")
        except jsbsim.BaseError as exc:
            self._fail(stage, str(exc))
        fdm.set_dt(self.dt_s)
        self.fdm = fdm
        self._pm = fdm.get_property_manager()
        self._nodes = {}

    @property
    def model(self) -> str:
        return self.files.describe()

    def _last_error(self) -> str:
        errors = [t for level, t in self.logger.records if level >= 3]
        return " ".join(errors[-1].split()) if errors else ""

    def _fail(self, step: str, detail: str):
        last = self._last_error()
        detail = " ".join(str(detail).split())
        text = f"JSBSim model {self.files.describe()}: {step} failed: {detail}"
        if last and last not in detail:
            text += f" (JSBSim: {last})"
        raise JsbsimError(text)

    def node(self, name: str, create: bool = False):
        n = self._nodes.get(name)
        if n is None:
            n = self._pm.get_node(name, create)
            if n is None:
                raise JsbsimError(f"JSBSim model {self.files.describe()}: no property {name!r}")
            self._nodes[name] = n
        return n

    def get(self, name: str) -> float:
        return self.node(name).get_double_value()

    def set(self, name: str, value: float, create: bool = False) -> None:
        self.node(name, create).set_double_value(float(value))

    def set_many(self, values: dict, create: bool = False) -> None:
        for k, v in values.items():
            self.set(k, v, create)

    def run_ic(self) -> None:
        try:
            ok = self.fdm.run_ic()
        except import_jsbsim().BaseError as exc:
            self._fail("run_ic", str(exc))
        if not ok:
            self._fail("run_ic", "run_ic returned False")
        self.steps = 0

    def step(self) -> None:
        """One JSBSim step (dt_s)."""
        try:
            self.fdm.run()
        except import_jsbsim().BaseError as exc:
            self._fail(f"run at step {self.steps + 1}", str(exc))
        self.steps += 1

    def diverged(self, values: dict) -> None:
        """Raise the one-line error for a state that is no longer finite (``values``: property -> value)."""
        bad = ", ".join(f"{k} = {v:g}" for k, v in values.items() if not math.isfinite(v))
        raise JsbsimError(f"JSBSim model {self.files.describe()}: the run went non-finite at step {self.steps} "
                          f"(t = {self.steps * self.dt_s:.4f} s, dt {self.dt_s:g} s): {bad}")


SEA_LEVEL_TEMPERATURE_R = 518.67
SEA_LEVEL_PRESSURE_PSF = 2116.228


def constant_atmosphere(session: Session, density_slug_ft3: float) -> None:
    """Hold JSBSim's air at one state (the SPEC's fly-out has one density): its override properties pin the
    temperature and pressure (sound speed, engine) at ISA sea level and the density at the given value."""
    session.set_many({"atmosphere/override/temperature": SEA_LEVEL_TEMPERATURE_R,
                      "atmosphere/override/pressure": SEA_LEVEL_PRESSURE_PSF,
                      "atmosphere/override/density": density_slug_ft3}, create=True)
