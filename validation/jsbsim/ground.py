"""The stock JSBSim f16 at rest on its own gear against the project's ground run with the same gear data.

JSBSim's BOGEY contacts (f16.xml NOSE_LG, LEFT_MLG, RIGHT_MLG) are what the project's F-16 gear comes from;
here JSBSim's own instance settles on a flat runway (the SPEC's flat, non-rotating planet, brakes on, engine
off) and its strut compressions, loads (spring x compression: at rest the dampers carry nothing) and pitch
attitude are compared with ``ground.static_state`` for an aircraft of JSBSim's weight, pitch inertia and CG
(as loaded: fuel and pilot move it from the empty CG the aircraft file measures its gear from).

What this does not check: JSBSim has no curved ground, so the ramp (curvature, the edge) is checked only
against the closed forms of tests/test_ground.py; and the full-thrust ground roll is not compared here (the
stock f16's thrust line sits 3.6 in above its CG, which the project's thrust-through-the-CG model does not
have: the nose-down thrust moment would shift some 700 lb from the nose gear at full afterburner).
"""

import math
from dataclasses import dataclass, replace

from aircraft import load_aircraft
from aircraft.constants import DEG
from aircraft.gear import LandingGear
from ground import GroundRun, arc, static_state

from .model import Planet
from .session import Session, shipped_model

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


def static_comparison(verbose: bool = False) -> StaticComparison:
    """Settle the stock f16 on a flat runway in JSBSim and solve the same gear in the project."""
    ses = Session(shipped_model("f16", Planet.flat()), DT_S, verbose)
    ses.set_many({"ic/terrain-elevation-ft": 0.0, "ic/h-agl-ft": 5.4, "ic/vt-fps": 0.0, "ic/theta-deg": 0.0,
                  "ic/lat-gc-rad": 0.0, "ic/long-gc-rad": 0.0, "ic/psi-true-deg": 0.0, "gear/gear-cmd-norm": 1.0,
                  "propulsion/fuel_freeze": 1.0, "fcs/fbw-override": 1.0, "fcs/left-brake-cmd-norm": 1.0,
                  "fcs/right-brake-cmd-norm": 1.0, "fcs/center-brake-cmd-norm": 1.0})
    ses.run_ic()
    for _ in range(int(SETTLE_S / DT_S)):
        ses.step()
    g = ses.get
    weight = g("inertia/weight-lbs")
    cg_x, cg_z = g("inertia/cg-x-in"), g("inertia/cg-z-in")
    f16 = load_aircraft("F-16")
    k_nose, k_main = f16.gear.nose.stiffness_lb_ft, f16.gear.main.stiffness_lb_ft
    comp = [g(f"gear/unit[{i}]/compression-ft") for i in range(3)]
    js = {"nose_load_lb": k_nose * comp[0], "main_load_lb": k_main * (comp[1] + comp[2]),
          "nose_compression_ft": comp[0], "main_compression_ft": 0.5 * (comp[1] + comp[2]),
          "theta_deg": g("attitude/theta-deg")}
    # The same gear about JSBSim's loaded CG (f16.xml contact points: nose x -299.6 z -72, main x -158.6
    # z -71.6 in; structural x aft, z up).
    nose = replace(f16.gear.nose, x_ft=(cg_x + 299.6) / 12.0, z_ft=(cg_z + 72.0) / 12.0)
    main = replace(f16.gear.main, x_ft=(cg_x + 158.6) / 12.0, z_ft=(cg_z + 71.6) / 12.0)
    ac = replace(f16, weight_lb=weight, iyy_slug_ft2=g("inertia/iyy-slugs_ft2"), gear=LandingGear(nose, main))
    run = GroundRun(ac, arc(12 * DEG, radius_ft=600.0))
    h, psi = static_state(run, weight)
    d_n = nose.z_ft * math.cos(psi) - nose.x_ft * math.sin(psi) - h
    d_m = main.z_ft * math.cos(psi) - main.x_ft * math.sin(psi) - h
    mine = {"nose_load_lb": k_nose * d_n, "main_load_lb": 2 * k_main * d_m, "nose_compression_ft": d_n,
            "main_compression_ft": d_m, "theta_deg": psi / DEG}
    return StaticComparison(weight, (cg_x, cg_z), js, mine)


if __name__ == "__main__":
    r = static_comparison()
    print(f"stock f16 at {r.weight_lb:,.1f} lb, CG x {r.cg_in[0]:.3f} z {r.cg_in[1]:.3f} in")
    for row in r.rows():
        print(f"{row['quantity']:22s} jsbsim {row['jsbsim']:12.6f} project {row['project']:12.6f} "
              f"diff {row['difference']:+.3e}")
