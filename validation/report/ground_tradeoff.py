"""The ramp designer's trade-off: a steeper or tighter ramp flies out from a shorter deck run (a lower exit
speed), and loads the gear more. For the F-16 (35,000 lb, T/W 0.9, the effector held at 0 deg, then constant
psi = the ramp angle with the default controller): for each circular-arc ramp (exit angle x radius) the
shortest deck run that flies out, the exit state there and the peak gear loads (their ratio to the static
loads), with m V^2 / (R W) beside them (the centripetal load a point on the arc would add, in g).

``python -m validation.report.ground_tradeoff`` prints the table, keeps it in
validation/results/ground_tradeoff.json and draws validation/results/ground_tradeoff.png.
"""

import pandas as pd

from aircraft import DEG, G0_FT_S2, RHO_SL_SLUG_FT3, load_aircraft
from aircraft.constants import kt_to_fps
from ground import GroundRun, Rollup, arc, shortest_deck_run

from .. import RESULTS, keep

RAMPS_DEG = (6.0, 9.0, 12.0)
RADII_FT = (300.0, 600.0, 1000.0)
TW = 0.9
REL_TOL = 3e-3


def tradeoff(ramps_deg=RAMPS_DEG, radii_ft=RADII_FT, tw: float = TW, aircraft: str = "F-16",
             rel_tol: float = REL_TOL) -> pd.DataFrame:
    ac = load_aircraft(aircraft)
    rows = []
    for ramp in ramps_deg:
        for radius in radii_ft:
            found = shortest_deck_run(Rollup(GroundRun(ac, arc(ramp * DEG, radius_ft=radius))), tw, rel_tol=rel_tol)
            row = {"aircraft": ac.name, "tw": tw, "ramp_deg": ramp, "radius_ft": radius, "found": found.found,
                   "deck_run_min_ft": found.deck_run_ft}
            if found.found:
                s = found.at.summary(0)
                v = kt_to_fps(s["v_exit_kt"])
                row.update({k: s[k] for k in ("v_exit_kt", "theta_exit_deg", "q_exit_deg_s", "alpha_exit_deg",
                                              "peak_nose_load_lb", "peak_main_load_lb", "peak_load_ratio_nose",
                                              "peak_load_ratio_main", "nose_bottomed", "main_bottomed")})
                row["centripetal_g"] = v * v / (radius * G0_FT_S2)
            rows.append(row)
    return pd.DataFrame(rows)


def tradeoff_figure(frame: pd.DataFrame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for radius, part in frame[frame["found"]].groupby("radius_ft"):
        axes[0].plot(part["v_exit_kt"], part["peak_load_ratio_main"], "o-", label=f"R {radius:g} ft")
        axes[1].plot(part["ramp_deg"], part["deck_run_min_ft"], "o-", label=f"R {radius:g} ft")
        for _, r in part.iterrows():
            axes[0].annotate(f"{r['ramp_deg']:g} deg", (r["v_exit_kt"], r["peak_load_ratio_main"]), fontsize=7)
    axes[0].set_xlabel("exit speed at the shortest deck run (kt)")
    axes[0].set_ylabel("peak main-gear load / static")
    axes[1].set_xlabel("ramp exit angle (deg)")
    axes[1].set_ylabel("shortest deck run that flies out (ft)")
    for ax in axes:
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    name = frame["aircraft"].iloc[0]
    fig.suptitle(f"{name}, T/W {frame['tw'].iloc[0]:g}: ramp angle and radius against deck run and gear load "
                 f"(sea level, rho {RHO_SL_SLUG_FT3})")
    fig.tight_layout()
    return fig


def rollup_figure(frame, title: str, surface_ft: float | None = None):
    """Brake release to the fly-out's end: height, airspeed, pitch attitude and rate, and the gear loads as a
    ratio of their static loads, against time; ``surface_ft``: the surface below (the sea), ft above the deck
    (negative), drawn in the height panel."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    ground = frame[frame["phase"] == "ground"]
    panels = [
        (axes[0, 0], frame, [("h_ft", "CG height above the deck")], "height (ft)"),
        (axes[0, 1], frame, [("v_kt", "true airspeed")], "true airspeed (kt)"),
        (axes[1, 0], frame, [("theta_deg", "theta"), ("psi_deg", "psi (pitch attitude)"), ("alpha_deg", "alpha")],
         "angle (deg)"),
        (axes[1, 1], frame, [("q_deg_s", "pitch rate")], "q (deg/s)"),
        (axes[2, 0], ground, [("nose_load_ratio", "nose"), ("main_load_ratio", "main")], "gear load / static"),
        (axes[2, 1], ground, [("nose_stroke_ft", "nose"), ("main_stroke_ft", "main")], "oleo stroke (ft)"),
    ]
    t_exit = ground["t_s"].iloc[-1]
    for ax, data, series, label in panels:
        for col, name in series:
            ax.plot(data["t_s"], data[col], label=name)
        ax.axvline(t_exit, color="k", lw=0.6, ls=":")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(series) > 1:
            ax.legend(fontsize=8)
    if surface_ft is not None:
        axes[0, 0].axhline(surface_ft, color="tab:blue", lw=1.2, ls="--", label="surface (impact below it)")
        axes[0, 0].legend(fontsize=8)
    for ax in axes[2]:
        ax.set_xlabel("time from brake release (s)")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    return fig


def main():
    frame = tradeoff()
    pd.set_option("display.width", 220)
    print(frame.to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    print(f"kept in {keep('ground_tradeoff', {'rows': frame.to_dict(orient='records')})}")
    fig = tradeoff_figure(frame)
    fig.savefig(RESULTS / "ground_tradeoff.png", dpi=110)
    print(f"drawn in {RESULTS / 'ground_tradeoff.png'}")


if __name__ == "__main__":
    main()
