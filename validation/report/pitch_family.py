"""The stick-fixed law for each aircraft (issue 14): launch speed against the fixed effector setting, beside
the two ideal laws, at ramps 12 and 15 deg and the nominal T/W; the best fixed setting with its launch speed.

`python -m validation.report.pitch_family [--out DIR]` prints the table, keeps it in
validation/results/pitch_family.json and draws DIR/stick_fixed_family.png (default validation/results).
Not yet a section of the HTML report (validation/report/page.py).
"""

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve_batch
from qdomain.best import best_stick_fixed
from qdomain.effector import StickFixed

from .. import keep
from ..benchmarks.bench_pitch import trimmable_settings

RAMPS_DEG = (12.0, 15.0)
SETTINGS = 9
RESULTS = Path(__file__).resolve().parents[1] / "results"


def family_frame() -> pd.DataFrame:
    """One row per aircraft, ramp and setting (deg, kt), with the ideal laws' launch speeds beside."""
    rows = []
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        settings = trimmable_settings(ac, SETTINGS)
        for ramp in RAMPS_DEG:
            cases = [QCase(ac, ac.nominal_tw, ramp * DEG, StickFixed(float(d))) for d in settings]
            ideal = solve_batch([QCase(ac, ac.nominal_tw, ramp * DEG, law)
                                 for law in (ConstantPitch(), OptimumAlpha())])
            for d, sol in zip(settings, solve_batch(cases), strict=True):
                rows.append({"aircraft": ac.name, "tw": ac.nominal_tw, "ramp_deg": ramp, "elevator_deg": d / DEG,
                             "feasible": sol.feasible, "v_launch_kt_q": sol.v_launch_kt if sol.feasible else np.nan,
                             "alpha_trim_deg": sol.case.alpha_trim_rad / DEG,
                             "v_launch_constant_psi_kt": ideal[0].v_launch_kt if ideal[0].feasible else np.nan,
                             "v_launch_optimum_alpha_kt": ideal[1].v_launch_kt if ideal[1].feasible else np.nan,
                             "reason": sol.reason})
    return pd.DataFrame(rows)


def best_frame() -> pd.DataFrame:
    rows = []
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        for ramp in RAMPS_DEG:
            b = best_stick_fixed(QCase(ac, ac.nominal_tw, ramp * DEG, StickFixed(0.0)))
            rows.append({"aircraft": ac.name, "ramp_deg": ramp, "best_elevator_deg": b.delta_rad / DEG,
                         "v_launch_kt_q": b.solution.v_launch_kt if b.solution.feasible else np.nan,
                         "rise_1deg_below_kt": b.rise_1deg_kt[0], "rise_1deg_above_kt": b.rise_1deg_kt[1],
                         "reason": b.solution.reason})
    return pd.DataFrame(rows)


def figure(frame: pd.DataFrame, best: pd.DataFrame):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(frame["aircraft"]))
    fig, axes = plt.subplots(1, len(names), figsize=(4 * len(names), 3.6), constrained_layout=True)
    for ax, name in zip(np.atleast_1d(axes), names, strict=True):
        for ramp, style in zip(RAMPS_DEG, ("-", "--"), strict=True):
            f = frame[(frame.aircraft == name) & (frame.ramp_deg == ramp)]
            ax.plot(f.elevator_deg, f.v_launch_kt_q, "o" + style, color="k", label=f"stick fixed, ramp {ramp:g}")
            ax.axhline(f.v_launch_constant_psi_kt.iloc[0], color="C0", ls=style, lw=1, label=f"constant psi, {ramp:g}")
            ax.axhline(f.v_launch_optimum_alpha_kt.iloc[0], color="C3", ls=style, lw=1,
                       label=f"optimum alpha, {ramp:g}")
            b = best[(best.aircraft == name) & (best.ramp_deg == ramp)]
            ax.plot(b.best_elevator_deg, b.v_launch_kt_q, "*", color="C2", ms=10)
        if not frame[frame.aircraft == name].feasible.any():
            ax.text(0.5, 0.5, "stick fixed infeasible at this T/W:\nF <= 0 (it decelerates) for every setting",
                    transform=ax.transAxes, ha="center", fontsize=8)
        ax.set_title(f"{name}, T/W {frame[frame.aircraft == name].tw.iloc[0]:g}")
        ax.set_xlabel("fixed elevator (deg)")
        ax.set_ylabel("launch speed (kt)")
        ax.grid(alpha=0.3)
    np.atleast_1d(axes)[0].legend(fontsize=6)
    return fig


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    frame, best = family_frame(), best_frame()
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(frame.drop(columns=["reason"]).to_string(index=False, float_format="%.2f"))
        print(best.drop(columns=["reason"]).to_string(index=False, float_format="%.3f"))
        print(best[["aircraft", "ramp_deg", "reason"]].to_string(index=False))
    results = {"family": frame.to_dict(orient="records"), "best": best.to_dict(orient="records")}
    print(f"kept in {keep('pitch_family', results, RESULTS)}")
    fig = figure(frame, best)
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / "stick_fixed_family.png", dpi=110)
    print(f"figure {args.out / 'stick_fixed_family.png'}")


if __name__ == "__main__":
    main()
