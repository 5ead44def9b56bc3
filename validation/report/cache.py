"""The report's cache: each section's results kept on disk, keyed by what they depend on.

A key is the section, the grid (quick or full) and a digest of everything that can change a number: the
source and data files of every package the sections run (aircraft, qdomain, sim, montecarlo, validation),
and the versions of the libraries that compute (numpy, scipy, pandas, jsbsim, matplotlib). Change any of
them and the section is computed afresh; a second report from the same code is read back in seconds.
A damaged or unreadable entry is ignored and recomputed, never trusted.
"""

import hashlib
import os
import pickle
import tempfile
from dataclasses import dataclass
from importlib import import_module
from pathlib import Path

from aircraft import InputError

PACKAGES = ("aircraft", "qdomain", "sim", "montecarlo", "validation")
LIBRARIES = ("numpy", "scipy", "pandas", "jsbsim", "matplotlib")
CODE_SUFFIXES = (".py", ".toml", ".csv", ".xml")
FORMAT = 1  # the layout of an entry; bumped when ReportData's sections change shape


def default_cache_dir(environ=os.environ) -> Path:
    """$XDG_CACHE_HOME/skijump, or ~/.cache/skijump."""
    base = environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "skijump"


def usable_cache_dir(folder, parameter: str = "cache_dir") -> Path:
    """A cache folder asked for by name, checked before the work: made if missing, and a file can be made in it
    (a probe, removed at once). A file, a path under a file or a folder that cannot be written is an InputError
    naming ``parameter`` (the default cache, not asked for, is skipped quietly where it cannot be written: the
    report does not depend on it)."""
    folder = Path(folder)
    allowed = "give a folder that can be written (it is made if missing)"
    try:
        folder.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".probe.", dir=folder)
    except (FileExistsError, NotADirectoryError):
        what = "is not a folder" if folder.exists() else "is under a file"
        raise InputError(f"`{parameter}` '{folder}' is not allowed: it {what}: {allowed}") from None
    except OSError as exc:
        raise InputError(f"`{parameter}` '{folder}' is not allowed: it cannot be written ({exc.strerror}): "
                         f"{allowed}") from None
    os.close(fd)
    os.unlink(probe)
    return folder


def code_digest() -> str:
    """SHA-256 over the packages' source and data files (path and bytes) and the libraries' versions."""
    h = hashlib.sha256(f"format {FORMAT}".encode())
    for name in PACKAGES:
        root = Path(import_module(name).__file__).parent
        for path in sorted(p for p in root.rglob("*") if p.suffix in CODE_SUFFIXES and "__pycache__" not in p.parts):
            if "results" in path.relative_to(root).parts:  # kept results are outputs, not inputs
                continue
            h.update(f"{name}/{path.relative_to(root).as_posix()}\0".encode())
            h.update(path.read_bytes())
    for lib in LIBRARIES:
        module = import_module(lib)
        h.update(f"{lib} {getattr(module, '__version__', '?')}\0".encode())
    return h.hexdigest()


@dataclass(frozen=True)
class SectionCache:
    """Entries ``<section>-<quick|full>-<digest>.pickle`` in ``folder`` (None: no cache, nothing kept)."""

    folder: Path | None
    digest: str = ""

    @classmethod
    def at(cls, folder) -> "SectionCache":
        return cls(None) if folder is None else cls(Path(folder), code_digest())

    def _path(self, section: str, quick: bool) -> Path:
        return self.folder / f"{section}-{'quick' if quick else 'full'}-{self.digest[:32]}.pickle"

    def get(self, section: str, quick: bool):
        """The kept result, or None (no cache, no entry, or an entry that does not read back)."""
        if self.folder is None:
            return None
        try:
            with open(self._path(section, quick), "rb") as f:
                return pickle.load(f)
        except Exception:  # missing, truncated, from another layout: recompute
            return None

    def put(self, section: str, quick: bool, value) -> None:
        """Keep ``value`` (written beside and renamed: a reader never sees half an entry); a cache that cannot
        be written is skipped (the report does not depend on it)."""
        if self.folder is None:
            return
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
            fd, tmp = tempfile.mkstemp(prefix=".section.", suffix=".part", dir=self.folder)
        except OSError:
            return
        try:
            with os.fdopen(fd, "wb") as f:
                pickle.dump(value, f, protocol=pickle.HIGHEST_PROTOCOL)
            os.replace(tmp, self._path(section, quick))
        except BaseException as exc:
            Path(tmp).unlink(missing_ok=True)
            if not isinstance(exc, OSError):
                raise
