"""The evidence: JSBSim as an independent integrator (``validation.jsbsim``), the report's figures, its own
numbers and the cross-validation page (``validation.report``), benchmarks (``validation.benchmarks``), the
provenance of the aircraft data (``validation/provenance``) and the notes that explain the numbers
(``validation/notes``). Depends on every package below it; nothing below depends on it.

``keep(name, results)`` writes a study's last results to ``validation/results/<name>.json`` (committed).
"""

import json
import os
import platform
import time
from pathlib import Path

from aircraft import jsonable, write_text_atomic

RESULTS = Path(__file__).resolve().parent / "results"


def machine() -> dict:
    """What the numbers were measured on."""
    import numpy as np
    import scipy
    return {"python": platform.python_version(), "numpy": np.__version__, "scipy": scipy.__version__,
            "cpus": os.cpu_count(), "machine": platform.machine(), "processor": platform.processor()}


def keep(name: str, results: dict, folder: Path = RESULTS) -> Path:
    """Write results to ``folder/<name>.json`` with the time and the machine (the last run's numbers)."""
    path = Path(folder) / f"{name}.json"
    doc = {"benchmark": name, "when_utc": time.strftime("%Y-%m-%dT%H:%M:%SZ", time.gmtime()),
           "machine": machine(), "results": jsonable(results)}
    write_text_atomic(path, json.dumps(doc, indent=2) + "\n")
    return path
