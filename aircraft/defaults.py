"""Defaults and allowed ranges shared by the whole project: each lives here and nowhere else.

The command line's defaults and help text read them from here; the library's dataclasses check
against them. Angles are degrees here (they are what a person reads and types); code converts.
"""

RAMP_DEG = 15.0
"""The report's baseline ramp exit angle, deg (command-line default where a ramp is optional)."""

RAMP_MAX_DEG = 60.0
"""Ramp exit angles are allowed in (0, RAMP_MAX_DEG) deg."""

TW_MAX = 10.0
"""Largest thrust/weight accepted."""

ALPHA_MAX_DEG = 15.0
"""The optimum-alpha law's default alpha limit (and trim alpha), deg: the report's baseline."""

ALPHA_EXIT_LIMIT_DEG = 30.0
"""|alpha at the ramp exit| must be below this, deg."""

T_MAX_S = 30.0
"""Default end of time of a time-domain fly-out, s (a fly-out to trim takes 3-10 s)."""

DT_S = 0.02
"""Default RK4 step, s. The launch speed is then within 1e-5 of its dt -> 0 limit for both laws
with the default controller (validation/benchmarks/bench_sim.py measures it)."""

DT_MAX_S = 0.1
"""Largest RK4 step accepted on the command line, s."""

EXIT_HEIGHT_FT = 60.0
"""Default height of the ramp exit above the surface, ft: about a carrier's flight deck above the sea
(Nimitz class: some 60 ft); a fly-out that comes down this far ends as *impact*. An example, not a
measured value: give the ramp's own with ``--exit-height-ft``."""

COMPLETION_HOLD_S = 1.0
"""A fly-out is complete (flyaway) when its conditions of completion (sim.monitor) have held this long, s:
never on a single sample."""

STEADY_G = 0.02
"""Above the trim speed, with theta >= 0 and thrust at least the drag, accelerations along and normal to the
path below this (g) are a climb settling to its steady state (sim.monitor): a fly-out exiting well above its
trim speed slows into its steady climb without ever accelerating, and is complete once it is there."""

ENGINE_CHUNK_RUNS = 16384
"""Runs the batch engine integrates together; larger batches are flown chunk after chunk."""

STUDY_CHUNK_RUNS = 8192
"""Runs per chunk of a Monte Carlo study (a unit of work for a worker; results do not depend on it)."""

MARGIN_CHUNK_RUNS = 512
"""Runs per chunk of a margin study (each run is a launch-speed search)."""

MARGIN_SEARCH_REL_TOL = 1e-5
"""Relative bracket width of each run's launch-speed search in a margin study (about 0.001 kt on 100 kt)."""

MARGIN_RUNS = 10000
"""Default number of sampled runs of a margin study."""

V_SEARCH_KT = (20.0, 600.0)
"""Exit speeds a launch-speed search may try, kt."""

SEARCH_REL_TOL = 1e-9
"""Default relative width of the final bracket of a time-domain launch-speed search."""

SPEEDS_PER_ROUND = 8
"""Exit speeds flown per bracket and round of a time-domain launch-speed search."""

FASTER_EXITS = 24
"""Exit speeds flown above a launch speed to check that every faster exit flies away too (``sim.faster_exits``):
evenly spaced up to FASTER_EXITS_TOP times the larger of the launch and the trim speed."""

FASTER_EXITS_TOP = 1.25
"""How far above the larger of the launch and the trim speed the faster exits checked reach (a ratio)."""

REPORT_WORKERS = 2
"""Local worker processes of the report (and the demo that writes it)."""

ENGINE = "compiled"
"""The fly-out engine of every command that flies and of the library: the compiled kernel (sim.kernel), or
"numpy", the reference engine (also the one that keeps time histories). Where numba cannot be imported the
compiled engine falls back to numpy, with one warning."""

KERNEL_LANES = 256
"""Runs the compiled kernel flies side by side in one block (one vectorised loop over them per step)."""

KERNEL_GROUP_RUNS = 2048
"""Runs per unit of work of one kernel thread (a block refills its lanes from its group as runs end)."""
# ---- ranges that keep the inputs physical and the work bounded -------------------------------------

V_EXIT_MAX_KT = 1000.0
"""Largest exit airspeed accepted, kt."""

WEIGHT_MAX_LB = 2.0e6
"""Largest weight accepted, lb."""

MAX_SINK_LIMIT_FT = 1.0e4
"""Largest allowed sink accepted, ft."""

EXIT_HEIGHT_MAX_FT = 1.0e5
"""Largest height of the ramp exit above the surface accepted, ft."""

Q_EXIT_LIMIT_DEG_S = 100.0
"""|pitch rate at the ramp exit| accepted, deg/s."""

T_MAX_LIMIT_S = 600.0
"""Longest end of time accepted, s."""

DT_MIN_S = 1e-4
"""Smallest RK4 step accepted, s."""

MAX_STEPS = 2_000_000
"""Most RK4 steps a fly-out may take (end of time / step); more: a larger step or an earlier end of time."""

RUNS_MAX = 100_000_000
"""Most runs one Monte Carlo study may fly; more: several studies with different seeds."""

MARGIN_RUNS_MAX = 1_000_000
"""Most runs one margin study may search (each is a launch-speed search)."""

FAMILY_MAX = 10_000
"""Most members a Q-domain family may have."""

WORKERS_PER_CORE_MAX = 4
"""Local worker processes allowed per core of the machine."""

RHO_RANGE_SLUG_FT3 = (1e-5, 0.01)
"""Air densities accepted, slug/ft^3 (the troposphere model gives 7.1e-4 to 2.5e-3)."""

PROGRESS_LINE_EVERY_S = 5.0
"""Away from a terminal (a log, CI) progress is one line at most this often, s."""

FULL_REPORT_MINUTES = 10
"""About how long the full report takes the first time on 2 cores (said by `skijump demo`), min."""

# ---- the ground run (deck and ramp) -------------------------------------------------------------------

RAMP_RADIUS_FT = (20.0, 1.0e5)
"""Ramp radii of curvature accepted, ft (an arc's radius; the smallest radius of a tabulated profile)."""

DECK_RUN_MAX_FT = 5000.0
"""Longest deck run accepted, ft."""

GROUND_DT_S = 0.005
"""Default RK4 step of the ground run on the ramp, s: the gear's modes are 5-9 rad/s and the contact forces
change with the surface. Against DOP853 (tests/test_ground.py) the F-16's exit speed is then within 1e-5 kt,
its exit pitch rate within 1e-3 deg/s, its peak gear loads within 0.5 %."""

GROUND_DECK_DT_S = 0.02
"""Default RK4 step of the ground run on the flat deck, s, until the leading wheel nears the ramp (the struts
only settle there after brake release)."""

GROUND_T_MAX_S = 120.0
"""Longest ground run, s (brake release to the last wheel off the ramp)."""

ELEVATOR_HELD_DEG = 0.0
"""Default effector setting held during the ground run, deg (+ trailing edge down)."""

ROLL_SPEED_FPS = 0.01
"""Below this rolling speed of a wheel, ft/s, its rolling friction falls linearly to zero (a regularised
Coulomb friction; at brake release thrust is far above friction, so the aircraft is through it within ms)."""

OPTIMAL_INTERVALS = 60
"""Default mesh of the optimal-control solver (``skijump optimal --nodes``): uniform intervals in t / t_f,
3 Radau collocation points each. Doubling it moves the minimum launch speed by < 1e-4 relative
(tests/test_optimal.py)."""

OPTIMAL_INTERVALS_MAX = 1000
"""Most mesh intervals allowed (each adds 21 variables and 21 collocation equations)."""

OPTIMAL_MAX_ITER = 3000
"""IPOPT's iteration limit; reaching it is a failed solve, reported with IPOPT's status."""

OPTIMAL_TOL = 1e-8
"""IPOPT's convergence tolerance (scaled NLP error)."""
