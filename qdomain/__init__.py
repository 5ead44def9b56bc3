"""The exact Q-domain solution of the ski-jump fly-out (report section 2.3) and its families.

Depends on ``aircraft`` only. Angles in radians; Q = rho V^2 S / (2 W); tau = T / W.
"""

from .equations import (
    airspeed_from_q,
    along_path_accel_g,
    dtheta_dq,
    normal_accel_g,
    path_accels_g,
    q_from_airspeed,
    trim_q,
)
from .family import Family, family_frame, headline_cases, ramp_family, solve_family, tw_family
from .laws import LAWS, ConstantPitch, Law, OptimumAlpha, as_law, make_law
from .optimum import AlphaChoice, optimum_alpha
from .search import Bracketing, SearchResult, lowest_passing
from .solver import QCase, QPath, QSolution, solve, solve_batch

__all__ = [
    "LAWS", "AlphaChoice", "Bracketing", "ConstantPitch", "Family", "Law", "OptimumAlpha", "QCase", "QPath",
    "QSolution", "SearchResult", "airspeed_from_q", "along_path_accel_g", "as_law", "dtheta_dq", "family_frame",
    "headline_cases",
    "lowest_passing", "make_law", "normal_accel_g", "optimum_alpha", "path_accels_g", "q_from_airspeed",
    "ramp_family", "solve", "solve_batch", "solve_family", "trim_q", "tw_family",
]
