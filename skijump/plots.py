"""Figures the command line writes (matplotlib, no display needed)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402

from aircraft.vocabulary import header  # noqa: E402
from validation.report.figures import draw_failure_curve  # noqa: E402


def save_figure(fig, path: Path) -> None:
    """The figure as PNG into ``path`` (the command's reserved temporary: it is renamed into place with the
    command's other outputs)."""
    fig.savefig(Path(path), format="png", dpi=110)
    plt.close(fig)


def flyout_figure(history, title: str, exit_height_ft: float | None = None):
    """Height (with the ramp exit's level and the surface below it), airspeed, climb angle, alpha and pitch
    attitude, both accelerations and the effector against time; ``title`` names the case and its outcome."""
    h = history.frame
    fig, axes = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    panels = [
        (axes[0, 0], [("h_ft", "height above the ramp exit")], "height above the ramp exit (ft)"),
        (axes[0, 1], [("v_kt", "true airspeed")], "true airspeed (kt)"),
        (axes[1, 0], [("theta_deg", "theta (climb angle)")], "theta (deg)"),
        (axes[1, 1], [("alpha_deg", "alpha"), ("psi_deg", "psi (pitch attitude)")], "angle (deg)"),
        (axes[2, 0], [("accel_along_g", "along the path"), ("accel_normal_g", "normal to the path")],
         "acceleration (g)"),
        (axes[2, 1], [("delta_deg", "effector position"), ("delta_cmd_deg", "effector command")],
         "effector (deg, + trailing edge down)"),
    ]
    for ax, series, label in panels:
        for col, name in series:
            if h[col].notna().any():
                ax.plot(h["t_s"], h[col], label=name)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if len(series) > 1:
            ax.legend(fontsize=8)
    axes[1, 0].axhline(0.0, color="k", lw=0.8)
    ax = axes[0, 0]
    ax.axhline(0.0, color="0.4", lw=0.8, ls="--", label="ramp exit level")
    if exit_height_ft is not None:
        low = min(float(h["h_ft"].min()), 0.0)
        ax.axhline(-exit_height_ft, color="C3", lw=1.5, label=f"surface, {exit_height_ft:g} ft below the exit")
        ax.set_ylim(bottom=min(low, -exit_height_ft) - 0.08 * exit_height_ft)
    ax.legend(fontsize=8)
    for ax in axes[2]:
        ax.set_xlabel("time from the ramp exit (s)")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def montecarlo_figure(result):
    """Failed and flown runs against the two largest errors; min theta and sink; the sensitivity."""
    import numpy as np
    t, s = result.table, result.summary
    fig, axes = plt.subplots(2, 2, figsize=(11, 8))
    names = [r["error"] for r in s["sensitivity"]][:2] or ["speed_error_kt", "thrust_error"]
    if len(names) == 1:
        names.append("run")
    ax = axes[0, 0]
    ok = ~t["failed"].to_numpy()
    ax.scatter(t[names[0]][ok], t[names[1]][ok], s=3, alpha=0.4, label="flies away")
    ax.scatter(t[names[0]][~ok], t[names[1]][~ok], s=3, alpha=0.6, color="C3", label="fails")
    ax.set_xlabel(header(names[0]))
    ax.set_ylabel(header(names[1]))
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.yaxis.set_major_locator(MaxNLocator(6))
    ax.legend(fontsize=8)
    ax.set_title("runs against the two errors that matter most", fontsize=10)
    ax = axes[0, 1]
    theta = t["min_theta_deg"].to_numpy()
    ax.hist(theta[np.isfinite(theta)], bins=60)
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlabel("lowest climb angle theta after the exit (deg)")
    ax.set_ylabel("runs")
    ax = axes[1, 0]
    sink = t["sink_ft"].to_numpy()
    ax.hist(sink[sink > 0], bins=60, color="C3")
    ax.set_xlabel("height lost by the runs that lose height (ft)")
    ax.set_ylabel("runs")
    ax = axes[1, 1]
    sens = s["sensitivity"]
    ax.barh([header(r["error"]) for r in sens], [r["corr_with_failure"] for r in sens])
    ax.set_xlabel("correlation with failure (-)")
    ax.axvline(0.0, color="k", lw=0.8)
    fig.suptitle(f"{s['aircraft']} {s['law']}: p_fail {s['p_fail']:.4g} [{s['ci_low']:.3g}, {s['ci_high']:.3g}], "
                 f"{s['runs']:,} runs at {s['v_exit_kt_nominal']:.2f} kt")
    fig.tight_layout()
    return fig


def margin_figure(result):
    """p_fail against margin with its 95 % interval, the target and the answer."""
    c, s = result.curve, result.summary
    fig, ax = plt.subplots(figsize=(8, 5))
    ax.set_yscale("log")
    draw_failure_curve(ax, c)
    ax.fill_between([], [], [], color="C0", alpha=0.15, label="95 % interval (Wilson)")
    ax.plot([], [], color="C0", lw=0.8, ls="-.", label="upper end of the interval where no run fails")
    ax.plot([], [], color="C0", lw=0.8, ls=":", label="from here no run fails")
    ax.axhline(s["p_fail_target"], color="k", ls="--", lw=0.8, label=f"target {s['p_fail_target']:g}")
    ax.axvline(s["margin_kt"], color="C3", lw=1.0, label=f"margin {s['margin_kt']:.2f} kt")
    ax.set_xlabel("margin above the Q-domain launch speed (kt)")
    ax.set_ylabel("failure probability (-)")
    ax.set_title(f"{s['aircraft']} {s['law']}, {s['controller']} controller, T/W {s['tw']:g}, ramp {s['ramp_deg']:g} "
                 f"deg\nQ-domain launch speed {s['v_launch_kt_q']:.2f} kt; {s['runs']:,} runs", fontsize=10)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    return fig

