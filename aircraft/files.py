"""Writing files so that a failure never leaves a partial file that looks finished; JSON-ready values.

Every file the project writes goes through :func:`write_atomic` (or :class:`AtomicFile` when it is
streamed): the content goes to a temporary file of a unique name in the target's folder, which is
renamed over the target only when complete.
"""

import math
import os
import tempfile
from pathlib import Path

import numpy as np


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


class AtomicFile:
    """A temporary file beside ``path`` (unique name, from mkstemp) that becomes ``path`` on
    :meth:`commit` and disappears on :meth:`abort`; ``tmp`` is where to write meanwhile."""

    def __init__(self, path):
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{self.path.name}.", suffix=".part", dir=self.path.parent)
        os.close(fd)
        self.tmp = Path(tmp)

    def commit(self) -> None:
        os.chmod(self.tmp, 0o666 & ~_umask())  # mkstemp makes it private; give it the usual mode of a new file
        os.replace(self.tmp, self.path)

    def abort(self) -> None:
        self.tmp.unlink(missing_ok=True)


def write_atomic(path, write) -> None:
    """Call ``write(tmp_path)`` on a temporary file in the same folder, then rename it into place."""
    target = AtomicFile(path)
    try:
        write(target.tmp)
        target.commit()
    except BaseException:
        target.abort()
        raise


def write_text_atomic(path, text: str) -> None:
    """``text`` (UTF-8) to ``path``, atomically."""
    write_atomic(path, lambda tmp: tmp.write_text(text, encoding="utf-8"))


def write_csv_atomic(frame, path) -> None:
    """A pandas table as CSV (10 significant digits), atomically."""
    write_atomic(path, lambda tmp: frame.to_csv(tmp, index=False, float_format="%.10g"))


def jsonable(obj):
    """numpy scalars to Python, NaN and inf to None (JSON has neither), through dicts and lists."""
    if isinstance(obj, dict):
        return {k: jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [jsonable(v) for v in obj]
    if isinstance(obj, np.generic):
        obj = obj.item()
    return None if isinstance(obj, float) and not math.isfinite(obj) else obj
