"""The stock JSBSim f16 at rest on its own gear against the project's ground run with the same gear data.

JSBSim's BOGEY contacts (f16.xml NOSE_LG, LEFT_MLG, RIGHT_MLG) are what the project's F-16 gear comes from;
here JSBSim's own instance settles on a flat runway (the SPEC's flat, non-rotating planet, brakes on, engine
off) and its strut compressions, loads (spring x compression: at rest the dampers carry nothing) and pitch
attitude are compared with ``ground.static_state`` for an aircraft of JSBSim's weight, pitch inertia and CG
(as loaded: fuel and pilot move it from the empty CG the aircraft file measures its gear from).

``ground_roll``: the same at full afterburner from brake release on a flat runway, JSBSim against the
project's ground run fed with JSBSim's own thrust (against airspeed, from the same roll) and its lift, drag
and pitching-moment coefficients on the runway (alpha stays within 0.1 deg of -0.28 deg there, in ground
effect, gear down: constant to 1e-3); JSBSim's thruster is moved to the loaded CG in a copy of f16.xml (the
project's thrust acts through the CG; as shipped the f16's thrust line sits 3.6 in above it). Compared: the
distance to each speed and the nose and main gear loads there (JSBSim's: spring x compression + damper x
compression rate, as its BOGEY contacts compute them).

What this does not check: JSBSim has no curved ground, so the ramp (curvature, the edge) is checked only
against the closed forms of tests/test_ground.py.
"""

import math
import re
from dataclasses import dataclass, replace

import numpy as np

from aircraft import SEA_LEVEL, TabulatedAero, TabulatedPitch, TabulatedThrust, ThrustTable, load_aircraft
from aircraft.constants import DEG, fps_to_kt
from aircraft.gear import LandingGear
from aircraft.model import PitchData
from ground import GroundCases, GroundRun, arc, run_rk4, static_state

from .model import Planet
from .session import (
    JsbsimError,
    ModelFiles,
    Session,
    constant_atmosphere,
    shipped_model,
    variant_of_shipped_model,
)

SETTLE_S = 20.0
"""Time JSBSim is left to settle on its gear, s (its struts are damped at about 0.5 of critical)."""
DT_S = 1.0 / 120.0
UNITS = ("NOSE_LG", "LEFT_MLG", "RIGHT_MLG")


@dataclass(frozen=True)
class StaticComparison:
    weight_lb: float
    cg_in: tuple[float, float]
    jsbsim: dict  # nose_load_lb, main_load_lb, nose_compression_ft, main_compression_ft, theta_deg
    project: dict

    def rows(self) -> list[dict]:
        return [{"quantity": k, "jsbsim": self.jsbsim[k], "project": self.project[k],
                 "difference": self.project[k] - self.jsbsim[k]} for k in self.jsbsim]


def _settle(ses: Session) -> None:
    ses.set_many({"ic/terrain-elevation-ft": 0.0, "ic/h-agl-ft": 5.4, "ic/vt-fps": 0.0, "ic/theta-deg": 0.0,
                  "ic/lat-gc-rad": 0.0, "ic/long-gc-rad": 0.0, "ic/psi-true-deg": 0.0, "gear/gear-cmd-norm": 1.0,
                  "propulsion/fuel_freeze": 1.0, "fcs/fbw-override": 1.0, "fcs/left-brake-cmd-norm": 1.0,
                  "fcs/right-brake-cmd-norm": 1.0, "fcs/center-brake-cmd-norm": 1.0})
    ses.run_ic()
    for _ in range(int(SETTLE_S / DT_S)):
        ses.step()


def _same_gear(ses: Session):
    """The project's F-16 at JSBSim's weight and pitch inertia, its gear about JSBSim's loaded CG."""
    g = ses.get
    weight = g("inertia/weight-lbs")
    cg_x, cg_z = g("inertia/cg-x-in"), g("inertia/cg-z-in")
    f16 = load_aircraft("F-16")
    # f16.xml contact points: nose x -299.6 z -72, main x -158.6 z -71.6 in (structural x aft, z up)
    nose = replace(f16.gear.nose, x_ft=(cg_x + 299.6) / 12.0, z_ft=(cg_z + 72.0) / 12.0)
    main = replace(f16.gear.main, x_ft=(cg_x + 158.6) / 12.0, z_ft=(cg_z + 71.6) / 12.0)
    return replace(f16, weight_lb=weight, iyy_slug_ft2=g("inertia/iyy-slugs_ft2"), gear=LandingGear(nose, main))


def static_comparison(verbose: bool = False) -> StaticComparison:
    """Settle the stock f16 on a flat runway in JSBSim and solve the same gear in the project."""
    ses = Session(shipped_model("f16", Planet.flat()), DT_S, verbose)
    _settle(ses)
    g = ses.get
    weight = g("inertia/weight-lbs")
    cg_x, cg_z = g("inertia/cg-x-in"), g("inertia/cg-z-in")
    f16 = load_aircraft("F-16")
    k_nose, k_main = f16.gear.nose.stiffness_lb_ft, f16.gear.main.stiffness_lb_ft
    comp = [g(f"gear/unit[{i}]/compression-ft") for i in range(3)]
    js = {"nose_load_lb": k_nose * comp[0], "main_load_lb": k_main * (comp[1] + comp[2]),
          "nose_compression_ft": comp[0], "main_compression_ft": 0.5 * (comp[1] + comp[2]),
          "theta_deg": g("attitude/theta-deg")}
    ac = _same_gear(ses)
    nose, main = ac.gear.nose, ac.gear.main
    run = GroundRun(ac, arc(12 * DEG, radius_ft=600.0))
    h, psi = static_state(run, weight)
    d_n = nose.z_ft * math.cos(psi) - nose.x_ft * math.sin(psi) - h
    d_m = main.z_ft * math.cos(psi) - main.x_ft * math.sin(psi) - h
    mine = {"nose_load_lb": k_nose * d_n, "main_load_lb": 2 * k_main * d_m, "nose_compression_ft": d_n,
            "main_compression_ft": d_m, "theta_deg": psi / DEG}
    return StaticComparison(weight, (cg_x, cg_z), js, mine)


THRUSTER = re.compile(r'(<thruster file="direct">\s*<location unit="IN">\s*)<x> 0 </x>(\s*<y> 0 </y>\s*)<z> 0 </z>')
ROLL_SPEEDS_KT = (40.0, 60.0, 80.0, 100.0, 120.0)


def thrust_at_cg_model(planet: Planet, cg_in: tuple[float, float]) -> ModelFiles:
    """A copy of the shipped f16 whose thruster sits at ``cg_in`` (x, z, in): the one change."""
    return variant_of_shipped_model("f16", "f16_thrust_at_cg", THRUSTER,
                                    rf"\g<1><x> {cg_in[0]:.9f} </x>\g<2><z> {cg_in[1]:.9f} </z>",
                                    "thruster at the origin", planet)


def _jsbsim_roll(verbose: bool, v_end_kt: float):
    planet = Planet.flat()
    probe = Session(shipped_model("f16", planet), DT_S, verbose)
    _settle(probe)
    cg = (probe.get("inertia/cg-x-in"), probe.get("inertia/cg-z-in"))
    ses = Session(thrust_at_cg_model(planet, cg), DT_S, verbose)
    constant_atmosphere(ses, SEA_LEVEL.density_slug_ft3)
    _settle(ses)
    ac = _same_gear(ses)
    g = ses.get
    ses.set_many({"fcs/left-brake-cmd-norm": 0.0, "fcs/right-brake-cmd-norm": 0.0, "fcs/center-brake-cmd-norm": 0.0,
                  "fcs/throttle-cmd-norm[0]": 1.0, "fcs/elevator-cmd-norm": 0.0})
    ses.fdm.get_propulsion().init_running(-1)
    k_n, c_n = ac.gear.nose.stiffness_lb_ft, ac.gear.nose.damping_lb_s_ft
    k_m, c_m = ac.gear.main.stiffness_lb_ft, ac.gear.main.damping_lb_s_ft
    x0 = g("position/distance-from-start-mag-mt") / 0.3048
    step0 = ses.steps
    rows = []
    while True:
        ses.step()
        qbar_s = g("aero/qbar-psf") * ac.wing_area_ft2
        nose = max(k_n * g("gear/unit[0]/compression-ft") + c_n * g("gear/unit[0]/compression-velocity-fps"), 0.0)
        main = sum(max(k_m * g(f"gear/unit[{i}]/compression-ft") + c_m * g(f"gear/unit[{i}]/compression-velocity-fps"),
                       0.0) for i in (1, 2))
        rows.append(((ses.steps - step0) * DT_S, g("position/distance-from-start-mag-mt") / 0.3048 - x0,
                     fps_to_kt(g("velocities/vt-fps")), nose, main, g("propulsion/engine[0]/thrust-lbs"),
                     g("forces/fwz-aero-lbs") / qbar_s if qbar_s > 0 else np.nan,
                     g("forces/fwx-aero-lbs") / qbar_s if qbar_s > 0 else np.nan,
                     g("moments/m-aero-lbsft") / (qbar_s * ac.mean_chord_ft) if qbar_s > 0 else np.nan,
                     g("aero/alpha-deg")))
        if rows[-1][2] >= v_end_kt:
            break
        if (ses.steps - step0) * DT_S > 60.0:
            raise JsbsimError("stock f16 ground roll: 120 kt not reached in 60 s")
    cols = ["t_s", "x_ft", "v_kt", "nose_load_lb", "main_load_lb", "thrust_lb", "cl", "cd", "cm", "alpha_deg"]
    return ac, {c: np.array([r[k] for r in rows]) for k, c in enumerate(cols)}


@dataclass(frozen=True)
class RollComparison:
    rows: list  # per speed: distance and loads, JSBSim and project
    coefficients: dict  # C_L, C_D, C_m used (means over the roll above 30 kt) and their spread


def ground_roll(verbose: bool = False, speeds_kt=ROLL_SPEEDS_KT, dt_s: float = 0.005) -> RollComparison:
    """The full-afterburner ground roll in JSBSim and in the project, from brake release to 120 kt."""
    v_end = max(speeds_kt)
    ac, js = _jsbsim_roll(verbose, v_end + 1.0)
    fast = js["v_kt"] > 30.0
    coef = {c: float(np.mean(js[c][fast])) for c in ("cl", "cd", "cm")}
    spread = {f"{c}_spread": float(np.ptp(js[c][fast])) for c in ("cl", "cd", "cm")}
    alphas = np.array([-10.0, 10.0]) * DEG
    aero = TabulatedAero(alphas, np.full(2, coef["cl"]), np.full(2, coef["cd"]))
    pitch = TabulatedPitch(alphas, np.array([-0.5, 0.5]), np.full((2, 2), coef["cm"]), ac.pitch.moment.cm_q_per_rad)
    order = np.argsort(js["v_kt"])
    v_tab, t_tab = np.maximum.accumulate(js["v_kt"][order]), js["thrust_lb"][order]
    keep = np.concatenate([[True], np.diff(v_tab) > 1e-9])
    thrust0 = float(t_tab[keep][0])
    table = ThrustTable(v_tab[keep], t_tab[keep] / thrust0)
    mine = replace(ac, aero=aero, pitch=PitchData(pitch, ac.pitch.effector), thrust_lb=thrust0,
                   thrust_table=table, nominal_tw=thrust0 / ac.weight_lb)
    run = GroundRun(mine, arc(12 * DEG, radius_ft=600.0), propulsion=TabulatedThrust(table),
                    t_max_s=float(js["t_s"][-1]))
    res = run_rk4(run, GroundCases(np.array([4000.0]), thrust0 / ac.weight_lb, ac.weight_lb,
                                   SEA_LEVEL.density_slug_ft3), dt=dt_s, record=[0], deck_dt=dt_s)
    h = res.histories[0]
    x_mine = h["x_ft"].to_numpy() - h["x_ft"].iloc[0]
    rows = []
    for v in speeds_kt:
        row = {"v_kt": v}
        for who, t, x, vv, n, m in (("jsbsim", js["t_s"], js["x_ft"], js["v_kt"], js["nose_load_lb"],
                                      js["main_load_lb"]),
                                     ("project", h["t_s"].to_numpy(), x_mine, h["v_kt"].to_numpy(),
                                      h["nose_load_lb"].to_numpy(), h["main_load_lb"].to_numpy())):
            row.update({f"t_{who}_s": float(np.interp(v, vv, t)), f"x_{who}_ft": float(np.interp(v, vv, x)),
                        f"nose_{who}_lb": float(np.interp(v, vv, n)), f"main_{who}_lb": float(np.interp(v, vv, m))})
        rows.append(row)
    return RollComparison(rows, {**coef, **spread, "thrust_at_rest_lb": thrust0, "weight_lb": ac.weight_lb})


if __name__ == "__main__":
    r = static_comparison()
    print(f"stock f16 at {r.weight_lb:,.1f} lb, CG x {r.cg_in[0]:.3f} z {r.cg_in[1]:.3f} in")
    for row in r.rows():
        print(f"{row['quantity']:22s} jsbsim {row['jsbsim']:12.6f} project {row['project']:12.6f} "
              f"diff {row['difference']:+.3e}")
    roll = ground_roll()
    print(roll.coefficients)
    for row in roll.rows:
        print(" ".join(f"{k} {v:.6g}" for k, v in row.items()))
