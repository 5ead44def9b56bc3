"""Fly a ``sim.Flyout`` in JSBSim: the generated model integrated by JSBSim, the pitch loop closed from Python.

Each JSBSim step (dt) the state is read back from JSBSim (attitude, pitch rate, velocity, position), the
controller's effector command is computed by ``sim.dynamics.rates`` itself (the same nonlinear dynamic
inversion, the same law, the same code as ``sim/``), and the effector lag with its travel and rate limits is
advanced over the step in closed form with that command held (the exact solution of sim's
delta' = clip((delta_cmd - delta) / tau, -rate, rate) for a constant command). The new position is written
to the model before the step, so JSBSim computes the forces of each state with the effector position of that
time; the thrust is written likewise (the aircraft's propulsion model at the step's airspeed). What differs
from ``sim/`` is JSBSim's integration at its dt and the command held over a step (a delay of dt/2 in the
loop): both vanish as dt -> 0, and the cross-check measures how fast.

The ideal controller (``sim.Ideal``) is flown for laws that hold an attitude (constant psi), by the model's
exact attitude hold (``pitch="hold"``). A law that sets the effector (stick fixed, scheduled; flown with
``sim.HeldEffector``, no controller) is written into the model (``model_xml(..., effector=law)``): the
setting is written once before the run, or the schedule is evaluated by JSBSim from its own Q; nothing is
written to the effector during the run, so only JSBSim's integration differs from ``sim/``.

Several fly-outs advance together, one JSBSim instance each, so the controller's numpy work is shared; a
search reuses its instances from round to round (``SessionPool``). Every step's samples go to ``sim``'s
fly-out monitor (the same outcome rules as every engine), and the launch speed is found by the project's one
search (``qdomain.search.lowest_passing``) on the same pass margin (``sim.monitor.pass_margin``).
"""

import math
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Atmosphere, InputError
from aircraft.constants import DEG, fps_to_kt
from qdomain import Bracketing, ConstantPitch, lowest_passing
from sim import Criteria, Flyout, FlyoutMonitor, Ideal, Metrics, Outcome, Runs, Sample, fly_dop853, pass_margin
from sim.dynamics import DELTA, PSI, QRATE, VX, VY, H, Plant, X, initial_state, rates

from .model import DELTA_PROPERTY, PSI_CMD_PROPERTY, THRUST_PROPERTY, Planet, effector_property
from .session import JsbsimError, ModelFiles, Session, constant_atmosphere, write_aircraft

DT_S = 1.0 / 120.0
"""JSBSim's default step, s."""

GROUND_BELOW_FT = 1000.0  # the terrain this far below the ramp exit: no contact, no ground effect

PITCH_DYNAMICS_INTEGRATORS = (("rate/rotational", 3), ("position/rotational", 3))
"""For the laws that set the effector (the aircraft's own pitch dynamics, no controller): Adams-Bashforth 2
(JSBSim's code 3) for the angular rates and the attitude instead of JSBSim's default rectangular Euler. With
Euler, JSBSim's stick-fixed launch speed is first order in its step (F-15 at -15 deg, 3 deg/s: +5.4e-4 at
1/120 s, +2.7e-4 at 1/240 s against the Q domain); with AB2, -3.2e-6 and -1.3e-6 (validation/notes/jsbsim.md)."""

JSBSIM_INTEGRATORS = {"rate/rotational": 1, "rate/translational": 3, "position/rotational": 1,
                      "position/translational": 4}
"""What JSBSim 1.3.3 integrates with unless told otherwise (measured, simulation/integrator/*): rectangular
Euler for the angular rates and the attitude, Adams-Bashforth 2 for the velocities, 3 for the position."""

HISTORY_COLUMNS = ("t_s", "x_ft", "h_ft", "v_kt", "q_nd", "theta_deg", "alpha_deg", "psi_deg", "q_deg_s",
                   "delta_deg", "delta_cmd_deg")


@dataclass(frozen=True)
class JsbsimSetup:
    """How JSBSim flies: step (s), planet, the air held at the run's density (as sim's) or JSBSim's standard
    atmosphere varying with height, integrators (None: JSBSim's defaults), and whether JSBSim may print."""

    dt_s: float = DT_S
    planet: Planet = field(default_factory=Planet.flat)
    constant_density: bool = True
    integrators: tuple[tuple[str, int], ...] | None = None  # e.g. (("rate/rotational", 5),): JSBSim's codes
    verbose: bool = False

    @classmethod
    def of(cls, flyout: Flyout, dt_s: float = DT_S, verbose: bool = False, **options) -> "JsbsimSetup":
        """The setup a fly-out is flown with: JSBSim's default integrators, except for a law that sets the
        effector (no controller: the aircraft's own pitch dynamics), PITCH_DYNAMICS_INTEGRATORS; ``options``:
        the other fields (``integrators`` given: those, None being JSBSim's defaults)."""
        options.setdefault("integrators", PITCH_DYNAMICS_INTEGRATORS if open_loop(flyout) else None)
        return cls(dt_s=dt_s, verbose=verbose, **options)

    def describe(self) -> dict:
        return {"dt_s": self.dt_s, "planet": self.planet.name, "planet_radius_ft": self.planet.radius_ft,
                "gravity_ft_s2": self.planet.surface_gravity_ft_s2, "constant_density": self.constant_density,
                "integrators": {**JSBSIM_INTEGRATORS, **dict(self.integrators or ())}}


@dataclass(frozen=True, eq=False)
class JsbsimFlight:
    """One JSBSim fly-out: its metrics (``sim.Metrics`` of one run, from sim's fly-out monitor), the JSBSim
    steps flown and, when recorded, its history (HISTORY_COLUMNS, units in the names)."""

    v_exit_kt: float
    metrics: Metrics
    steps: int
    history: pd.DataFrame | None = None

    @property
    def outcome(self) -> Outcome:
        return Outcome(int(self.metrics.outcome[0]))

    @property
    def min_theta_rad(self) -> float:
        return float(self.metrics.min_theta_rad[0])

    @property
    def sink_ft(self) -> float:
        return float(self.metrics.sink_ft[0])

    @property
    def max_alpha_rad(self) -> float:
        return float(self.metrics.max_alpha_rad[0])

    @property
    def t_trim_s(self) -> float:
        return float(self.metrics.t_trim_s[0])

    @property
    def t_end_s(self) -> float:
        return float(self.metrics.t_end_s[0])

    @property
    def saturation_s(self) -> float:
        return float(self.metrics.saturation_s[0])


def actuator_step(delta, cmd, dt, tau, rate):
    """Effector position after dt of delta' = clip((cmd - delta) / tau, -rate, rate) with cmd constant
    (elementwise): first at the rate limit while |cmd - delta| > rate tau, then exponentially."""
    e0 = cmd - delta
    sign = np.sign(e0)
    limited = np.abs(e0) > rate * tau
    t_lim = np.where(limited, (np.abs(e0) - rate * tau) / rate, 0.0)  # time spent at the rate limit
    still = limited & (t_lim >= dt)
    e_start = np.where(limited, sign * rate * tau, e0)  # error when the exponential phase begins
    e_end = e_start * np.exp(-np.maximum(dt - t_lim, 0.0) / tau)
    return np.where(still, delta + sign * rate * dt, cmd - e_end)


def _initial_conditions(flyout: Flyout, v_fps: float, h_ft: float) -> dict:
    return {"ic/terrain-elevation-ft": h_ft - GROUND_BELOW_FT, "ic/h-sl-ft": h_ft, "ic/lat-gc-rad": 0.0,
            "ic/long-gc-rad": 0.0, "ic/psi-true-rad": 0.0, "ic/phi-rad": 0.0, "ic/beta-rad": 0.0,
            "ic/vt-fps": v_fps, "ic/gamma-rad": flyout.ramp_rad, "ic/alpha-rad": flyout.alpha_exit_rad,
            "ic/p-rad_sec": 0.0, "ic/q-rad_sec": flyout.q_exit_rad_s, "ic/r-rad_sec": 0.0}


STATE_PROPERTIES = ("position/lat-gc-rad", "position/h-sl-ft", "velocities/v-north-fps", "velocities/v-down-fps",
                    "attitude/theta-rad", "velocities/q-rad_sec")


class SessionPool:
    """JSBSim instances kept between the fly-outs of a search (a launch-speed search flies a model 20-30 times):
    ``take`` gives instances of a model at a setup, to be initialised anew (``open_sessions`` sets every
    initial condition and input each time), ``give`` puts them back. Not thread-safe, as JSBSim."""

    def __init__(self):
        self._free: dict = {}
        self.created = 0

    def take(self, files: ModelFiles, setup: "JsbsimSetup", n: int) -> list[Session]:
        free = self._free.setdefault((files, setup), [])
        out = []
        for _ in range(n):
            if free:
                out.append(free.pop())
                continue
            ses = Session(files, setup.dt_s, setup.verbose)
            ses.pool_key = (files, setup)
            self.created += 1
            out.append(ses)
        return out

    def give(self, sessions: list[Session]) -> None:
        for ses in sessions:
            self._free[ses.pool_key].append(ses)


def open_sessions(flyout: Flyout, runs: Runs, setup: JsbsimSetup, files: ModelFiles,
                  atmosphere: Atmosphere, pool: SessionPool | None = None) -> list[Session]:
    """One initialised JSBSim instance per run, at the ramp exit, with the effector at sim's first command
    (for a law that sets the effector: where the law puts it at the exit). ``pool``: instances to reuse."""
    plant = Plant.of(flyout, runs)
    s0 = initial_state(flyout, plant)
    made = pool.take(files, setup, len(runs)) if pool is not None else \
        [Session(files, setup.dt_s, setup.verbose) for _ in range(len(runs))]
    for j, ses in enumerate(made):
        for name, value in setup.integrators or ():
            ses.set(f"simulation/integrator/{name}", value)
        if setup.constant_density:
            constant_atmosphere(ses, float(runs.rho[j]))
        ses.set_many(_initial_conditions(flyout, float(runs.v_exit_fps[j]), atmosphere.altitude_ft))
        ses.set(THRUST_PROPERTY, float(flyout.propulsion.thrust_lb(runs.thrust_lb[j], runs.v_exit_fps[j])))
        ses.set(DELTA_PROPERTY, 0.0 if flyout.ideal else float(s0[DELTA, j]))
        if flyout.ideal:
            ses.set(PSI_CMD_PROPERTY, flyout.law.held_attitude(flyout.ramp_rad))
        ses.run_ic()
        _check_start(ses, flyout, float(runs.v_exit_fps[j]))
    return made


def _check_start(ses: Session, flyout: Flyout, v_fps: float) -> None:
    """JSBSim's initial state is the ramp exit (its IC solver could otherwise quietly differ)."""
    got = {"velocities/vt-fps": (ses.get("velocities/vt-fps"), v_fps, 1e-9 * v_fps),
           "flight-path/gamma-rad": (ses.get("flight-path/gamma-rad"), flyout.ramp_rad, 1e-9),
           "attitude/theta-rad": (ses.get("attitude/theta-rad"), flyout.ramp_rad + flyout.alpha_exit_rad, 1e-9),
           "velocities/q-rad_sec": (ses.get("velocities/q-rad_sec"), flyout.q_exit_rad_s, 1e-12)}
    for name, (value, want, tol) in got.items():
        if not abs(value - want) <= tol:
            raise JsbsimError(f"JSBSim model {ses.model}: run_ic gave {name} = {value!r}, not {want!r}")


def open_loop(flyout: Flyout) -> bool:
    """The law sets the effector and no controller flies (``sim.HeldEffector``): the model holds the effector."""
    return bool(getattr(flyout.controller, "open_loop", False))


def model_files(flyout: Flyout, planet: Planet) -> ModelFiles:
    """The generated model a fly-out flies: the exact attitude hold for the ideal controller; else the
    aircraft's pitch model, with the law's effector written into it when the law sets the effector."""
    if flyout.ideal:
        return write_aircraft(flyout.aircraft, planet, "hold")
    return write_aircraft(flyout.aircraft, planet, "model", effector=flyout.law if open_loop(flyout) else None)


def fly(flyout: Flyout, v_exit_kt, tw: float, setup: JsbsimSetup | None = None, record: bool = False,
        weight_lb: float | None = None, atmosphere: Atmosphere = SEA_LEVEL,
        files: ModelFiles | None = None, pool: SessionPool | None = None) -> list[JsbsimFlight]:
    """Fly ``flyout`` in JSBSim at each exit speed (kt), at T/W ``tw``; all together, one instance each.
    ``setup``: default ``JsbsimSetup.of(flyout)``; ``files``: a model already written (default:
    ``model_files`` of the fly-out); ``pool``: JSBSim instances to reuse (and to return them to)."""
    setup = JsbsimSetup.of(flyout) if setup is None else setup
    if flyout.ideal and flyout.law.held_attitude(flyout.ramp_rad) is None:
        raise InputError(f"the ideal controller is flown in JSBSim for laws that hold an attitude (an exact "
                         f"attitude hold), not for {flyout.law.name}; use the default controller")
    runs = Runs.nominal(flyout, v_exit_kt, tw, weight_lb, atmosphere)
    files = files or model_files(flyout, setup.planet)
    sessions = open_sessions(flyout, runs, setup, files, atmosphere, pool)
    flights = _advance(flyout, runs, setup, sessions, atmosphere.altitude_ft, record)
    if pool is not None:
        pool.give(sessions)
    return flights


def _advance(flyout, runs, setup, sessions, h0_ft, record):
    ac, dt, n = flyout.aircraft, setup.dt_s, len(runs)
    plant = Plant.of(flyout, runs)
    radius = setup.planet.radius_ft + h0_ft
    held = open_loop(flyout)  # the model holds the effector: nothing computed or written for it here
    closed = not (flyout.ideal or held)  # sim's controller, closed from here every step
    eff = ac.pitch.effector if closed else None
    tau = flyout.controller.actuator_tau_s if closed else None
    effector_at = effector_property(flyout.law) if held else DELTA_PROPERTY
    delta = np.array([s.get(DELTA_PROPERTY) for s in sessions])
    lat0 = np.array([s.get("position/lat-gc-rad") for s in sessions])
    steps = int(math.ceil(flyout.t_max_s / dt - 1e-9))
    monitor = FlyoutMonitor(plant.q_trim, plant.trim_along_g, Criteria.of(flyout))
    met, flown = Metrics.empty(n), np.zeros(n, dtype=int)
    act, sub = np.arange(n), plant  # the runs still flying and their per-run constants
    rows = [[] for _ in range(n)] if record else None
    for k in range(steps + 1):
        raw = np.array([[sessions[j].get(p) for p in STATE_PROPERTIES] for j in act]).T
        for c, j in enumerate(act):
            if not np.all(np.isfinite(raw[:, c])):
                sessions[j].diverged(dict(zip(STATE_PROPERTIES, raw[:, c], strict=True)))
        s = np.empty((7, act.size))
        s[X] = (raw[0] - lat0[act]) * radius
        s[H] = raw[1] - h0_ft
        s[VX], s[VY] = raw[2], -raw[3]
        s[PSI], s[QRATE] = raw[4], raw[5]
        s[DELTA] = [sessions[j].get(effector_at) for j in act] if held and record else delta[act]
        theta = np.arctan2(s[VY], s[VX])
        v2 = s[VX] ** 2 + s[VY] ** 2
        alpha = s[PSI] - theta
        q_nd = sub.rho_s * v2 / sub.weight
        cmd, nz, saturated = np.full(act.size, np.nan), np.full(act.size, np.nan), np.zeros(act.size, dtype=bool)
        if closed:
            _, p = rates(flyout, sub, s, with_point=True)
            cmd, nz, saturated = p.delta_cmd, p.load_factor_g, p.saturated
        t = k * dt
        monitor.observe(t, dt, Sample(theta, s[H], s[X], q_nd, alpha, nz, saturated, np.ones(act.size, dtype=bool)),
                        dt if k < steps else 0.0)
        if record:
            hist = np.column_stack([np.full(act.size, t), s[X], s[H], fps_to_kt(np.sqrt(v2)), q_nd, theta / DEG,
                                    alpha / DEG, s[PSI] / DEG, s[QRATE] / DEG, s[DELTA] / DEG, cmd / DEG])
            for c, j in enumerate(act):
                rows[j].append(hist[c])
        flown[act] = k
        keep = monitor.keep
        if k == steps or not keep.any():
            break
        if not keep.all():
            met.put(act[~keep], monitor.release(~keep))
            act, sub, cmd, v2 = act[keep], sub.take(keep), cmd[keep], v2[keep]
        if closed:
            delta[act] = actuator_step(delta[act], cmd, dt, tau, eff.rate_max_rad_s)
        thrust = flyout.propulsion.thrust_lb(sub.thrust, np.sqrt(v2))
        for c, j in enumerate(act):
            if closed:
                sessions[j].set(DELTA_PROPERTY, delta[j])
            sessions[j].set(THRUST_PROPERTY, float(np.broadcast_to(thrust, act.shape)[c]))
            sessions[j].step()
    met.put(act, monitor.finish(steps * dt))
    out = []
    for j in range(n):
        frame = pd.DataFrame(np.vstack(rows[j]), columns=HISTORY_COLUMNS) if record else None
        out.append(JsbsimFlight(float(fps_to_kt(runs.v_exit_fps[j])), met.take([j]), int(flown[j]), frame))
    return out


JSBSIM_BRACKETING = Bracketing(below=1 - 0.02, above=1 + 0.02, widen_below=1 - 2 * 0.02, widen_above=1 + 2 * 0.02,
                               slide=True, max_rounds=30)
"""JSBSim fly-outs are dear: a bracket of +-2 % around a good guess (sim's launch speed), slid by 4 %."""


@dataclass(frozen=True)
class JsbsimLaunchSpeed:
    """The JSBSim launch speed (kt): the smallest exit speed whose flight-path angle never goes below zero."""

    found: bool
    v_launch_kt: float
    bracket_kt: tuple[float, float]
    flyouts: int
    reason: str = ""


JSBSIM_NEAR_BRACKETING = Bracketing(below=1 - 0.002, above=1 + 0.002, widen_below=1 - 2 * 0.002,
                                    widen_above=1 + 2 * 0.002, slide=True, max_rounds=60)
"""For a guess known to be close (the Q domain's launch speed of a law JSBSim flies exactly as the Q domain
solves it): +-0.2 %, slid by 0.4 % while it holds no sign change."""


def search_launch_speed(fly_fn, v_guess_kt: float, rel_tol: float = 1e-5, speeds_per_round: int = 4,
                        bracketing: Bracketing = JSBSIM_BRACKETING) -> JsbsimLaunchSpeed:
    """Smallest exit speed whose flight-path angle never goes below zero, with ``fly_fn(list of exit speeds,
    kt) -> list of JsbsimFlight`` (one case; each round's speeds flown together): the project's one search
    (``qdomain.lowest_passing``) from ``v_guess_kt`` with ``bracketing``, on ``sim.pass_margin``."""
    if not (v_guess_kt > 0 and math.isfinite(v_guess_kt)):
        raise InputError(f"launch-speed search needs a positive first guess, got {v_guess_kt!r} kt")

    def evaluate(case_index, v):
        flights = fly_fn([float(x) for x in v])
        return np.array([float(pass_margin(f.metrics, 0.0)[0]) for f in flights])

    r = lowest_passing(evaluate, [v_guess_kt], bracketing, rel_tol, speeds_per_round)
    return JsbsimLaunchSpeed(bool(r.found[0]), float(r.value[0]), (float(r.low[0]), float(r.high[0])),
                             r.evaluations, r.reason[0])


def launch_speed(flyout: Flyout, tw: float, v_guess_kt: float, setup: JsbsimSetup | None = None,
                 rel_tol: float = 1e-5, speeds_per_round: int = 4, weight_lb: float | None = None,
                 atmosphere: Atmosphere = SEA_LEVEL, bracketing: Bracketing = JSBSIM_BRACKETING,
                 pool: SessionPool | None = None) -> JsbsimLaunchSpeed:
    """The JSBSim launch speed of ``flyout`` at T/W ``tw`` (see ``search_launch_speed``); the JSBSim instances
    are reused from round to round (``pool``: also from another search); ``setup``: as for ``fly``."""
    pool = SessionPool() if pool is None else pool
    setup = JsbsimSetup.of(flyout) if setup is None else setup
    files = model_files(flyout, setup.planet)
    return search_launch_speed(lambda v: fly(flyout, v, tw, setup, weight_lb=weight_lb, atmosphere=atmosphere,
                                             files=files, pool=pool),
                               v_guess_kt, rel_tol, speeds_per_round, bracketing)


def generated_launch_speed(ac, tw: float, ramp_rad: float, dt_s: float, v_guess_kt: float,
                           rel_tol: float, verbose: bool = False) -> JsbsimLaunchSpeed:
    """JSBSim launch speed of ``ac`` at constant psi held exactly (the model's attitude hold)."""
    flyout = Flyout(ac, ramp_rad, ConstantPitch(), Ideal())
    return launch_speed(flyout, tw, v_guess_kt, JsbsimSetup(dt_s=dt_s, verbose=verbose), rel_tol=rel_tol)


COMPARED = (("theta_deg", "max_dtheta_deg"), ("v_kt", "max_dv_kt"), ("h_ft", "max_dh_ft"),
            ("alpha_deg", "max_dalpha_deg"), ("psi_deg", "max_dpsi_deg"))
SIM_HISTORY_DT_S = 1e-3  # sim's dense output sampled this finely: linear interpolation adds < 1e-5 deg, 1e-5 ft


def compare_histories(sim_frame: pd.DataFrame, jsbsim_frame: pd.DataFrame) -> dict:
    """Largest |JSBSim - sim| of each compared quantity over the time both fly-outs share, with sim
    interpolated (linearly, from its fine samples) to JSBSim's step times."""
    t_end = min(sim_frame["t_s"].iloc[-1], jsbsim_frame["t_s"].iloc[-1])
    js = jsbsim_frame[jsbsim_frame["t_s"] <= t_end + 1e-12]
    out = {"compared_until_s": float(t_end)}
    for col, key in COMPARED:
        ref = np.interp(js["t_s"], sim_frame["t_s"], sim_frame[col])
        out[key] = float(np.max(np.abs(js[col].to_numpy() - ref)))
    return out


def sim_history(flyout: Flyout, v_exit_kt: float, tw: float) -> pd.DataFrame:
    """``sim``'s reference fly-out (DOP853, rtol 1e-10) sampled every SIM_HISTORY_DT_S."""
    runs = Runs.nominal(flyout, [v_exit_kt], tw)
    return fly_dop853(flyout, runs, record=[0], history_dt=SIM_HISTORY_DT_S).histories[0].frame
