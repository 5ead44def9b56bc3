"""The achievable minimum launch speed: optimal control of the time-domain fly-out (CasADi + IPOPT).

Depends on ``aircraft``, ``qdomain`` and ``sim`` (the fly-out, its plant constants, the default
controller for the warm start and the launch-speed searches for comparison).

* ``collocation``: direct collocation (Radau IIA) of any ODE on an ``Opti`` problem.
* ``models``: the aircraft's aerodynamic, pitching-moment and thrust models as CasADi expressions.
* ``problem``: the ski-jump problem (minimise the exit airspeed over effector histories), its warm start
  and solution; ``OptimalSolution.open_loop_flyout()`` flies the optimum in the simulator.
* ``speeds``: the optimum beside the Q-domain bound and the default controller's speeds.
"""

from .collocation import Mesh, Transcription, collocate
from .models import casadi_form
from .problem import (
    HISTORY_COLUMNS,
    OptimalCase,
    OptimalSolution,
    WarmStart,
    solve_optimal,
    status_words,
    warm_from,
    warm_start,
    with_authority,
)
from .speeds import FourSpeeds, four_speeds

__all__ = ["HISTORY_COLUMNS", "FourSpeeds", "Mesh", "OptimalCase", "OptimalSolution", "Transcription", "WarmStart",
           "casadi_form", "collocate", "four_speeds", "solve_optimal", "status_words", "warm_from", "warm_start",
           "with_authority"]
