"""The compiled fly-out kernel (numba); ``sim.compiled`` drives it, ``sim.engine`` falls back to the numpy
engine where numba cannot be imported.

- ``fastmath``: branch-free atan2 and sincos (so that the loops vectorise; numba from the package index has
  no SVML).
- ``models``: the compiled counterparts of the models, laws and controllers, chosen by the class of their
  ``kernel_model`` descriptions.
- ``flight``: the blocked RK4 integration and the monitor's rules per run.

Compiled code is cached on disk (numba's ``cache=True``, in ``__pycache__`` beside these files). numba keys
a cached function on its own source file only; the kernel inlines code from several files, so a cache
locator (``_Locator``) stamps every function of these files with a hash of all of them, of sim/monitor.py
(whose formulas the kernel compiles) and of the values it compiles in from other files (``_OUTSIDE``: unit
constants, the block width, the outcome codes), and a change to any of them recompiles the kernel.
"""

import hashlib
import itertools
import os
import warnings
from pathlib import Path

import llvmlite.binding as llvm
import numpy as np
from numba import config
from numba.core import caching
from numba.core.errors import NumbaIRAssumptionWarning

try:
    import fcntl
except ImportError:  # not POSIX: numba's own unlocked cache writes
    fcntl = None

from aircraft.constants import DEG, FT_S_PER_KT, G0_FT_S2
from aircraft.defaults import KERNEL_LANES, STEADY_G

from ..results import Outcome

# numba's own inlining of the kernel's nested inline functions trips one of its internal checks ("variable ...
# is not in scope"), a warning about its bookkeeping, printed at the first compile; the compiled results are
# what tests/test_kernel.py holds to the numpy engine.
warnings.filterwarnings("ignore", message=r"variable .* is not in scope", category=NumbaIRAssumptionWarning)


def values_digest(values) -> bytes:
    """Bytes that change when any of ``values`` does (numbers, tuples, enums: their repr; arrays: their bytes,
    shape and type), for a cache stamp of what compiled code takes in as constants."""
    parts = []
    for value in values:
        if isinstance(value, np.ndarray):
            parts.append(value.tobytes() + repr((value.shape, value.dtype.str)).encode())
        else:
            parts.append(repr(value).encode())
    return b"\0".join(parts)


_OUTSIDE = (DEG, FT_S_PER_KT, G0_FT_S2, KERNEL_LANES, STEADY_G, tuple((o.name, int(o)) for o in Outcome))
"""What the kernel's files (and sim/monitor.py's functions it inlines) import from elsewhere and compile in as
constants: numba's cache does not see a change of them, so the stamp does."""

_HERE = Path(__file__).resolve().parent
_SOURCES = sorted(_HERE.glob("*.py")) + [_HERE.parent / "monitor.py"]  # the ahead-of-use compiler is sim/warm.py
_STAMP = hashlib.sha256(b"".join(p.read_bytes() for p in _SOURCES) + values_digest(_OUTSIDE)).hexdigest()




def _wide_vectors():
    """Let LLVM use 512-bit vectors where the CPU has AVX-512 (its default there is 256 bits): the kernel's loops
    are bound by the latency of long chains of dependent operations, and eight lanes an instruction instead
    of four halves it per run. Results do not change (the same IEEE operations lane by lane). numba reads
    ``config.CPU_FEATURES`` when it first builds its code generator, so this acts only if the kernel is the
    process's first numba code (the case in this project) and only where nobody has set NUMBA_CPU_FEATURES;
    the cache keys compiled code by the features."""
    if config.CPU_FEATURES is None:
        features = llvm.get_host_cpu_features()
        if features.get("avx512f", False):
            config.CPU_FEATURES = features.flatten() + ",-prefer-256-bit"


_wide_vectors()

_InTree = getattr(caching, "InTreeCacheLocator", None) or caching._InTreeCacheLocator
_Impl = getattr(caching, "CacheImpl", None) or caching._CacheImpl


class _Locator(_InTree):
    """numba's in-tree cache locator for the kernel's files, stamped with the hash of all of them (in
    NUMBA_CACHE_DIR/skijump_kernel instead when that is set)."""

    def __init__(self, py_func, py_file):
        super().__init__(py_func, py_file)
        if config.CACHE_DIR:
            self._cache_path = os.path.join(config.CACHE_DIR, "skijump_kernel")

    def get_source_stamp(self):
        return _STAMP

    @classmethod
    def from_function(cls, py_func, py_file):
        if Path(py_file).resolve().parent != _HERE:
            return None
        return super().from_function(py_func, py_file)


if _Locator not in _Impl._locator_classes:
    _Impl._locator_classes.insert(0, _Locator)


def _save_under_lock(self, key, data):
    """numba's ``IndexDataCacheFile.save`` made safe for processes compiling one function at once (``sim.warm``'s
    compilers, pytest-xdist's workers, a study's local workers): under an exclusive lock on a file beside the
    index, the data file is written first, then the index that names it. numba's own reads the index, writes it
    back with the new entry and then writes the data, unlocked: two processes saving side by side pick the same
    data file, one index entry is lost, and an index can name the code of another signature for a while."""
    with open(self._index_path + ".lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)  # released when the file is closed
        overloads = self._load_index()
        name = overloads.get(key)
        if name is None:
            taken = set(overloads.values())
            name = next(n for n in map(self._data_name, itertools.count(1)) if n not in taken)
        self._save_data(name, data)
        overloads[key] = name
        self._save_index(overloads)


if fcntl is not None:
    caching.IndexDataCacheFile.save = _save_under_lock


def threads(wanted: int | None) -> int:
    """The number of threads to fly with: ``wanted``, or one per core."""
    return max(1, int(os.cpu_count() or 1) if wanted is None else int(wanted))
