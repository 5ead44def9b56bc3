"""The ground run: brake release, deck, ramp, to the last wheel off the ramp's edge.

A rigid body in the vertical plane (x, h, pitch), state rows X, H (CG, ft; X from the main wheels at
brake release, H above the deck), VX, VY (ft/s), PSI (pitch attitude, rad), Q (pitch rate, rad/s):

    m X'' = T cos(psi + alpha_e) - D cos(theta) - L sin(theta) + sum of gear forces (X)
    m H'' = T sin(psi + alpha_e) + L cos(theta) - D sin(theta) - W + sum of gear forces (H)
    I psi'' = C_m(alpha, delta, q c / 2V) qbar S c + sum of gear moments about the CG

with the aircraft's own lift, drag and pitching moment (ground effect ignored), thrust along the thrust
line through the CG, and the pitch effector held at a setting (stick fixed: the pilot's hands off, as on a
ski jump). Each gear unit (aircraft.gear) touches the surface at its contact point; its compression is the
vertical gap times cos(slope), d = (h_s(X_p) - H_p) cos(sigma) (the distance to the tangent at the wheel's
station; within d^2 kappa / 2 of the normal distance), and its force is load x (-grad d): normal to the
surface up to a tilt of d kappa (0.1 deg at d = 0.5 ft on a 300 ft radius), and exactly the gradient of
the strut's energy, so that with damping, friction, thrust and aerodynamics off the run conserves energy.
Rolling friction acts along the surface against the wheel's rolling speed. A wheel past the ramp's edge,
or above the surface, carries nothing; the step is landed on each wheel's crossing of the edge.

Two integrators: fixed-step RK4 over a batch of runs (one deck run each), and scipy's DOP853 with event
location (the reference). The run ends when the last wheel leaves the ramp (or every wheel is off the
surface once the main wheels are on the ramp: a lift-off before the edge); its state is the exit state.
"""

import functools
import math
from dataclasses import dataclass, field, fields

import numpy as np
from scipy.integrate import solve_ivp

from aircraft import Aircraft, ConstantThrust, InputError, Propulsion, checks
from aircraft.constants import DEG, G0_FT_S2, kt_to_fps
from aircraft.defaults import (
    GROUND_DECK_DT_S,
    GROUND_DT_S,
    GROUND_T_MAX_S,
    RHO_RANGE_SLUG_FT3,
    ROLL_SPEED_FPS,
    TW_MAX,
    V_EXIT_MAX_KT,
    WEIGHT_MAX_LB,
)
from aircraft.gear import spring_force_lb

from .ramp import RampProfile, Surface

X, H, VX, VY, PSI, Q = range(6)
N_STATE = 6
NOSE, MAIN = 0, 1
NEWTON_ITERATIONS = 50
DECK_REACH = 3.0  # long deck steps end this many of them (at the present speed) before the ramp
STATIC_TOL = 1e-11  # g and rad/s^2: the static equilibrium's residual (3.5e-7 lb on 35,000 lb)
V_MIN_FPS = 1e-9  # below this airspeed the pitch-damping term's 1/V is held (its moment is ~V, so ~0 there)

ENDS = ("exit", "lifted", "stopped", "timeout", "diverged")
"""How a ground run ends: the last wheel left the ramp's edge (exit); every wheel left the surface on the
ramp before the edge (lifted: it flew off the ramp); it rolled back or stopped before the edge (stopped);
not at the edge by the end of time (timeout); the state stopped being finite (diverged)."""
EXIT, LIFTED, STOPPED, TIMEOUT, DIVERGED = range(5)


@dataclass(frozen=True)
class GroundRun:
    """What a batch of ground runs shares: the aircraft (with its gear), the ramp, the effector setting held,
    the thrust model and the physics switched on (the checks switch terms off)."""

    aircraft: Aircraft
    profile: RampProfile
    elevator_rad: float = 0.0
    propulsion: Propulsion = field(default_factory=ConstantThrust)
    t_max_s: float = GROUND_T_MAX_S
    aero: bool = True
    thrust: bool = True
    damping: bool = True
    friction: bool = True

    def __post_init__(self):
        ac = self.aircraft
        if ac.gear is None:
            raise InputError(f"{ac.name} has no landing gear ([gear.nose] and [gear.main] in its aircraft file): "
                             "the ground run needs it")
        if ac.iyy_slug_ft2 is None:
            raise InputError(f"{ac.name} has no pitch inertia (mass.iyy_slug_ft2): the ground run needs it")
        if ac.pitch is not None:
            eff = ac.pitch.effector
            checks.angle("elevator_rad", self.elevator_rad, eff.delta_min_rad / DEG, eff.delta_max_rad / DEG)
        checks.number("t_max_s", self.t_max_s, 0.0, 600.0, low_open=True, unit="s")


@dataclass(frozen=True, eq=False)
class GroundCases:
    """Per-run inputs: deck run (ft), T/W, weight (lb), air density (slug/ft^3), speed at the start (ft/s;
    0 is brake release, from rest)."""

    deck_run_ft: np.ndarray
    tw: np.ndarray
    weight_lb: np.ndarray
    rho: np.ndarray
    v0_fps: np.ndarray = 0.0

    def __post_init__(self):
        n = np.size(self.deck_run_ft)
        for f in fields(self):
            object.__setattr__(self, f.name, np.broadcast_to(np.asarray(getattr(self, f.name), dtype=float),
                                                             (n,)).copy())
        checks.numbers("tw", self.tw, 0.0, TW_MAX)
        checks.numbers("weight_lb", self.weight_lb, 0.0, WEIGHT_MAX_LB, low_open=True, unit="lb")
        checks.numbers("density_slug_ft3", self.rho, *RHO_RANGE_SLUG_FT3, unit="slug/ft^3")
        checks.numbers("v0_kt", self.v0_fps, 0.0, V_EXIT_MAX_KT, unit="kt", scale=1.0 / kt_to_fps(1.0))

    def __len__(self):
        return self.deck_run_ft.size

    def take(self, idx) -> "GroundCases":
        return GroundCases(*(getattr(self, f.name)[idx] for f in fields(self)))


@dataclass(frozen=True, eq=False)
class Contact:
    """Each unit (rows NOSE, MAIN) at one state of every run: loads and geometry."""

    load_lb: np.ndarray  # whole unit, lb (>= 0)
    spring_lb: np.ndarray  # whole unit's spring force, lb
    compression_ft: np.ndarray  # d (<= 0: above the surface)
    stroke_ft: np.ndarray  # the oleo's stroke
    x_ft: np.ndarray  # X of the contact point, ft
    energy_ft_lb: np.ndarray  # strain energy of the unit's springs, ft lb


@dataclass(frozen=True, eq=False)
class Point:
    """Quantities at one state of every run (angles rad, speeds ft/s)."""

    v_fps: np.ndarray
    theta: np.ndarray
    alpha: np.ndarray
    contact: Contact


@dataclass(frozen=True, eq=False)
class _Units:
    """The two units' parameters as (2, 1) columns (row NOSE, MAIN), for one evaluation of both."""

    x: np.ndarray
    z: np.ndarray
    count: np.ndarray
    k: np.ndarray
    preload: np.ndarray
    stroke: np.ndarray
    compliance: np.ndarray
    damping: np.ndarray
    mu: np.ndarray

    @staticmethod
    @functools.cache
    def of(gear) -> "_Units":
        def col(f):
            return np.array([[float(f(u))] for u in gear.units])
        return _Units(col(lambda u: u.x_ft), col(lambda u: u.z_ft), col(lambda u: u.count),
                      col(lambda u: u.stiffness_lb_ft), col(lambda u: u.preload_lb), col(lambda u: u.stroke_ft),
                      col(lambda u: u.tyre_compliance_ft_lb), col(lambda u: u.damping_lb_s_ft),
                      col(lambda u: u.rolling_friction))


def rates(run: GroundRun, cases: GroundCases, surface: Surface, s: np.ndarray, on: np.ndarray,
          with_point: bool = False):
    """d(state)/dt (6, n) of every run; ``on`` (2, n): units not yet past the ramp's edge."""
    ac = run.aircraft
    g = _Units.of(ac.gear)
    mass = cases.weight_lb * (1.0 / G0_FT_S2)
    vx, vy, psi, q = s[VX], s[VY], s[PSI], s[Q]
    v2 = vx * vx + vy * vy
    v = np.sqrt(v2)
    moving = v > 0.0
    v_safe = np.where(moving, v, 1.0)
    cos_t, sin_t = np.where(moving, vx / v_safe, 1.0), np.where(moving, vy / v_safe, 0.0)
    theta = np.arctan2(vy, vx)
    alpha = psi - theta
    fx = 0.0
    fh = -cases.weight_lb
    moment = 0.0
    if run.thrust:
        thrust = run.propulsion.thrust_lb(cases.tw * cases.weight_lb, v)
        fx = fx + thrust * np.cos(psi + ac.thrust_angle_rad)
        fh = fh + thrust * np.sin(psi + ac.thrust_angle_rad)
    if run.aero:
        qbar_s = (0.5 * ac.wing_area_ft2) * cases.rho * v2
        cl, cd = ac.aero.coefficients(alpha)
        lift, drag = cl * qbar_s, cd * qbar_s
        fx = fx - drag * cos_t - lift * sin_t
        fh = fh + lift * cos_t - drag * sin_t
        if ac.pitch is not None:
            qhat = q * (0.5 * ac.mean_chord_ft) / np.maximum(v, V_MIN_FPS)
            moment = moment + qbar_s * ac.mean_chord_ft * ac.pitch.moment.cm(alpha, run.elevator_rad, qhat)
    cp, sp = np.cos(psi), np.sin(psi)
    rx, rh = g.x * cp + g.z * sp, g.x * sp - g.z * cp  # (2, n): contact points from the CG, earth axes
    xp, hp = s[X] + rx, s[H] + rh
    vxp, vhp = vx - q * rh, vy + q * rx
    h, h1, h2, present = surface.at(xp)
    cs = 1.0 / np.sqrt(1.0 + h1 * h1)
    gap = h - hp
    d = gap * cs
    dd_dx = h1 * cs - gap * h1 * h2 * (cs * cs * cs)
    touching = on & present & (d > 0.0)
    spring = np.where(touching, g.count * spring_force_lb(d, g.k, g.preload, g.stroke, g.compliance), 0.0)
    load = spring
    if run.damping:
        load = load + np.where(touching, g.count * g.damping * (dd_dx * vxp - cs * vhp), 0.0)
    load = np.maximum(load, 0.0)
    gx, gh = -dd_dx * load, cs * load
    if run.friction:
        v_roll = (vxp + h1 * vhp) * cs
        mu = g.mu * load * np.maximum(np.minimum(v_roll * (1.0 / ROLL_SPEED_FPS), 1.0), -1.0)
        gx, gh = gx - mu * cs, gh - mu * h1 * cs
    fx = fx + gx.sum(axis=0)
    fh = fh + gh.sum(axis=0)
    moment = moment + (rx * gh - rh * gx).sum(axis=0)
    out = np.empty_like(s)
    out[X], out[H], out[VX], out[VY] = vx, vy, fx / mass, fh / mass
    out[PSI], out[Q] = q, moment * (1.0 / ac.iyy_slug_ft2)
    if not with_point:
        return out, None
    units = ac.gear.units
    strokes = np.where(touching, np.vstack([u.stroke_of(spring[i] / u.count) for i, u in enumerate(units)]), 0.0)
    energies = np.where(touching, np.vstack([u.count * u.spring_energy_ft_lb(d[i]) for i, u in enumerate(units)]),
                        0.0)
    comps = np.where(on & present, d, -np.inf)
    return out, Point(v, theta, alpha, Contact(load, spring, comps, strokes, xp, energies))


def energy_ft_lb(run: GroundRun, cases: GroundCases, s: np.ndarray, point: Point) -> np.ndarray:
    """Kinetic, potential and strain energy of every run, ft lb (what a conservative run keeps)."""
    mass = cases.weight_lb / G0_FT_S2
    kinetic = 0.5 * mass * (s[VX] ** 2 + s[VY] ** 2) + 0.5 * run.aircraft.iyy_slug_ft2 * s[Q] ** 2
    return kinetic + cases.weight_lb * s[H] + point.contact.energy_ft_lb.sum(axis=0)


def static_state(run: GroundRun, weight_lb: float) -> tuple[float, float]:
    """(H, psi) at rest on the deck under the weight alone (no thrust, no air): the gear's equilibrium."""
    ac = run.aircraft
    g = ac.gear
    still = GroundRun(ac, run.profile, run.elevator_rad, run.propulsion, run.t_max_s, False, False, False, False)
    cases = GroundCases(np.array([1e3]), 0.0, weight_lb, RHO_RANGE_SLUG_FT3[1])
    surface = Surface(run.profile, cases.deck_run_ft)
    on = np.ones((2, 1), dtype=bool)
    nose, main = g.static_split_lb(weight_lb)
    d_n = g.nose.compression_at(nose / g.nose.count)
    d_m = g.main.compression_at(main / g.main.count)
    # first guess: each unit compressed by its share of the weight, small angles
    psi0 = ((g.nose.z_ft - d_n) - (g.main.z_ft - d_m)) / (g.nose.x_ft - g.main.x_ft)
    h0 = g.nose.z_ft - g.nose.x_ft * psi0 - d_n

    def residual(y):
        st = np.array([[0.0], [y[0]], [0.0], [0.0], [y[1]], [0.0]])
        d, _ = rates(still, cases, surface, st, on)
        return [d[VY, 0] / G0_FT_S2, d[Q, 0]]

    y = np.array([h0, psi0])
    for _ in range(NEWTON_ITERATIONS):  # Newton's method with a central-difference Jacobian
        r = np.asarray(residual(y))
        if np.max(np.abs(r)) <= STATIC_TOL:
            return float(y[0]), float(y[1])
        jac = np.empty((2, 2))
        for k, step in enumerate((1e-7, 1e-9)):
            e = np.zeros(2)
            e[k] = step
            jac[:, k] = (np.asarray(residual(y + e)) - np.asarray(residual(y - e))) / (2 * step)
        y = y - np.linalg.solve(jac, r)
    raise InputError(f"{ac.name}: no static equilibrium of the gear on the deck at {weight_lb:,.0f} lb "
                     f"(residual {np.max(np.abs(residual(y))):.3g} g after {NEWTON_ITERATIONS} Newton steps)")


def initial_state(run: GroundRun, cases: GroundCases) -> np.ndarray:
    """At rest (or at the start speed) on the deck in the gear's static equilibrium, the main wheels at X = 0."""
    n = len(cases)
    s = np.zeros((N_STATE, n))
    main = run.aircraft.gear.main
    for w in np.unique(cases.weight_lb):
        h, psi = static_state(run, float(w))
        k = cases.weight_lb == w
        s[X, k] = -(main.x_ft * math.cos(psi) + main.z_ft * math.sin(psi))
        s[H, k], s[PSI, k] = h, psi
    s[VX] = cases.v0_fps
    return s


@dataclass(frozen=True, eq=False)
class GroundResult:
    """What a batch of ground runs gave, one element per run (angles rad, lengths ft, loads lb)."""

    run: GroundRun
    cases: GroundCases
    end: np.ndarray  # index into ENDS
    t_end_s: np.ndarray
    state: np.ndarray  # (6, n) at the end: the exit state
    static_lb: np.ndarray  # (2, n) static load of nose and main (the weight split by the CG)
    peak_lb: np.ndarray  # (2, n)
    peak_x_ft: np.ndarray  # (2, n): X of the unit's contact point at its peak
    peak_t_s: np.ndarray  # (2, n)
    max_stroke_ft: np.ndarray  # (2, n)
    released_ft_lb: np.ndarray  # strain energy carried off by wheels leaving the edge compressed
    histories: dict
    method: str

    def exit_summary(self, i: int = 0) -> dict:
        """Run i's exit state and loads, units in the names (degrees at this edge)."""
        s = self.state[:, i]
        v = math.hypot(s[VX], s[VY])
        theta = math.atan2(s[VY], s[VX])
        static = self.static_lb[:, i]
        deck = float(self.cases.deck_run_ft[i])
        return {
            "ground_end": ENDS[int(self.end[i])], "deck_run_ft": deck, "t_ground_s": float(self.t_end_s[i]),
            "v_exit_kt": v / kt_to_fps(1.0), "theta_exit_deg": theta / DEG, "psi_exit_deg": s[PSI] / DEG,
            "alpha_exit_deg": (s[PSI] - theta) / DEG, "q_exit_deg_s": s[Q] / DEG,
            "x_exit_ft": float(s[X]), "h_exit_ft": float(s[H]),
            "static_nose_load_lb": float(static[NOSE]), "static_main_load_lb": float(static[MAIN]),
            "peak_nose_load_lb": float(self.peak_lb[NOSE, i]), "peak_main_load_lb": float(self.peak_lb[MAIN, i]),
            "peak_load_ratio_nose": float(self.peak_lb[NOSE, i] / static[NOSE]),
            "peak_load_ratio_main": float(self.peak_lb[MAIN, i] / static[MAIN]),
            "peak_nose_ramp_ft": float(self.peak_x_ft[NOSE, i] - deck),
            "peak_main_ramp_ft": float(self.peak_x_ft[MAIN, i] - deck),
            "peak_nose_t_s": float(self.peak_t_s[NOSE, i]), "peak_main_t_s": float(self.peak_t_s[MAIN, i]),
            "max_nose_stroke_ft": float(self.max_stroke_ft[NOSE, i]),
            "max_main_stroke_ft": float(self.max_stroke_ft[MAIN, i]),
            "nose_bottomed": bool(self.max_stroke_ft[NOSE, i] >= self.run.aircraft.gear.nose.stroke_ft),
            "main_bottomed": bool(self.max_stroke_ft[MAIN, i] >= self.run.aircraft.gear.main.stroke_ft),
        }


HISTORY_COLUMNS = ("t_s", "x_ft", "h_ft", "v_kt", "theta_deg", "alpha_deg", "psi_deg", "q_deg_s",
                   "nose_load_lb", "main_load_lb", "nose_load_ratio", "main_load_ratio", "nose_stroke_ft",
                   "main_stroke_ft", "nose_x_ft", "main_x_ft", "energy_ft_lb")


def history_rows(run, cases, t, s, p: Point, static, released) -> np.ndarray:
    """Rows of HISTORY_COLUMNS; ``energy_ft_lb`` is kinetic + potential + strain + ``released`` (the strain
    energy wheels carried off the edge so far): what a run without losses keeps."""
    c = p.contact
    return np.column_stack([
        np.broadcast_to(t, s[X].shape), s[X], s[H], p.v_fps / kt_to_fps(1.0), p.theta / DEG, p.alpha / DEG,
        s[PSI] / DEG, s[Q] / DEG, c.load_lb[NOSE], c.load_lb[MAIN], c.load_lb[NOSE] / static[NOSE],
        c.load_lb[MAIN] / static[MAIN], c.stroke_ft[NOSE], c.stroke_ft[MAIN], c.x_ft[NOSE], c.x_ft[MAIN],
        energy_ft_lb(run, cases, s, p) + released])


def _static_loads(run, cases):
    return np.array([run.aircraft.gear.static_split_lb(w) for w in cases.weight_lb]).T


class _Tracker:
    """Peaks, ends and histories of a batch, fed one sample of every run at a time."""

    def __init__(self, run, cases, record):
        n = len(cases)
        self.run, self.cases = run, cases
        self.static = _static_loads(run, cases)
        self.peak, self.peak_x, self.peak_t = np.zeros((2, n)), np.full((2, n), np.nan), np.full((2, n), np.nan)
        self.stroke = np.zeros((2, n))
        self.record = {int(i): [] for i in record}
        self.released = np.zeros(n)  # strain energy carried off the edge so far, ft lb

    def histories(self):
        import pandas as pd
        return {i: pd.DataFrame(np.vstack(rows), columns=HISTORY_COLUMNS) for i, rows in self.record.items() if rows}


def _take_point(p: Point, i) -> Point:
    c = p.contact
    return Point(p.v_fps[[i]], p.theta[[i]], p.alpha[[i]],
                 Contact(*(getattr(c, f.name)[:, [i]] for f in fields(Contact))))


def _ended(run, surface, s, p: Point, on, t):
    """Each run's end (index into ENDS), or -1 while it goes on."""
    finite = np.all(np.isfinite(s), axis=0)
    main_on_ramp = p.contact.x_ft[MAIN] > surface.deck_run_ft
    end = np.full(s.shape[1], -1)
    end = np.where(~on.any(axis=0), EXIT, end)
    end = np.where((end < 0) & main_on_ramp & np.all(p.contact.compression_ft <= 0.0, axis=0) & (t > 0), LIFTED, end)
    end = np.where((end < 0) & (t > 0) & (s[VX] <= 0.0), STOPPED, end)
    end = np.where((end < 0) & (t >= run.t_max_s - 1e-12), TIMEOUT, end)
    return np.where(finite, end, DIVERGED)


def _edge_time(run, surface, s, d1, on):
    """(2, n): time for each unit still on to reach the ramp's edge at its present velocity and acceleration
    (inf if it does not get there)."""
    g = _Units.of(run.aircraft.gear)
    psi, q, qdot = s[PSI], s[Q], d1[Q]
    cp, sp = np.cos(psi), np.sin(psi)
    rx, rh = g.x * cp + g.z * sp, g.x * sp - g.z * cp
    gap = surface.edge_x_ft - (s[X] + rx)
    vel = s[VX] - q * rh
    acc = d1[VX] - qdot * rh - q * q * rx
    disc = np.maximum(vel * vel + 2.0 * acc * gap, 0.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = 2.0 * gap / (vel + np.sqrt(disc))
    return np.where(on & (gap >= 0.0) & (vel > 0.0) & np.isfinite(t) & (t >= 0.0), t, np.inf)


def run_rk4(run: GroundRun, cases: GroundCases, dt: float = GROUND_DT_S, record=(),
            deck_dt: float | None = None) -> GroundResult:
    """Every run from brake release (or its start speed) to its end, classical RK4 at step ``dt`` (s), each
    run's step shortened to land on its wheels' crossings of the ramp's edge. On the flat deck, until the
    leading wheel comes within DECK_REACH steps of the ramp, the step is ``deck_dt`` (default GROUND_DECK_DT_S,
    never below ``dt``): the struts there only settle after brake release."""
    checks.time_step(dt, run.t_max_s)
    deck_dt = max(dt, GROUND_DECK_DT_S if deck_dt is None else deck_dt)
    checks.time_step(deck_dt, run.t_max_s)
    n = len(cases)
    surface = Surface(run.profile, cases.deck_run_ft)
    s = initial_state(run, cases)
    on = np.ones((2, n), dtype=bool)
    t = np.zeros(n)
    tracker = _Tracker(run, cases, record)
    end = np.full(n, -1)
    t_end = np.full(n, np.nan)
    final = np.full((N_STATE, n), np.nan)
    released = tracker.released
    act = np.arange(n)
    cs, sf = cases, surface
    while act.size:
        d1, p = rates(run, cs, sf, s, on, with_point=True)
        tracker_observe(tracker, act, t, s, p)
        now = _ended(run, sf, s, p, on, t)
        gone = now >= 0
        if gone.any():
            idx = act[gone]
            end[idx], t_end[idx], final[:, idx] = now[gone], t[gone], s[:, gone]
            keep = ~gone
            act, s, on, t, d1 = act[keep], s[:, keep], on[:, keep], t[keep], d1[:, keep]
            cs, sf = cases.take(act), Surface(run.profile, cases.deck_run_ft[act])
            if not act.size:
                break
        edge = _edge_time(run, sf, s, d1, on)
        # the long step on the flat deck, until the leading wheel is within reach of the ramp
        lead_x = s[X] + np.max(_Units.of(run.aircraft.gear).x) * np.cos(s[PSI]) + 1.0
        on_deck = lead_x + DECK_REACH * deck_dt * np.maximum(s[VX], 1.0) < sf.deck_run_ft
        h = np.minimum(np.minimum(np.where(on_deck, deck_dt, dt), run.t_max_s - t), edge.min(axis=0))
        crossing = edge <= h[None, :]
        d2, _ = rates(run, cs, sf, s + (0.5 * h) * d1, on)
        d3, _ = rates(run, cs, sf, s + (0.5 * h) * d2, on)
        d4, _ = rates(run, cs, sf, s + h * d3, on)
        s = s + (h / 6.0) * (d1 + 2.0 * (d2 + d3) + d4)
        t = t + h
        if crossing.any():  # the loads just before a wheel leaves the edge, then the wheel goes
            _, pc = rates(run, cs, sf, s, on, with_point=True)
            tracker_observe(tracker, act, t, s, pc)
            released[act] += np.where(crossing, pc.contact.energy_ft_lb, 0.0).sum(axis=0)
            on = on & ~crossing
    return GroundResult(run, cases, end, t_end, final, tracker.static, tracker.peak, tracker.peak_x,
                        tracker.peak_t, tracker.stroke, released, tracker.histories(), "rk4")


def tracker_observe(tracker: _Tracker, act, t, s, p: Point):
    """Feed the tracker the active runs ``act`` (it holds every run of the batch)."""
    c = p.contact
    full = np.zeros((2, tracker.peak.shape[1]))
    load, x, stroke = full.copy(), np.full_like(full, np.nan), full.copy()
    load[:, act], x[:, act], stroke[:, act] = c.load_lb, c.x_ft, c.stroke_ft
    higher = load > tracker.peak
    tt = np.zeros(tracker.peak.shape[1])
    tt[act] = t
    tracker.peak = np.where(higher, load, tracker.peak)
    tracker.peak_x = np.where(higher, x, tracker.peak_x)
    tracker.peak_t = np.where(higher, tt[None, :], tracker.peak_t)
    tracker.stroke = np.maximum(tracker.stroke, stroke)
    for i, rows in tracker.record.items():
        j = np.searchsorted(act, i)
        if j < act.size and act[j] == i:
            rows.append(history_rows(tracker.run, tracker.cases.take([i]), t[j], s[:, [j]], _take_point(p, j),
                                     tracker.static[:, [i]], tracker.released[i])[0])


RTOL, ATOL = 1e-11, 1e-10
MAX_SEGMENTS = 50  # solve_ivp segments of one run (two edge crossings and a few bounces on the deck)
SAMPLE_S = 1e-3


class _Segmented:
    """One run flown by solve_ivp segment after segment, with the units still on the ramp fixed per segment."""

    def __init__(self, run: GroundRun, one: GroundCases):
        self.run, self.one = run, one
        self.surface = Surface(run.profile, one.deck_run_ft)
        self.on = np.ones((2, 1), dtype=bool)

    def fun(self, t, y):
        return rates(self.run, self.one, self.surface, y.reshape(-1, 1), self.on)[0][:, 0]

    def point(self, y) -> Point:
        y = np.asarray(y, dtype=float).reshape(N_STATE, -1)
        return rates(self.run, self.one, self.surface, y, np.broadcast_to(self.on, (2, y.shape[1])),
                     with_point=True)[1]

    def edge(self, k):
        def event(t, y):
            if not self.on[k, 0]:  # already past the edge: this event no longer fires
                return -1.0
            return float(self.point(y).contact.x_ft[k, 0] - self.surface.edge_x_ft[0])
        event.terminal, event.direction = True, 1.0
        return event

    def airborne(self, t, y):
        c = self.point(y).contact
        return float(np.max(np.where(self.on[:, 0], c.compression_ft[:, 0], -1.0)))

    airborne.terminal, airborne.direction = True, -1.0


def run_dop853(run: GroundRun, cases: GroundCases, rtol: float = RTOL, atol: float = ATOL, record=(),
               max_step_s: float = 0.05) -> GroundResult:
    """Each run with DOP853 (solve_ivp), segment after segment: each wheel's crossing of the edge and each
    lift-off from the surface located as events; peaks from the dense solution every SAMPLE_S."""
    n = len(cases)
    s0 = initial_state(run, cases)
    tracker = _Tracker(run, cases, record)
    end, t_end = np.full(n, -1), np.full(n, np.nan)
    final = np.full((N_STATE, n), np.nan)
    released = tracker.released
    for i in range(n):
        seg = _Segmented(run, cases.take([i]))
        t0, y0 = 0.0, s0[:, i]
        for _ in range(MAX_SEGMENTS):
            sol = solve_ivp(seg.fun, (t0, run.t_max_s), y0, method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                            events=[seg.edge(0), seg.edge(1), seg.airborne], max_step=max_step_s)
            ts = np.unique(np.append(np.arange(t0, sol.t[-1], SAMPLE_S), sol.t[-1]))
            ys = sol.sol(ts)
            tracker_observe_series(tracker, i, ts, ys, seg.point(ys))
            t0, y0 = float(sol.t[-1]), sol.y[:, -1]
            if sol.status != 1:
                end[i] = TIMEOUT if sol.status == 0 else DIVERGED
                break
            fired = [k for k in range(3) if sol.t_events[k].size]
            if fired[0] < 2:  # a wheel at the edge: it leaves, with the strain energy it held
                released[i] += float(seg.point(y0).contact.energy_ft_lb[fired[0], 0])
                seg.on[fired[0], 0] = False
                if not seg.on.any():
                    end[i] = EXIT
                    break
                continue
            if seg.point(y0).contact.x_ft[MAIN, 0] > seg.surface.deck_run_ft[0]:
                end[i] = LIFTED
                break
            # a bounce on the deck before the ramp: go on
        else:
            end[i] = DIVERGED
        t_end[i], final[:, i] = t0, y0
    return GroundResult(run, cases, end, t_end, final, tracker.static, tracker.peak, tracker.peak_x,
                        tracker.peak_t, tracker.stroke, released, tracker.histories(), "dop853")


def tracker_observe_series(tracker: _Tracker, i: int, ts, ys, pts: Point):
    c = pts.contact
    k = np.argmax(c.load_lb, axis=1)
    for u in range(2):
        j = k[u]
        if c.load_lb[u, j] > tracker.peak[u, i]:
            tracker.peak[u, i], tracker.peak_x[u, i], tracker.peak_t[u, i] = c.load_lb[u, j], c.x_ft[u, j], ts[j]
    tracker.stroke[:, i] = np.maximum(tracker.stroke[:, i], c.stroke_ft.max(axis=1))
    if i in tracker.record:
        rows = history_rows(tracker.run, tracker.cases.take(np.zeros(ts.size, dtype=int)), ts, ys, pts,
                            np.repeat(tracker.static[:, [i]], ts.size, axis=1), tracker.released[i])
        tracker.record[i].extend(list(rows))


def run_ground(run: GroundRun, cases: GroundCases, method: str = "rk4", dt: float = GROUND_DT_S,
               record=()) -> GroundResult:
    """The ground runs of a batch with RK4 (step ``dt``, s) or DOP853."""
    if method == "rk4":
        return run_rk4(run, cases, dt, record)
    if method == "dop853":
        return run_dop853(run, cases, record=record)
    raise InputError(f"integrator {method!r}: allowed rk4, dop853")


__all__ = ["ENDS", "GroundCases", "GroundResult", "GroundRun", "HISTORY_COLUMNS", "energy_ft_lb", "initial_state",
           "rates", "run_dop853", "run_ground", "run_rk4", "static_state"]
