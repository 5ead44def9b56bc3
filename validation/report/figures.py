"""Figures 1-33 of the report (section 3), regenerated from the exact Q-domain solver.

Each figure is one ``FigureSpec`` in the constant table ``FIGURES``: the solver runs it needs
(``Run``: aircraft, T/W, ramp, law and how far past the launch point the plotted path goes) and
a function that draws it from their solutions. ``make_figures`` solves the runs of every
requested figure in one ``solve_batch`` call (runs shared between figures are solved once), then
draws each figure and writes it atomically; ``figure(n)`` builds one figure, whose Line2D data
the tests read back.

Conventions: radians inside, degrees only in labels and legends. Q = rho V^2 S / (2 W) is
nondimensional; accelerations are in g; the "efficiency" dtheta/dQ is in radians per unit Q.
Airspeeds in knots are sea-level true airspeeds at the aircraft's nominal weight (``QCase.v_kt``).
As in the report, the curves continue past the launch point (theta = theta_ramp), which is
marked on each; an infeasible case is not drawn, and the legend says why.
"""

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field, replace
from functools import partial
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import viridis
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from aircraft import DEG, InputError, OutputSet, load_aircraft
from aircraft.progress import bar as progress_bar
from qdomain import (
    ConstantPitch,
    Law,
    OptimumAlpha,
    QCase,
    QPath,
    QSolution,
    dtheta_dq,
    optimum_alpha,
    path_accels_g,
    solve_batch,
)

# ---- the report's parameter tables (section 3), radians where they are angles -------------------

AIRCRAFT = ("F-4", "A-10", "F-15", "F-16")
TW_ALL = (0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0)  # section 3.1.1 (Figs 1-5, 11-13)
TW_OPTIMUM = TW_ALL[1:]  # section 3.2.1 (Figs 19-23): 0.6 to 2.0
RAMPS_RAD = tuple(d * DEG for d in range(6, 21, 2))  # section 3.1.2 (Figs 6-10, 14-16)
ALPHA_MAX_RAD = tuple(d * DEG for d in range(8, 21, 2))  # section 3.2.2 (Figs 24-28)
PSI_15 = 15 * DEG
F15_TW = 0.71
POINT_Q = (("A", 0.5), ("B", 0.4), ("C", 0.3), ("D", 0.2))  # section 3.2.1, where Fig 18 looks
REPORT_POINTS_THETA_RAD = {"trim": 0.0, "A": 0.8 * DEG, "B": 3.1 * DEG, "C": 7.9 * DEG, "D": 18.1 * DEG}
REPORT_TRIM_Q = 0.66  # section 3.2.1: the trim point of the same table

# How far the plotted curves go past the launch point (the report's curves run on beyond it).
THETA_STOP_PSI15_RAD = 20 * DEG  # constant psi = 15 deg: on to alpha = -5 deg
THETA_PAST_RAMP_RAD = 5 * DEG  # constant psi = ramp angle: 5 deg past it, alpha = -5 deg again
THETA_STOP_OPTIMUM_RAD = 25 * DEG  # optimum alpha <= 15 deg, T/W family
THETA_STOP_ALPHA_MAX_RAD = 30 * DEG  # optimum alpha, alpha_max family
ALPHA_RANGE_FIG18_RAD = (0.0, 25 * DEG)

DPI = 110
FIGSIZE_IN = (10.0, 6.2)


# ---- what a figure needs and how it is drawn --------------------------------------------------

@dataclass(frozen=True)
class Run:
    """One solver run: aircraft name, T/W, ramp angle (rad), law, and where the recorded path
    stops past the launch point (``theta_stop_rad`` or ``q_stop``; None: at the launch point).
    Hashable, so that figures sharing a run share its solution."""

    aircraft: str
    tw: float
    ramp_rad: float
    law: Law
    theta_stop_rad: float | None = None
    q_stop: float | None = None


@dataclass(frozen=True)
class Curve:
    """One plotted curve: its run, legend label and matplotlib style."""

    run: Run
    label: str
    style: Mapping = field(default_factory=dict)


@dataclass(frozen=True)
class Quantity:
    """A quantity along a path against Q: axis label (with units), its values on a path and its
    value at the launch point of a solution."""

    axis_label: str
    on_path: Callable[[QPath], np.ndarray]
    at_launch: Callable[[QSolution], float]


QUANTITIES = {
    "alpha": Quantity(r"angle of attack $\alpha$ (deg)", lambda p: p.alpha_rad / DEG,
                      lambda s: s.alpha_launch_rad / DEG),
    "theta": Quantity(r"climb angle $\theta$ (deg)", lambda p: p.theta_rad / DEG, lambda s: s.case.ramp_rad / DEG),
    "along": Quantity("acceleration along the flight path (g)", lambda p: p.accel_along_g,
                      lambda s: s.accel_along_g),
    "normal": Quantity("acceleration normal to the flight path (g)", lambda p: p.accel_normal_g,
                       lambda s: s.accel_normal_g),
    "efficiency": Quantity(r"efficiency $d\theta/dQ$ (rad per unit Q)", lambda p: p.dtheta_dq,
                           lambda s: s.dtheta_dq),
}

Solutions = Mapping[Run, QSolution]


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report: number, title, the runs it plots and its drawing function
    ``draw(fig, solutions)``."""

    number: int
    title: str
    runs: tuple[Run, ...]
    draw: Callable[[Figure, Solutions], None]


@dataclass(frozen=True)
class Series:
    """Launch or trim Q of a family of runs against the family's parameter (T/W or ramp, deg)."""

    label: str
    runs: tuple[Run, ...]
    x: tuple[float, ...]
    end: str  # "launch" or "trim"
    style: Mapping = field(default_factory=dict)
    x_unit: str = ""  # for the legend's note on infeasible points


# ---- solving -----------------------------------------------------------------------------------

def solve_runs(runs: Iterable[Run]) -> dict[Run, QSolution]:
    """Solve the distinct runs in one ``solve_batch`` call, paths recorded."""
    unique = list(dict.fromkeys(runs))
    fleet = {name: load_aircraft(name) for name in dict.fromkeys(r.aircraft for r in unique)}
    cases = [QCase(fleet[r.aircraft], r.tw, r.ramp_rad, r.law) for r in unique]
    solutions = solve_batch(cases, record_path=True,
                            theta_stop_rad=[math.nan if r.theta_stop_rad is None else r.theta_stop_rad for r in unique],
                            q_stop=[math.nan if r.q_stop is None else r.q_stop for r in unique])
    return dict(zip(unique, solutions, strict=True))


# ---- small drawing helpers ---------------------------------------------------------------------

def _deg(angle_rad: float) -> str:
    """An angle for a label: degrees, shortest form (15, not 15.000000000000002)."""
    return f"{round(angle_rad / DEG, 6):g}"


def _kt_per_sqrt_q(case: QCase) -> float:
    """V (kt) = k sqrt(Q) for this case's weight and air: k, from the case's own conversion."""
    return float(case.v_kt(1.0))


def _knots_ticks(q_lo: float, q_hi: float, k: float) -> list[float]:
    """Round airspeeds (kt) for a knots axis over Q in [q_lo, q_hi], V = k sqrt(Q). V ~ sqrt(Q)
    crowds the low speeds together: a tick closer than 5 % of the axis to the last one is dropped."""
    candidates = MaxNLocator(nbins=9, steps=[1, 2, 2.5, 5, 10]).tick_values(0.0, k * math.sqrt(max(q_hi, 0.0)))
    kept: list[float] = []
    for v in candidates:
        q = (v / k) ** 2
        if q_lo - 1e-12 <= q <= q_hi + 1e-12 and (not kept or q - (kept[-1] / k) ** 2 >= 0.05 * (q_hi - q_lo)):
            kept.append(float(v))
    return kept


def _knots_axis(ax, case: QCase, which: str = "x"):
    """A secondary axis in knots where ``ax`` has Q on axis ``which`` (top or right side); call it
    after the axis limits are final (the ticks are placed for them)."""
    k = _kt_per_sqrt_q(case)

    def to_kt(q):
        return case.v_kt(np.clip(q, 0.0, None))

    def to_q(v):
        return np.square(np.clip(v, 0.0, None) / k)

    label = (f"airspeed (kt), {case.aircraft.name} at {case.weight:,.0f} lb, sea level")
    if which == "x":
        sec = ax.secondary_xaxis("top", functions=(to_kt, to_q))
        sec.set_xlabel(label)
        sec.set_xticks(_knots_ticks(*ax.get_xlim(), k))
    else:
        sec = ax.secondary_yaxis("right", functions=(to_kt, to_q))
        sec.set_ylabel(label)
        sec.set_yticks(_knots_ticks(*ax.get_ylim(), k))
    return sec


def _absence_note(sol: QSolution) -> str:
    """Why a case is not drawn, short enough for a legend (the solver's reason, condensed)."""
    reason = sol.reason
    p = sol.path
    if p is not None and p.q.size > 1 and "falls to zero" in reason:
        return rf"not drawn: F = 0 at $\theta$ = {np.nanmax(p.theta_rad) / DEG:.1f}$\degree$ < ramp"
    if p is not None and p.q.size > 1:
        return rf"not drawn: $\theta$ only reaches {np.nanmax(p.theta_rad) / DEG:.1f}$\degree$"
    return "not drawn: " + reason.split(":")[0]  # "no trim" / "infeasible" (no path at all)


def _legend(ax, **kwargs):
    """Legend outside the axes on the right, so it never hides a curve."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8, borderaxespad=0.0, **kwargs)


def _family_colours(n: int) -> list:
    """n colours in order along a monotone parameter (dark = first)."""
    return [viridis(x) for x in np.linspace(0.0, 0.9, n)]


def _efficiency_limits(launch_values: Sequence[float]) -> tuple[float, float]:
    """y range for dtheta/dQ: the launch values with room to spare. Continued curves head to
    -infinity where F -> 0; the figure shows the region up to the launch points and a bit more."""
    lo = 1.5 * min(min(launch_values), -1.0)
    return lo, 0.08 * -lo


def _q_axis(ax, case: QCase):
    """Label the Q axis, start it at Q = 0 and add the knots axis for ``case`` on top."""
    ax.set_xlabel(r"Q = $\rho V^2 S / (2W)$ (nondimensional dynamic pressure)")
    ax.set_xlim(left=0.0)
    ax.grid(True, alpha=0.3)
    _knots_axis(ax, case, "x")


# ---- drawing: curves against Q ------------------------------------------------------------------

def _draw_q_family(fig: Figure, sols: Solutions, *, curves: Sequence[Curve], quantity: str, launch_label: str,
                   legend_title: str | None = None) -> None:
    """One panel: ``quantity`` against Q for each curve, launch points marked, knots on top."""
    qty = QUANTITIES[quantity]
    ax = fig.add_subplot()
    launch_q, launch_y, drawn = [], [], []
    for curve in curves:
        sol = sols[curve.run]
        if not sol.feasible:
            ax.plot([], [], ls="none", label=f"{curve.label}: {_absence_note(sol)}")
            continue
        ax.plot(sol.path.q, qty.on_path(sol.path), label=curve.label, **curve.style)
        launch_q.append(sol.q_launch)
        launch_y.append(qty.at_launch(sol))
        drawn.append(sol)
    ax.plot(launch_q, launch_y, ls="none", marker="o", ms=5, mfc="none", mec="k", label=launch_label)
    if quantity == "theta":
        ax.set_ylim(bottom=0.0)
    if quantity in ("normal", "efficiency", "along"):
        ax.axhline(0.0, color="k", lw=0.7)
    if quantity == "efficiency" and launch_y:
        ax.set_ylim(*_efficiency_limits(launch_y))
    ax.set_ylabel(qty.axis_label)
    ax.set_xlim(0.0, 1.04 * max((s.q_trim for s in drawn), default=1.0))  # Q runs up to the trim points
    _q_axis(ax, sols[curves[0].run].case)  # any run's case: one aircraft and weight per panel
    _legend(ax, title=legend_title)


def _q_family_spec(number: int, title: str, curves: Sequence[Curve], quantity: str, launch_label: str,
                   legend_title: str | None = None) -> FigureSpec:
    """A figure of ``quantity`` (a key of QUANTITIES) against Q for a family of curves."""
    draw = partial(_draw_q_family, curves=tuple(curves), quantity=quantity, launch_label=launch_label,
                   legend_title=legend_title)
    return FigureSpec(number, title, tuple(c.run for c in curves), draw)


# ---- drawing: launch and trim speeds against a parameter -----------------------------------------

def _legend_below(fig: Figure, ncol: int):
    """Legend under the panels (figures whose right-hand side holds an axis or a second panel)."""
    fig.legend(loc="outside lower center", ncol=ncol, fontsize=8)


def _series_points(series: Series, sols: Solutions):
    """(x, Q, kt, note): the feasible points of a series, and a legend note naming the others."""
    xs, qs, kts, missing = [], [], [], []
    for x, run in zip(series.x, series.runs, strict=True):
        sol = sols[run]
        if series.end == "trim":
            ok, q, kt = sol.q_trim > 0, sol.q_trim, sol.v_trim_kt
        else:
            ok, q, kt = sol.feasible, sol.q_launch, sol.v_launch_kt
        if ok:
            xs.append(x)
            qs.append(q)
            kts.append(kt)
        else:
            missing.append(f"{x:g}")
    note = f" (infeasible at {', '.join(missing)}{series.x_unit})" if missing else ""
    return np.array(xs), np.array(qs), np.array(kts), note


def _draw_speeds_fleet(fig: Figure, sols: Solutions, *, series: Sequence[Series], xlabel: str) -> None:
    """Two panels for several aircraft: airspeed (kt) per aircraft, and the same points in Q
    (one Q is a different airspeed for each aircraft's wing loading)."""
    ax_kt, ax_q = fig.subplots(1, 2, sharex=True)
    for s in series:
        x, q, kt, note = _series_points(s, sols)
        ax_kt.plot(x, kt, label=s.label + note, **s.style)
        ax_q.plot(x, q, label="_" + s.label, **s.style)  # "_": one legend entry per series, from panel (a)
    ax_kt.set_ylabel("airspeed (kt), sea level, nominal weight")
    ax_q.set_ylabel(r"Q = $\rho V^2 S / (2W)$")
    for ax, name in ((ax_kt, "(a) in knots"), (ax_q, "(b) in Q")):
        ax.set_xlabel(xlabel)
        ax.set_title(name, fontsize=10)
        ax.grid(True, alpha=0.3)
        ax.set_ylim(bottom=0.0)
        ax.set_xticks(series[0].x)
    _legend_below(fig, ncol=4)


def _draw_speeds_one(fig: Figure, sols: Solutions, *, series: Sequence[Series], xlabel: str,
                     vlines: Sequence[tuple[float, str]] = ()) -> None:
    """One panel for one aircraft: Q against the parameter, knots on a right-hand axis."""
    ax = fig.add_subplot()
    for s in series:
        x, q, _, note = _series_points(s, sols)
        ax.plot(x, q, label=s.label + note, **s.style)
    for x, label in vlines:
        ax.axvline(x, color="grey", ls=":", lw=1.0, label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(r"Q = $\rho V^2 S / (2W)$")
    ax.set_ylim(bottom=0.0)
    ax.set_xticks(series[0].x)
    ax.grid(True, alpha=0.3)
    _knots_axis(ax, sols[series[0].runs[0]].case, "y")
    _legend_below(fig, ncol=3)


def _speeds_spec(number: int, title: str, series: Sequence[Series], xlabel: str, fleet: bool,
                 **kwargs) -> FigureSpec:
    """Launch and trim speeds against a parameter: two panels (kt, Q) for several aircraft
    (``fleet``), else one panel in Q with a knots axis."""
    draw = partial(_draw_speeds_fleet if fleet else _draw_speeds_one, series=tuple(series), xlabel=xlabel, **kwargs)
    return FigureSpec(number, title, tuple(r for s in series for r in s.runs), draw)


# ---- the runs the figures share ------------------------------------------------------------------

def _nominal_tw(name: str) -> float:
    """The report's nominal T/W (section 3.1.2), from the aircraft file."""
    return load_aircraft(name).nominal_tw


def _psi15_run(name: str, tw: float) -> Run:
    """Constant psi = 15 deg on a 15 deg ramp (section 3.1.1), plotted on to theta = 20 deg."""
    return Run(name, tw, PSI_15, ConstantPitch(PSI_15), theta_stop_rad=THETA_STOP_PSI15_RAD)


def _psi_ramp_run(name: str, tw: float, ramp_rad: float) -> Run:
    """Constant psi = ramp angle (section 3.1.2), plotted on to 5 deg past the ramp angle."""
    return Run(name, tw, ramp_rad, ConstantPitch(), theta_stop_rad=ramp_rad + THETA_PAST_RAMP_RAD)


def _optimum15_run(tw: float) -> Run:
    """F-15, optimum alpha <= 15 deg trimmed at 15 deg, 15 deg ramp (section 3.2.1), on to 25 deg."""
    return Run("F-15", tw, PSI_15, OptimumAlpha(PSI_15), theta_stop_rad=THETA_STOP_OPTIMUM_RAD)


def _alpha_max_run(alpha_max_rad: float) -> Run:
    """Optimum alpha with alpha_trim = alpha_max = ramp angle (section 3.2.2), F-15 at T/W 0.71."""
    return Run("F-15", F15_TW, alpha_max_rad, OptimumAlpha(alpha_max_rad), theta_stop_rad=THETA_STOP_ALPHA_MAX_RAD)


def _five_cases() -> tuple[Curve, ...]:
    """Section 3.2.3's five F-15 cases at T/W 0.71, drawn as far as the report says."""
    a15, a20 = 15 * DEG, 20 * DEG
    return (
        Curve(Run("F-15", F15_TW, a15, ConstantPitch(a15)), r"(1) $\psi$ = 15$\degree$ constant",
              {"color": "C0", "ls": "--"}),
        Curve(Run("F-15", F15_TW, a15, OptimumAlpha(a15), q_stop=0.20),
              r"(2) optimum, $\alpha_{trim}$ = $\alpha_{max}$ = 15$\degree$", {"color": "C0"}),
        Curve(Run("F-15", F15_TW, a20, ConstantPitch(a20)), r"(3) $\psi$ = 20$\degree$ constant",
              {"color": "C3", "ls": "--"}),
        Curve(Run("F-15", F15_TW, a20, OptimumAlpha(a20), q_stop=0.15),
              r"(4) optimum, $\alpha_{trim}$ = $\alpha_{max}$ = 20$\degree$", {"color": "C3"}),
        # (5) joins (4) below Q 0.47: drawn wide, pale and underneath so that (4) stays visible on it.
        Curve(Run("F-15", F15_TW, a20, OptimumAlpha(a20, a15), q_stop=0.15),
              r"(5) optimum, $\alpha_{trim}$ = 15$\degree$, $\alpha_{max}$ = 20$\degree$",
              {"color": "C2", "lw": 4.0, "alpha": 0.55, "zorder": 1}),
    )


def _tw_curves(name: str, tws: Sequence[float], make_run: Callable[[float], Run]) -> list[Curve]:
    """One curve per T/W, plus the aircraft's nominal T/W (dashed black) when it is not in the list."""
    curves = [Curve(make_run(tw), f"T/W {tw:.2f}", {"color": c}) for tw, c in zip(tws, _family_colours(len(tws)),
                                                                                  strict=True)]
    nominal = _nominal_tw(name)
    if nominal not in tws:  # the report's nominal T/W, added for reference (not a report curve)
        curves.append(Curve(make_run(nominal), f"T/W {nominal:.2f} (nominal)", {"color": "k", "ls": "--"}))
    return curves


def _ramp_curves(runs: Sequence[Run], label: str) -> list[Curve]:
    """One curve per run of a ramp family, ``label`` formatted with the ramp angle in degrees."""
    return [Curve(r, label.format(_deg(r.ramp_rad)), {"color": c})
            for r, c in zip(runs, _family_colours(len(runs)), strict=True)]


# ---- the figures ---------------------------------------------------------------------------------

PSI15 = r"$\psi$ = 15$\degree$"
LAUNCH_15 = r"launch ($\theta$ = $\theta_{ramp}$ = 15$\degree$)"
LAUNCH_RAMP = r"launch ($\theta$ = $\theta_{ramp}$)"
TW_LABEL = "thrust-to-weight ratio T/W"
RAMP_LABEL = r"ramp angle $\theta_{ramp}$ (deg)"
Q_QUANTITIES = (("along", "acceleration along the flight path"), ("normal", "acceleration normal to the flight path"),
                ("efficiency", r"efficiency $d\theta/dQ$"))


def _figs_01_05() -> list[FigureSpec]:
    """Figs 1-4: climb angle, constant psi 15 deg, T/W 0.4-2.0 per aircraft; Fig 5: their launch and trim speeds."""
    specs = []
    for number, name in enumerate(AIRCRAFT, start=1):
        curves = _tw_curves(name, TW_ALL, partial(_psi15_run, name))
        specs.append(_q_family_spec(number, f"Figure {number}. {name}: climb angle for constant pitch attitude {PSI15},"
                                    f" T/W 0.4 to 2.0", curves, "theta", LAUNCH_15))
    series = []
    for name, colour in zip(AIRCRAFT, ("C0", "C1", "C2", "C3"), strict=True):
        runs = tuple(_psi15_run(name, tw) for tw in TW_ALL)
        series += [Series(f"{name} launch", runs, TW_ALL, "launch", {"color": colour, "marker": "o", "ms": 4}),
                   Series(f"{name} trim", runs, TW_ALL, "trim", {"color": colour, "ls": "--", "marker": "s", "ms": 3})]
    specs.append(_speeds_spec(5, f"Figure 5. Launch and trim speeds for constant pitch attitude {PSI15} "
                              r"($\theta_{ramp}$ = 15$\degree$), F-4, A-10, F-15, F-16", series, TW_LABEL, fleet=True))
    return specs


def _figs_06_10() -> list[FigureSpec]:
    """Figs 6-9: climb angle, psi = ramp angle 6-20 deg, nominal T/W per aircraft; Fig 10: their speeds."""
    specs, series = [], []
    for number, name, colour in zip(range(6, 10), AIRCRAFT, ("C0", "C1", "C2", "C3"), strict=True):
        tw = _nominal_tw(name)
        runs = tuple(_psi_ramp_run(name, tw, r) for r in RAMPS_RAD)
        specs.append(_q_family_spec(number, f"Figure {number}. {name}, T/W = {tw:.2f}: climb angle for constant pitch"
                                    r" attitude $\psi$ = $\theta_{ramp}$",
                                    _ramp_curves(runs, r"$\theta_{{ramp}}$ = {}$\degree$"), "theta", LAUNCH_RAMP))
        x = tuple(r / DEG for r in RAMPS_RAD)
        series += [Series(f"{name} launch (T/W {tw:.2f})", runs, x, "launch",
                          {"color": colour, "marker": "o", "ms": 4}),
                   Series(f"{name} trim", runs, x, "trim", {"color": colour, "ls": "--", "marker": "s", "ms": 3})]
    series = [replace(s, x_unit=" deg") for s in series]
    specs.append(_speeds_spec(10, r"Figure 10. Launch and trim speeds for constant pitch attitude $\psi$ = "
                              r"$\theta_{ramp}$ and nominal T/W", series, RAMP_LABEL, fleet=True))
    return specs


def _figs_11_16() -> list[FigureSpec]:
    """F-15 along-path and normal accelerations and efficiency: Figs 11-13 (psi 15 deg, T/W family),
    Figs 14-16 (psi = ramp angle, T/W 0.71, ramp family)."""
    specs = []
    psi15 = _tw_curves("F-15", TW_ALL, partial(_psi15_run, "F-15"))
    ramps = _ramp_curves([_psi_ramp_run("F-15", F15_TW, r) for r in RAMPS_RAD], r"$\theta_{{ramp}}$ = {}$\degree$")
    for offset, (quantity, what) in enumerate(Q_QUANTITIES):
        specs.append(_q_family_spec(11 + offset, f"Figure {11 + offset}. F-15, constant pitch attitude {PSI15}: {what}",
                                    psi15, quantity, LAUNCH_15))
        specs.append(_q_family_spec(14 + offset, f"Figure {14 + offset}. F-15, constant pitch attitude $\\psi$ = "
                                    f"$\\theta_{{ramp}}$, T/W = 0.71: {what}", ramps, quantity, LAUNCH_RAMP))
    return specs


def _draw_fig17(fig: Figure, sols: Solutions, *, run: Run) -> None:
    """Climb angle against Q (optimum alpha <= 15 deg, T/W 0.71) with the solver's points A-D and,
    as separate markers, the report's table, which does not fit T/W 0.71 (report-numbers.md)."""
    sol = sols[run]
    ax = fig.add_subplot()
    p = sol.path
    ax.plot(p.q, p.theta_rad / DEG, color="C0", label=r"solver, optimum $\alpha \leq$ 15$\degree$")
    q_pts = np.array([q for _, q in POINT_Q])
    th_pts = p.theta_at(q_pts) / DEG
    ax.plot(np.append(q_pts, sol.q_trim), np.append(th_pts, 0.0), ls="none", marker="o", color="C0",
            label="solver: points A-D and trim")
    for (name, q), th in zip(POINT_Q, th_pts, strict=True):
        ax.annotate(f"{name}: {th:.2f}" + r"$\degree$", (q, th), xytext=(6, -4), textcoords="offset points",
                    color="C0", fontsize=9)
    report_q = [REPORT_TRIM_Q] + [q for _, q in POINT_Q]
    report_th = [REPORT_POINTS_THETA_RAD[k] / DEG for k in ("trim", "A", "B", "C", "D")]
    ax.plot(report_q, report_th, ls="none", marker="x", ms=8, mew=2, color="C3",
            label="report's table (sec. 3.2.1): A-D and trim\n(does not fit T/W 0.71, see report-numbers.md)")
    for (name, q), th in zip(POINT_Q, report_th[1:], strict=True):
        ax.annotate(name, (q, th), xytext=(-16, -4), textcoords="offset points", color="C3", fontsize=9)
    ax.axhline(run.ramp_rad / DEG, color="grey", ls=":", lw=1.0)
    ax.plot([sol.q_launch], [run.ramp_rad / DEG], ls="none", marker="o", ms=7, mfc="none", mec="k",
            label=rf"launch ($\theta$ = 15$\degree$): Q = {sol.q_launch:.3f}")
    ax.set_ylabel(QUANTITIES["theta"].axis_label)
    ax.set_ylim(bottom=0.0)
    ax.set_xlim(0.0, 1.04 * sol.q_trim)
    _q_axis(ax, sol.case)
    _legend(ax)


def _draw_fig18(fig: Figure, sols: Solutions, *, run: Run) -> None:
    """dtheta/dQ = N / (2 Q F) against alpha at points A-D (Q from the report, theta from the
    solver's path): the law takes the largest (closest to 0 from below) value at alpha <= alpha_max."""
    sol = sols[run]
    case, ac = sol.case, sol.case.aircraft
    amax = run.law.alpha_max_rad
    alpha = np.linspace(*ALPHA_RANGE_FIG18_RAD, 501)
    ax = fig.add_subplot()
    ax.axvspan(amax / DEG, ALPHA_RANGE_FIG18_RAD[1] / DEG, color="grey", alpha=0.12,
               label=rf"$\alpha > \alpha_{{max}}$ = {_deg(amax)}$\degree$: not allowed")
    zeros = []
    for (name, q), colour in zip(POINT_Q, ("C0", "C1", "C2", "C3"), strict=True):
        theta = float(sol.path.theta_at(q))
        n, f = path_accels_g(ac.aero, case.tw, ac.thrust_angle_rad, q, alpha, theta)
        with np.errstate(divide="ignore", invalid="ignore"):
            eff = np.where(f > 0.0, dtheta_dq(q, n, f), np.nan)  # only F > 0 is a fly-out
        ax.plot(alpha / DEG, eff, color=colour, label=rf"{name}: Q = {q:g} ({float(case.v_kt(q)):.0f} kt), "
                rf"$\theta$ = {theta / DEG:.2f}$\degree$")
        best = optimum_alpha(ac.aero, case.tw, ac.thrust_angle_rad, q, theta, amax)
        ax.plot([float(best.alpha_rad) / DEG], [float(dtheta_dq(q, best.normal_g, best.along_g))], ls="none",
                marker="o", ms=7, color=colour, label=rf"{name}: the law's choice, $\alpha$ = "
                rf"{float(best.alpha_rad) / DEG:.2f}$\degree$")
        # The alpha with dtheta/dQ = 0 (N = 0), were alpha not limited: the law at the model's own limit.
        free = optimum_alpha(ac.aero, case.tw, ac.thrust_angle_rad, q, theta, ALPHA_RANGE_FIG18_RAD[1])
        if bool(free.level):
            zeros.append((name, float(free.alpha_rad)))
    for name, a in zeros:
        ax.plot([a / DEG], [0.0], ls="none", marker="D", ms=6, mfc="none", mec="k",
                label=rf"{name}: $d\theta/dQ$ = 0 at $\alpha$ = {a / DEG:.1f}$\degree$")
    ax.axhline(0.0, color="k", lw=0.7)
    ax.axvline(amax / DEG, color="k", ls=":", lw=1.0)
    ax.set_xlim(*(a / DEG for a in ALPHA_RANGE_FIG18_RAD))
    ax.set_ylim(-14.0, 3.0)
    ax.set_xlabel(r"angle of attack $\alpha$ (deg)")
    ax.set_ylabel(r"$d\theta/dQ$ = N / (2 Q F) (rad per unit Q)")
    ax.grid(True, alpha=0.3)
    _legend(ax)


def _figs_17_23() -> list[FigureSpec]:
    """F-15, optimum alpha <= 15 deg: Figs 17-18 (T/W 0.71, points A-D), 19-22 (T/W 0.6-2.0), 23 (speeds)."""
    run = _five_cases()[1].run  # optimum alpha <= 15 deg, T/W 0.71, down to Q 0.20
    cond = r"F-15, optimum $\alpha \leq$ 15$\degree$, T/W = 0.71"
    specs = [FigureSpec(17, f"Figure 17. {cond}: climb angle", (run,), partial(_draw_fig17, run=run)),
             FigureSpec(18, f"Figure 18. {cond}: selection of the angle of attack for best efficiency", (run,),
                        partial(_draw_fig18, run=run))]
    curves = _tw_curves("F-15", TW_OPTIMUM, _optimum15_run)
    for number, (quantity, what) in zip(range(19, 23), (("theta", "climb angle"), *Q_QUANTITIES), strict=True):
        specs.append(_q_family_spec(number, rf"Figure {number}. F-15, optimum $\alpha \leq$ 15$\degree$, "
                                    rf"$\theta_{{ramp}}$ = 15$\degree$: {what}", curves, quantity, LAUNCH_15))
    psi = tuple(_psi15_run("F-15", tw) for tw in TW_ALL)
    opt = tuple(_optimum15_run(tw) for tw in TW_OPTIMUM)
    series = [
        Series(rf"launch, constant {PSI15}", psi, TW_ALL, "launch", {"color": "C0", "marker": "o", "ms": 4}),
        Series(r"launch, optimum $\alpha \leq$ 15$\degree$", opt, TW_OPTIMUM, "launch",
               {"color": "C3", "marker": "o", "ms": 4}),
        Series(rf"trim, constant {PSI15}", psi, TW_ALL, "trim", {"color": "C0", "ls": "--", "marker": "s", "ms": 3}),
        Series(r"trim, optimum $\alpha \leq$ 15$\degree$ (same trim: $\alpha_{trim}$ = 15$\degree$)", opt,
               TW_OPTIMUM, "trim", {"color": "C3", "ls": "none", "marker": "x", "ms": 7}),
    ]
    specs.append(_speeds_spec(23, r"Figure 23. F-15, $\theta_{ramp}$ = 15$\degree$: launch and trim speeds for "
                              rf"constant {PSI15} and for optimum $\alpha \leq$ 15$\degree$", series, TW_LABEL,
                              fleet=False, vlines=((F15_TW, "nominal T/W 0.71"),)))
    return specs


def _figs_24_28() -> list[FigureSpec]:
    """F-15, T/W 0.71, optimum alpha with alpha_max = alpha_trim = ramp angle 8-20 deg: Figs 24-27,
    and Fig 28 (launch and trim speeds against constant psi = ramp angle)."""
    runs = [_alpha_max_run(a) for a in ALPHA_MAX_RAD]
    curves = [Curve(r, rf"$\alpha_{{max}}$ = $\alpha_{{trim}}$ = {_deg(r.ramp_rad)}$\degree$", {"color": c})
              for r, c in zip(runs, _family_colours(len(runs)), strict=True)]
    mark = r"$\theta$ reaches $\alpha_{max}$ (launch, $\theta_{ramp}$ = $\alpha_{max}$)"
    specs = []
    for number, (quantity, what) in zip(range(24, 28), (("theta", "climb angle"), *Q_QUANTITIES), strict=True):
        specs.append(_q_family_spec(number, rf"Figure {number}. F-15, optimum $\alpha \leq \alpha_{{max}}$, T/W = 0.71:"
                                    f" {what}", curves, quantity, mark))
    x = tuple(a / DEG for a in ALPHA_MAX_RAD)
    psi = tuple(_psi_ramp_run("F-15", F15_TW, a) for a in ALPHA_MAX_RAD)
    series = [
        Series(r"launch, constant $\psi$ = $\theta_{ramp}$", psi, x, "launch", {"color": "C0", "marker": "o", "ms": 4}),
        Series(r"launch, optimum $\alpha$, $\alpha_{max}$ = $\theta_{ramp}$", tuple(runs), x, "launch",
               {"color": "C3", "marker": "o", "ms": 4}),
        Series(r"trim, constant $\psi$ = $\theta_{ramp}$", psi, x, "trim",
               {"color": "C0", "ls": "--", "marker": "s", "ms": 3}),
        Series(r"trim, optimum $\alpha$ (same trim: $\alpha_{trim}$ = $\theta_{ramp}$)", tuple(runs), x, "trim",
               {"color": "C3", "ls": "none", "marker": "x", "ms": 7}),
    ]
    specs.append(_speeds_spec(28, r"Figure 28. F-15, T/W = 0.71: launch and trim speeds for constant $\psi$ = "
                              r"$\theta_{ramp}$ and optimum $\alpha$ ($\alpha_{max}$ = $\theta_{ramp}$)", series,
                              RAMP_LABEL, fleet=False))
    return specs


def _figs_29_33() -> list[FigureSpec]:
    """Section 3.2.3's five F-15 cases: alpha, climb angle, accelerations and efficiency (Figs 29-33)."""
    curves = _five_cases()
    what = (("alpha", "angle of attack"), ("theta", "climb angle"), *Q_QUANTITIES)
    return [_q_family_spec(number, rf"Figure {number}. F-15, T/W = 0.71, $\alpha_{{trim}} \leq \alpha_{{max}}$ "
                           f"(section 3.2.3, five cases): {name}", curves, quantity, LAUNCH_RAMP)
            for number, (quantity, name) in zip(range(29, 34), what, strict=True)]


def _registry() -> dict[int, FigureSpec]:
    """Every figure's spec by number (checked complete: 1 to 33)."""
    specs = [*_figs_01_05(), *_figs_06_10(), *_figs_11_16(), *_figs_17_23(), *_figs_24_28(), *_figs_29_33()]
    table = {s.number: s for s in specs}
    if sorted(table) != list(range(1, 34)) or len(specs) != 33:
        raise RuntimeError(f"figure table incomplete or duplicated: {sorted(s.number for s in specs)}")
    return table


FIGURES: dict[int, FigureSpec] = _registry()
"""The report's figures by number: a constant table, built once at import (no solving)."""


# ---- building and writing ------------------------------------------------------------------------

def render(spec: FigureSpec, sols: Solutions) -> Figure:
    """Draw one figure from solved runs (an Agg canvas, no pyplot state)."""
    fig = Figure(figsize=FIGSIZE_IN, layout="constrained")
    FigureCanvasAgg(fig)
    spec.draw(fig, sols)
    fig.suptitle(spec.title, fontsize=11)
    return fig


def figure(n: int) -> Figure:
    """Build figure ``n`` (1 to 33) of the report from the solver."""
    if n not in FIGURES:
        raise InputError(f"no figure {n}: the report has figures 1 to 33")
    spec = FIGURES[n]
    return render(spec, solve_runs(spec.runs))




def make_figures(out_dir, numbers: Iterable[int] | None = None, progress: bool = False) -> list[Path]:
    """Write ``figNN.png`` into ``out_dir`` for each figure number (default: all 33); returns the
    paths in figure order. All the runs are solved in one batch first; ``progress``: figures drawn, on stderr."""
    wanted = sorted(FIGURES) if numbers is None else sorted(set(numbers))
    unknown = [n for n in wanted if n not in FIGURES]
    if unknown:
        raise InputError(f"no figure {unknown}: the report has figures 1 to 33")
    out = Path(out_dir)
    paths = [out / f"fig{n:02d}.png" for n in wanted]
    with OutputSet() as outputs:  # every path checked first; all renamed into place together at the end
        files = [outputs.reserve(p, "out") for p in paths]
        runs = [r for n in wanted for r in FIGURES[n].runs]
        with progress_bar(len(wanted), "figures", "figures", progress) as bar:
            bar.set_postfix_str(f"solving their {len(runs)} cases in one batch")
            sols = solve_runs(runs)
            bar.set_postfix_str("drawing")
            for n, f in zip(wanted, files, strict=True):
                render(FIGURES[n], sols).savefig(f.tmp, format="png", dpi=DPI)
                bar.update(1)
    return paths


def draw_failure_curve(ax, curve, color=None, label="p_fail"):
    """p_fail against margin on a log axis where it is above zero (a log axis has no zero: the margin from
    which no run fails is marked with a dotted line instead), with its 95 % interval (its upper end is never
    zero)."""
    m = curve["margin_kt"].to_numpy()
    p, lo, hi = (curve[k].to_numpy() for k in ("p_fail", "ci_low", "ci_high"))
    some = p > 0
    line, = ax.plot(np.where(some, m, np.nan), np.where(some, p, np.nan), color=color, label=label)
    ax.fill_between(m, lo, hi, where=some, color=line.get_color(), alpha=0.15, lw=0)
    ax.plot(np.where(some, np.nan, m), np.where(some, np.nan, hi), color=line.get_color(), lw=0.8, ls="-.")
    zero = np.flatnonzero(~some)
    if zero.size:
        ax.axvline(m[zero[0]], color=line.get_color(), lw=0.8, ls=":")
    runs = int(curve["runs"].iloc[0])
    floor = 0.2 / runs  # below the smallest p_fail a run can show (1 / runs)
    bottom = ax.get_ylim()[0] if ax.get_yscale() == "log" and ax.has_data() else floor
    ax.set_ylim(bottom=max(min(bottom, floor), 1e-12))
    return line


# ---- what a figure plots, against the solver -------------------------------------------------------

def _solved_again(spec: FigureSpec) -> dict[Run, QSolution]:
    """The figure's runs solved again, in a batch of their own in the reverse order (not the figure's batch, which
    the report shares among figures): a figure that plots the wrong run, or a batch that mixes its members up,
    shows as a difference. One batch, as the solver is used everywhere (solved one at a time, the quick report's
    129 runs took 19 s of its 25 s of figures)."""
    kw = getattr(spec.draw, "keywords", {})
    runs = [*spec.runs, *(c.run for c in kw.get("curves", ())), *(r for ser in kw.get("series", ()) for r in ser.runs)]
    return solve_runs(reversed(list(dict.fromkeys(runs))))


def _relative(got, want) -> float:
    got, want = np.asarray(got, float), np.asarray(want, float)
    if got.shape != want.shape:
        return math.inf
    return float(np.max(np.abs(got - want) / np.maximum(np.abs(want), 1e-12), initial=0.0))


def plotted_against_solver(n: int, fig: Figure | None = None) -> float:
    """Figure ``n`` drawn, its plotted data read back, and compared with each run solved afresh: the largest
    relative difference of every launch marker and every curve's trim end (curves against Q), of every
    launch and trim speed (speed figures), of the points A-D (Fig 17) and of the law's choices (Fig 18).
    A figure that plots the wrong run, the wrong quantity or a stale number shows here (inf: a count
    differs). ``fig``: the figure already drawn (default: draw it)."""
    spec = FIGURES[n]
    fig = fig if fig is not None else render(spec, solve_runs(spec.runs))
    lines = {ln.get_label(): ln for ax in fig.axes for ln in ax.get_lines()}
    kw = getattr(spec.draw, "keywords", {})
    fresh = _solved_again(spec)
    worst = 0.0
    if "curves" in kw:
        qty = QUANTITIES[kw["quantity"]]
        drawn = [(c, fresh[c.run]) for c in kw["curves"]]
        drawn = [(c, s) for c, s in drawn if s.feasible]
        mq, my = (np.asarray(a, float) for a in lines[kw["launch_label"]].get_data())
        worst = max(worst, _relative(mq, [s.q_launch for _, s in drawn]),
                    _relative(my, [qty.at_launch(s) for _, s in drawn]))
        for c, s in drawn:
            q, y = (np.asarray(a, float) for a in lines[c.label].get_data())
            end = int(np.argmax(q))  # the trim end: Q is largest there
            worst = max(worst, _relative(q[end], s.q_trim), abs(y[end] - qty.on_path(s.path)[-1]) /
                        max(1.0, abs(qty.on_path(s.path)[-1])))
    elif "series" in kw:
        for series in kw["series"]:
            sols = [fresh[r] for r in series.runs]
            trim = series.end == "trim"
            sols = [s for s in sols if (s.q_trim > 0 if trim else s.feasible)]
            want_kt = [s.v_trim_kt if trim else s.v_launch_kt for s in sols]
            want_q = [s.q_trim if trim else s.q_launch for s in sols]
            plotted = [ln for ax in fig.axes for ln in ax.get_lines()
                       if ln.get_label() in (series.label, "_" + series.label) or ln.get_label().startswith(
                           series.label + " (infeasible")]
            for ln in plotted:
                y = np.asarray(ln.get_ydata(), float)
                worst = max(worst, min(_relative(y, want_kt), _relative(y, want_q)))
    elif n == 17:
        s = fresh[spec.runs[0]]
        q, th = (np.asarray(a, float) for a in lines["solver: points A-D and trim"].get_data())
        want = np.append(s.path.theta_at(np.array([q for _, q in POINT_Q])) / DEG, 0.0)
        worst = max(worst, _relative(q, [*(q for _, q in POINT_Q), s.q_trim]), float(np.max(np.abs(th - want))))
    elif n == 18:
        s = fresh[spec.runs[0]]
        ac, case = s.case.aircraft, s.case
        for name, q in POINT_Q:
            theta = float(s.path.theta_at(q))
            best = optimum_alpha(ac.aero, case.tw, ac.thrust_angle_rad, q, theta, spec.runs[0].law.alpha_max_rad)
            (ln,) = [v for k, v in lines.items() if k.startswith(f"{name}: the law's choice")]
            worst = max(worst, _relative(ln.get_xdata(), [float(best.alpha_rad) / DEG]))
    return worst
