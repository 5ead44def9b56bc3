"""The stick-fixed law for each aircraft (issue 14): launch speed against the fixed effector setting, beside
the two ideal laws, at ramps 12 and 15 deg and the nominal T/W; the best fixed setting with its launch speed.

`python -m validation.report.pitch_family [--out DIR]` prints the table, keeps it in
validation/results/pitch_family.json and draws DIR/stick_fixed_family.png (default validation/results).
The report's stick-fixed section (validation/report/page.py, ``stick_fixed_section``) shows the same.
"""

import argparse
from dataclasses import replace
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft import DEG, load_aircraft, shipped_aircraft_names
from aircraft.defaults import ENGINE
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve_batch
from qdomain.best import best_stick_fixed
from qdomain.effector import StickFixed
from sim import pitch_engine

from .. import keep
from ..benchmarks.bench_pitch import trimmable_settings

RAMPS_DEG = (12.0, 15.0)
SETTINGS = 9
Q_EXITS_DEG_S = (0.0, 2.0, 4.0, 6.0, 8.0)  # exit pitch rates of the rate family (the ramp's nose-up rate)
RESULTS = Path(__file__).resolve().parents[1] / "results"


def _v(sol) -> float:
    return sol.v_launch_kt if sol.feasible else np.nan


def ideal_speeds(ac, ramp_deg: float) -> dict:
    """The two ideal laws' Q-domain launch speeds (kt) at the aircraft's nominal T/W: constant psi = ramp and
    optimum alpha (alpha_max 15 deg)."""
    cpsi, opt = solve_batch([QCase(ac, ac.nominal_tw, ramp_deg * DEG, law)
                             for law in (ConstantPitch(), OptimumAlpha())])
    return {"v_launch_kt_q_constant_psi": _v(cpsi), "v_launch_kt_q_optimum_alpha": _v(opt)}


def family_frame(names=None, settings: int = SETTINGS, solutions: list | None = None,
                 engine: str = ENGINE) -> pd.DataFrame:
    """One row per aircraft, ramp and setting (deg, kt), with the ideal laws' launch speeds beside; ``settings``
    evenly across each aircraft's trimmable range; ``solutions``: a list that receives each row's solution, with
    its path; ``engine``: what flies the Q-domain paths ("compiled" or "numpy", ``sim.engine.pitch_engine``)."""
    rows = []
    for name in names or shipped_aircraft_names():
        ac = load_aircraft(name)
        deltas = trimmable_settings(ac, settings)
        for ramp in RAMPS_DEG:
            cases = [QCase(ac, ac.nominal_tw, ramp * DEG, StickFixed(float(d))) for d in deltas]
            ideal = ideal_speeds(ac, ramp)
            sols = solve_batch(cases, record_path=solutions is not None, engine=pitch_engine(engine))
            if solutions is not None:
                solutions.extend(sols)
            for d, sol in zip(deltas, sols, strict=True):
                rows.append({"aircraft": ac.name, "tw": ac.nominal_tw, "ramp_deg": ramp, "elevator_deg": d / DEG,
                             "feasible": sol.feasible, "v_launch_kt_q": _v(sol),
                             "alpha_trim_deg": sol.case.alpha_trim_rad / DEG, **ideal, "reason": sol.reason})
    return pd.DataFrame(rows)


def best_frame(names=None, engine: str = ENGINE) -> pd.DataFrame:
    """The best fixed setting (``qdomain.best``) per aircraft and ramp with its launch speed, its moment trim,
    the ideal laws' launch speeds beside, and how flat the optimum is (deg, kt); ``engine`` as ``family_frame``."""
    rows = []
    for name in names or shipped_aircraft_names():
        ac = load_aircraft(name)
        for ramp in RAMPS_DEG:
            b = best_stick_fixed(QCase(ac, ac.nominal_tw, ramp * DEG, StickFixed(0.0)), engine=pitch_engine(engine))
            rows.append({"aircraft": ac.name, "tw": ac.nominal_tw, "ramp_deg": ramp,
                         "best_elevator_deg": b.delta_rad / DEG,
                         "alpha_trim_deg": b.solution.case.alpha_trim_rad / DEG, "v_launch_kt_q": _v(b.solution),
                         **ideal_speeds(ac, ramp), "launch_rise_1deg_below_kt": b.rise_1deg_kt[0],
                         "launch_rise_1deg_above_kt": b.rise_1deg_kt[1], "reason": b.solution.reason})
    return pd.DataFrame(rows)


def grid_best_frame(family: pd.DataFrame) -> pd.DataFrame:
    """The lowest launch speed of ``family_frame`` per aircraft and ramp (the quick report's stand-in for the
    search of ``best_frame``, same columns but the flatness): the best setting on the grid, not searched."""
    rows = []
    for (name, ramp), part in family.groupby(["aircraft", "ramp_deg"], sort=False):
        flies = part[part["feasible"].astype(bool)]
        r = part.iloc[len(part) // 2] if flies.empty else flies.loc[flies["v_launch_kt_q"].idxmin()]
        rows.append({"aircraft": name, "tw": r["tw"], "ramp_deg": ramp,
                     "best_elevator_deg": np.nan if flies.empty else r["elevator_deg"],
                     "alpha_trim_deg": r["alpha_trim_deg"], "v_launch_kt_q": r["v_launch_kt_q"],
                     "v_launch_kt_q_constant_psi": r["v_launch_kt_q_constant_psi"],
                     "v_launch_kt_q_optimum_alpha": r["v_launch_kt_q_optimum_alpha"], "reason": r["reason"]})
    return pd.DataFrame(rows)


def rate_frame(best: pd.DataFrame, q_exits_deg_s=Q_EXITS_DEG_S, engine: str = ENGINE) -> pd.DataFrame:
    """Launch speed against the exit pitch rate (deg/s) at each aircraft's best setting, per ramp (kt); ``engine``
    as ``family_frame``."""
    rows = []
    for b in best[np.isfinite(best["best_elevator_deg"])].itertuples():
        ac = load_aircraft(b.aircraft)
        law = StickFixed(b.best_elevator_deg * DEG)
        cases = [QCase(ac, ac.nominal_tw, b.ramp_deg * DEG, replace(law, q_exit_rad_s=r * DEG)) for r in q_exits_deg_s]
        for r, sol in zip(q_exits_deg_s, solve_batch(cases, engine=pitch_engine(engine)), strict=True):
            rows.append({"aircraft": b.aircraft, "tw": ac.nominal_tw, "ramp_deg": b.ramp_deg,
                         "elevator_deg": b.best_elevator_deg, "q_exit_deg_s": r, "feasible": sol.feasible,
                         "v_launch_kt_q": _v(sol), "reason": sol.reason})
    return pd.DataFrame(rows, columns=["aircraft", "tw", "ramp_deg", "elevator_deg", "q_exit_deg_s", "feasible",
                                       "v_launch_kt_q", "reason"])


def figure(frame: pd.DataFrame, best: pd.DataFrame, rates: pd.DataFrame | None = None):
    """Launch speed against the fixed setting (top row; the best setting starred) and, with ``rates``, against
    the exit pitch rate at the best setting (bottom row), one column per aircraft, beside the ideal laws."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = list(dict.fromkeys(frame["aircraft"]))
    n_rows = 1 if rates is None else 2
    if len(names) == 1 and rates is not None:  # one aircraft: its two panels side by side, not stacked
        fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
        axes = axes.reshape(2, 1)
    else:
        fig, axes = plt.subplots(n_rows, len(names), figsize=(4 * len(names), 3.6 * n_rows), constrained_layout=True,
                                 squeeze=False)
    for col, name in enumerate(names):
        ax = axes[0, col]
        for ramp, style in zip(RAMPS_DEG, ("-", "--"), strict=True):
            f = frame[(frame.aircraft == name) & (frame.ramp_deg == ramp)]
            ax.plot(f.elevator_deg, f.v_launch_kt_q, "o" + style, color="k", label=f"stick fixed, ramp {ramp:g}")
            _ideal_lines(ax, f, ramp, style)
            b = best[(best.aircraft == name) & (best.ramp_deg == ramp)]
            ax.plot(b.best_elevator_deg, b.v_launch_kt_q, "*", color="C2", ms=10)
        if not frame[frame.aircraft == name].feasible.any():
            ax.text(0.5, 0.5, "stick fixed infeasible at this T/W:\nF <= 0 (it decelerates) for every setting",
                    transform=ax.transAxes, ha="center", fontsize=8)
        ax.set_title(f"{name}, T/W {frame[frame.aircraft == name].tw.iloc[0]:g}")
        ax.set_xlabel("fixed elevator (deg)")
        if rates is not None:
            ax = axes[1, col]
            for ramp, style in zip(RAMPS_DEG, ("-", "--"), strict=True):
                r = rates[(rates.aircraft == name) & (rates.ramp_deg == ramp)]
                if len(r):
                    ax.plot(r.q_exit_deg_s, r.v_launch_kt_q, "s" + style, color="k",
                            label=f"best setting {r.elevator_deg.iloc[0]:.2f} deg, ramp {ramp:g}")
                _ideal_lines(ax, frame[(frame.aircraft == name) & (frame.ramp_deg == ramp)], ramp, style)
            if not len(rates[rates.aircraft == name]):
                ax.text(0.5, 0.5, "no setting flies", transform=ax.transAxes, ha="center", fontsize=8)
            ax.set_title(f"{name}: exit pitch rate at the best setting")
            ax.set_xlabel("exit pitch rate (deg/s, nose up)")
            ax.legend(fontsize=6)
    for ax in axes.flat:
        ax.set_ylabel("launch speed (kt)")
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=6)
    return fig


def _ideal_lines(ax, f, ramp, style):
    ax.axhline(f.v_launch_kt_q_constant_psi.iloc[0], color="C0", ls=style, lw=1, label=f"constant psi, {ramp:g}")
    ax.axhline(f.v_launch_kt_q_optimum_alpha.iloc[0], color="C3", ls=style, lw=1, label=f"optimum alpha, {ramp:g}")


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", type=Path, default=RESULTS)
    args = p.parse_args(argv)
    frame, best = family_frame(), best_frame()
    rates = rate_frame(best)
    with pd.option_context("display.width", 200, "display.max_columns", 20):
        print(frame.drop(columns=["reason"]).to_string(index=False, float_format="%.2f"))
        print(best.drop(columns=["reason"]).to_string(index=False, float_format="%.3f"))
        print(best[["aircraft", "ramp_deg", "reason"]].to_string(index=False))
        print(rates.drop(columns=["reason"]).to_string(index=False, float_format="%.2f"))
    results = {"family": frame.to_dict(orient="records"), "best": best.to_dict(orient="records"),
               "rates": rates.to_dict(orient="records")}
    print(f"kept in {keep('pitch_family', results, RESULTS)}")
    fig = figure(frame, best, rates)
    args.out.mkdir(parents=True, exist_ok=True)
    fig.savefig(args.out / "stick_fixed_family.png", dpi=110)
    print(f"figure {args.out / 'stick_fixed_family.png'}")


if __name__ == "__main__":
    main()
