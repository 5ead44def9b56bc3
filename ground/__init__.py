"""The ground run: deck, ramp and landing gear, from brake release to the last wheel off the ramp, and the
fly-out that follows it (``rollup``).

Between ``sim`` and ``montecarlo`` in the layering: it reads the aircraft and its gear (``aircraft``) and hands
its exit state to the existing fly-out (``sim``). Angles in radians inside; degrees at the edges.
"""

from .ramp import RampProfile, Surface, arc, profile_of, read_table, shipped_profiles, table
from .rollup import DeckRun, Rollup, RollupResult, fly_rollup, flyout_margin, shortest_deck_run
from .run import (
    ENDS,
    GroundCases,
    GroundResult,
    GroundRun,
    energy_ft_lb,
    run_dop853,
    run_ground,
    run_rk4,
    static_state,
)

__all__ = ["DeckRun", "ENDS", "GroundCases", "GroundResult", "GroundRun", "RampProfile", "Rollup", "RollupResult",
           "Surface", "arc", "energy_ft_lb", "fly_rollup", "flyout_margin", "profile_of", "read_table", "run_dop853",
           "run_ground", "run_rk4", "shipped_profiles", "shortest_deck_run", "static_state", "table"]
