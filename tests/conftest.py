"""Fixtures shared by the tests: the shipped fleet (loaded once a session), and a JSBSim cache folder of the
session's own, so that generated JSBSim models never go to the user's cache.

Markers: ``slow`` (more than a few seconds), ``jsbsim`` (flies JSBSim). ``pytest -m "not slow"`` is the quick
loop; ``make test`` runs everything, on every core (pytest-xdist, ``--dist loadgroup``): the slow tests are
handed out first so that no core is left with a long test at the end, and the tests of the quick report share
one report (``xdist_group("report")`` keeps them on one worker, where the session fixture computes it once).
"""

import pytest

from aircraft import load_aircraft, shipped_aircraft_names

NAMES = ["F-4", "A-10", "F-15", "F-16"]


def pytest_collection_modifyitems(items):
    """Slow tests first (a stable sort: the order within each kind is kept)."""
    items.sort(key=lambda item: item.get_closest_marker("slow") is None)


@pytest.fixture(scope="session")
def quick_report(tmp_path_factory):
    """The quick report (JSBSim included), computed once with a fresh section cache: (ReportData, cache folder).
    Tests that use it carry ``pytest.mark.xdist_group("report")``."""
    from validation.report.page import compute_report
    cache_dir = tmp_path_factory.mktemp("report-cache")
    return compute_report(quick=True, workers=2, cache_dir=cache_dir), cache_dir


@pytest.fixture(scope="session")
def fleet():
    """The four shipped aircraft by name (frozen dataclasses: safe to share)."""
    assert shipped_aircraft_names() == NAMES
    return {n: load_aircraft(n) for n in NAMES}


@pytest.fixture(scope="session")
def f16(fleet):
    return fleet["F-16"]


@pytest.fixture(scope="session", autouse=True)
def _jsbsim_cache(tmp_path_factory):
    """Generated JSBSim files go to a test folder, not the user's cache."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("SKIJUMP_CACHE_DIR", str(tmp_path_factory.mktemp("jsbsim-cache")))
        yield
