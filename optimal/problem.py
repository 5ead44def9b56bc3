"""The lowest ramp-exit airspeed from which some effector history flies the aircraft out.

Optimal control of the time-domain equations 2.2-2.4 (``sim.dynamics``, here in path axes), with the
aircraft's own lift, drag, pitching-moment and thrust models (``optimal.models``):

    states   x, h (ft), V (ft/s), theta, psi (rad), q (rad/s), delta (rad, effector)
    control  u = d(delta)/dt (rad/s), constant over each mesh interval
    m V'       = T cos(alpha + alpha_e) - D - W sin(theta)
    m V theta' = T sin(alpha + alpha_e) + L - W cos(theta)
    psi' = q,  I q' = C_m(alpha, delta, q c / 2V) qbar S c,  delta' = u,  alpha = psi - theta

    minimise   V(0)
    subject to x(0) = h(0) = 0, theta(0) = ramp, psi(0) = ramp + alpha_exit, q(0) = q_exit,
               delta(0) free within the travel (the effector can be set on the ramp),
               delta_min <= delta <= delta_max, |u| <= rate limit,
               alpha_min(aero data) <= alpha <= min(law's alpha_max, alpha_stall),
               theta >= 0 (no sink allowed, the report's criterion) or height lost below the highest point
               so far <= max_sink_ft, height above the surface (h > -exit_height_ft),
               at t_f (free): Q = Q_trim (the law's trim, as the simulator's completion; Q >= Q_trim with a
               sink allowed), theta >= 0, theta' >= 0 (climbing) and F >= 0 (accelerating along the path).

The sink allowance is the running maximum written with one auxiliary variable per point (h_max_i >=
h_max_{i-1}, h_max_i >= h_i, h_i >= h_max_i - max_sink), which holds exactly when the height never falls
more than the allowance below its highest point so far.

Transcription: direct collocation (``optimal.collocation``), warm-started from the default controller's
fly-out at its own launch speed (``sim``). IPOPT's status comes back in words; anything but a converged
solve is a result with ``found`` False and the reason, never a number.
"""

import math
import time
from dataclasses import dataclass, field, replace

import casadi as ca
import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Atmosphere, InfeasibleError, InputError, checks
from aircraft.constants import DEG, G0_FT_S2, fps_to_kt, kt_to_fps
from aircraft.defaults import OPTIMAL_INTERVALS, OPTIMAL_MAX_ITER, OPTIMAL_TOL
from qdomain import QCase, solve
from sim import EffectorHistory, Flyout, PitchController, ReferenceFollowing, Runs, fly_rk4, launch_speed
from sim.dynamics import Plant

from .collocation import Mesh, Transcription, collocate
from .models import casadi_form

X, H, V, THETA, PSI, QRATE, DELTA = range(7)
STATE_NAMES = ("x_ft", "h_ft", "v_fps", "theta_rad", "psi_rad", "q_rad_s", "delta_rad")
HISTORY_COLUMNS = ("t_s", "x_ft", "h_ft", "v_kt", "q_nd", "theta_deg", "alpha_deg", "psi_deg", "q_deg_s", "delta_deg",
                   "delta_rate_deg_s")
IPOPT_INFEASIBLE = ("Infeasible_Problem_Detected",)
TF_WEIGHT = 1e-7


def check_alpha_max(aircraft, alpha_max_rad: float) -> float:
    """The optimum's alpha limit (rad): above 0 and at most the stall alpha, inside the aerodynamic data (the
    optimum-alpha law it is compared with flies it too); the message states that whole range at once."""
    aero = aircraft.aero
    low = max(0.0, aero.alpha_min_rad / DEG)
    high = min(aircraft.alpha_stall_rad, aero.alpha_max_rad) / DEG
    return checks.angle("alpha_max_rad", alpha_max_rad, low, high, low_open=True,
                        how_to_ask=f"above 0 and at most {aircraft.name}'s stall alpha, inside its aerodynamic data")


@dataclass(frozen=True)
class OptimalCase:
    """One optimal-control problem.

    ``flyout`` gives the aircraft, the ramp, the law (its largest alpha bounds alpha, its trim point is the
    end condition: the optimum-alpha law by default), alpha and pitch rate at the exit, propulsion, the sink
    allowance and the exit height; its controller is not used (the warm start flies the default one).
    """

    flyout: Flyout
    tw: float
    mesh: Mesh = field(default_factory=lambda: Mesh(OPTIMAL_INTERVALS))
    weight_lb: float | None = None
    atmosphere: Atmosphere = SEA_LEVEL
    max_iter: int = OPTIMAL_MAX_ITER
    tol: float = OPTIMAL_TOL
    alpha_max_rad: float | None = None  # None: the law's largest alpha (and at most the stall)

    def __post_init__(self):
        ac = self.flyout.aircraft
        PitchController().check(ac)
        checks.integer("max_iter", self.max_iter, 1, 100_000)
        checks.number("tol", self.tol, 1e-14, 1e-3)
        Runs.nominal(self.flyout, [1.0], self.tw, self.weight_lb, self.atmosphere)  # checks tw, weight
        if self.alpha_max_rad is not None:
            check_alpha_max(ac, self.alpha_max_rad)

    @property
    def alpha_limit_rad(self) -> float:
        """The largest alpha allowed: the law's (the Q domain's bound flies the same), at most the stall."""
        f = self.flyout
        law = f.law.max_alpha(f.ramp_rad) if self.alpha_max_rad is None else self.alpha_max_rad
        return min(law, f.aircraft.alpha_stall_rad)

    def runs(self, v_exit_kt) -> Runs:
        return Runs.nominal(self.flyout, np.atleast_1d(v_exit_kt), self.tw, self.weight_lb, self.atmosphere)


@dataclass(frozen=True, eq=False)
class WarmStart:
    """The default controller's fly-out at its own launch speed (if it has none: 5 % above the Q domain's)."""

    v_exit_kt: float
    t_final_s: float
    frame: pd.DataFrame  # sim.results.HISTORY_COLUMNS
    controller_found: bool
    controller_v_launch_kt: float
    controller_reason: str


def warm_from(solution: "OptimalSolution") -> WarmStart:
    """A solved trajectory as the initial guess of a related problem (a finer mesh, more authority)."""
    w = solution.warm
    return WarmStart(solution.v_launch_kt, solution.t_final_s, solution.frame, w.controller_found,
                     w.controller_v_launch_kt, w.controller_reason)


def with_authority(aircraft, factor: float):
    """``aircraft`` with ``factor`` times the pitch authority: C_m_delta and the effector rate limit times
    ``factor`` (so the largest control moment and its rate grow by ``factor``; the travel in degrees stays).
    Linear pitch models only."""
    checks.number("factor", factor, 1.0, 1e4)
    moment = aircraft.pitch.moment
    if not hasattr(moment, "cm_delta_per_rad"):
        raise InputError(f"{aircraft.name}'s pitch model is a table: its authority cannot be scaled")
    eff = aircraft.pitch.effector
    pitch = replace(aircraft.pitch, moment=replace(moment, cm_delta_per_rad=moment.cm_delta_per_rad * factor),
                    effector=replace(eff, rate_max_rad_s=eff.rate_max_rad_s * factor))
    return replace(aircraft, pitch=pitch)


WARM_ABOVE_BOUND = 1.05
"""Without a controller launch speed, the warm start flies the default controller this much above the Q
domain's (where the time domain usually lies: 0-10 % above it)."""


def warm_start(case: OptimalCase) -> WarmStart:
    """The initial guess: the default controller's launch speed and its fly-out history to the trim speed."""
    flyout = replace(case.flyout, controller=PitchController())
    ls = launch_speed(flyout, case.tw, weight_lb=case.weight_lb, atmosphere=case.atmosphere,
                      max_sink_ft=case.flyout.max_sink_ft)
    if ls.found:
        v = ls.v_launch_kt
    else:
        ac = flyout.aircraft
        q = solve(QCase(ac, case.tw, flyout.ramp_rad, flyout.law, case.atmosphere,
                        ac.weight_lb if case.weight_lb is None else case.weight_lb))
        if not q.feasible:
            raise InfeasibleError(f"no warm start: the default controller finds no launch speed ({ls.reason}) "
                                  f"and the Q domain none ({q.reason})")
        v = WARM_ABOVE_BOUND * q.v_launch_kt
    res = fly_rk4(flyout, case.runs(v), record=[0])
    frame = res.histories[0].frame
    t_trim = float(res.metrics.t_trim_s[0])
    if not math.isfinite(t_trim):
        t_trim = float(min(frame["t_s"].iloc[-1], 10.0))
    return WarmStart(float(v), t_trim, frame, ls.found, ls.v_launch_kt if ls.found else math.nan, ls.reason)


@dataclass(frozen=True, eq=False)
class OptimalSolution:
    """What the solver gave. ``found``: IPOPT converged (``status`` is IPOPT's return status in words either
    way; ``infeasible``: IPOPT found the problem locally infeasible). Speeds in kt, the history in
    ``HISTORY_COLUMNS`` (every collocation point)."""

    case: OptimalCase
    found: bool
    infeasible: bool
    status: str
    iterations: int
    solve_time_s: float
    v_launch_kt: float
    q_launch: float
    t_final_s: float
    frame: pd.DataFrame
    warm: WarmStart

    @property
    def reason(self) -> str:
        return "" if self.found else f"IPOPT did not converge: {self.status}"

    def effector_history(self) -> EffectorHistory:
        """The optimal effector schedule for the simulator's open-loop controller (delta against x)."""
        x, d = self.frame["x_ft"].to_numpy(), self.frame["delta_deg"].to_numpy() * DEG
        keep = np.append(True, np.diff(x) > 0)
        eff = self.case.flyout.aircraft.pitch.effector
        return EffectorHistory(x[keep] - x[0], np.clip(d[keep], eff.delta_min_rad, eff.delta_max_rad))

    def reference_following(self, **gains) -> ReferenceFollowing:
        """A controller that follows this optimum: its effector history fed forward, the default controller's
        dynamic inversion closed on its attitude (``gains``: omega_rad_s, zeta, actuator_tau_s)."""
        fr = self.frame
        x = fr["x_ft"].to_numpy()
        keep = np.append(True, np.diff(x) > 0)
        eff = self.case.flyout.aircraft.pitch.effector
        delta = np.clip(fr["delta_deg"].to_numpy()[keep] * DEG, eff.delta_min_rad, eff.delta_max_rad)
        return ReferenceFollowing(x[keep] - x[0], fr["psi_deg"].to_numpy()[keep] * DEG,
                                  fr["q_deg_s"].to_numpy()[keep] * DEG, delta, **gains)

    def open_loop_flyout(self) -> Flyout:
        """The case's fly-out with the optimal schedule as its (open-loop) controller."""
        return replace(self.case.flyout, controller=self.effector_history())


def status_words(status: str) -> str:
    """IPOPT's return status as words: ``Infeasible_Problem_Detected`` -> ``infeasible problem detected``."""
    return status.replace("_", " ").strip().lower()


def _dynamics(case: OptimalCase, plant: Plant) -> tuple[ca.Function, ca.Function]:
    """(z, u) -> dz/dt and z -> (alpha, Q, F (g), theta' (rad/s)) in CasADi, the aircraft's own models."""
    ac = case.flyout.aircraft
    coefficients = casadi_form(ac.aero)
    cm_of = casadi_form(ac.pitch.moment)
    thrust_of = casadi_form(case.flyout.propulsion)
    weight, mass, rho_s = float(plant.weight[0]), float(plant.mass[0]), float(plant.rho_s[0])
    nominal = float(plant.thrust[0])
    z = ca.SX.sym("z", 7)
    u = ca.SX.sym("u", 1)
    v, theta, psi, q, delta = z[V], z[THETA], z[PSI], z[QRATE], z[DELTA]
    alpha = psi - theta
    qbar_s = rho_s * v * v
    thrust = thrust_of(nominal, v)
    cl, cd = coefficients(alpha)
    lift, drag = cl * qbar_s, cd * qbar_s
    v_dot = (thrust * ca.cos(alpha + ac.thrust_angle_rad) - drag - weight * ca.sin(theta)) / mass
    theta_dot = (thrust * ca.sin(alpha + ac.thrust_angle_rad) + lift - weight * ca.cos(theta)) / (mass * v)
    cm = cm_of(alpha, delta, q * (0.5 * ac.mean_chord_ft) / v)
    q_dot = cm * qbar_s * ac.mean_chord_ft / ac.iyy_slug_ft2
    rates = ca.vertcat(v * ca.cos(theta), v * ca.sin(theta), v_dot, theta_dot, q, q_dot, u)
    f = ca.Function("skijump", [z, u], [rates])
    out = ca.Function("outputs", [z], [ca.vertcat(alpha, qbar_s / weight, v_dot / G0_FT_S2, theta_dot)])
    return f, out


def _initial_guess(opti: ca.Opti, tr: Transcription, warm: WarmStart, x_scale, u_scale, case: OptimalCase):
    fr = warm.frame
    t = tr.mesh.fractions * warm.t_final_s
    src = fr["t_s"].to_numpy()
    cols = {X: fr["x_ft"], H: fr["h_ft"], V: kt_to_fps(fr["v_kt"]), THETA: fr["theta_deg"] * DEG,
            PSI: fr["psi_deg"] * DEG, QRATE: fr["q_deg_s"] * DEG, DELTA: fr["delta_deg"] * DEG}
    guess = np.vstack([np.interp(t, src, np.asarray(cols[i], dtype=float)) for i in range(7)])
    eff = case.flyout.aircraft.pitch.effector
    guess[DELTA] = np.clip(guess[DELTA], eff.delta_min_rad, eff.delta_max_rad)
    opti.set_initial(tr.scaled_states, guess / np.asarray(x_scale)[:, None])
    nodes = guess[DELTA, tr.mesh.nodes]
    rate = np.clip(np.diff(nodes) / (warm.t_final_s / tr.mesh.intervals), -eff.rate_max_rad_s, eff.rate_max_rad_s)
    opti.set_initial(tr.scaled_controls, rate[None, :] / u_scale[0])
    return guess


def solve_optimal(case: OptimalCase, warm: WarmStart | None = None) -> OptimalSolution:
    """The lowest exit airspeed of ``case`` over all effector histories within the effector's limits.

    Parameters
    ----------
    case : OptimalCase
    warm : WarmStart, optional
        The initial guess; by default ``warm_start(case)`` (the default controller at its launch speed).

    Returns
    -------
    OptimalSolution
        ``found`` False (with IPOPT's status) when IPOPT did not converge; speeds in kt.
    """
    warm = warm_start(case) if warm is None else warm
    flyout, ac = case.flyout, case.flyout.aircraft
    eff = ac.pitch.effector
    plant = Plant.of(flyout, case.runs(warm.v_exit_kt))
    q_trim = float(plant.q_trim[0])
    f, outputs = _dynamics(case, plant)
    v_scale = kt_to_fps(max(warm.v_exit_kt, 50.0))
    x_scale = [v_scale * warm.t_final_s, 50.0, v_scale, 0.2, 0.2, 0.2, 0.2]
    u_scale = [eff.rate_max_rad_s]
    opti = ca.Opti()
    tr = collocate(opti, f, x_scale, u_scale, warm.t_final_s, case.mesh)
    s, n_pts = tr.states, case.mesh.points
    out = outputs.map(n_pts)(s)
    alpha, q_nd, along_g, theta_dot = out[0, :], out[1, :], out[2, :], out[3, :]
    v0 = s[V, 0]
    sub = opti.subject_to
    sub(s[X, 0] == 0)
    sub(s[H, 0] == 0)
    sub(s[THETA, 0] == flyout.ramp_rad)
    sub(s[PSI, 0] == flyout.ramp_rad + flyout.alpha_exit_rad)
    sub(s[QRATE, 0] == flyout.q_exit_rad_s)
    sub(opti.bounded(eff.delta_min_rad, s[DELTA, :], eff.delta_max_rad))
    sub(opti.bounded(-1.0, tr.scaled_controls, 1.0))
    sub(opti.bounded(ac.aero.alpha_min_rad, alpha, case.alpha_limit_rad))
    sub(s[V, :] >= 0.1 * v_scale)
    sub(s[H, :] >= -flyout.exit_height_ft)
    if flyout.max_sink_ft == 0:
        sub(s[THETA, 1:] >= 0)
    else:
        h_max = opti.variable(1, n_pts)
        opti.set_initial(h_max, 0.0)
        sub(h_max[0] == 0)
        sub(h_max[1:] >= h_max[:-1])
        sub(h_max >= s[H, :])
        sub(s[H, :] >= h_max - flyout.max_sink_ft)
    # the end: the trim speed reached. With theta >= 0 throughout, its first crossing (a determined t_f); with
    # a sink allowed the aircraft may pass the trim speed still descending, so t_f is then any time past it
    sub(q_nd[-1] == q_trim if flyout.max_sink_ft == 0 else q_nd[-1] >= q_trim)
    sub(s[THETA, -1] >= 0)
    sub(theta_dot[-1] >= 0)
    sub(along_g[-1] >= 0)
    sub(opti.bounded(0.05, tr.scaled_t_final, flyout.t_max_s / warm.t_final_s))
    _initial_guess(opti, tr, warm, x_scale, u_scale, case)
    opti.set_initial(tr.scaled_t_final, 1.0)
    # With a sink allowed t_f is not determined by the end condition (any time past the trim speed serves):
    # a weight of 1e-7 on t_f picks the earliest and leaves V(0) unchanged to about 1e-7 relative.
    opti.minimize(v0 / v_scale + (0.0 if flyout.max_sink_ft == 0 else TF_WEIGHT * tr.scaled_t_final))
    opti.solver("ipopt", {"print_time": False},
                {"print_level": 0, "sb": "yes", "max_iter": case.max_iter, "tol": case.tol})
    start = time.perf_counter()
    try:
        sol = opti.solve()
        values = sol.value
    except RuntimeError:
        values = opti.debug.value
    elapsed = time.perf_counter() - start
    stats = opti.stats()
    status = str(stats.get("return_status", "unknown"))
    found = bool(stats.get("success", False)) and status == "Solve_Succeeded"
    states = np.asarray(values(s), dtype=float).reshape(7, n_pts)
    rates = np.asarray(values(tr.point_controls), dtype=float).reshape(1, -1)
    outs = np.asarray(values(out), dtype=float).reshape(4, n_pts)
    t_final = float(values(tr.t_final))
    frame = pd.DataFrame({
        "t_s": case.mesh.fractions * t_final, "x_ft": states[X], "h_ft": states[H], "v_kt": fps_to_kt(states[V]),
        "q_nd": outs[1], "theta_deg": states[THETA] / DEG, "alpha_deg": outs[0] / DEG, "psi_deg": states[PSI] / DEG,
        "q_deg_s": states[QRATE] / DEG, "delta_deg": states[DELTA] / DEG,
        "delta_rate_deg_s": np.append(rates[0, 0], rates[0]) / DEG,
    }, columns=list(HISTORY_COLUMNS))
    v_launch = float(fps_to_kt(states[V, 0])) if found else math.nan
    q_launch = float(outs[1, 0]) if found else math.nan
    return OptimalSolution(case, found, status in IPOPT_INFEASIBLE, status_words(status),
                           int(stats.get("iter_count", 0)), elapsed, v_launch, q_launch, t_final, frame, warm)

