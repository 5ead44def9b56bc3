"""Fixtures shared by the tests: the shipped fleet (loaded once a session), and a JSBSim cache folder of the
session's own, so that generated JSBSim models never go to the user's cache.

Markers: ``slow`` (more than a few seconds), ``jsbsim`` (flies JSBSim). ``pytest -m "not slow"`` is the quick
loop; ``make test`` runs everything.
"""

import pytest

from aircraft import load_aircraft, shipped_aircraft_names

NAMES = ["F-4", "A-10", "F-15", "F-16"]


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
