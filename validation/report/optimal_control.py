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


def speed_rows(names=None, ramps_deg=RAMPS_DEG, verbose: bool = False, solutions: list | None = None) -> pd.DataFrame:
    """One row per aircraft and ramp (``FourSpeeds.summary`` and the open-loop replay); ``solutions``: a list
    that receives each case's optimal solution (for its figure)."""
    rows = []
    for name in names or shipped_aircraft_names():
        ac = load_aircraft(name)
        for ramp in ramps_deg:
            fs = four_speeds(OptimalCase(Flyout(ac, ramp * DEG, OptimumAlpha()), ac.nominal_tw))
            s = fs.summary()
            sol = fs.optimal
            if solutions is not None:
                solutions.append(sol)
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
            if verbose:
                print(f"{ac.name} ramp {ramp:g}: Q {s['v_launch_kt_q_optimum_alpha']:.3f}, optimal "
                      f"{s['v_launch_kt_optimal']}, controller {s['v_launch_kt_controller']:.3f}, constant psi "
                      f"{s['v_launch_kt_constant_psi']:.3f}, reference following "
                      f"{s['v_launch_kt_reference_following']} ({s['solver_status']}, {s['iterations']} it)",
                      flush=True)
    return pd.DataFrame(rows)


def optimal_figure(solution, title: str):
    """alpha, effector, theta and airspeed against time: optimal control and the default controller's fly-out."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    opt, ctl = solution.frame, solution.warm.frame
    fig, axes = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    panels = [(axes[0, 0], "alpha_deg", "alpha (deg)"), (axes[0, 1], "delta_deg", "effector (deg, + TE down)"),
              (axes[1, 0], "theta_deg", "theta (deg)"), (axes[1, 1], "v_kt", "airspeed (kt)")]
    for ax, col, label in panels:
        ax.plot(opt["t_s"], opt[col], label=f"optimal control, {solution.v_launch_kt:.2f} kt")
        ax.plot(ctl["t_s"], ctl[col], "--", label=f"default controller, {solution.warm.v_exit_kt:.2f} kt")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes[1, 0].axhline(0.0, color="k", lw=0.8)
    axes[0, 0].legend(fontsize=8)
    for ax in axes[1]:
        ax.set_xlabel("time from the ramp exit (s)")
        ax.set_xlim(0, max(opt["t_s"].iloc[-1], 1.0) * 1.2)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def main():
    frame = speed_rows(verbose=True)
    path = keep("optimal_control", {"replay_dt_s": REPLAY_DT_S, "below": BELOW,
                                    "rows": frame.to_dict(orient="records")})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
