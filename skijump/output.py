"""What the command line prints and writes: text tables with units, JSON, atomic CSV files."""

from aircraft import jsonable, write_atomic, write_csv_atomic, write_frame_csv
from aircraft.constants import DEG, deg_out, fps_to_kt
from aircraft.defaults import EXIT_HEIGHT_FT
from aircraft.vocabulary import TERMS, header
from qdomain import Family, QSolution

from .tables import Column, format_table, num

__all__ = ["jsonable", "write_atomic", "write_csv_atomic", "write_frame_csv"]


def _condition_line(sol: QSolution) -> str:
    c = sol.case
    atm = c.atmosphere
    return (f"weight {num(c.weight, ',.0f')} lb, altitude {num(atm.altitude_ft, ',.0f')} ft, "
            f"ISA{'+' if atm.temp_offset_c >= 0 else ''}{num(atm.temp_offset_c)} C "
            f"(rho {c.rho:.7f} slug/ft^3), wing loading {c.wing_loading_psf:.1f} lb/ft^2")


POINT_COLUMNS = [
    Column("point", "point"), Column("q", "Q", "{:.4f}"), Column("v_kt", "TAS (kt)", "{:.2f}"),
    Column("theta_deg", "theta (deg)"), Column("alpha_deg", "alpha (deg)"),
    Column("accel_along_g", "along-path accel (g)", "{:.3f}"),
    Column("accel_normal_g", "normal accel (g)", "{:.3f}"), Column("dtheta_dq", "dtheta/dQ (rad)"),
]


def qsolve_text(sol: QSolution) -> str:
    c = sol.case
    path = sol.path
    at_trim = type(c.law).pitch_dynamics  # effector laws reach the trim Q on their own path, not at theta 0
    trim = {"point": "at trim Q" if at_trim else "trim", "q": sol.q_trim, "v_kt": sol.v_trim_kt,
            "theta_deg": float(path.theta_rad[-1]) / DEG if at_trim else 0.0,
            "alpha_deg": (float(path.alpha_rad[-1]) if at_trim else c.alpha_trim_rad) / DEG,
            "accel_along_g": float(path.accel_along_g[-1]),
            "accel_normal_g": float(path.accel_normal_g[-1]), "dtheta_dq": float(path.dtheta_dq[-1])}
    launch = {"point": "launch", "q": sol.q_launch, "v_kt": sol.v_launch_kt, "theta_deg": c.ramp_rad / DEG,
              "alpha_deg": sol.alpha_launch_rad / DEG, "accel_along_g": sol.accel_along_g,
              "accel_normal_g": sol.accel_normal_g, "dtheta_dq": sol.dtheta_dq}
    lines = [
        f"{c.aircraft.name}: {c.law.describe(c.ramp_rad)}; T/W {num(c.tw)}, ramp {num(c.ramp_rad / DEG)} deg",
        _condition_line(sol),
        "",
        format_table([launch, trim], POINT_COLUMNS),
        "",
        (f"launch to trim: {num(sol.distance_to_trim_ft, ',.0f')} ft along the path "
         f"({num(sol.horizontal_distance_to_trim_ft, ',.0f')} ft horizontal), climbing "
         f"{num(sol.height_gain_ft, ',.1f')} ft, in {num(sol.time_to_trim_s, '.2f')} s"),
    ]
    if at_trim:  # the row is the path at the trim Q, where the pitching motion has not yet settled
        lines.append(f"at the trim Q the path is not yet trimmed: the moment trim there is alpha "
                     f"{num(c.alpha_trim_rad / DEG, '.3f')} deg in level flight")
    if sol.sink_ft is not None:
        lines.append(f"sink below the highest point: {num(sol.sink_ft, ',.2f')} ft (the launch speed's criterion)")
    return "\n".join(lines)


FAMILY_COLUMNS = [
    Column("tw", "T/W", "{:.3g}"), Column("ramp_deg", "ramp (deg)", "{:g}"),
    Column("q_launch", "Q launch", "{:.4f}"), Column("v_launch_kt_q", "TAS launch (kt)", "{:.2f}"),
    Column("q_trim", "Q trim", "{:.4f}"), Column("v_trim_kt", "TAS trim (kt)", "{:.2f}"),
    Column("alpha_launch_deg", "alpha launch (deg)"),
    Column("accel_along_g", "along accel (g)", "{:.3f}"), Column("accel_normal_g", "normal accel (g)", "{:.3f}"),
    Column("dtheta_dq", "dtheta/dQ (rad)"), Column("note", "note"),
]


def _rows(solutions):
    rows = []
    for s in solutions:
        row = s.summary()
        row["note"] = "" if s.feasible else s.reason
        rows.append(row)
    return rows


SINK_COLUMN = Column("sink_ft", "sink (ft)")


def family_text(family: Family, max_sink_ft: float = 0.0) -> str:
    """The family's table; with a sink allowed (``max_sink_ft``, ft) a line saying so and each path's sink."""
    solutions = family.solutions
    first = solutions[0].case
    sink = [SINK_COLUMN] if max_sink_ft > 0 else []
    criterion = ([f"criterion: sink at most {max_sink_ft:g} ft below the highest point (and the surface "
                  f"{EXIT_HEIGHT_FT:g} ft below the exit not reached)"] if max_sink_ft > 0 else [])
    if family.vary in ("elevator", "q-exit"):  # a stick-fixed family: its setting and exit rate in the table
        head = (f"{first.aircraft.name}: stick fixed, {family.vary} varied; T/W {num(first.tw)}, "
                f"ramp {num(first.ramp_rad / DEG)} deg")
        columns = [Column("elevator_deg", "elevator (deg)", "{:g}"), Column("q_exit_deg_s", "q exit (deg/s)", "{:g}"),
                   *FAMILY_COLUMNS[2:-1], *sink, FAMILY_COLUMNS[-1]]
        return "\n".join([head, _condition_line(solutions[0]), *criterion, "",
                          format_table(_rows(solutions), columns)])
    fixed = (f"ramp {num(first.ramp_rad / DEG)} deg" if family.vary == "tw" else f"T/W {num(first.tw)}")
    law = first.law.describe(first.ramp_rad if family.vary == "tw" else None)
    head = f"{first.aircraft.name}: {law}; {fixed}"
    columns = [*FAMILY_COLUMNS[:-1], *sink, FAMILY_COLUMNS[-1]]
    return "\n".join([head, _condition_line(solutions[0]), *criterion, "", format_table(_rows(solutions), columns)])


HEADLINE_COLUMNS = [
    Column("aircraft", "aircraft"), Column("tw", "T/W", "{:.2f}"), Column("law", "law"),
    Column("q_launch", "Q launch", "{:.4f}"), Column("v_launch_kt_q", "TAS launch (kt)", "{:.2f}"),
    Column("q_trim", "Q trim", "{:.4f}"), Column("v_trim_kt", "TAS trim (kt)", "{:.2f}"),
    Column("alpha_launch_deg", "alpha launch (deg)", "{:.3f}"),
    Column("distance_to_trim_ft", "to trim (ft)", "{:,.1f}"), Column("time_to_trim_s", "to trim (s)", "{:.2f}"),
    Column("note", "note"),
]


def headline_text(solutions) -> str:
    ramp = solutions[0].case.ramp_rad / DEG
    return "\n".join([
        f"Launch and trim speeds at nominal T/W, {ramp:g} deg ramp, sea level ISA, the report's weights",
        "(constant-psi: pitch attitude = ramp angle; optimum-alpha: alpha_max = alpha_trim = 15 deg)",
        "",
        format_table(_rows(solutions), HEADLINE_COLUMNS),
    ])


def wrap(text: str, width: int) -> str:
    """Each line of ``text`` wrapped at ``width`` characters (figure titles)."""
    import textwrap
    return "\n".join(textwrap.fill(line, width) for line in text.split("\n"))


def simulate_title(result) -> str:
    fo = result.flyout
    return (f"{fo.aircraft.name}: {fo.law.describe(fo.ramp_rad)}, {fo.controller.name} controller; "
            f"T/W {float(result.runs.tw[0]):g}, ramp {fo.ramp_rad / DEG:g} deg, "
            f"exit {float(fps_to_kt(result.runs.v_exit_fps[0])):.2f} kt true airspeed")


def simulate_summary(result) -> dict:
    fo, runs = result.flyout, result.runs
    return {
        "aircraft": fo.aircraft.name, "law": fo.law.name, "controller": fo.controller.name,
        "integrator": result.method, "dt_s": result.dt_s, "tw": float(runs.tw[0]),
        "ramp_deg": deg_out(fo.ramp_rad),
        "v_exit_kt": round(float(fps_to_kt(runs.v_exit_fps[0])), 9), "weight_lb": float(runs.weight_lb[0]),
        "density_slug_ft3": float(runs.rho[0]), "max_sink_ft": fo.max_sink_ft,
        "exit_height_ft": fo.exit_height_ft, "stall_alpha_deg": deg_out(fo.aircraft.alpha_stall_rad),
        "t_max_s": fo.t_max_s, **result.metrics.summary(0),
    }


def sink_text(sink_ft: float) -> str:
    """A height loss for a table: 0 only when nothing was lost, never 0.00 beside a sink."""
    if sink_ft == 0:
        return "0"
    return f"{sink_ft:.2f}" if sink_ft >= 0.01 else f"{sink_ft:.2g}"


def small_angle_text(deg: float) -> str:
    """An angle in deg to 3 decimals, or to 2 significant figures when that would show a sign beside zeros."""
    if deg == 0:
        return "0"
    return f"{deg:+.3f}" if abs(deg) >= 0.0005 else f"{deg:+.2g}"


def verdict_text(s: dict) -> str:
    """Which criterion decided the outcome, in words, with its numbers."""
    o, sink = s["outcome"], s["sink_ft"]
    theta = f"theta never below 0 (min {small_angle_text(s['min_theta_deg'])} deg)"
    if s["min_theta_deg"] < 0:
        theta = f"theta went below 0 (min {small_angle_text(s['min_theta_deg'])} deg)"
    allowed = ("no height loss is allowed" if s["max_sink_ft"] == 0
               else f"the allowance is {s['max_sink_ft']:g} ft")
    lost = f"it lost {sink_text(sink)} ft below its highest point ({allowed})"
    if o == "flyaway":
        return (f"flyaway: past the trim speed at {s['t_trim_s']:.2f} s and climbing out, complete at "
                f"{s['t_end_s']:.2f} s; {theta}" + (f"; {lost}" if sink > 0 else ""))
    if o == "sink":
        drop = s["drop_below_exit_ft"]
        low = (f"its lowest point is {sink_text(drop)} ft below the ramp exit, {s['exit_height_ft'] - drop:.1f} ft "
               "above the surface" if drop > 0 else "it never came below the ramp exit")
        return f"sink: {theta} and {lost}; {low}"
    if o == "impact":
        return (f"impact: came down to the surface {s['exit_height_ft']:g} ft below the ramp exit at "
                f"{s['t_end_s']:.2f} s; {theta}")
    if o == "stall":
        return (f"stall: alpha reached {s['max_alpha_deg']:.2f} deg, above the stall limit "
                f"{s['stall_alpha_deg']:g} deg, at {s['t_end_s']:.2f} s")
    if o == "timeout":
        return f"timeout: not complete by the end of time, {s['t_max_s']:g} s; {theta}"
    return f"diverged: the state stopped being finite at {s['t_end_s']:.2f} s"


SIM_COLUMNS = [
    Column("outcome", "outcome"), Column("min_theta_deg", "min theta (deg)", "{:.3f}"),
    Column("sink_text", "sink (ft)"), Column("max_alpha_deg", "max alpha (deg)"),
    Column("max_nz_g", "max load factor (g)", "{:.3f}"), Column("t_trim_s", "to trim (s)", "{:.2f}"),
    Column("x_trim_ft", "to trim (ft)"), Column("saturation_s", "effector saturated (s)", "{:.2f}"),
]


def simulate_text(result, summary: dict) -> str:
    row = {**summary, "sink_text": sink_text(summary["sink_ft"])}
    return "\n".join([simulate_title(result), "", format_table([row], SIM_COLUMNS), "", verdict_text(summary)])


def law_options_text(options: dict) -> str:
    """A law's options as ``Law.option_values`` gives them, in words with the vocabulary's units: "alpha_max 15
    deg, alpha_trim 15 deg" (the key's unit suffix read as its unit)."""
    parts = []
    for key, value in options.items():
        if value is None:
            continue
        unit = TERMS[key].unit if key in TERMS else ""
        name = key.removesuffix("_" + unit.replace("/", "_")) if unit else key
        parts.append(f"{name} {value:g} {unit}".rstrip() if isinstance(value, float | int) else f"{name} {value}")
    return ", ".join(parts)


def launch_speed_text(summary: dict, law_options: dict | None = None) -> str:
    """The launch speed in one line, the law's options (``Law.option_values``) beside its name, and the
    faster-exit check below."""
    sink = "theta never below 0" if summary["max_sink_ft"] == 0 else f"sink <= {summary['max_sink_ft']:g} ft"
    options = law_options_text(law_options or {})
    law = f"{summary['law']} ({options})" if options else summary["law"]
    summary = {**summary, "law": law}
    if summary["method"] == "q":
        head = (f"{summary['aircraft']} {summary['law']}, T/W {summary['tw']:g}, ramp {summary['ramp_deg']:g} deg: "
                f"launch speed {summary['v_launch_kt_q']:.2f} kt (Q {summary['q_launch']:.4f}) for {sink}, "
                f"trim {summary['v_trim_kt']:.2f} kt (Q {summary['q_trim']:.4f}) [Q domain, exact]")
    else:
        head = (f"{summary['aircraft']} {summary['law']}, {summary['controller']} controller, T/W {summary['tw']:g}, "
                f"ramp {summary['ramp_deg']:g} deg: launch speed {summary['v_launch_kt_sim']:.2f} kt "
                f"(Q {summary['q_launch']:.4f}) for {sink} [time domain, {summary['flyouts']} fly-outs]")
        if summary.get("reason"):  # found at the search's lowest speed: slower exits were not flown
            head += (f"\n{summary['v_launch_kt_sim']:.2f} kt is the lowest exit speed the search flies, and it passes: "
                     "slower exits were not flown")
    return head + "\n" + faster_exits_text(summary["faster_exits"])


def faster_exits_text(fe: dict) -> str:
    """The faster-exit check in words (``sim.FasterExits.summary``)."""
    flown = (f"{fe['checked']} faster exits from {fe['v_exit_kt_low']:.2f} to {fe['v_exit_kt_high']:.2f} kt "
             f"({fe['controller']} controller)")
    if fe["all_fly_away"]:
        return f"faster exits: all {flown} pass too"
    how = ", ".join(f"{name} {n}" for name, n in fe["failing_outcomes"].items())
    above = ("the fastest flown fails too, so no speed checked is shown safe" if fe["v_fail_kt_high"] >=
             fe["v_exit_kt_high"] else f"every exit flown above {fe['v_fail_kt_high']:.2f} kt passes")
    return (f"WARNING: faster exits fail: {fe['failing']} of {flown} do not pass ({how}), between "
            f"{fe['v_fail_kt_low']:.2f} and {fe['v_fail_kt_high']:.2f} kt; {above}. This law does not pass from "
            "every exit above its launch speed: an exit is safe only above the fastest failing one")


def _fmt(x, spec):
    return "-" if x is None else spec.format(x)


def montecarlo_text(s: dict) -> str:
    margin = ("" if s.get("margin_kt") is None
              else f" ({s['margin_kt']:+.2f} kt on the Q-domain {s['v_launch_kt_q']:.2f} kt)")
    e = s["errors_1sigma"]
    sink = "theta below 0" if s["max_sink_ft"] == 0 else f"sink above {s['max_sink_ft']:g} ft"
    lines = [
        f"{s['aircraft']}: {s['law']}, {s['controller']} controller; T/W {s['tw']:g}, ramp {s['ramp_deg']:g} deg, "
        f"nominal exit {s['v_exit_kt_nominal']:.2f} kt{margin}",
        f"errors (1 sigma): thrust {100 * e['thrust_error']:g} %, weight {100 * e['weight_error']:g} %, "
        f"exit speed {e['speed_error_kt']:g} kt, temperature {e['temp_error_c']:g} C; a run fails on {sink}, "
        "impact, stall, or not completing",
        "",
        f"runs {s['runs']:,}  failures {s['failures']:,}  p_fail {s['p_fail']:.4g}  "
        f"95 % interval [{s['ci_low']:.4g}, {s['ci_high']:.4g}] ({s['ci_method']})",
        "outcomes: " + ", ".join(f"{k} {v:,}" for k, v in s["outcomes"].items() if v),
        f"{s['elapsed_s']:.2f} s, {s['runs_per_s']:,.0f} runs/s, seed {s['seed']}",
        "",
    ]
    # a row a metric: its words and unit, its values as a column of that metric shows them (its own decimals)
    cols = [Column("metric", "metric")] + [Column(f"p{p}", f"p{p}") for p in (1, 5, 50, 95, 99)]
    rows = [{"metric": header(m), **{k: Column(m, "").cell({m: x}) for k, x in v.items()}}
            for m, v in s["percentiles"].items()]
    lines.append(format_table(rows, cols))
    if s["sensitivity"]:
        lines += ["", "what drives the failures (errors in units of their sigma):",
                  format_table([{**row, "error": header(row["error"])} for row in s["sensitivity"]], [
                      Column("error", "error"), Column("sigma", "1 sigma", "{:g}"),
                      Column("corr_with_failure", "corr. with failure", "{:+.3f}"),
                      Column("mean_z_of_failures", "mean of failures (sigma)", "{:+.2f}"),
                      Column("p_fail_lowest_tenth", "p_fail, lowest 10 %", "{:.4f}"),
                      Column("p_fail_highest_tenth", "p_fail, highest 10 %", "{:.4f}"),
                      Column("share", "share", "{:.0%}")])]
    if s.get("out"):
        lines += ["", f"every run written to {s['out']}"]
    return "\n".join(lines)


def margin_text(s: dict) -> str:
    return "\n".join([
        f"{s['aircraft']}: {s['law']}, {s['controller']} controller; T/W {s['tw']:g}; Q-domain launch speed "
        f"{s['v_launch_kt_q']:.2f} kt",
        f"margin for p_fail <= {s['p_fail_target']:g} at 95 % confidence: {s['margin_kt']:.2f} kt "
        f"(exit at {s['v_exit_kt']:.2f} kt)",
        f"there: p_fail {s['p_fail_at_margin']:.4g}, interval [{s['ci_low']:.4g}, {s['ci_high']:.4g}] "
        f"({s['ci_method']}, {s['runs']:,} runs, seed {s['seed']})",
        f"at zero margin p_fail is {s['p_fail_at_zero_margin']:.4g}; critical margin median "
        f"{_fmt(s['critical_margin_percentiles_kt']['p50'], '{:.2f}')} kt, 99th percentile "
        f"{_fmt(s['critical_margin_percentiles_kt']['p99'], '{:.2f}')} kt; {s['elapsed_s']:.1f} s",
        *([] if s.get("faster_exits") is None else
          ["the nominal run at its own launch speed: " + faster_exits_text(s["faster_exits"])]),
    ])


def report_text(result) -> str:
    failed = [r["check"] for r in result.rows if r["result"] == "FAIL"]
    lines = [f"report: {result.html_path} ({result.headline}; tables as CSV beside it)"]
    lines += [f"  FAIL: {name}" for name in failed]
    return "\n".join(lines)


def crosscheck_text(r) -> str:
    """The JSBSim cross-check for a person: launch speeds three ways, and the same fly-out compared."""
    name = r.get("aircraft", "F-16")  # the stock f16's name already says so
    law = r["law"]
    if r.get("q_exit_deg_s") is not None:  # a law that sets the effector: its setting and exit state
        held = (f"elevator {r['elevator_deg']:g} deg" if r.get("elevator_deg") is not None
                else f"schedule {r.get('elevator_schedule')}")
        law += (f" ({held}, alpha_exit {r['alpha_exit_deg']:g} deg, q_exit {r['q_exit_deg_s']:g} deg/s; the effector "
                "set by the JSBSim model itself, no controller)")
    head = (f"{name}: {law}, T/W {r['tw']:g}, ramp {r['ramp_deg']:g} deg; JSBSim step "
            f"{r['jsbsim_dt_s']:.5g} s; speeds are true airspeeds")
    speed = "{:.2f}"  # one format for every launch speed; their differences are shown relative, below
    rows = [{"what": "launch speed, Q domain", "value": speed.format(r["v_launch_kt_q"]), "unit": "kt"},
            {"what": "launch speed, time domain (sim)", "value": speed.format(r["v_launch_kt_sim"]), "unit": "kt"},
            {"what": "launch speed, JSBSim", "value": speed.format(r["v_launch_kt_jsbsim"]), "unit": "kt"},
            {"what": "JSBSim / sim - 1", "value": f"{r['v_launch_kt_jsbsim'] / r['v_launch_kt_sim'] - 1:+.2e}",
             "unit": "-"},
            {"what": "JSBSim / Q domain - 1", "value": f"{r['v_launch_kt_jsbsim'] / r['v_launch_kt_q'] - 1:+.2e}",
             "unit": "-"},
            {"what": "same fly-out: max |theta difference|", "value": f"{r['max_dtheta_deg']:.2e}", "unit": "deg"},
            {"what": "same fly-out: max |airspeed difference|", "value": f"{r['max_dv_kt']:.2e}", "unit": "kt"},
            {"what": "same fly-out: max |height difference|", "value": f"{r['max_dh_ft']:.2e}", "unit": "ft"}]
    if "v_launch_kt_q_clean" in r:  # the stock f16: its gap below is measured from the elevator-0 polar's
        rows[0]["what"] = "launch speed, Q domain (trimmed polar)"
        rows.insert(0, {"what": "launch speed, Q domain (elevator-0 polar)",
                        "value": speed.format(r["v_launch_kt_q_clean"]), "unit": "kt"})
    if "max_dalpha_deg" in r:
        rows.append({"what": "same fly-out: max |alpha difference|", "value": f"{r['max_dalpha_deg']:.2e}",
                     "unit": "deg"})
    table = format_table(rows, [Column("what", "quantity"), Column("value", "value"), Column("unit", "unit")])
    lines = [head, "", table]
    if r.get("dt_study"):
        half = r["dt_study"][-1]
        lines += ["", f"at half the JSBSim step ({half['dt_s']:.5g} s): launch speed "
                      f"{half['v_launch_kt_jsbsim']:.2f} kt (JSBSim / sim - 1 = "
                      f"{half['launch_rel_diff_vs_sim']:+.2e}), "
                      f"max |theta difference| {half['max_dtheta_deg']:.2e} deg"]
    if r.get("gap"):
        g = r["gap"]
        parts = [("trim elevator", "trim_elevator_kt"), ("JSBSim integration and world", "jsbsim_integration_kt"),
                 ("pitch dynamics (trim drift with dynamic pressure)", "pitch_dynamics_kt"),
                 ("thrust change with speed", "thrust_change_with_speed_kt"),
                 ("flap switching, on the launch speed", "flap_switching_on_launch_speed_kt")]
        rows = [{"what": what, "kt": g[key]} for what, key in parts if key in g]
        rows.append({"what": "total: JSBSim stock f16 - Q domain (elevator-0 polar)", "kt": g.get("total_kt")})
        lines += ["", "the gap between the stock f16 and the Q domain, by source:",
                  format_table(rows, [Column("what", "source"), Column("kt", "gap component (kt)", "{:+.2f}")])]
    return "\n".join(lines)


ROLLUP_COLUMNS = [
    Column("deck_run_ft", "deck run (ft)", "{:,.1f}"), Column("v_exit_kt", "TAS exit (kt)", "{:.2f}"),
    Column("theta_exit_deg", "theta exit (deg)", "{:.3f}"), Column("alpha_exit_deg", "alpha exit (deg)", "{:.3f}"),
    Column("q_exit_deg_s", "q exit (deg/s)", "{:+.3f}"), Column("h_exit_ft", "CG height (ft)"),
    Column("t_ground_s", "ground run (s)", "{:.2f}"),
]
GEAR_COLUMNS = [
    Column("unit", "unit"), Column("static_lb", "static (lb)", "{:,.0f}"), Column("peak_lb", "peak (lb)", "{:,.0f}"),
    Column("ratio", "peak / static", "{:.3f}"), Column("ramp_ft", "at ramp station (ft)", "{:.1f}"),
    Column("t_s", "at time (s)"), Column("stroke_ft", "max stroke (ft)", "{:.3f}"),
    Column("bottomed", "oleo bottomed"),
]


def rollup_text(s: dict) -> str:
    """Inputs, exit state, gear loads and the fly-out's outcome of one rollup (``RollupResult.summary``)."""
    radius = f", radius {s['radius_ft']:g} ft" if s.get("radius_ft") else ""
    title = (f"{s['aircraft']}: T/W {s['tw']:g}, {s['weight_lb']:,.0f} lb; ramp {s['ramp_profile']} "
             f"{s['ramp_deg']:.4g} deg{radius} ({s['ramp_length_ft']:.1f} ft long, {s['ramp_height_ft']:.2f} ft "
             f"high); effector held at {s['elevator_deg']:g} deg on the ground; then {s['law']}, "
             f"{s['controller']} controller")
    lines = [title]
    if "deck_run_min_ft" in s:
        lines.append(f"shortest deck run that flies out: {s['deck_run_min_ft']:,.2f} ft "
                     f"[{s['bracket_ft'][0]:,.2f}, {s['bracket_ft'][1]:,.2f}] ({s['rollups']} rollups)")
    lines += ["", format_table([s], ROLLUP_COLUMNS), ""]
    rows = [{"unit": u, "static_lb": s[f"static_{u}_load_lb"], "peak_lb": s[f"peak_{u}_load_lb"],
             "ratio": s[f"peak_load_ratio_{u}"], "ramp_ft": s[f"peak_{u}_ramp_ft"], "t_s": s[f"peak_{u}_t_s"],
             "stroke_ft": s[f"max_{u}_stroke_ft"], "bottomed": "yes" if s[f"{u}_bottomed"] else "no"}
            for u in ("nose", "main")]
    lines += [format_table(rows, GEAR_COLUMNS), ""]
    if s["ground_end"] not in ("exit", "lifted"):
        lines.append(f"{s['outcome']}: the ground run ended before the ramp's edge ({s['ground_end']})")
    else:
        fly = {k[len("flyout_"):]: v for k, v in s.items() if k.startswith("flyout_")}
        fly.update({"outcome": s["outcome"], "max_sink_ft": s["max_sink_ft"], "t_max_s": s["t_max_s"],
                    "exit_height_ft": s["deck_height_ft"] + s["h_exit_ft"], "stall_alpha_deg": s["stall_alpha_deg"]})
        lines.append("fly-out: " + verdict_text(fly))
    return "\n".join(lines)
