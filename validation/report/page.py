"""The cross-validation report: one self-contained HTML page (figures embedded, no external
assets) and the same tables as CSV. It is what an engineer opens first: every check with its
tolerance and a pass or fail mark computed from the numbers on the page.

``build_report(out_dir, quick=False)``; ``quick`` runs a reduced grid (for the tests).
"""

import base64
import html
import io
import math
import platform
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft import DEG, SEA_LEVEL, load_aircraft, shipped_aircraft_names, write_csv_atomic, write_text_atomic
from aircraft.defaults import RAMP_DEG
from qdomain import ConstantPitch, QCase, headline_cases, solve, solve_batch

from . import time_domain
from .report_numbers import AGREES, REPORT_NUMBERS

DEFAULT_TOLERANCES = {
    "ideal_vs_q": 1e-5,  # relative: time domain, ideal controller, against the Q domain
    "default_psi_vs_q": 5e-3,  # relative: default controller, constant psi
    "jsbsim_vs_q": 5e-3,  # relative: JSBSim (generated model) launch speed against the Q domain
    "jsbsim_theta_deg": 0.1,  # largest theta difference, sim against JSBSim, same fly-out
    "report_numbers": 1.0,  # difference over the reading precision, for the numbers that agree
}
MC_ERRORS = {"thrust_sigma": 0.03, "weight_sigma": 0.02, "speed_sigma_kt": 3.0, "temp_sigma_c": 5.0}
MC_P_FAIL = 0.01


@dataclass(frozen=True)
class Check:
    """One check: a measured value against a tolerance. The tolerance is a number, or the key of
    one in the tolerance table (resolved when the page is written); pass or fail is computed."""

    section: str
    name: str
    value: float
    tolerance: float | str
    comparison: str = "<="  # value <= tolerance, or ">=", or "=="
    unit: str = ""

    def limit(self, tolerances: Mapping) -> float:
        return tolerances[self.tolerance] if isinstance(self.tolerance, str) else self.tolerance

    def passed(self, tolerances: Mapping) -> bool:
        if self.value is None or (isinstance(self.value, float) and math.isnan(self.value)):
            return False
        lim = self.limit(tolerances)
        return {"<=": self.value <= lim, ">=": self.value >= lim, "==": self.value == lim}[self.comparison]

    def row(self, tolerances: Mapping) -> dict:
        return {"section": self.section, "check": self.name, "value": self.value, "comparison": self.comparison,
                "tolerance": self.limit(tolerances), "unit": self.unit,
                "result": "pass" if self.passed(tolerances) else "FAIL"}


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
    """Everything the page shows, computed once; written with a tolerance table."""

    sections: tuple
    checks: tuple
    meta: dict


@dataclass(frozen=True)
class ReportResult:
    html_path: Path
    csv_paths: tuple
    rows: tuple  # the checks as written: value, tolerance, result

    @property
    def passed(self) -> bool:
        return all(r["result"] == "pass" for r in self.rows)


# ---- sections ---------------------------------------------------------------------------------

def headline_section() -> Section:
    sols = solve_batch(headline_cases(RAMP_DEG * DEG))
    frame = pd.DataFrame([{k: s.summary()[k] for k in ("aircraft", "law", "tw", "q_launch", "v_launch_kt", "q_trim",
                                                         "v_trim_kt", "alpha_launch_deg", "distance_to_trim_ft",
                                                         "time_to_trim_s")} for s in sols])
    sec = Section("headline", "Launch and trim speeds (Q domain)",
                  "Each aircraft at its nominal T/W and weight, sea level ISA, 15 deg ramp. Constant psi flies "
                  "psi = the ramp angle; optimum alpha has alpha_max = alpha_trim = 15 deg.")
    sec.tables.append(("Exact Q-domain solution", frame, "headline.csv"))
    return sec


def time_domain_section(quick: bool, workers: int) -> tuple[Section, list]:
    grid = time_domain.launch_speed_grid(ramps_deg=(15.0,) if quick else (8.0, 12.0, 15.0),
                                         tws="nominal" if quick else time_domain.NOMINAL_AND_ONE,
                                         rel_tol=1e-6 if quick else 1e-7, workers=workers)
    sec = Section("time", "Q domain against time domain",
                  "Launch speed = the smallest exit speed whose flight-path angle never goes below zero. Ideal: the "
                  "law is flown exactly; default: the dynamic-inversion pitch controller (3 rad/s, damping 0.9, "
                  "effector lag 0.05 s and the aircraft's travel and rate limits), RK4 at 0.02 s.")
    sec.tables.append(("Launch speeds (kt) and the time-domain gaps (relative)", grid, "time_vs_q.csv"))
    psi = grid[grid["law"] == "constant-psi"]
    opt = grid[grid["law"] == "optimum-alpha"]
    checks = [
        Check("time", "ideal controller vs Q domain, largest |relative difference|",
              float(np.nanmax(np.abs(grid["gap_ideal"]))), "ideal_vs_q"),
        Check("time", "default controller, constant psi, vs Q domain, largest |relative difference|",
              float(np.nanmax(np.abs(psi["gap_default"]))), "default_psi_vs_q"),
        Check("time", "default controller, optimum alpha: time domain is slower than the Q domain (gap > 0)",
              float(np.nanmin(opt["gap_default"])), 0.0, ">="),
    ]
    sec.notes.append(
        f"Optimum alpha with the default controller needs {100 * np.nanmin(opt['gap_default']):.1f} to "
        f"{100 * np.nanmax(opt['gap_default']):.1f} % more exit speed than the Q domain says: the aircraft leaves "
        "the ramp at alpha 0 and must rotate to the law's alpha at the lowest dynamic pressure of the fly-out, with a "
        "limited effector. The Q domain assumes it is there at once. Constant psi asks for no such rotation. "
        "(validation/notes/time-vs-q.md: the gap against the controller's bandwidth.)")
    return sec, checks


def report_numbers_section() -> tuple[Section, list]:
    rows, checks = [], []
    for n in REPORT_NUMBERS:
        value = n.compute()
        rows.append({"key": n.key, "where": n.where, "quantity": n.quantity, "unit": n.unit,
                     "report": n.report_value, "reading_precision": n.reading_precision, "solver": value,
                     "difference": value - n.report_value, "verdict": n.status})
        if n.status == AGREES:
            checks.append(Check("report", f"{n.key}: |solver - report| / reading precision",
                                abs(value - n.report_value) / n.reading_precision, "report_numbers"))
    sec = Section("report", "The report's own numbers against the solver",
                  "Every number stated in the report's text (its four tables of 3.2.1 are held back for "
                  "independent acceptance and not used). Where the solver disagrees, the disagreement is measured "
                  "and explained (validation/notes/report-numbers.md), not tuned away.")
    sec.tables.append(("Report text numbers", pd.DataFrame(rows), "report_numbers.csv"))
    explained = {}
    for n in REPORT_NUMBERS:  # one explanation per distinct reason, naming the numbers it covers
        if n.status != AGREES:
            explained.setdefault(n.note, []).append(n.key)
    sec.footnotes.extend(f"{', '.join(keys)}: {note}" for note, keys in explained.items())
    return sec, checks


def jsbsim_section(quick: bool) -> tuple[Section, list]:
    from ..jsbsim.compare import report_rows
    frame, stock, notes = report_rows(quick=quick)
    sec = Section("jsbsim", "Time domain against JSBSim",
                  "JSBSim 1.3.3 flies models generated from the same aircraft files (same mass, inertia, geometry, "
                  "thrust, aerodynamics, pitch model and controller); and the stock JSBSim F-16 as shipped, against "
                  "the Q domain fed with aerodynamics and thrust extracted from JSBSim itself.")
    sec.tables.append(("Generated models: launch speeds (kt) and the largest differences over the same fly-out",
                       frame, "jsbsim.csv"))
    if stock is not None:
        sec.tables.append(("Stock JSBSim F-16", stock, "jsbsim_stock_f16.csv"))
    sec.notes.extend(notes)
    checks = [
        Check("jsbsim", "JSBSim launch speed vs Q domain, largest |relative difference|",
              float(np.nanmax(np.abs(frame["v_launch_kt_jsbsim"] / frame["v_launch_kt_q"] - 1))), "jsbsim_vs_q"),
        Check("jsbsim", "sim vs JSBSim, same fly-out: largest |theta difference|",
              float(np.nanmax(frame["max_dtheta_deg"])), "jsbsim_theta_deg", unit="deg"),
    ]
    return sec, checks


def montecarlo_section(quick: bool, workers: int) -> tuple[Section, list]:
    from dataclasses import replace

    from montecarlo import ErrorModel, Study, failure_curve, margin_study, run_study
    from sim import Flyout, PitchController

    runs = 200 if quick else 2000
    p_fail = 0.05 if quick else MC_P_FAIL
    margins = (0.0, 2.5, 5.0, 10.0)
    rows, curves, checks = [], [], []
    for name in shipped_aircraft_names():
        ac = load_aircraft(name)
        v_q = solve(QCase(ac, ac.nominal_tw, 15 * DEG, ConstantPitch())).v_launch_kt
        flyout = Flyout(ac, 15 * DEG, ConstantPitch(), PitchController(), max_sink_ft=0.0)
        study = Study(flyout, ac.nominal_tw, ac.weight_lb, SEA_LEVEL, v_q, ErrorModel(**MC_ERRORS), runs, seed=1)
        m = margin_study(study, p_fail, workers=workers)
        crit = m.table["critical_margin_kt"].to_numpy()
        at = failure_curve(crit, np.array(margins))
        # The same runs flown at that margin: each must fail exactly when its critical margin is above it.
        flown = run_study(replace(study, v_exit_kt=v_q + m.margin_kt), workers=workers).table["failed"].to_numpy()
        clear = np.abs(crit - m.margin_kt) > 2e-3
        mismatches = int(np.sum(flown[clear] != (crit > m.margin_kt)[clear]))
        rows.append({"aircraft": name, "tw": ac.nominal_tw, "v_q_launch_kt": v_q, "runs": runs,
                     "margin_kt_for_p_fail": m.margin_kt, "p_fail_target": p_fail,
                     "ci_high_at_margin": m.summary["ci_high"], "p_fail_flown_at_margin": float(flown.mean()),
                     **{f"p_fail_at_{g:g}_kt": p for g, p in zip(margins, at["p_fail"], strict=True)}})
        curves.append((name, m.curve))
        checks.append(Check("montecarlo", f"{name}: runs flown at the margin that disagree with their critical margin",
                            float(mismatches), 0.0, "=="))
        checks.append(Check("montecarlo", f"{name}: upper bound of p_fail at the margin <= target",
                            m.summary["ci_high"], p_fail))
    sec = Section("montecarlo", "Monte Carlo: failure probability against margin",
                  f"Constant psi = 15 deg ramp, default controller, nominal T/W, {runs} runs each (seed 1). Errors, "
                  f"1 sigma: thrust {100 * MC_ERRORS['thrust_sigma']:g} %, "
                  f"weight {100 * MC_ERRORS['weight_sigma']:g} %, "
                  f"exit speed {MC_ERRORS['speed_sigma_kt']:g} kt, temperature {MC_ERRORS['temp_sigma_c']:g} C. A run "
                  "fails if theta goes below zero, it stalls or does not finish. Margin = exit speed above the "
                  "Q-domain launch speed; the interval is Wilson's, 95 %.")
    sec.tables.append(("Margin for the target failure probability, and p_fail at a few margins", pd.DataFrame(rows),
                       "montecarlo_margins.csv"))
    sec.figures.append(("Failure probability against margin (shaded: 95 % interval)", _margin_png(curves, p_fail)))
    return sec, checks


def figures_section(quick: bool) -> tuple[Section, list]:
    import tempfile

    from .figures import make_figures
    numbers = (3, 5, 23, 29) if quick else None
    with tempfile.TemporaryDirectory() as tmp:
        paths = make_figures(tmp, numbers)
        pngs = [(p.stem, p.read_bytes()) for p in paths]
    sec = Section("figures", "The report's figures, from the Q-domain solver",
                  "Figures 1-33 of the report redrawn by `skijump figures` (curves continue past the launch point, "
                  "which is marked; infeasible cases are left out and the legend says so).")
    for stem, png in pngs:
        sec.figures.append((f"Figure {int(stem[3:])}", png))
    want = 4 if quick else 33
    return sec, [Check("figures", "figures drawn", float(len(pngs)), float(want), "==")]


# ---- assembling the page -------------------------------------------------------------------------

def _margin_png(curves, p_fail) -> bytes:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4.6))
    for name, c in curves:
        floor = 0.5 / c["runs"].iloc[0]
        line, = ax.plot(c["margin_kt"], c["p_fail"].clip(lower=floor), label=name)
        ax.fill_between(c["margin_kt"], c["ci_low"].clip(lower=floor), c["ci_high"].clip(lower=floor),
                        color=line.get_color(), alpha=0.15)
    ax.axhline(p_fail, color="k", ls="--", lw=0.8, label=f"target {p_fail:g}")
    ax.set_yscale("log")
    ax.set_xlabel("margin above the Q-domain launch speed (kt)")
    ax.set_ylabel("failure probability")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    return buf.getvalue()


def versions() -> dict:
    from importlib.metadata import version

    import jsbsim
    import scipy
    return {"skijump": version("skijump"), "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "pandas": pd.__version__, "jsbsim": jsbsim.__version__,
            "machine": f"{platform.machine()}, {platform.system()}"}


CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Helvetica,Arial,sans-serif;margin:0 auto;max-width:1180px;
padding:0 24px 48px;color:#1b1f24;line-height:1.45}
h1{font-size:1.7em;margin:28px 0 4px} h2{font-size:1.3em;margin-top:36px;border-bottom:2px solid #d0d7de;
padding-bottom:4px} .sub{color:#57606a;margin-top:0}
table{border-collapse:collapse;margin:10px 0 18px;font-size:.86em;display:block;overflow-x:auto;max-width:100%}
th,td{border:1px solid #d0d7de;padding:4px 8px;text-align:right;white-space:nowrap}
th{background:#f6f8fa;position:sticky;top:0;white-space:normal;vertical-align:bottom;max-width:110px}
td.t{text-align:left;white-space:normal;min-width:120px;max-width:360px}
tr:nth-child(even) td{background:#fbfcfd} .pass{color:#116329;font-weight:600} .fail{color:#b3261e;font-weight:700}
.badge{display:inline-block;padding:3px 10px;border-radius:12px;font-weight:600}
.badge.ok{background:#dafbe1;color:#116329} .badge.bad{background:#ffebe9;color:#b3261e}
figure{margin:12px 0 22px} figure img{max-width:100%;border:1px solid #d0d7de} figcaption{color:#57606a;font-size:.9em}
.grid{display:grid;grid-template-columns:repeat(auto-fill,minmax(520px,1fr));gap:14px}
.note{background:#f6f8fa;border-left:4px solid #8c959f;padding:8px 12px;margin:8px 0}
nav a{margin-right:14px} caption{caption-side:top;text-align:left;font-weight:600;padding:4px 0;font-size:1.05em}
"""


def _cell(value, column: str) -> str:
    if isinstance(value, bool | np.bool_):
        return "yes" if value else "no"
    if isinstance(value, float | np.floating):
        if math.isnan(value):
            return "-"
        if column.startswith("gap") or column in ("difference",):
            return f"{value:+.3g}"
        return f"{value:.6g}"
    return html.escape(str(value))


def _table_html(caption: str, frame: pd.DataFrame) -> str:
    text_cols = {c for c in frame.columns if frame[c].dtype == object or pd.api.types.is_string_dtype(frame[c])}
    # Headers break after their underscores, so that wide tables of long column names fit the page.
    head = "".join(f"<th>{html.escape(str(c)).replace('_', '_<wbr>')}</th>" for c in frame.columns)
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
    return (f"<table><caption>{html.escape(caption)}</caption><thead><tr>{head}</tr></thead>"
            f"<tbody>{''.join(body)}</tbody></table>")


def _png_html(caption: str, png: bytes) -> str:
    data = base64.b64encode(png).decode("ascii")
    return (f'<figure><img alt="{html.escape(caption)}" src="data:image/png;base64,{data}">'
            f"<figcaption>{html.escape(caption)}</figcaption></figure>")


def render(data: ReportData, tolerances: Mapping) -> str:
    rows = [c.row(tolerances) for c in data.checks]
    passed = sum(r["result"] == "pass" for r in rows)
    ok = passed == len(rows)
    badge = f'<span class="badge {"ok" if ok else "bad"}">{passed} of {len(rows)} checks pass</span>'
    sections, meta = data.sections, data.meta
    nav = "".join(f'<a href="#{s.key}">{html.escape(s.title)}</a>' for s in sections)
    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<meta name='viewport' content='width=device-width, initial-scale=1'>",
        f"<title>skijump cross-validation report</title><style>{CSS}</style></head><body>",
        "<h1>skijump: cross-validation report</h1>",
        f"<p class='sub'>{html.escape(meta['generated'])} &middot; {'quick grid' if meta['quick'] else 'full grid'}"
        f" &middot; computed in {meta['elapsed_s']:.0f} s &middot; {badge}</p>",
        f"<nav><a href='#checks'>Checks</a>{nav}<a href='#versions'>Versions</a></nav>",
        "<h2 id='checks'>Checks</h2><p>Each mark is computed from the numbers on this page against the tolerance "
        "shown (the same numbers are in the CSV files next to this page).</p>",
        _table_html("All checks", pd.DataFrame(rows)),
    ]
    for s in sections:
        parts.append(f"<h2 id='{s.key}'>{html.escape(s.title)}</h2><p>{html.escape(s.intro)}</p>")
        for note in s.notes:
            parts.append(f"<div class='note'>{html.escape(note)}</div>")
        for caption, frame, _ in s.tables:
            parts.append(_table_html(caption, frame))
        for note in s.footnotes:
            parts.append(f"<div class='note'>{html.escape(note)}</div>")
        if s.figures:
            parts.append("<div class='grid'>" + "".join(_png_html(c, p) for c, p in s.figures) + "</div>")
    vt = pd.DataFrame([{"package": k, "version": v} for k, v in meta["versions"].items()])
    parts.append("<h2 id='versions'>Versions</h2>" + _table_html("What produced this page", vt))
    parts.append("</body></html>")
    return "\n".join(parts)


def compute_report(quick: bool = False, workers: int = 2, with_jsbsim: bool = True) -> ReportData:
    """Run every section (the expensive part)."""
    t0 = time.perf_counter()
    sections, checks = [headline_section()], []
    builders = [lambda: time_domain_section(quick, workers), report_numbers_section]
    if with_jsbsim:
        builders.append(lambda: jsbsim_section(quick))
    builders += [lambda: montecarlo_section(quick, workers), lambda: figures_section(quick)]
    for build in builders:
        sec, cs = build()
        sections.append(sec)
        checks.extend(cs)
    meta = {"generated": time.strftime("generated %Y-%m-%d %H:%M UTC", time.gmtime()), "quick": quick,
            "elapsed_s": time.perf_counter() - t0, "versions": versions()}
    return ReportData(tuple(sections), tuple(checks), meta)


def write_report(data: ReportData, out_dir, tolerances: Mapping | None = None) -> ReportResult:
    """index.html and the CSV tables (checks.csv among them) into ``out_dir``."""
    tol = {**DEFAULT_TOLERANCES, **(tolerances or {})}
    out = Path(out_dir)
    csv_paths = []
    for s in data.sections:
        for _, frame, name in s.tables:
            write_csv_atomic(frame, out / name)
            csv_paths.append(out / name)
    rows = tuple(c.row(tol) for c in data.checks)
    write_csv_atomic(pd.DataFrame(list(rows)), out / "checks.csv")
    csv_paths.append(out / "checks.csv")
    page = render(data, tol)
    write_text_atomic(out / "index.html", page)
    return ReportResult(out / "index.html", tuple(csv_paths), rows)


def build_report(out_dir, quick: bool = False, tolerances: Mapping | None = None, workers: int = 2,
                 with_jsbsim: bool = True) -> ReportResult:
    """Compute every section and write the page and its CSV tables."""
    return write_report(compute_report(quick, workers, with_jsbsim), out_dir, tolerances)
