"""The stock JSBSim F-16 (``f16`` as shipped with jsbsim 1.3.3) against the Q domain fed with its own data.

Everything about the stock model is measured from JSBSim itself:

* Weight: the report's 35,000 lb. The difference from the shipped 20,630 lb is added to the pilot point mass
  (``inertia/pointmass-weight-lbs[0]``), which is moved so that the CG stays at the as-shipped CG (adding it at
  the pilot's seat would move the CG 60 in forward and saturate the elevator). The pitch inertia JSBSim then
  computes is reported: 56,089 slug ft^2 against 57,108 as shipped, the pilot's own 230 lb now sitting with
  the added mass near the CG.
* Thrust: the F100 engine, its throttle set for each exit speed so that the thrust at the launch condition
  (that airspeed, sea level) is T/W x 35,000 lb; then left alone (thrust falls as speed rises) or, for the
  "constant thrust" comparison, servoed from Python every step to hold that thrust.
* The aerodynamics at the fly-out's Mach number, by the frozen-state method (``extract_polar``): the state is
  set with ``ic/*``, integration is suspended and the FCS stepped, and the aerodynamic forces and moments are
  read back. Gear down (the aircraft has just left the deck), leading-edge flap on its schedule (gear down in
  the air it switches from 0 to 15 deg above alpha = 0.0873 rad, at once), trailing-edge flaperons as the FCS
  sets them (they cancel), out of ground effect. Two polars: "clean" (elevator 0) and "trimmed" (the elevator
  that zeroes the total pitching moment, thrust line included, at the launch dynamic pressure). The flap
  switch gets two table rows 2e-7 rad apart so the table keeps its step.
* Pitch control: ``fcs/fbw-override`` = 1 and ``fcs/elevator-cmd-norm`` written from Python every step by an
  attitude hold built like ``sim``'s controller: a nonlinear dynamic inversion with the extracted pitch
  moment (clean C_m(alpha), dC_m/d delta_e(alpha), JSBSim's own thrust moment each step), bandwidth 3 rad/s,
  damping 0.9, plus an integral term for what the inversion misses.

The world is the SPEC's: the flat planet of ``jsbsim_model`` (g = 32.174 ft/s^2) and the air held at the
sea-level density (``constant_atmosphere``), so that the Q-domain comparison sees the aircraft, not the world.
"""

import math
import re
from dataclasses import dataclass, field, replace

import numpy as np
import pandas as pd

from aircraft import SEA_LEVEL, Aircraft, InfeasibleError, InputError, TabulatedAero, TabulatedThrust, ThrustTable
from aircraft.constants import DEG, fps_to_kt, kt_to_fps
from aircraft.defaults import RAMP_MAX_DEG, T_MAX_S
from qdomain import ConstantPitch, QCase, along_path_accel_g, solve, trim_q
from sim import Criteria, Flyout, FlyoutMonitor, Ideal, Sample, launch_speeds

from .fly import (
    DT_S,
    GROUND_BELOW_FT,
    HISTORY_COLUMNS,
    JsbsimFlight,
    JsbsimLaunchSpeed,
    compare_histories,
    generated_launch_speed,
    search_launch_speed,
    sim_history,
)
from .model import Planet
from .session import (
    JsbsimError,
    ModelFiles,
    Session,
    constant_atmosphere,
    shipped_model,
    variant_of_shipped_model,
)

STOCK_MODEL = "f16"
REPORT_WEIGHT_LB = 35000.0
"""The report's F-16 weight (SPEC section 3)."""

ELEVATOR_RAD_PER_CMD = 0.436
"""f16.xml, fbw-override: fcs/elevator-pos-rad = 0.436 x fcs/elevator-cmd-norm (clipped to [-1, 0.44])."""

ELEVATOR_CMD_RANGE = (-1.0, 0.44)
LEF_SWITCH_ALPHA_RAD = 0.0873
"""f16.xml fcs/lef-pos-rad: gear down in the air, 0.262 rad of leading-edge flap for aero/alpha-rad > 0.0873."""

LEF_DEPLOYED_RAD = 0.262
ALPHA_GRID_DEG = np.arange(-4.0, 26.0 + 1e-9, 0.5)
SETTLE_STEPS_MAX = 400  # frozen FCS steps allowed for the elevator to reach its command (full travel: 36)
STALL_RAD = 30 * DEG  # the f16 FCS fades the stick to zero by 30 deg; C_L peaks at 35 deg (aircraft-data.md)


@dataclass(frozen=True)
class HoldGains:
    """Attitude hold: desired pitch acceleration w^2 e + k_i int(e) - 2 z w q (e = psi_cmd - psi, rad)."""

    omega_rad_s: float = 3.0
    zeta: float = 0.9
    ki_per_s3: float = 2.7  # w^3 / 10: a slow integral, well inside the loop's stability (Routh: < 2 z w^3)


@dataclass(frozen=True)
class StockSetup:
    """How the stock F-16 is flown. ``lef``: "schedule" (as shipped) or "locked" (a copy of f16.xml whose flap
    switch always gives 0.262 rad); ``thrust``: "throttle" (fixed after it is set at the exit) or "constant"
    (servoed every step to the exit thrust)."""

    tw: float
    ramp_rad: float
    weight_lb: float = REPORT_WEIGHT_LB
    dt_s: float = DT_S
    planet: Planet = field(default_factory=Planet.flat)
    lef: str = "schedule"
    thrust: str = "throttle"
    hold: HoldGains = field(default_factory=HoldGains)
    verbose: bool = False

    def __post_init__(self):
        if self.lef not in ("schedule", "locked") or self.thrust not in ("throttle", "constant"):
            raise InputError(f"stock F-16 setup: lef {self.lef!r} (schedule|locked), thrust {self.thrust!r} "
                              "(throttle|constant)")
        if not (0 < self.tw <= 2.0 and 0 < self.ramp_rad < RAMP_MAX_DEG * DEG):
            raise InputError(f"stock F-16: T/W {self.tw:g} must be in (0, 2] and the ramp in (0, {RAMP_MAX_DEG:g}) deg")

    @property
    def thrust_lb(self) -> float:
        return self.tw * self.weight_lb


def lef_locked_model(planet: Planet) -> ModelFiles:
    """A copy of the shipped f16 (with its Systems folder) whose leading-edge flap switch is a constant
    0.262 rad, written to the cache: the one change is that switch."""
    return variant_of_shipped_model(STOCK_MODEL, "f16_lef_locked",
                                    re.compile(r'<switch name="fcs/lef-pos-rad">.*?</switch>', re.S),
                                    f'<switch name="fcs/lef-pos-rad">\n    <default value="{LEF_DEPLOYED_RAD}"/>\n'
                                    '   </switch>', "leading-edge flap switch", planet)


class StockRig:
    """One stock-F-16 JSBSim instance at the report's weight, reused for every frozen state and fly-out."""

    def __init__(self, setup: StockSetup):
        self.setup = setup
        files = shipped_model(STOCK_MODEL, setup.planet) if setup.lef == "schedule" else lef_locked_model(setup.planet)
        self.ses = Session(files, setup.dt_s, setup.verbose)
        ses = self.ses
        constant_atmosphere(ses, SEA_LEVEL.density_slug_ft3)
        ses.set_many({"fcs/fbw-override": 1.0, "propulsion/fuel_freeze": 1.0, "gear/gear-cmd-norm": 1.0})
        self._ic(kt_to_fps(150.0), 0.0, 0.0)
        ses.run_ic()  # loads the fuel: the shipped weight and CG are known from here
        self.shipped_weight_lb = ses.get("inertia/weight-lbs")
        self.cg_in = (ses.get("inertia/cg-x-in"), ses.get("inertia/cg-z-in"))
        w_p = ses.get("inertia/pointmass-weight-lbs[0]")
        x_p, z_p = ses.get("inertia/pointmass-location-X-inches[0]"), ses.get("inertia/pointmass-location-Z-inches[0]")
        add = setup.weight_lb - self.shipped_weight_lb
        if add < -w_p:
            raise InputError(f"stock F-16: weight {setup.weight_lb:g} lb is below its shipped weight less the pilot")
        w_new = w_p + add
        # The enlarged point mass sits where pilot + added mass (at the CG) have their centre: the CG stays put.
        ses.set("inertia/pointmass-weight-lbs[0]", w_new)
        ses.set("inertia/pointmass-location-X-inches[0]", (w_p * x_p + add * self.cg_in[0]) / w_new)
        ses.set("inertia/pointmass-location-Z-inches[0]", (w_p * z_p + add * self.cg_in[1]) / w_new)
        ses.run_ic()
        self.weight_lb = ses.get("inertia/weight-lbs")
        self.iyy_slug_ft2 = ses.get("inertia/iyy-slugs_ft2")
        cg = (ses.get("inertia/cg-x-in"), ses.get("inertia/cg-z-in"))
        if abs(self.weight_lb - setup.weight_lb) > 1e-6 * setup.weight_lb or max(
                abs(a - b) for a, b in zip(cg, self.cg_in, strict=True)) > 1e-6:
            raise JsbsimError(f"stock F-16: the added mass gave {self.weight_lb:g} lb, CG {cg} in, not as meant")
        self.area_ft2, self.chord_ft = ses.get("metrics/Sw-sqft"), ses.get("metrics/cbarw-ft")

    # ------------------------------------------------------------ states

    def _ic(self, v_fps, alpha_rad, gamma_rad, q_rad_s=0.0):
        self.ses.set_many({"ic/terrain-elevation-ft": -GROUND_BELOW_FT, "ic/h-sl-ft": 0.0, "ic/lat-gc-rad": 0.0,
                           "ic/long-gc-rad": 0.0, "ic/psi-true-rad": 0.0, "ic/phi-rad": 0.0, "ic/beta-rad": 0.0,
                           "ic/vt-fps": v_fps, "ic/gamma-rad": gamma_rad, "ic/alpha-rad": alpha_rad,
                           "ic/p-rad_sec": 0.0, "ic/q-rad_sec": q_rad_s, "ic/r-rad_sec": 0.0})

    def freeze(self, v_fps, alpha_rad, gamma_rad=0.0, q_rad_s=0.0, elevator_rad=0.0, throttle=None, steps=2):
        """Set the state, suspend integration and step the FCS (the elevator reaches its command, the flap
        switch and the engine answer); the state does not move."""
        fdm = self.ses.fdm
        if fdm.integration_suspended():
            fdm.resume_integration()
        self._ic(v_fps, alpha_rad, gamma_rad, q_rad_s)
        self.ses.set("fcs/elevator-cmd-norm", elevator_rad / ELEVATOR_RAD_PER_CMD)
        if throttle is not None:
            self.ses.set("fcs/throttle-cmd-norm[0]", throttle)
        self.ses.run_ic()
        fdm.get_propulsion().init_running(-1)
        fdm.suspend_integration()
        target = ELEVATOR_RAD_PER_CMD * min(max(elevator_rad / ELEVATOR_RAD_PER_CMD, ELEVATOR_CMD_RANGE[0]),
                                            ELEVATOR_CMD_RANGE[1])
        for k in range(SETTLE_STEPS_MAX):  # the elevator is rate limited (166.7 deg/s): step until it is there
            self.ses.step()
            if k + 1 >= steps and abs(self.ses.get("fcs/elevator-pos-rad") - target) < 1e-12:
                return
        raise JsbsimError(f"JSBSim model {self.ses.model}: the elevator did not reach {target:.6f} rad in "
                          f"{SETTLE_STEPS_MAX} frozen steps (at {self.ses.get('fcs/elevator-pos-rad'):.6f})")

    def coefficients(self) -> dict:
        """Aerodynamic coefficients of the current (frozen) state: C_L, C_D (wind axes), C_m about the CG
        (aerodynamic and thrust parts), the elevator, the flap and the thrust."""
        g = self.ses.get
        q_s = g("aero/qbar-psf") * self.area_ft2
        return {"alpha_rad": g("aero/alpha-rad"), "cl": g("forces/fwz-aero-lbs") / q_s,
                "cd": g("forces/fwx-aero-lbs") / q_s, "cm_aero": g("moments/m-aero-lbsft") / (q_s * self.chord_ft),
                "cm_prop": g("moments/m-prop-lbsft") / (q_s * self.chord_ft), "elevator_rad": g("fcs/elevator-pos-rad"),
                "lef_rad": g("fcs/lef-pos-rad"), "thrust_lb": g("propulsion/engine[0]/thrust-lbs"),
                "qbar_psf": g("aero/qbar-psf"), "mach": g("velocities/mach"), "qhat": g("velocities/q-aero-rad_sec")
                * g("aero/ci2vel")}

    def throttle_for(self, v_fps, thrust_lb, gamma_rad=0.0) -> tuple[float, float]:
        """The throttle command giving ``thrust_lb`` at airspeed v (sea level), by secant steps on the
        frozen state; and dT/d(throttle) there (lb)."""
        def thrust(x):
            self.freeze(v_fps, 0.0, gamma_rad, throttle=x)
            return self.ses.get("propulsion/engine[0]/thrust-lbs")

        x0, x1 = 0.55, 0.7
        t0, t1 = thrust(x0), thrust(x1)
        for _ in range(30):
            if abs(t1 - thrust_lb) < 1e-3 or t1 == t0:
                break
            x0, x1, t0 = x1, min(1.0, max(0.0, x1 + (thrust_lb - t1) * (x1 - x0) / (t1 - t0))), t1
            t1 = thrust(x1)
        if abs(t1 - thrust_lb) > 1e-2 * max(1.0, 1e-4 * thrust_lb):
            raise JsbsimError(f"JSBSim model {self.ses.model}: no throttle gives {thrust_lb:.0f} lb at "
                              f"{fps_to_kt(v_fps):.1f} kt (got {t1:.0f} lb at throttle {x1:.3f})")
        return x1, (t1 - t0) / (x1 - x0)


# ---------------------------------------------------------------- extraction


@dataclass(frozen=True, eq=False)
class StockPolar:
    """Aerodynamics of the stock F-16 extracted at one airspeed (frozen states, q = 0 unless said). Angles in
    radians; C_m about the CG; ``*_trim`` at the elevator that zeroes aerodynamic + thrust moment."""

    v_kt: float
    mach: float
    qbar_psf: float
    throttle: float
    thrust_lb: float
    alpha_rad: np.ndarray
    lef_rad: np.ndarray
    cl: np.ndarray  # elevator 0
    cd: np.ndarray
    cm: np.ndarray  # aerodynamic, elevator 0
    cm_prop: float  # thrust moment coefficient at this qbar
    cl_de: np.ndarray  # per rad of elevator, between 0 and DE_PROBE_RAD (the table is linear there)
    cd_de: np.ndarray
    cm_de: np.ndarray
    cl_q: np.ndarray  # per unit qhat = q c / 2V
    cm_q: np.ndarray
    de_trim_rad: np.ndarray
    cl_trim: np.ndarray
    cd_trim: np.ndarray

    def aero(self, which: str = "trim") -> TabulatedAero:
        """The polar as a table for the solvers: "trim" or "clean"."""
        if which == "trim":
            return TabulatedAero(self.alpha_rad, self.cl_trim, self.cd_trim)
        return TabulatedAero(self.alpha_rad, self.cl, self.cd)

    def interp(self, name: str, alpha_rad):
        return np.interp(alpha_rad, self.alpha_rad, getattr(self, name))


DE_PROBE_RAD = -5 * DEG  # elevator of the second frozen point at each alpha (nose-up, as trim needs)
Q_PROBE_RAD_S = 0.05


def alpha_grid_rad() -> np.ndarray:
    """0.5 deg rows from -4 to 26 deg and two rows 1e-7 rad either side of the flap switch (not on it: there
    JSBSim's alpha, rebuilt from the velocity components, may land either side by rounding)."""
    grid = np.append(ALPHA_GRID_DEG * DEG, [LEF_SWITCH_ALPHA_RAD - 1e-7, LEF_SWITCH_ALPHA_RAD + 1e-7])
    return np.unique(np.round(grid, 12))


def extract_polar(rig: StockRig, v_kt: float, alpha_rad=None) -> StockPolar:
    """The polar at airspeed v_kt (kt, sea level) with the engine at the exit thrust (see StockPolar)."""
    v = kt_to_fps(v_kt)
    throttle, _ = rig.throttle_for(v, rig.setup.thrust_lb)
    alpha_rad = alpha_grid_rad() if alpha_rad is None else np.asarray(alpha_rad, dtype=float)
    rows = []
    for a in alpha_rad:
        rig.freeze(v, a, throttle=throttle)
        c0 = rig.coefficients()
        rig.freeze(v, a, elevator_rad=DE_PROBE_RAD, throttle=throttle)
        c1 = rig.coefficients()
        rig.freeze(v, a, q_rad_s=Q_PROBE_RAD_S, throttle=throttle)
        cq = rig.coefficients()
        de = c1["elevator_rad"] - c0["elevator_rad"]
        slopes = {k: (c1[k] - c0[k]) / de for k in ("cl", "cd", "cm_aero")}
        # Trim: C_m,aero(alpha, de) + C_m,prop = 0, the elevator table being linear over [DE_PROBE, 0]; then
        # checked (and corrected once) at the trim elevator itself.
        de_trim = -(c0["cm_aero"] + c0["cm_prop"]) / slopes["cm_aero"]
        for _ in range(3):
            rig.freeze(v, a, elevator_rad=de_trim, throttle=throttle)
            ct = rig.coefficients()
            residual = ct["cm_aero"] + ct["cm_prop"]
            if abs(residual) < 1e-10:
                break
            de_trim -= residual / slopes["cm_aero"]
        if abs(ct["alpha_rad"] - a) > 1e-9 or abs(ct["elevator_rad"] - de_trim) > 1e-9:
            raise JsbsimError(f"JSBSim model {rig.ses.model}: frozen state at alpha {a / DEG:.4f} deg did not hold "
                              f"(alpha {ct['alpha_rad'] / DEG:.4f} deg, elevator {ct['elevator_rad'] / DEG:.4f} deg)")
        per_qhat = {k: (cq[k] - c0[k]) / cq["qhat"] for k in ("cl", "cm_aero")}
        rows.append((a, c0["lef_rad"], c0["cl"], c0["cd"], c0["cm_aero"], c0["cm_prop"], slopes["cl"], slopes["cd"],
                     slopes["cm_aero"], per_qhat["cl"], per_qhat["cm_aero"], de_trim, ct["cl"], ct["cd"]))
    cols = np.array(rows).T
    return StockPolar(float(v_kt), c0["mach"], c0["qbar_psf"], throttle, c0["thrust_lb"], cols[0], cols[1], cols[2],
                      cols[3], cols[4], float(np.mean(cols[5])), cols[6], cols[7], cols[8], cols[9], cols[10], cols[11],
                      cols[12], cols[13])


def thrust_table(rig: StockRig, throttle: float, v_exit_kt: float, speeds_kt=None) -> ThrustTable:
    """Thrust at a fixed throttle against airspeed (sea level), as a ratio of the thrust at ``v_exit_kt``."""
    speeds = np.asarray(speeds_kt if speeds_kt is not None else np.linspace(0.7, 1.8, 23) * v_exit_kt)
    speeds = np.unique(np.append(speeds, v_exit_kt))
    thrust = []
    for v in speeds:
        rig.freeze(kt_to_fps(v), 0.0, throttle=throttle)
        thrust.append(rig.ses.get("propulsion/engine[0]/thrust-lbs"))
    thrust = np.array(thrust)
    return ThrustTable(speeds, thrust / thrust[np.searchsorted(speeds, v_exit_kt)])


def extracted_aircraft(polar: StockPolar, rig: StockRig, which: str = "trim",
                       table: ThrustTable | None = None) -> Aircraft:
    """The stock F-16 as the project's solvers see it: the extracted polar, the exit thrust, 35,000 lb."""
    s = rig.setup
    return Aircraft(name=f"F-16 (JSBSim stock f16, extracted, {which})",
                    description="aerodynamics and thrust measured from JSBSim's shipped f16 (validation/stock_f16.py)",
                    weight_lb=s.weight_lb, thrust_lb=s.thrust_lb, nominal_tw=s.tw, thrust_angle_rad=0.0,
                    wing_area_ft2=rig.area_ft2, mean_chord_ft=rig.chord_ft, alpha_stall_rad=STALL_RAD,
                    aero=polar.aero(which), iyy_slug_ft2=rig.iyy_slug_ft2, thrust_table=table)


# ---------------------------------------------------------------- flight


def fly_stock(rig: StockRig, polar: StockPolar, v_exit_kt: float, record: bool = False) -> JsbsimFlight:
    """The stock F-16 off the ramp at ``v_exit_kt`` holding psi = ramp angle (alpha_exit 0, q_exit 0)."""
    s, ses = rig.setup, rig.ses
    g = ses.get
    v0 = kt_to_fps(v_exit_kt)
    throttle, dt_dthrottle = rig.throttle_for(v0, s.thrust_lb, s.ramp_rad)
    psi_cmd, dt = s.ramp_rad, s.dt_s
    q_s_c = rig.area_ft2 * rig.chord_ft
    trim_aero = polar.aero("trim")
    q_trim = float(trim_q(trim_aero, s.tw, 0.0, psi_cmd))
    trim_along = along_path_accel_g(s.tw, q_trim, psi_cmd, 0.0, 0.0, trim_aero.coefficients(psi_cmd)[1])
    w, z, ki = s.hold.omega_rad_s, s.hold.zeta, s.hold.ki_per_s3
    tab = (polar.alpha_rad, polar.cm, polar.cm_de, polar.cm_q)

    def elevator(alpha, e, integral, q, qbar, qhat, cm_prop):
        """Dynamic inversion with the extracted moment model: the elevator whose moment gives the wanted
        pitch acceleration at this state."""
        cm0, cm_de, cm_q = (np.interp(alpha, tab[0], col) for col in tab[1:])
        wanted = rig.iyy_slug_ft2 * (w * w * e + ki * integral - 2.0 * z * w * q) / (qbar * q_s_c)
        return (wanted - cm0 - cm_q * qhat - cm_prop) / cm_de

    rig.freeze(v0, 0.0, s.ramp_rad, throttle=throttle)
    c = rig.coefficients()
    first = elevator(0.0, 0.0, 0.0, 0.0, c["qbar_psf"], 0.0, c["cm_prop"])
    rig.freeze(v0, 0.0, s.ramp_rad, elevator_rad=first, throttle=throttle)
    ses.fdm.resume_integration()
    lat0, integral = g("position/lat-gc-rad"), 0.0
    radius = s.planet.radius_ft
    steps = int(math.ceil(T_MAX_S / dt))
    rows = []
    monitor = FlyoutMonitor(np.array([q_trim]), trim_along, Criteria(STALL_RAD))
    last = first
    one = np.ones(1, dtype=bool)
    for k in range(steps + 1):
        psi, q, gamma, alpha = g("attitude/theta-rad"), g("velocities/q-rad_sec"), g("flight-path/gamma-rad"), \
            g("aero/alpha-rad")
        vt, h, qbar = g("velocities/vt-fps"), g("position/h-sl-ft"), g("aero/qbar-psf")
        state = {"attitude/theta-rad": psi, "velocities/q-rad_sec": q, "flight-path/gamma-rad": gamma,
                 "velocities/vt-fps": vt, "position/h-sl-ft": h}
        if not all(map(math.isfinite, state.values())):
            ses.diverged(state)
        t = k * dt
        q_nd = qbar * rig.area_ft2 / rig.weight_lb
        x = (g("position/lat-gc-rad") - lat0) * radius
        # The elevator is not where it was sent: the step just flown was saturated.
        saturated = k > 0 and abs(g("fcs/elevator-pos-rad") - last) > 1e-4
        monitor.observe(t, dt, Sample(*(np.array([v]) for v in (gamma, h, x, q_nd, alpha, math.nan)),
                                      np.array([saturated]), one), dt if k < steps else 0.0)
        e = psi_cmd - psi
        cmd = elevator(alpha, e, integral, q, qbar, g("aero/ci2vel") * q, g("moments/m-prop-lbsft") / (qbar * q_s_c))
        if record:
            rows.append((t, x, h, fps_to_kt(vt), q_nd, gamma / DEG, alpha / DEG, psi / DEG, q / DEG,
                         g("fcs/elevator-pos-rad") / DEG, cmd / DEG, g("propulsion/engine[0]/thrust-lbs"),
                         g("forces/fwz-aero-lbs") / (qbar * rig.area_ft2), g("aero/ci2vel") * q, g("fcs/lef-pos-rad")))
        if k == steps or not monitor.keep[0]:
            break
        integral += e * dt
        sent = min(max(cmd / ELEVATOR_RAD_PER_CMD, ELEVATOR_CMD_RANGE[0]), ELEVATOR_CMD_RANGE[1])
        last = sent * ELEVATOR_RAD_PER_CMD  # where the FCS clip lets the elevator go
        ses.set("fcs/elevator-cmd-norm", cmd / ELEVATOR_RAD_PER_CMD)
        if s.thrust == "constant":  # the engine answers the throttle at once: one secant step per JSBSim step
            throttle += (s.thrust_lb - g("propulsion/engine[0]/thrust-lbs")) / dt_dthrottle
            ses.set("fcs/throttle-cmd-norm[0]", throttle)
        ses.step()
    frame = None
    if record:
        frame = pd.DataFrame(rows, columns=[*HISTORY_COLUMNS, "thrust_lb", "cl", "qhat", "lef_rad"])
    return JsbsimFlight(float(v_exit_kt), monitor.finish(steps * dt), k, frame)


def stock_launch_speed(rig: StockRig, polar: StockPolar, v_guess_kt: float, rel_tol: float = 1e-5) -> \
        JsbsimLaunchSpeed:
    """Smallest exit speed whose flight-path angle never goes below zero, each exit flown by ``fly_stock``."""
    return search_launch_speed(lambda speeds: [fly_stock(rig, polar, v) for v in speeds], v_guess_kt, rel_tol,
                               speeds_per_round=2)


# ---------------------------------------------------------------- the whole comparison


def _q_launch_kt(ac: Aircraft, tw: float, ramp_rad: float) -> float:
    sol = solve(QCase(ac, tw, ramp_rad, ConstantPitch()))
    if not sol.feasible:
        raise InfeasibleError(f"stock F-16, extracted polar: the Q-domain case is infeasible ({sol.reason})")
    return float(sol.v_launch_kt)


def gap_study(tw: float, ramp_rad: float, dt_s: float = DT_S, rel_tol: float = 1e-5, verbose: bool = False,
              with_flap_study: bool = True) -> dict:
    """Stock F-16 launch speed against the Q domain fed with its extracted data, and the gap taken apart.

    The gap (stock launch speed - Q domain with the elevator-0 polar) telescopes through launch speeds that
    each change one thing: the trimmed polar (trim elevator), JSBSim flying the extracted aircraft with an
    exact hold (JSBSim's integration and world), the stock aircraft with its thrust servoed constant (pitch
    dynamics), the stock aircraft as set (thrust change with speed). Independent estimates beside them: sim
    with JSBSim's thrust table (thrust), the polar trimmed at the trim speed (trim drift), and the flap
    locked (flap switching).

    Returns a dict (JSON-ready, units in the names) and, under "histories", the stock fly-out at its launch
    speed and the sim fly-out of the extracted aircraft at the same exit speed (pandas frames)."""
    setup = StockSetup(tw, ramp_rad, dt_s=dt_s, verbose=verbose)
    rig = StockRig(setup)
    # The polar at the launch dynamic pressure: first guess from a polar at 110 kt, then once more at the
    # Q-domain launch speed it gives (the trim elevator depends on qbar through the thrust moment).
    polar = extract_polar(rig, 110.0)
    v_q = _q_launch_kt(extracted_aircraft(polar, rig), tw, ramp_rad)
    polar = extract_polar(rig, v_q)
    table = thrust_table(rig, polar.throttle, polar.v_kt)
    ac_trim = extracted_aircraft(polar, rig, "trim", table)
    ac_clean = extracted_aircraft(polar, rig, "clean", table)
    v_q_trim, v_q_clean = _q_launch_kt(ac_trim, tw, ramp_rad), _q_launch_kt(ac_clean, tw, ramp_rad)
    # The trim elevator moves as the dynamic pressure rises (the thrust moment coefficient falls): the polar
    # trimmed at the Q-domain trim speed instead of the launch speed bounds that quasi-static part.
    v_trim = float(solve(QCase(ac_trim, tw, ramp_rad, ConstantPitch())).v_trim_kt)
    polar_end = extract_polar(rig, v_trim)
    v_q_trim_end = _q_launch_kt(extracted_aircraft(polar_end, rig), tw, ramp_rad)
    # sim with the extracted aircraft, the law flown exactly: constant thrust (= Q domain) and JSBSim's thrust
    # against speed at the fixed throttle.
    with_table = TabulatedThrust.of(ac_trim)
    sim_const = launch_speeds(Flyout(ac_trim, ramp_rad, ConstantPitch(), Ideal()), [tw], rel_tol=1e-9)[0]
    sim_table = launch_speeds(Flyout(ac_trim, ramp_rad, ConstantPitch(), Ideal(), propulsion=with_table), [tw],
                              rel_tol=1e-9)[0]
    # JSBSim integrating the extracted aircraft with an exact attitude hold: the Q-domain world in JSBSim.
    hold = _found(generated_launch_speed(ac_trim, tw, ramp_rad, dt_s, v_q_trim, rel_tol, verbose),
                  "the extracted aircraft with an exact hold")
    stock = _found(stock_launch_speed(rig, polar, v_q_trim, rel_tol), "the stock f16")
    rig_const = StockRig(replace(setup, thrust="constant"))
    stock_const = _found(stock_launch_speed(rig_const, polar, stock.v_launch_kt, rel_tol),
                         "the stock f16 at constant thrust")
    half = _found(stock_launch_speed(StockRig(replace(setup, dt_s=dt_s / 2)), polar, stock.v_launch_kt, rel_tol),
                  "the stock f16 at dt/2")
    flight = fly_stock(rig, polar, stock.v_launch_kt, record=True)
    sim_flight = sim_history(Flyout(ac_trim, ramp_rad, ConstantPitch(), Ideal(), propulsion=with_table),
                             stock.v_launch_kt, tw)
    diffs = compare_histories(sim_flight, flight.history)
    hist = flight.history
    de_trim_at = polar.interp("de_trim_rad", hist["alpha_deg"].to_numpy() * DEG)
    result = {
        "aircraft": "F-16 (JSBSim stock f16)", "law": ConstantPitch.name, "tw": tw, "ramp_deg": ramp_rad / DEG,
        "stock": True, "weight_lb": rig.weight_lb, "shipped_weight_lb": rig.shipped_weight_lb,
        "weight_added_as": "pilot point mass enlarged and moved so the CG stays at the as-shipped CG",
        "cg_in": list(rig.cg_in), "iyy_slug_ft2": rig.iyy_slug_ft2, "jsbsim_dt_s": dt_s,
        "planet": setup.planet.name, "gravity_ft_s2": setup.planet.surface_gravity_ft_s2,
        "v_launch_kt_q": v_q_trim, "v_launch_kt_q_clean": v_q_clean,
        "v_launch_kt_sim": sim_table.v_launch_kt, "v_launch_kt_sim_constant_thrust": sim_const.v_launch_kt,
        "v_launch_kt_jsbsim": stock.v_launch_kt, "v_launch_kt_jsbsim_constant_thrust": stock_const.v_launch_kt,
        "v_launch_kt_jsbsim_exact_hold": hold.v_launch_kt, "v_launch_kt_jsbsim_half_dt": half.v_launch_kt,
        "v_exit_kt": stock.v_launch_kt, **diffs,
        "extraction": {"v_kt": polar.v_kt, "mach": polar.mach, "qbar_psf": polar.qbar_psf, "throttle_cmd_norm":
                       polar.throttle, "thrust_lb": polar.thrust_lb, "cm_thrust": polar.cm_prop,
                       "alpha_deg": list(polar.alpha_rad / DEG), "cl": list(polar.cl), "cd": list(polar.cd),
                       "cl_trim": list(polar.cl_trim), "cd_trim": list(polar.cd_trim),
                       "elevator_trim_deg": list(polar.de_trim_rad / DEG), "lef_deg": list(polar.lef_rad / DEG),
                       "thrust_ratio_at_1p5_v": float(table.ratio(1.5 * polar.v_kt)),
                       "v_trim_kt_q": v_trim, "elevator_trim_at_v_trim_deg": list(polar_end.de_trim_rad / DEG)},
        "flight": {"max_psi_error_deg": float(np.max(np.abs(hist["psi_deg"] - ramp_rad / DEG))),
                   "max_elevator_from_launch_trim_deg": float(np.max(np.abs(hist["delta_deg"] - de_trim_at / DEG))),
                   "thrust_end_over_start": float(hist["thrust_lb"].iloc[-1] / hist["thrust_lb"].iloc[0]),
                   "t_end_s": flight.t_end_s, "outcome": flight.outcome.name.lower(),
                   "elevator_saturation_s": flight.saturation_s,
                   "flap_switch_t_s": _first_time(hist, hist["lef_rad"] > 0)},
    }
    gap = {
        "total_kt": stock.v_launch_kt - v_q_clean,
        "trim_elevator_kt": v_q_trim - v_q_clean,
        "jsbsim_integration_kt": hold.v_launch_kt - v_q_trim,
        "pitch_dynamics_kt": stock_const.v_launch_kt - hold.v_launch_kt,
        "trim_drift_bound_kt": v_q_trim_end - v_q_trim,
        "thrust_change_with_speed_kt": stock.v_launch_kt - stock_const.v_launch_kt,
        "thrust_change_with_speed_kt_sim": sim_table.v_launch_kt - sim_const.v_launch_kt,
    }
    if with_flap_study:
        gap.update(_flap_study(setup, v_q_trim, stock.v_launch_kt, rel_tol))
    result["gap"] = gap
    result["histories"] = {"sim": sim_flight, "jsbsim": hist}
    return result


def _found(found: JsbsimLaunchSpeed, what: str) -> JsbsimLaunchSpeed:
    if not found.found:
        raise JsbsimError(f"JSBSim launch-speed search for {what}: {found.reason}")
    return found


def _first_time(frame, mask) -> float:
    t = frame["t_s"][mask.to_numpy()]
    return float(t.iloc[0]) if len(t) else math.nan


def _flap_study(setup: StockSetup, v_q_trim: float, v_stock: float, rel_tol: float) -> dict:
    """The same gap with the leading-edge flap locked deployed (a copy of f16.xml without the switch)."""
    rig = StockRig(replace(setup, lef="locked"))
    polar = extract_polar(rig, v_q_trim)
    v_q = _q_launch_kt(extracted_aircraft(polar, rig), setup.tw, setup.ramp_rad)
    locked = _found(stock_launch_speed(rig, polar, v_q, rel_tol), "the stock f16 with its flap locked")
    return {"flap_locked_v_launch_kt_q": v_q, "flap_locked_v_launch_kt_jsbsim": locked.v_launch_kt,
            "flap_switching_on_launch_speed_kt": v_stock - locked.v_launch_kt,
            "flap_switching_on_gap_kt": (v_stock - v_q_trim) - (locked.v_launch_kt - v_q)}
