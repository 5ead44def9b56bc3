"""The cross-validation report: one self-contained HTML page (figures embedded, no external
assets) and the same tables as CSV. It is what an engineer opens first: every check with its
tolerance and a pass or fail mark computed from the numbers on the page.

``build_report(out_dir, quick=False)``; ``quick`` runs a reduced grid (for the tests).
"""

import base64
import html
import io
import math
import os
import platform
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft import (
    DEG,
    SEA_LEVEL,
    AtomicFolder,
    OutputSet,
    load_aircraft,
    output_set,
    shipped_aircraft_names,
    write_frame_csv,
)
from aircraft.defaults import RAMP_DEG
from aircraft.progress import bar as progress_bar
from aircraft.vocabulary import header
from montecarlo.execute import check_workers
from qdomain import LAWS, QCase, headline_cases, make_law, solve, solve_batch

from . import time_domain
from .checks import DEFAULT_TOLERANCES, FAIL, FIGURE_AGAINST_SOLVER, MONTECARLO_MISMATCHES, Check, Explanation
from .checks import headline as headline
from .report_numbers import AGREES, REPORT_NUMBERS

LAW_NAMES = tuple(name for name, law in LAWS.items() if not law.pitch_dynamics)
"""The report's two laws (the laws that set alpha; the pitch-equation laws have their own study)."""
MC_ERRORS = {"thrust_sigma": 0.03, "weight_sigma": 0.02, "speed_sigma_kt": 3.0, "temp_sigma_c": 5.0}
MC_P_FAIL = 0.01
FRESH_SEED = 2  # the margin is found on seed 1's runs and checked on seed 2's
QUICK_FAMILY_SETTINGS = 5  # fixed settings an aircraft in the quick report's stick-fixed family (full: 9)
QUICK_STICK_AIRCRAFT = ("F-16",)  # the quick report's stick-fixed section: its family and its time-domain case


@dataclass
class Section:
    key: str
    title: str
    intro: str
    tables: list = field(default_factory=list)  # (caption, DataFrame, csv name)
    figures: list = field(default_factory=list)  # (caption, png bytes)
    notes: list = field(default_factory=list)  # shown before the tables
    footnotes: list = field(default_factory=list)  # shown after them


@dataclass(frozen=True)
class ReportData:
    """Everything the page shows, computed once; written with a tolerance table. ``tolerances``: the range
    of every check (DEFAULT_TOLERANCES and the ranges the sections add for their own checks)."""

    sections: tuple
    checks: tuple
    meta: dict
    tolerances: dict


@dataclass(frozen=True)
class ReportResult:
    html_path: Path
    csv_paths: tuple
    rows: tuple  # the checks as written: value, allowed range, result

    @property
    def passed(self) -> bool:
        """No check failed (a known, explained disagreement with the report is not a failure)."""
        return all(r["result"] != FAIL for r in self.rows)

    @property
    def headline(self) -> str:
        return headline(self.rows)


# ---- sections ---------------------------------------------------------------------------------

def headline_section() -> Section:
    sols = solve_batch(headline_cases(RAMP_DEG * DEG))
    frame = pd.DataFrame([{k: s.summary()[k] for k in ("aircraft", "law", "tw", "q_launch", "v_launch_kt_q", "q_trim",
                                                         "v_trim_kt", "alpha_launch_deg", "distance_to_trim_ft",
                                                         "time_to_trim_s")} for s in sols])
    sec = Section("headline", "Launch and trim speeds (Q domain)",
                  "Each aircraft at its nominal T/W and weight, sea level ISA, 15 deg ramp. Constant psi flies "
                  "psi = the ramp angle; optimum alpha has alpha_max = alpha_trim = 15 deg.")
    sec.tables.append(("Exact Q-domain solution", frame, "headline.csv"))
    return sec


def time_domain_section(quick: bool, workers: int) -> tuple[Section, list, dict]:
    grid = time_domain.launch_speed_grid(ramps_deg=(15.0,) if quick else (8.0, 12.0, 15.0),
                                         tws="nominal" if quick else time_domain.NOMINAL_AND_ONE,
                                         rel_tol=1e-6 if quick else 1e-7, workers=workers)
    turning = time_domain.turning_point_rows()
    sec = Section("time", "Q domain against time domain",
                  "Launch speed = the smallest exit speed whose flight-path angle never goes below zero. Ideal: the "
                  "law is flown exactly; default: the dynamic-inversion pitch controller (3 rad/s, damping 0.9, "
                  "effector lag 0.05 s and the aircraft's travel and rate limits), RK4 at 0.02 s.")
    sec.tables.append(("Launch speeds (kt) and the time-domain gaps (relative)", grid, "time_vs_q.csv"))
    sec.tables.append(("Through the Q domain's turning point: cases that decelerate after the exit (ideal "
                       "controller, RK4 at 0.01 s)", turning, "time_vs_q_turning.csv"))
    psi = grid[grid["law"] == "constant-psi"]
    opt = grid[grid["law"] == "optimum-alpha"]
    checks = [
        Check("time", "time.ideal_vs_q", "Ideal controller against the Q domain: largest |relative difference| of the "
              "launch speed", float(np.nanmax(np.abs(grid["gap_ideal"])))),
        Check("time", "time.turning_ideal_vs_q", "Through the turning point (A-10, T/W 0.34, 18 and 20 deg, constant "
              "psi): ideal controller against the Q domain, largest |relative difference|",
              float(np.nanmax(np.abs(turning["gap_ideal"])))),
        Check("time", "time.default_psi_gap_low", "Default controller, constant psi: smallest relative excess of the "
              "time-domain launch speed over the Q domain's", float(np.nanmin(psi["gap_default"]))),
        Check("time", "time.default_psi_gap_high", "Default controller, constant psi: largest relative excess over "
              "the Q domain", float(np.nanmax(psi["gap_default"]))),
        Check("time", "time.default_opt_gap_low", "Default controller, optimum alpha: smallest relative excess over "
              "the Q domain (its optimum is a bound)", float(np.nanmin(opt["gap_default"]))),
        Check("time", "time.default_opt_gap_high", "Default controller, optimum alpha: largest relative excess over "
              "the Q domain", float(np.nanmax(opt["gap_default"]))),
    ]
    sec.notes.append(
        f"Optimum alpha with the default controller needs {100 * np.nanmin(opt['gap_default']):.1f} to "
        f"{100 * np.nanmax(opt['gap_default']):.1f} % more exit speed than the Q domain says: the aircraft leaves "
        "the ramp at alpha 0 and must rotate to the law's alpha at the lowest dynamic pressure of the fly-out, with a "
        "limited effector. The Q domain assumes it is there at once. Constant psi asks for no such rotation. "
        "(validation/notes/time-vs-q.md: the gap against the controller's bandwidth.)")
    return sec, checks, {}


def report_numbers_section() -> tuple[Section, list, dict]:
    rows, checks, ranges = [], [], {}
    for n in REPORT_NUMBERS:
        value = n.compute()
        key = f"report.{n.key}"
        ranges[key] = (None, n.reading_precision)
        explanation = None if n.status == AGREES else Explanation(n.note, n.solver_value, value)
        checks.append(Check("report", key, f"{n.quantity} ({n.where}): |solver - report|", abs(value - n.report_value),
                            n.unit, explanation))
        rows.append({"key": n.key, "where": n.where, "quantity": n.quantity, "unit": n.unit,
                     "report": n.report_value, "reading_precision": n.reading_precision, "solver": value,
                     "difference": value - n.report_value, "verdict": n.status})
    sec = Section("report", "The report's own numbers against the solver",
                  "Every number stated in the report's text, each a check within the reading precision of the plot it "
                  "was read from. The report's four tables of section 3.2.1 are held back for independent "
                  "acceptance and not used here. Where the solver disagrees, the disagreement is measured and "
                  "explained (validation/notes/report-numbers.md), not tuned away: such a check is marked 'differs, "
                  "explained' while the solver still gives the number the explanation was written for, and FAIL if "
                  "that number moves.")
    sec.tables.append(("Report text numbers", pd.DataFrame(rows), "report_numbers.csv"))
    explained = {}
    for n in REPORT_NUMBERS:  # one explanation per distinct reason, naming the numbers it covers
        if n.status != AGREES:
            explained.setdefault(n.note, []).append(n.key)
    sec.footnotes.extend(f"{', '.join(keys)}: {note}" for note, keys in explained.items())
    return sec, checks, ranges


def jsbsim_section(quick: bool) -> tuple[Section, list, dict]:
    from ..jsbsim.compare import report_rows
    frame, stock, notes = report_rows(quick=quick)
    sec = Section("jsbsim", "Time domain against JSBSim",
                  "JSBSim 1.3.3 flies models generated from the same aircraft files (same mass, inertia, geometry, "
                  "thrust, aerodynamics, pitch model and controller), for both laws; and the stock JSBSim F-16 as "
                  "shipped, against the Q domain fed with aerodynamics and thrust extracted from JSBSim itself.")
    sec.tables.append(("Generated models: launch speeds and the largest differences over the same fly-out",
                       frame, "jsbsim.csv"))
    if stock is not None:
        sec.tables.append(("Stock JSBSim F-16: launch speeds and the gap to the Q domain by source", stock,
                           "jsbsim_stock_f16.csv"))
    sec.notes.extend(notes)
    rel_q = frame["v_launch_kt_jsbsim"] / frame["v_launch_kt_q"] - 1
    rel_sim = frame["v_launch_kt_jsbsim"] / frame["v_launch_kt_sim"] - 1
    psi, opt = (frame["law"] == "constant-psi").to_numpy(), (frame["law"] == "optimum-alpha").to_numpy()
    checks = [
        Check("jsbsim", "jsbsim.launch_vs_sim", "JSBSim against the time domain, same controller, both laws: largest "
              "|relative difference| of the launch speed", float(np.nanmax(np.abs(rel_sim)))),
        Check("jsbsim", "jsbsim.launch_vs_q_low", "Constant psi: smallest relative excess of JSBSim's launch speed "
              "over the Q domain's", _nan_min(rel_q[psi])),
        Check("jsbsim", "jsbsim.launch_vs_q_high", "Constant psi: largest relative excess of JSBSim's launch speed "
              "over the Q domain's", _nan_max(rel_q[psi])),
        Check("jsbsim", "jsbsim.opt_launch_vs_q_low", "Optimum alpha: smallest relative excess of JSBSim's launch "
              "speed over the Q domain's (its optimum is a bound)", _nan_min(rel_q[opt])),
        Check("jsbsim", "jsbsim.opt_launch_vs_q_high", "Optimum alpha: largest relative excess of JSBSim's launch "
              "speed over the Q domain's", _nan_max(rel_q[opt])),
        Check("jsbsim", "jsbsim.theta_over_own_error", "Same fly-out, sim against JSBSim, both laws: largest |theta "
              "difference| over JSBSim's own error estimate (from its run at half the step)",
              float(np.nanmax(frame["max_dtheta_deg"] / frame["jsbsim_theta_error_deg"]))),
    ]
    return sec, checks, {}


def optimal_section(quick: bool) -> tuple[Section, list, dict]:
    """The achievable minimum launch speed by optimal control (optimal/, CasADi + IPOPT) beside the Q domain's
    bound, the default controller and constant psi; each optimum flown open loop in the RK4 simulator."""
    from .optimal_control import RAMPS_DEG, optimal_figure, speed_rows
    solutions = []
    frame = (speed_rows(["A-10"], (12.0,), solutions=solutions) if quick
             else speed_rows(None, RAMPS_DEG, solutions=solutions))
    found = frame["found"].astype(bool).to_numpy()
    v_opt, v_q = frame["v_launch_kt_optimal"].to_numpy(float), frame["v_launch_kt_q_optimum_alpha"].to_numpy(float)
    v_psi, v_ctl = frame["v_launch_kt_constant_psi"].to_numpy(float), frame["v_launch_kt_controller"].to_numpy(float)
    replay = frame.reindex(columns=["open_loop_passes_at_optimum", "open_loop_fails_below"]).fillna(False)
    open_loop_bad = int(np.sum(~(replay.iloc[:, 0].astype(bool) & replay.iloc[:, 1].astype(bool)).to_numpy()[found]))
    following = np.abs(frame.reindex(columns=["reference_following_vs_optimal"]).iloc[:, 0].to_numpy(float))
    shown = ["aircraft", "tw", "ramp_deg", "v_launch_kt_q_optimum_alpha", "v_launch_kt_optimal",
             "v_launch_kt_controller", "v_launch_kt_constant_psi", "v_launch_kt_reference_following",
             "reachable_share_of_bound", "controller_max_alpha_deg", "solver_status", "iterations", "nodes"]
    sec = Section("optimal", "Optimal control: the achievable minimum launch speed",
                  "The lowest exit speed from which some effector history within the effector's travel and rate "
                  "flies out (theta >= 0, alpha <= 15 deg, ending at the trim speed climbing): direct collocation "
                  "(Radau IIA) in CasADi with IPOPT, warm-started from the default controller. Beside it the Q "
                  "domain's optimum alpha (unlimited pitch authority: a bound), the default controller on the "
                  "optimum-alpha law and constant psi with the controller. Each optimum is flown open loop in the "
                  "RK4 simulator at 1 ms: it must fly out at the optimal speed and fail 0.5 % below"
                  f"{'; the A-10 at 12 deg only on the quick grid' if quick else ''}.")
    sec.tables.append(("Launch speeds (kt) and the share of the controller's gap to the bound that optimal control "
                       "closes", frame[[c for c in shown if c in frame.columns]], "optimal_control.csv"))
    for sol in solutions:  # the histories at 12 deg: optimal control against the default controller
        if sol.found and abs(sol.case.flyout.ramp_rad / DEG - 12.0) < 1e-9:
            fig = optimal_figure(sol, f"{sol.case.flyout.aircraft.name}, T/W {sol.case.tw:g}, ramp 12 deg: optimal "
                                      "control against the default controller")
            buf = io.BytesIO()
            fig.savefig(buf, format="png", dpi=110)
            import matplotlib.pyplot as plt
            plt.close(fig)
            sec.figures.append((f"{sol.case.flyout.aircraft.name}, ramp 12 deg: alpha, effector, theta and airspeed, "
                                "optimal control against the default controller", buf.getvalue()))
    checks = [
        Check("optimal", "optimal.not_found", "Cases where IPOPT did not report 'solve succeeded'",
              float(np.sum(~found)), "cases"),
        Check("optimal", "optimal.vs_bound", "Optimal control against the Q domain's optimum alpha: smallest relative "
              "excess (the bound cannot be beaten)", _nan_min((v_opt / v_q - 1)[found])),
        Check("optimal", "optimal.vs_constant_psi", "Constant psi with the controller over optimal control: smallest "
              "relative excess", _nan_min((v_psi / v_opt - 1)[found])),
        Check("optimal", "optimal.vs_controller", "The default controller over optimal control: smallest relative "
              "excess (it may exceed the 15 deg alpha the optimum keeps, by a little)",
              _nan_min((v_ctl / v_opt - 1)[found])),
        Check("optimal", "optimal.open_loop", "Optima that do not fly out open loop at their speed, or do not fail "
              "0.5 % below", float(open_loop_bad), "cases"),
        Check("optimal", "optimal.reference_following", "Reference following against optimal control: largest "
              "|relative difference| of the launch speed", _nan_max(following[found])),
    ]
    return sec, checks, {}


def _figure_png(fig, dpi: int = 110) -> bytes:
    """A matplotlib figure as PNG bytes (the figure is closed)."""
    import matplotlib.pyplot as plt
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return buf.getvalue()


def stick_fixed_section(quick: bool, jsbsim_rows=None) -> tuple[Section, list, dict]:
    """The pitching-moment equation (2.28) in the Q domain with the effector held (validation/report/stick_fixed.py):
    the family against the fixed setting and the exit pitch rate, the best setting per aircraft beside the ideal
    laws, the moment balance where stick fixed needs more speed than constant psi, and its checks against the
    time domain, the stiff-pitch limit and the closed-form short period.

    Parameters
    ----------
    quick : bool
        The reduced grid: the F-16 alone (family, time domain), 5 settings, the best setting the lowest of them
        (no search), the stiff-pitch limit to C_mq x 10.
    jsbsim_rows : callable, optional
        ``jsbsim_rows(quick) -> DataFrame`` of JSBSim flying stick-fixed cases (columns ``aircraft``,
        ``ramp_deg``, ``elevator_deg``, ``q_exit_deg_s``, ``v_launch_kt_q``, ``v_launch_kt_jsbsim``): shown as a
        table with the check ``stick.jsbsim_vs_q`` (largest |JSBSim / Q - 1|). None: no JSBSim rows.
    """
    from . import stick_fixed as sf
    from .pitch_family import SETTINGS, best_frame, family_frame, figure, grid_best_frame, rate_frame

    names = QUICK_STICK_AIRCRAFT if quick else tuple(shipped_aircraft_names())
    solutions = []
    family = family_frame(names, settings=QUICK_FAMILY_SETTINGS if quick else SETTINGS, solutions=solutions)
    best = grid_best_frame(family) if quick else best_frame(names)
    rates = rate_frame(best)
    timed = sf.time_domain_rows(QUICK_STICK_AIRCRAFT if quick else tuple(sf.TIME_CASES))
    stiff, period = sf.pitch_model_checks(sf.QUICK_STIFF_FACTORS if quick else sf.STIFF_FACTORS)
    balance = sf.moment_balance_rows(family, solutions)
    on_quick = (f". On the quick grid the {', '.join(names)} alone, {QUICK_FAMILY_SETTINGS} settings, the best "
                f"setting the lowest of them (not searched), C_mq x {sf.QUICK_STIFF_FACTORS[-1]:g} at most" if quick
                else "")
    sec = Section("stick", "Stick fixed: the pitching-moment equation in the Q domain",
                  "The report's 'most complete solution' (section 2.4): eq 2.28 integrated with eq 2.21, Q the "
                  "independent variable, alpha = psi - theta decided by the aircraft's own pitching moment "
                  "C_m(alpha, delta, q c / 2V) with the effector held at a setting from the ramp exit (the Harrier "
                  "technique: trimmed before the run, the stick not moved until clear). Each aircraft at its "
                  "nominal T/W, sea level, ramps 12 and 15 deg, exit alpha 0; the ideal laws beside it: constant "
                  "psi = ramp and optimum alpha (alpha_max 15 deg). The derivation, eps and r: "
                  f"validation/notes/pitch-q-domain.md{on_quick}.")
    sec.figures.append(("Stick fixed: launch speed against the fixed elevator setting (star: the best setting) and "
                        "against the exit pitch rate at the best setting, ramp 12 deg solid and 15 deg dashed, beside "
                        "constant psi and optimum alpha", _figure_png(figure(family, best, rates))))
    sec.tables.append((("Lowest launch speed of the quick grid's settings" if quick else "Best fixed setting "
                        "(searched over the effector's travel)") + " per aircraft and ramp: launch speed beside the "
                       "ideal laws, the moment trim it flies to" + ("" if quick else ", and how flat the optimum is"),
                       best, "stick_fixed_best.csv"))
    sec.notes.append(sf.best_note(best, searched=not quick))
    if not balance.empty:
        sec.tables.append(("Where a fixed setting needs more speed than constant psi (the setting with the largest "
                           "excess): the moment balance", balance, "stick_fixed_moment_balance.csv"))
        sec.notes.append(sf.moment_balance_note(balance))
    sec.tables.append(("Launch speed against the exit pitch rate at the best setting", rates, "stick_fixed_rates.csv"))
    sec.tables.append((f"Q domain against the time domain flying the held effector (RK4 at {sf.DT_S:g} s; its launch "
                       f"speed interpolated between fly-outs {sf.BRACKET_REL:g} either side of the Q domain's)", timed,
                       "stick_fixed_time_vs_q.csv"))
    sec.tables.append((f"Stiff-pitch limit: {sf.STIFF_AIRCRAFT} with C_m = C_m_alpha (alpha - ramp) + C_mq qhat, "
                       "C_mq scaled: the gap to constant psi falls as the damping holds psi", stiff,
                       "stick_fixed_stiff_limit.csv"))
    sec.tables.append((f"Short period of the linear model at frozen speed ({sf.SHORT_PERIOD_AIRCRAFT}, C_m_alpha x "
                       f"{sf.SHORT_PERIOD_STIFFNESS:g}, trimmed at {sf.SHORT_PERIOD_TRIM_DEG:g} deg): closed form "
                       "against the oscillation of the Q-domain path", pd.DataFrame([period.row()]),
                       "stick_fixed_short_period.csv"))
    sec.tables.append(("The family: launch speed at each fixed setting", family, "stick_fixed_family.csv"))
    gaps = np.abs(stiff["gap_to_constant_psi"].to_numpy(float))
    checks = [
        Check("stick", "stick.time_vs_q", "Stick fixed, Q domain against the time domain flying the held effector "
              "(RK4): largest |relative difference| of the launch speed",
              _nan_max(np.abs(timed.reindex(columns=["launch_rel_diff_sim_vs_q"]).iloc[:, 0]))),
        Check("stick", "stick.time_to_trim_vs_q", "Stick fixed, the same fly-out at the Q-domain launch speed: largest "
              "|relative difference| of the time to trim",
              _nan_max(np.abs(timed.reindex(columns=["time_rel_diff_sim_vs_q"]).iloc[:, 0]))),
        Check("stick", "stick.stiff_trend", "Stiff-pitch limit: largest ratio of the gap to constant psi at one C_mq "
              "to the gap at a tenth of it (falls as the stiffness grows)", _nan_max(gaps[1:] / gaps[:-1])),
        Check("stick", "stick.short_period", "Short period: |relative difference| of the Q-domain path's period and "
              "the closed form at frozen speed", abs(period.period_path_s / period.period_closed_s - 1)),
    ]
    if not quick:  # the search and the stiffest model (on the quick grid the best is the grid's lowest: no check)
        fam_min = family[family["feasible"].astype(bool)].groupby(["aircraft", "ramp_deg"])["v_launch_kt_q"].min()
        best_v = best.set_index(["aircraft", "ramp_deg"])["v_launch_kt_q"].reindex(fam_min.index)
        checks.append(Check("stick", "stick.best_vs_family", "Best fixed setting: smallest relative excess of the "
                            "family's lowest launch speed over the searched best's (the search must find the lowest)",
                            _nan_min(fam_min.to_numpy(float) / best_v.to_numpy(float) - 1)))
        checks.append(Check("stick", "stick.stiff_gap", "Stiff-pitch limit: the gap to constant psi at C_mq x "
                            f"{stiff['cm_q_factor'].max():g}", float(gaps[-1])))
    if jsbsim_rows is not None:
        frame = jsbsim_rows(quick)
        sec.tables.append(("JSBSim flying the stick-fixed law on the generated models against the Q domain", frame,
                           "stick_fixed_jsbsim.csv"))
        checks.append(Check("stick", "stick.jsbsim_vs_q", "Stick fixed, JSBSim against the Q domain: largest |relative "
                            "difference| of the launch speed",
                            _nan_max(np.abs(frame["v_launch_kt_jsbsim"] / frame["v_launch_kt_q"] - 1))))
    return sec, checks, {}


def _stick_jsbsim_rows(quick: bool):
    """JSBSim flying the stick-fixed law (validation.jsbsim.compare.STICK_FIXED_CASES; the quick report: the
    F-16's case alone)."""
    from ..jsbsim.compare import STICK_FIXED_CASES, stick_fixed_rows
    cases = [c for c in STICK_FIXED_CASES if c.aircraft in QUICK_STICK_AIRCRAFT] if quick else STICK_FIXED_CASES
    return stick_fixed_rows(cases)


def _nan_min(values) -> float:
    values = np.asarray(values, float)
    return float(np.nanmin(values)) if values.size else math.nan


def _nan_max(values) -> float:
    values = np.asarray(values, float)
    return float(np.nanmax(values)) if values.size else math.nan


def montecarlo_section(quick: bool, workers: int) -> tuple[Section, list, dict]:
    from dataclasses import replace

    from montecarlo import ErrorModel, Study, failure_curve, margin_study, run_study, wilson_interval
    from sim import Flyout, PitchController

    runs = 200 if quick else 2000
    p_fail = 0.05 if quick else MC_P_FAIL
    margins = (0.0, 2.5, 5.0, 10.0)
    rows, curves, checks, ranges = [], [], [], {}
    cases = ([("F-16", law) for law in LAW_NAMES] if quick
             else [(name, law) for name in shipped_aircraft_names() for law in LAW_NAMES])
    for name, law_name in cases:
        ac, law = load_aircraft(name), make_law(law_name)
        v_q = solve(QCase(ac, ac.nominal_tw, RAMP_DEG * DEG, law)).v_launch_kt
        flyout = Flyout(ac, RAMP_DEG * DEG, law, PitchController(), max_sink_ft=0.0)
        study = Study(flyout, ac.nominal_tw, ac.weight_lb, SEA_LEVEL, v_q, ErrorModel(**MC_ERRORS), runs, seed=1)
        m = margin_study(study, p_fail, workers=workers)
        crit = m.table["critical_margin_kt"].to_numpy()
        at = failure_curve(crit, np.array(margins))
        at_margin = replace(study, v_exit_kt=v_q + m.margin_kt)
        # The same runs flown at that margin: each must fail exactly when its critical margin is above it.
        flown = run_study(at_margin, workers=workers).table["failed"].to_numpy()
        clear = np.abs(crit - m.margin_kt) > 2e-3
        mismatches = int(np.sum(flown[clear] != (crit > m.margin_kt)[clear]))
        # Fresh runs (another seed) flown at that margin: their failure rate must be consistent with the target.
        fresh = run_study(replace(at_margin, seed=FRESH_SEED), workers=workers).table["failed"].to_numpy()
        fresh_lo, fresh_hi = (float(x) for x in wilson_interval(int(fresh.sum()), fresh.size))
        rows.append({"aircraft": name, "law": law_name, "tw": ac.nominal_tw, "v_launch_kt_q": v_q, "runs": runs,
                     "margin_kt_for_p_fail": m.margin_kt, "p_fail_target": p_fail,
                     "ci_high_at_margin": m.summary["ci_high"], "p_fail_flown_at_margin": float(flown.mean()),
                     "p_fail_fresh_seed": float(fresh.mean()), "ci_fresh_seed_low": fresh_lo,
                     "ci_fresh_seed_high": fresh_hi,
                     **{f"p_fail_at_{g:g}_kt_margin": p for g, p in zip(margins, at["p_fail"], strict=True)}})
        curves.append((f"{name} {law_name}", m.curve))
        key = f"montecarlo.{name}.{law_name}"
        ranges[f"{key}.mismatches"] = MONTECARLO_MISMATCHES
        ranges[f"{key}.fresh"] = (None, p_fail)
        checks.append(Check("montecarlo", f"{key}.mismatches", f"{name} {law_name}: runs flown at the margin whose "
                            "outcome disagrees with their critical margin", float(mismatches), "runs"))
        checks.append(Check("montecarlo", f"{key}.fresh", f"{name} {law_name}: {runs} fresh runs (seed {FRESH_SEED}) "
                            "flown at the "
                            f"margin: lower end of the 95 % interval of their p_fail, against the target {p_fail:g}",
                            fresh_lo))
    sec = Section("montecarlo", "Monte Carlo: failure probability against margin",
                  f"Both laws (constant psi = ramp), 15 deg ramp, default controller, nominal T/W, {runs} runs each "
                  f"(seed 1){'; the F-16 only on the quick grid' if quick else ''}. Errors, "
                  f"1 sigma: thrust {100 * MC_ERRORS['thrust_sigma']:g} %, "
                  f"weight {100 * MC_ERRORS['weight_sigma']:g} %, "
                  f"exit speed {MC_ERRORS['speed_sigma_kt']:g} kt, temperature {MC_ERRORS['temp_sigma_c']:g} C. A run "
                  "fails if theta goes below zero, it hits the surface, stalls or does not complete. Margin = exit "
                  "speed above the Q-domain launch speed; the interval is Wilson's, 95 %. The margin is found on seed "
                  f"1's runs and checked on seed {FRESH_SEED}'s: fresh runs at that margin must not fail significantly "
                  "more often than the target.")
    sec.tables.append(("Margin for the target failure probability, and p_fail at a few margins", pd.DataFrame(rows),
                       "montecarlo_margins.csv"))
    sec.figures.append(("Failure probability against margin (shaded: 95 % interval)", _margin_png(curves, p_fail)))
    return sec, checks, ranges


def figures_section(quick: bool) -> tuple[Section, list, dict]:
    from .figures import DPI, FIGURES, plotted_against_solver, render, solve_runs
    numbers = (3, 5, 7, 23, 29) if quick else tuple(sorted(FIGURES))
    sols = solve_runs(r for n in numbers for r in FIGURES[n].runs)
    sec = Section("figures", "The report's figures, from the Q-domain solver",
                  "Figures 1-33 of the report redrawn by `skijump figures` (curves continue past the launch point, "
                  "which is marked; a case with no launch is left out and the legend says why). Each figure's plotted "
                  "data are read back and compared with its runs solved afresh.")
    checks, ranges = [], {}
    for n in numbers:
        fig = render(FIGURES[n], sols)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI)
        sec.figures.append((FIGURES[n].title, buf.getvalue()))
        ranges[f"figures.{n}"] = FIGURE_AGAINST_SOLVER
        checks.append(Check("figures", f"figures.{n}", f"Figure {n}: plotted launch and trim points against its runs "
                            "solved afresh, largest relative difference", plotted_against_solver(n, fig)))
    return sec, checks, ranges


def ground_section(quick: bool, with_jsbsim: bool) -> tuple[Section, list, dict]:
    """Deck run, ramp and gear loads (ground/): one rollup's histories, the trade-off of ramp angle and radius
    against deck run and gear load, and the gear against JSBSim's stock f16 (at rest and in a ground roll)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ground import GroundRun, Rollup, arc, fly_rollup

    from .ground_tradeoff import RADII_FT, RAMPS_DEG, REL_TOL, rollup_figure, tradeoff, tradeoff_figure

    sec = Section("ground", "Deck run, ramp and gear loads",
                  "The ground run before the fly-out (skijump rollup): the F-16 from brake release at T/W 0.9 along "
                  "the deck, onto a circular-arc ramp, on its landing gear (JSBSim's f16.xml contact points, springs "
                  "and dampers; stroke an estimate), the effector held at 0 deg, to the last wheel off the ramp; "
                  "its exit state starts the fly-out (constant psi, default controller). JSBSim has no curved "
                  "ground: the ramp itself is checked against closed forms in tests/test_ground.py.")
    checks = []
    f16 = load_aircraft("F-16")
    res = fly_rollup(Rollup(GroundRun(f16, arc(12 * DEG, radius_ft=600.0))), [500.0], tw=0.9, record=[0])
    fig = rollup_figure(res.frame(0), "F-16, T/W 0.9, 500 ft deck, 12 deg arc of 600 ft radius")
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    sec.figures.append(("One rollup: brake release, deck, ramp (the dotted line: the last wheel off), fly-out",
                        buf.getvalue()))
    ramps, radii, tol = ((12.0,), (600.0, 1000.0), 2e-2) if quick else (RAMPS_DEG, RADII_FT, REL_TOL)
    frame = tradeoff(ramps, radii, rel_tol=tol)
    sec.tables.append(("Shortest deck run that flies out, exit state and peak gear loads, by ramp angle and radius "
                       f"(the search's passing end, its bracket {100 * tol:g} % of the deck run wide: a deck run "
                       "that flies out, at most that much longer than the shortest; `skijump rollup "
                       "--find-deck-run` searches to 0.1 %)", frame, "ground_tradeoff.csv"))
    fig = tradeoff_figure(frame)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    sec.figures.append(("Trade-off: gear load against exit speed, deck run against ramp angle", buf.getvalue()))
    flies = frame["found"].to_numpy(dtype=bool)
    checks.append(Check("ground", "ground.deck_run_found", "Every ramp of the trade-off: a shortest deck run found "
                        "(fraction of ramps)", float(flies.mean())))
    drops = [float(part.sort_values("radius_ft")["peak_load_ratio_main"].diff().max())
             for _, part in frame[flies].groupby("ramp_deg")]
    checks.append(Check("ground", "ground.load_falls_with_radius", "Peak main-gear load ratio: largest rise from "
                        "one radius to the next larger one at the same ramp angle (a larger radius must not load "
                        "the gear more)", max(drops)))
    if with_jsbsim:
        from ..jsbsim.ground import ground_roll, static_comparison
        static = static_comparison()
        sec.tables.append(("Stock JSBSim f16 at rest on its gear against the project's static solution",
                           pd.DataFrame(static.rows()), "ground_jsbsim_static.csv"))
        rel = max(abs(r["difference"]) / r["jsbsim"] for r in static.rows() if r["quantity"].endswith("_lb"))
        checks.append(Check("ground", "ground.jsbsim_static_loads", "JSBSim f16 at rest: largest relative "
                            "difference of the nose and main gear loads", rel))
        roll = ground_roll()
        table = pd.DataFrame(roll.rows)
        sec.tables.append(("Full-afterburner ground roll from brake release: JSBSim's stock f16 (thruster at the CG) "
                           "against the project with the same gear, JSBSim's thrust and runway coefficients",
                           table, "ground_jsbsim_roll.csv"))
        checks.append(Check("ground", "ground.jsbsim_roll_distance", "Ground roll: largest relative difference of "
                            "the distance to 40-120 kt", float(np.max(np.abs(table["x_project_ft"] /
                                                                              table["x_jsbsim_ft"] - 1)))))
        loads = np.concatenate([table["nose_project_lb"] / table["nose_jsbsim_lb"] - 1,
                                table["main_project_lb"] / table["main_jsbsim_lb"] - 1])
        checks.append(Check("ground", "ground.jsbsim_roll_loads", "Ground roll: largest relative difference of the "
                            "nose and main gear loads at 40-120 kt", float(np.max(np.abs(loads)))))
    return sec, checks, {}


# ---- assembling the page -------------------------------------------------------------------------

def _margin_png(curves, p_fail) -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .figures import draw_failure_curve
    fig, ax = plt.subplots(figsize=(10, 5.5))
    ax.set_yscale("log")
    for k, (name, c) in enumerate(curves):
        draw_failure_curve(ax, c, color=f"C{k}", label=name)
    ax.axhline(p_fail, color="k", ls="--", lw=0.8, label=f"target {p_fail:g}")
    ax.set_yscale("log")
    ax.set_xlabel("margin above the Q-domain launch speed (kt)")
    ax.set_ylabel("failure probability (-); dotted: from here no run fails")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


LIBRARIES = ("numpy", "scipy", "pandas", "matplotlib", "jsbsim", "pyarrow", "tqdm", "numba", "dask", "distributed",
             "casadi")
"""The libraries whose versions the report lists (casadi's wheel carries the IPOPT it solves with)."""


def git_commit() -> str:
    """The checkout's commit (with '+changes' when files differ from it), or 'not a git checkout'."""
    import subprocess
    root = Path(__file__).resolve().parents[2]
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short=12", "HEAD"], capture_output=True,
                              text=True, timeout=10, check=True).stdout.strip()
        dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no"],
                               capture_output=True, text=True, timeout=10, check=True).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return "not a git checkout"
    return head + (" +changes" if dirty else "")


def versions() -> dict:
    """The version of skijump (and its commit), Python, every library that computes or writes, the machine."""
    from importlib.metadata import PackageNotFoundError, version
    out = {"skijump": version("skijump"), "git commit": git_commit(), "python": platform.python_version()}
    for lib in LIBRARIES:
        try:
            out[lib] = version(lib)
        except PackageNotFoundError:
            out[lib] = "not installed"
    out["machine"] = f"{platform.machine()}, {platform.system()}, {os.cpu_count()} cores"
    return out


TITLE = "skijump cross-validation report"
CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0 auto;max-width:1180px;
padding:0 24px 48px;color:#1b1f24;line-height:1.45}
h1{font-size:1.7em;margin:28px 0 4px} h2{font-size:1.3em;margin-top:36px;border-bottom:2px solid #d0d7de;
padding-bottom:4px} .sub{color:#57606a;margin-top:0}
.scroll{overflow-x:auto;max-width:100%;margin:10px 0 18px;border-left:1px solid #eaeef2}
table{border-collapse:collapse;font-size:.86em}
th,td{border:1px solid #d0d7de;padding:4px 8px;text-align:right;white-space:nowrap}
th{background:#f6f8fa;white-space:normal;vertical-align:bottom;min-width:64px;max-width:180px;hyphens:none;
word-break:normal;overflow-wrap:normal}
td.t{text-align:left;white-space:normal;min-width:120px;max-width:420px}
tr:nth-child(even) td{background:#fbfcfd} .pass{color:#116329;font-weight:600} .fail{color:#b3261e;font-weight:700}
.badge{display:inline-block;padding:3px 10px;border-radius:12px;font-weight:600}
.badge.ok{background:#dafbe1;color:#116329} .badge.bad{background:#ffebe9;color:#b3261e}
figure{margin:16px 0 28px} figure img{width:100%;height:auto;border:1px solid #d0d7de}
figcaption{color:#1b1f24;font-size:.95em;margin-top:4px}
.note{background:#f6f8fa;border-left:4px solid #8c959f;padding:8px 12px;margin:8px 0}
nav a{margin-right:14px} caption{caption-side:top;text-align:left;font-weight:600;padding:4px 0;font-size:1.05em}
"""


SIGNED = ("gap", "difference", "shift", "rel_diff")
"""Columns whose sign matters (a difference): shown with it."""


def _cell(value, column: str) -> str:
    """A value for people: four significant figures, no negative zero, yes/no, '-' for a missing value."""
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, int | np.integer):
        return f"{int(value):,}" if abs(int(value)) >= 10_000 else str(int(value))
    if isinstance(value, float | np.floating):
        if math.isnan(value):
            return "-"
        return four_figures(float(value), any(word in column for word in SIGNED))
    return html.escape(str(value))


def four_figures(value: float, signed: bool = False) -> str:
    """Four significant figures, trailing zeros kept (85.60, not 85.6): fixed notation from 0.001 to a million
    (thousands separated: 25,160), scientific outside it; zero as 0."""
    sign = "+" if signed else ""
    if value == 0 or not math.isfinite(value):
        return "0" if value == 0 else str(value)
    size = abs(value)
    if 1e-3 <= size < 1e6:
        text = f"{value:{sign},.{max(0, 3 - math.floor(math.log10(size)))}f}"
    else:
        text = f"{value:{sign}.3e}"
    return text


def _table_html(caption: str, frame: pd.DataFrame) -> str:
    text_cols = {c for c in frame.columns if frame[c].dtype == object or pd.api.types.is_string_dtype(frame[c])}
    # Headers in words with their units (aircraft.vocabulary); the CSV files keep the keys.
    head = "".join(f"<th title='{html.escape(str(c))}'>{html.escape(header(str(c)))}</th>" for c in frame.columns)
    body = []
    for _, row in frame.iterrows():
        cells = []
        for c in frame.columns:
            v = row[c]
            cls = ' class="t"' if c in text_cols else ""
            if c == "result":
                cls = ' class="pass"' if v == "pass" else ' class="fail"'
            cells.append(f"<td{cls}>{_cell(v, str(c))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return (f"<div class='scroll'><table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(body)}</tbody></table></div>")


MATHTEXT = {r"\psi": "ψ", r"\theta": "θ", r"\alpha": "α", r"\degree": "°", r"\leq": "≤", r"\geq": "≥",
            r"\rho": "ρ", r"\Theta": "Θ", r"\,": " "}


def plain_title(title: str) -> str:
    """A matplotlib title (mathtext between $...$) as plain text: '$\\psi$ = 15$\\degree$' -> 'ψ = 15°'."""
    text = title
    for tex, char in MATHTEXT.items():
        text = text.replace(tex, char)
    text = text.replace("_{", "_").replace("{", "").replace("}", "").replace("$", "")
    return " ".join(text.split())


def _png_html(caption: str, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    caption = plain_title(caption)
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def render(data: ReportData, tolerances: Mapping) -> str:
    rows = [c.row(tolerances) for c in data.checks]
    ok = all(r["result"] != FAIL for r in rows)
    badge = f'<span class="badge {"ok" if ok else "bad"}">{headline(rows)}</span>'
    sections, meta = data.sections, data.meta
    nav = "".join(f'<a href="#{s.key}">{html.escape(s.title)}</a>' for s in sections)
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<meta name='viewport' content='width=device-width, initial-scale=1'>",
        f"<title>{TITLE}</title><style>{CSS}</style></head><body>",
        "<h1>skijump: cross-validation report</h1>",
        f"<p class='sub'>{html.escape(meta['generated'])} &middot; {'quick grid' if meta['quick'] else 'full grid'}"
        f" &middot; computed in {meta['elapsed_s']:.0f} s &middot; {badge}</p>",
        f"<nav><a href='#checks'>Checks</a>{nav}<a href='#versions'>Versions</a></nav>",
        "<h2 id='checks'>Checks</h2><p>Each mark is computed from the numbers on this page against the range "
        "shown (the same numbers are in the CSV files next to this page): pass inside it; 'differs, explained' for a "
        "known disagreement with the report whose explanation still applies; FAIL otherwise.</p>",
        _table_html("All checks", pd.DataFrame(rows).drop(columns=["key"])),
    ]
    for s in sections:
        parts.append(f"<h2 id='{s.key}'>{html.escape(s.title)}</h2><p>{html.escape(s.intro)}</p>")
        for note in s.notes:
            parts.append(f"<div class='note'>{html.escape(note)}</div>")
        for caption, frame, _ in s.tables:
            parts.append(_table_html(caption, frame))
        for note in s.footnotes:
            parts.append(f"<div class='note'>{html.escape(note)}</div>")
        parts.extend(_png_html(c, p) for c, p in s.figures)  # one a row, at the page's width
    vt = pd.DataFrame([{"package": k, "version": v} for k, v in meta["versions"].items()])
    parts.append("<h2 id='versions'>Versions</h2>" + _table_html("What produced this page", vt))
    parts.append("</body></html>")
    return "\n".join(parts)


SECTIONS = {
    "time": lambda quick, workers, with_jsbsim: time_domain_section(quick, workers),
    "report": lambda quick, workers, with_jsbsim: report_numbers_section(),
    "jsbsim": lambda quick, workers, with_jsbsim: jsbsim_section(quick),
    "ground": lambda quick, workers, with_jsbsim: ground_section(quick, with_jsbsim),
    "montecarlo": lambda quick, workers, with_jsbsim: montecarlo_section(quick, workers),
    "optimal": lambda quick, workers, with_jsbsim: optimal_section(quick),
    "stick": lambda quick, workers, with_jsbsim: stick_fixed_section(quick,
                                                                     _stick_jsbsim_rows if with_jsbsim else None),
    "figures": lambda quick, workers, with_jsbsim: figures_section(quick),
}
"""The sections after the headline, in page order: key -> build(quick, workers, with_jsbsim) -> (Section, checks,
ranges)."""
LONGEST_FIRST = ("jsbsim", "optimal", "report", "ground", "figures", "time", "stick", "montecarlo")
"""The order sections start in when they run side by side: the longest first keeps both cores busy to the end
(measured on the quick report, 2 cores: jsbsim 30 s, optimal 18, report 13, ground 11, figures 7.5, time 6,
stick 5.4, montecarlo 2.2 CPU-s; the full report's order is close to it)."""


class _BuildSection:
    """A picklable 'build this section' for worker processes (each section on one core)."""

    def __init__(self, quick: bool, with_jsbsim: bool):
        self.quick, self.with_jsbsim = quick, with_jsbsim

    def __call__(self, key: str):
        t0 = time.perf_counter()
        return key, SECTIONS[key](self.quick, 1, self.with_jsbsim), time.perf_counter() - t0


def compute_report(quick: bool = False, workers: int = 2, with_jsbsim: bool = True, cache_dir=None,
                   progress: bool = False) -> ReportData:
    """Run every section (the expensive part): side by side on ``workers`` processes, each section read
    from the cache in ``cache_dir`` when its inputs and the code are those it was computed with.

    Parameters
    ----------
    quick : bool
        The reduced grid (the F-16 only for JSBSim and Monte Carlo, five figures, nominal T/W).
    workers : int
        Local processes; sections run side by side, one a process (1: one after another, in this process).
    with_jsbsim : bool
        Include the JSBSim section.
    cache_dir : path, optional
        Where sections are kept (validation.report.cache); None computes everything and keeps nothing.
    progress : bool
        Sections done, on stderr.
    """
    from montecarlo.execute import run_local

    from .cache import SectionCache

    t0 = time.perf_counter()
    keys = [k for k in SECTIONS if with_jsbsim or k != "jsbsim"]
    cache = SectionCache.at(cache_dir)
    built, seconds, cached = {}, {}, []
    entry = {k: k if with_jsbsim else f"{k}-without-jsbsim" for k in keys}  # a section may use JSBSim inside
    for key in keys:
        kept = cache.get(entry[key], quick)
        if kept is not None:
            built[key], seconds[key] = kept, 0.0
            cached.append(key)
    todo = [k for k in LONGEST_FIRST if k in keys and k not in built]
    with progress_bar(len(keys), "report", "sections", progress) as bar:
        bar.update(len(cached))
        bar.set_postfix_str(", ".join(todo))
        for key, result, took in run_local(_BuildSection(quick, with_jsbsim), todo, workers):
            built[key], seconds[key] = result, took
            cache.put(entry[key], quick, result)
            bar.set_postfix_str(f"{key} done in {took:.0f} s", refresh=False)
            bar.update(1)
    sections, checks, tolerances = [headline_section()], [], dict(DEFAULT_TOLERANCES)
    for key in keys:
        sec, cs, ranges = built[key]
        sections.append(sec)
        checks.extend(cs)
        tolerances.update(ranges)
    meta = {"generated": time.strftime("generated %Y-%m-%d %H:%M UTC", time.gmtime()), "quick": quick,
            "elapsed_s": time.perf_counter() - t0, "versions": versions(), "cached": cached,
            "section_seconds": seconds}
    return ReportData(tuple(sections), tuple(checks), meta, tolerances)


def write_report(data: ReportData, out_dir, tolerances: Mapping | None = None,
                 outputs: OutputSet | None = None) -> ReportResult:
    """index.html and the CSV tables (checks.csv among them) as the folder ``out_dir``: written beside it and
    swapped in whole (the previous report stays whole until then; a folder of other files is refused);
    ``tolerances``: ranges that replace the report's own (key -> (low, high)); ``outputs``: the caller's set,
    committed by the caller."""
    with output_set(outputs) as outputs:
        return write_report_into(data, reserve_report_folder(outputs, out_dir), tolerances)


def _earlier_report(folder: Path) -> bool:
    """A report an earlier version wrote (no list of its files): its index.html and CSV tables only."""
    page = folder / "index.html"
    return (page.is_file() and f"<title>{TITLE}</title>" in page.read_text(encoding="utf-8", errors="replace")
            and all(p.is_file() and p.suffix in (".csv", ".html") for p in folder.iterdir()))


def reserve_report_folder(outputs: OutputSet, out_dir) -> AtomicFolder:
    """The report's folder, checked and reserved in ``outputs`` (new, empty, or a report skijump wrote)."""
    return outputs.reserve_folder(out_dir, "out", earlier=_earlier_report)


def write_report_into(data: ReportData, folder: AtomicFolder, tolerances: Mapping | None = None) -> ReportResult:
    """The report's files into ``folder.tmp`` (a folder reserved before the computing); the paths returned are
    where they will be once the folder is committed."""
    tol = {**data.tolerances, **(tolerances or {})}
    names = [name for s in data.sections for _, _, name in s.tables]
    for s in data.sections:
        for _, frame, name in s.tables:
            write_frame_csv(frame, folder.tmp / name)
    rows = tuple(c.row(tol) for c in data.checks)
    write_frame_csv(pd.DataFrame(list(rows)), folder.tmp / "checks.csv")
    (folder.tmp / "index.html").write_text(render(data, tol), encoding="utf-8")
    return ReportResult(folder.path / "index.html", tuple(folder.path / n for n in [*names, "checks.csv"]), rows)


def build_report(out_dir, quick: bool = False, tolerances: Mapping | None = None, workers: int = 2,
                 with_jsbsim: bool = True, outputs: OutputSet | None = None, cache_dir=None,
                 progress: bool = False) -> ReportResult:
    """Compute every section (:func:`compute_report`) and write the page and its CSV tables as the folder
    ``out_dir`` (see :func:`write_report`). The folder and ``workers`` are checked before anything is computed."""
    check_workers(workers, cluster=False)  # the report runs on local processes only
    with output_set(outputs) as outputs:
        folder = reserve_report_folder(outputs, out_dir)
        data = compute_report(quick, workers, with_jsbsim, cache_dir=cache_dir, progress=progress)
        return write_report_into(data, folder, tolerances)
