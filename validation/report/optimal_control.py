"""The four launch speeds of every shipped aircraft at its nominal T/W, ramps 8/12/15 deg, alpha_exit 0
(``python -m validation.report.optimal_control``): the Q-domain optimum-alpha bound, optimal control, the
default controller on the optimum-alpha law and constant psi with the default controller; and, for each
optimum, its effector history flown open loop in the RK4 simulator at the optimal speed and 0.5 % below.

Numbers for validation/notes/optimal-control.md, kept in validation/results/optimal_control.json.
"""

import pandas as pd

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from optimal import OptimalCase, four_speeds
from qdomain import OptimumAlpha
from sim import Flyout, fly_rk4, pass_margin

from .. import keep

RAMPS_DEG = (8.0, 12.0, 15.0)
REPLAY_DT_S = 0.001
BELOW = 0.995


def speed_rows(names=None, ramps_deg=RAMPS_DEG) -> pd.DataFrame:
    rows = []
    for name in names or shipped_aircraft_names():
        ac = load_aircraft(name)
        for ramp in ramps_deg:
            fs = four_speeds(OptimalCase(Flyout(ac, ramp * DEG, OptimumAlpha()), ac.nominal_tw))
            s = fs.summary()
            sol = fs.optimal
            if sol.found:
                res = fly_rk4(sol.open_loop_flyout(), sol.case.runs([sol.v_launch_kt, BELOW * sol.v_launch_kt]),
                              dt=REPLAY_DT_S)
                margin = pass_margin(res.metrics, 0.0)
                s["open_loop_min_theta_rad"] = float(res.metrics.min_theta_rad[0])
                s["open_loop_passes_at_optimum"] = bool(margin[0] >= -1e-4)
                s["open_loop_fails_below"] = bool(margin[1] < 0)
                v_follow = s["v_launch_kt_reference_following"]
                s["reference_following_vs_optimal"] = None if v_follow is None else v_follow / sol.v_launch_kt - 1
            rows.append(s)
            print(f"{ac.name} ramp {ramp:g}: Q {s['v_launch_kt_q_optimum_alpha']:.3f}, optimal "
                  f"{s['v_launch_kt_optimal']}, controller {s['v_launch_kt_controller']:.3f}, constant psi "
                  f"{s['v_launch_kt_constant_psi']:.3f}, reference following {s['v_launch_kt_reference_following']} "
                  f"({s['solver_status']}, {s['iterations']} it)", flush=True)
    return pd.DataFrame(rows)


def main():
    frame = speed_rows()
    path = keep("optimal_control", {"replay_dt_s": REPLAY_DT_S, "below": BELOW,
                                    "rows": frame.to_dict(orient="records")})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
