"""The ``skijump`` command: parse, call one function, print.

Angles are degrees on the command line and in every file written; the code inside uses radians.
Exit status: 0 done, 2 bad input (paths included), 3 an infeasible case, 1 an internal failure,
130 interrupted (SIGINT), 143 terminated (SIGTERM); a closed pipe (``| head``) ends quietly.
Every output path is checked before anything is computed, and a command's outputs are written together
at the end, or not at all.
"""

import argparse
import decimal
import json
import math
import os
import re
import signal
import sys
from dataclasses import replace
from pathlib import Path

from aircraft import (
    DEG,
    Atmosphere,
    InfeasibleError,
    InputError,
    OutputSet,
    RuntimeFailure,
    SkijumpError,
    load_aircraft,
    make_propulsion,
)
from aircraft import defaults as D
from aircraft.propulsion import THRUST_MODELS
from montecarlo import ErrorModel, margin_study, nominal_study, run_study
from montecarlo.execute import check_workers
from qdomain import LAWS, QCase, headline_cases, make_law, solve, solve_batch, solve_family
from qdomain.family import VARIES
from sim import (
    CONTROLLERS,
    ENGINES,
    METHODS,
    Flyout,
    HeldEffector,
    Ideal,
    Runs,
    faster_exits,
    fly,
    launch_speed,
    pitch_engine,
)

from . import __version__, output

EXIT_OK, EXIT_FAILURE, EXIT_USAGE, EXIT_INFEASIBLE = 0, 1, 2, 3
EXIT_INTERRUPTED, EXIT_TERMINATED, EXIT_BROKEN_PIPE = 130, 143, 141  # 128 + SIGINT, SIGTERM, SIGPIPE
DEFAULT_CONTROLLER = "default"
"""The controller of every command that flies, unless --controller says otherwise."""

FLAGS = {
    "law": "--law", "psi_deg": "--psi", "alpha_max_deg": "--alpha-max", "alpha_trim_deg": "--alpha-trim",
    "psi_rad": "--psi", "alpha_max_rad": "--alpha-max", "alpha_trim_rad": "--alpha-trim", "tw": "--tw",
    "ramp_rad": "--ramp", "weight_lb": "--weight-lb", "altitude_ft": "--altitude-ft",
    "temp_offset_c": "--temp-offset-c", "t_max_s": "--t-max", "dt_s": "--dt", "max_sink_ft": "--max-sink-ft",
    "exit_height_ft": "--exit-height-ft", "alpha_exit_rad": "--alpha-exit", "q_exit_rad_s": "--q-exit",
    "runs": "--runs", "seed": "--seed", "workers": "--workers", "scheduler": "--scheduler", "out": "--out",
    "csv": "--csv", "plot": "--plot", "chunk_runs": "--chunk-runs", "p_fail": "--p-fail", "v_exit_kt": "--v-exit-kt",
    "margin_kt": "--margin-kt", "thrust_sigma": "--thrust-error-sigma", "weight_sigma": "--weight-error-sigma",
    "speed_sigma_kt": "--speed-error-sigma-kt", "temp_sigma_c": "--temp-offset-sigma-c", "stock": "--stock",
    "vary": "--vary", "values": "--values", "intervals": "--nodes",
    "elevator_deg": "--elevator-deg", "delta_rad": "--elevator-deg", "elevator_schedule": "--elevator-schedule",
    "alpha_exit_deg": "--alpha-exit", "q_exit_deg_s": "--q-exit", "aircraft": "--aircraft",
    "ramp_profile": "--ramp-profile", "cache_dir": "--cache-dir",
}
"""Library parameter -> command-line flag: an input error names `parameter`; the command line shows its flag."""


def flag_message(message: str) -> str:
    """A library message with each `parameter` replaced by its flag (or shown bare when it has none)."""
    return re.sub(r"`([A-Za-z_][A-Za-z0-9_]*)`", lambda m: FLAGS.get(m.group(1), m.group(1)), message)


class _UsageError(Exception):
    """argparse refused the command line; main reports it like any other bad input."""


_NUMBER = r"(\d+\.?\d*(e[-+]?\d+)?|\.\d+(e[-+]?\d+)?|inf|infinity|nan)"
NEGATIVE_NUMBER = re.compile(rf"^-{_NUMBER}(:[-+]?{_NUMBER}){{0,2}}$", re.IGNORECASE)
"""What argparse takes as a value, not a flag, after an option: every negative number float() reads (-1e-3, -inf,
-nan; argparse's own pattern has only -1 and -1.5, so ``--ramp -inf`` was "expected one argument"), and a range
START:STOP[:STEP] that starts with one (``--values -20:-4:4``)."""


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump) in the project's form, ``skijump: error: ...`` (main adds the
    prefix, and the JSON error object under --json), naming the command's own help."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER  # argparse reads it to tell a value from a flag

    def error(self, message):
        message = re.sub(r"^argument (\S+?)(/\S+)?: ", r"\1: ", message)  # "--tw: ...", as the project's own
        raise _UsageError(f"{message} (see {self.prog} --help)")


def _fail(message: str, code: int, as_json: bool):
    if as_json:
        print(json.dumps({"error": message}))
    print(message if message.startswith("skijump") else f"skijump: error: {message}", file=sys.stderr)
    raise SystemExit(code)


def _values(text_list):
    """Numbers, or ranges START:STOP:STEP (inclusive of STOP); at most FAMILY_MAX in all, counted before any
    list is made."""
    out = []
    for text in text_list:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise InputError(f"--values: range '{text}' must be START:STOP:STEP")
            start, stop, step = (_number(p, "--values") for p in parts)
            if step <= 0 or stop < start:
                raise InputError(f"--values: range '{text}' needs STEP > 0 and STOP >= START")
            steps = (stop - start) / step  # a tiny STEP makes 1e+298 of them, or more than a float holds
            count = math.floor(steps + 1e-9) + 1 if steps < 1e15 else None  # counted exactly where it can be
            if count is None or len(out) + count > D.FAMILY_MAX:
                many = (f"{count:,}" if count is not None else f"about {steps:.3g}" if math.isfinite(steps)
                        else "more than 1e+308")
                raise InputError(f"--values: '{text}' makes {many} members: at most {D.FAMILY_MAX:,} in a family; "
                                 "take a larger STEP")
            out += [round(start + i * step, 12) for i in range(count)]
        else:
            out.append(_number(text, "--values"))
    if len(out) > D.FAMILY_MAX:
        raise InputError(f"--values: {len(out):,} members: at most {D.FAMILY_MAX:,} in a family")
    return out


def _number(text, option):
    try:
        value = float(text)
    except ValueError:
        raise InputError(f"{option}: '{text}' is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{option}: '{text}' is not a finite number")
    return value + 0.0  # -0 is 0


def finite(text: str) -> float:
    """argparse type: a finite number (nan and inf are refused here, before any range check)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"'{text}' is not a finite number")
    return value + 0.0  # -0 is 0: no signed zero in what is printed or echoed


WHOLE_DIGITS_MAX = 30
"""The most digits a whole number written in exponent form may have (1e30): far above every bound of the
command line (--seed's is 2**63 - 1, 19 digits), small enough that 1e999999 is not written out in full."""


def whole(text: str) -> int:
    """argparse type: a whole number, written as one (1000) or in exponent form (1e3, 2.5e6); 1.5 is not one."""
    try:
        return int(text)
    except ValueError:
        pass
    try:  # exactly, in decimal: 1e9 is 1000000000, 9.223372036854775807e18 is not rounded by a float
        value = decimal.Decimal(text.strip())
    except decimal.InvalidOperation:
        value = None
    if value is None or not value.is_finite() or value != value.to_integral_value():
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None
    if value.adjusted() >= WHOLE_DIGITS_MAX:
        raise argparse.ArgumentTypeError(f"'{text}' is not allowed: it has more than {WHOLE_DIGITS_MAX} digits")
    return int(value)


def path(text: str) -> Path:
    """argparse type: a path, not empty (whether it can be written is checked before the work)."""
    if not text.strip():
        raise argparse.ArgumentTypeError("'' is not a path")
    return Path(text)


def png_path(text: str) -> Path:
    """argparse type: a path for a figure, which is written as PNG: its name must end in .png."""
    out = path(text)
    if out.suffix.lower() != ".png":
        raise argparse.ArgumentTypeError(f"'{text}': figures are written as PNG, so the name must end in .png")
    return out


def _add_condition(p):
    p.add_argument("--weight-lb", type=finite, help="aircraft weight, lb (default: the aircraft file's)")
    p.add_argument("--altitude-ft", type=finite, default=0.0, help="pressure altitude, ft (default 0)")
    p.add_argument("--temp-offset-c", type=finite, default=0.0, help="ISA temperature offset, deg C (default 0)")


def _add_law(p, required=True, exit_flags=True, default_law=None):
    p.add_argument("--law", choices=list(LAWS), required=required,
                   help="the law after the ramp: constant-psi (pitch attitude held), optimum-alpha (the alpha of "
                        "greatest climb-angle rate, up to alpha-max), stick-fixed (the effector held at "
                        "--elevator-deg, the pitch equation flown) or scheduled (the effector scheduled in Q)"
                        + (f" (default {default_law})" if default_law else ""))
    _add_effector_law(p, exit_flags)
    p.add_argument("--psi", type=finite, metavar="DEG",
                   help="constant-psi: pitch attitude, deg (default: the ramp angle)")
    p.add_argument("--alpha-max", type=finite, metavar="DEG",
                   help=f"optimum-alpha: alpha limit, deg (default {D.ALPHA_MAX_DEG:g})")
    p.add_argument("--alpha-trim", type=finite, metavar="DEG",
                   help="optimum-alpha: trim alpha, deg (default: alpha-max)")


def _add_effector_law(p, exit_flags):
    """The options of the laws that set the effector (stick-fixed, scheduled: qdomain.effector)."""
    p.add_argument("--elevator-deg", metavar="DEG|best",
                   help="stick-fixed: the effector setting held from the ramp exit, deg (+ trailing edge down), or "
                        "'best' (the setting with the lowest launch speed, searched over the travel); rollup: the "
                        f"setting held during the ground run (default {D.ELEVATOR_HELD_DEG:g})")
    p.add_argument("--elevator-schedule", type=path, metavar="CSV",
                   help="scheduled: the effector against Q, a CSV file q,delta_deg (q increasing)")
    if exit_flags:  # the commands that fly have these as time-domain options (_add_flight)
        p.add_argument("--alpha-exit", type=finite, default=None, metavar="DEG",
                       help="stick-fixed, scheduled: alpha at the ramp exit, deg (default 0)")
        p.add_argument("--q-exit", type=finite, default=None, metavar="DEG/S",
                       help="stick-fixed, scheduled: pitch rate at the ramp exit, deg/s (default 0)")


def _elevator(text):
    """--elevator-deg: None, 'best' or a finite number."""
    if text is None or text == "best":
        return text
    return _number(text, "--elevator-deg")


def _law(args, best_case=None):
    """The law of the command line. ``--elevator-deg best``: ``best_case(law)`` gives the case to search."""
    options = dict(psi_deg=args.psi, alpha_max_deg=args.alpha_max, alpha_trim_deg=args.alpha_trim)
    elevator = _elevator(getattr(args, "elevator_deg", None))
    options["elevator_deg"] = 0.0 if elevator == "best" else elevator
    options["elevator_schedule"] = getattr(args, "elevator_schedule", None)
    if LAWS[args.law].pitch_dynamics or not getattr(args, "exit_in_flight", False):
        options["alpha_exit_deg"] = getattr(args, "alpha_exit", None)
        options["q_exit_deg_s"] = getattr(args, "q_exit", None)
    law = make_law(args.law, **options)
    if elevator != "best":
        return law
    if best_case is None:
        raise InputError("--elevator-deg best is searched for one case (qsolve, simulate, launch-speed): give a "
                         "number here")
    from qdomain.best import best_stick_fixed
    best = best_stick_fixed(best_case(law), engine=_q_engine(args))
    if not math.isfinite(best.delta_rad):
        raise InfeasibleError(f"--elevator-deg best: no setting in the travel flies: {best.solution.reason}")
    args.best_elevator = best
    return law.with_delta(best.delta_rad)


def _q_engine(args):
    """The engine of the launch search of a Q-domain solution of stick-fixed or scheduled
    (``sim.engine.pitch_engine``): the command's --engine, or the default."""
    return pitch_engine(getattr(args, "engine", None) or D.ENGINE)


def _best_summary(args) -> dict:
    best = getattr(args, "best_elevator", None)
    return {} if best is None else best.summary()


def _case(args, tw=None, ramp_deg=None) -> QCase:
    aircraft = load_aircraft(args.aircraft)
    atmosphere = Atmosphere(args.altitude_ft, args.temp_offset_c)
    tw = aircraft.nominal_tw if tw is None else tw

    def case(law):
        return QCase(aircraft, tw, ramp_deg * DEG, law, atmosphere, args.weight_lb)

    return case(_law(args, case))


def _csv(frame, target) -> None:
    output.write_frame_csv(frame, target.tmp)


def _reserve(args, outputs: OutputSet, *names) -> list:
    """The command's output files ``names`` (argparse destinations) reserved in ``outputs`` (None for one not
    asked for), once its input files are named there, so that no output replaces one: the aircraft file and
    the tables it names, the elevator schedule, a ramp profile table."""
    if getattr(args, "aircraft", None) is not None:
        aircraft = load_aircraft(args.aircraft)
        outputs.read(aircraft.path, "aircraft")
        for field, table in aircraft.data_files.items():
            outputs.read(table, "aircraft", f"the table {field} of the aircraft file given to `aircraft`")
    if getattr(args, "elevator_schedule", None) is not None:
        outputs.read(args.elevator_schedule, "elevator_schedule")
    if getattr(args, "ramp_profile", "arc") != "arc":
        outputs.read(args.ramp_profile, "ramp_profile")
    return [outputs.reserve(getattr(args, name), name) if getattr(args, name) else None for name in names]


INPUT_KEYS = {"ramp": "ramp_deg", "psi": "psi_deg", "alpha_max": "alpha_max_deg", "alpha_trim": "alpha_trim_deg",
              "alpha_exit": "alpha_exit_deg", "q_exit": "q_exit_deg_s", "t_max": "t_max_s", "dt": "dt_s",
              "p_fail": "p_fail_target"}
"""argparse destination -> the vocabulary's name (aircraft.vocabulary), where the two differ."""
NOT_INPUTS = {"func", "command", "reference", "json", "quiet", "exit_in_flight", "best_elevator"}
"""What the namespace holds that is not an input (the command's plumbing, results kept on it)."""


def _aircraft_defaults(args) -> dict:
    """What an unset option stands for, in the vocabulary's names: the aircraft's weight and nominal T/W (where
    T/W is not the varied quantity), and the law's own settings at the ramp angle (psi = the ramp for constant
    psi, the aircraft's alpha_max for optimum alpha; ``Law.summary``)."""
    name = getattr(args, "aircraft", None)
    if name is None:
        return {}
    try:
        aircraft = load_aircraft(name)
    except SkijumpError:  # the command has failed on its input already
        return {}
    out = {"weight_lb": aircraft.weight_lb}
    vary = getattr(args, "vary", None)
    if vary != "tw":
        out["tw"] = aircraft.nominal_tw
    ramp = getattr(args, "ramp", None)
    if ramp is None and vary not in (None, "ramp"):  # a family over another quantity, at the default ramp
        ramp = out["ramp_deg"] = D.RAMP_DEG
    if getattr(args, "workers", None) is None and "workers" in vars(args) and getattr(args, "scheduler", None) is None:
        out["workers"] = check_workers(None)
    try:
        if getattr(args, "law", None) is not None and ramp is not None and _elevator(
                getattr(args, "elevator_deg", None)) != "best":
            out.update(_law(args).bind(aircraft).option_values(ramp * DEG))
    except SkijumpError:  # the law is refused (the command says so) or searched ("best")
        pass
    return out


def _inputs(args) -> dict:
    """The command's inputs for its JSON: every option with its default filled in, in the vocabulary's names
    (None only where an option does not apply: a law's setting under another law, an output not asked for)."""
    out, defaults = {}, _aircraft_defaults(args)
    for name, value in vars(args).items():
        if name in NOT_INPUTS:
            continue
        if value is None and name in TIME_DOMAIN:
            value = TIME_DOMAIN[name] if name != "controller" else DEFAULT_CONTROLLER
        key = INPUT_KEYS.get(name, name)
        if value is None:
            value = defaults.get(key)
        out[key] = str(value) if isinstance(value, Path) else value
    if isinstance(out.get("values"), list):  # a family's members as numbers, ranges expanded
        try:
            out["values"] = _values(out["values"])
        except SkijumpError:
            pass
    return dict(sorted(out.items()))


def _print_json(args, result) -> None:
    """One JSON object: the result's keys and ``inputs`` (a list result goes under ``rows``)."""
    body = {"rows": result} if isinstance(result, list) else dict(result)
    print(json.dumps(output.jsonable({**body, "inputs": _inputs(args)}), indent=2))


def cmd_qsolve(args, outputs: OutputSet):
    [csv] = _reserve(args, outputs, "csv")
    case = _case(args, args.tw, args.ramp)
    sol = solve(case, max_sink_ft=args.max_sink_ft, engine=_q_engine(args))
    if not sol.feasible:
        raise InfeasibleError(_q_no_launch(args, sol))
    if csv:
        _csv(sol.path_frame(), csv)
    summary = {**sol.summary(), **_best_summary(args), "faster_exits": _q_faster_exits(args, sol)}
    _print_json(args, summary) if args.json else print(output.qsolve_text(sol) + "\n"
                                                       + output.faster_exits_text(summary["faster_exits"]))


def _q_flyout(args) -> Flyout:
    """The Q domain's law in the time domain: flown exactly (the ideal controller), or with the effector held
    where the law sets it; the default time-domain options."""
    flyout = _flyout(args)
    return flyout if LAWS[args.law].pitch_dynamics else replace(flyout, controller=Ideal())


def _q_no_launch(args, sol) -> str:
    """Why the Q domain has no launch speed; where its path back from trim only misses the ramp
    (``QSolution.misses_ramp``), with the answer another way: the law flown exactly in the time domain."""
    if not sol.misses_ramp:
        return sol.reason
    found = launch_speed(_q_flyout(args), args.tw, weight_lb=args.weight_lb,
                         atmosphere=Atmosphere(args.altitude_ft, args.temp_offset_c), max_sink_ft=args.max_sink_ft,
                         engine=_time(args, "engine"))
    flown = "flown exactly in the time domain (launch-speed --method time --controller ideal)"
    if not found.found:
        return f"{sol.reason}; {flown} no exit flies away either: {found.reason}"
    trim = (f", the trim speed being {sol.v_trim_kt:.2f} kt" if math.isfinite(sol.v_trim_kt) else "")
    lowest = (f"every exit down to {found.v_launch_kt:.2f} kt, the lowest searched, flies away" if found.reason
              else f"the lowest exit that flies away is {found.v_launch_kt:.2f} kt")
    return (f"{sol.reason}; {flown} {lowest}{trim}: an exit whose own path reaches the trim speed (one at or above "
            "it starts there) is not on that path")


def _q_faster_exits(args, sol) -> dict:
    """The Q-domain launch speed's faster exits (``sim.faster_exits``), flown as the Q domain flies its law: the
    ideal controller (the law exactly), or the effector held where the law sets it; default time-domain options."""
    return faster_exits(_q_flyout(args), args.tw, sol.v_launch_kt, args.weight_lb, Atmosphere(args.altitude_ft,
                        args.temp_offset_c), args.max_sink_ft, engine=_time(args, "engine")).summary()


def cmd_qfamily(args, outputs: OutputSet):
    [csv] = _reserve(args, outputs, "csv")
    values = _values(args.values)
    if args.vary == "tw" and args.tw is not None:
        raise InputError("--vary tw takes its T/W values from --values; give --ramp, not --tw")
    if args.vary == "ramp" and args.ramp is not None:
        raise InputError("--vary ramp takes its ramp angles from --values; give --tw, not --ramp")
    # the varied quantity at its default in the base case: solve_family replaces it (and names --values)
    if args.vary in ("elevator", "q-exit") and args.law != "stick-fixed":
        raise InputError(f"--vary {args.vary} varies the stick-fixed law: give --law stick-fixed")
    if args.vary == "elevator" and args.elevator_deg is not None:
        raise InputError("--vary elevator takes its settings from --values; do not give --elevator-deg")
    if args.vary == "q-exit" and args.q_exit is not None:
        raise InputError("--vary q-exit takes its exit pitch rates from --values; do not give --q-exit")
    if args.vary == "elevator":
        args.elevator_deg = "0"  # each member's setting comes from --values
    if _elevator(getattr(args, "elevator_deg", None)) == "best":
        raise InputError("--elevator-deg best is searched for one case (qsolve, simulate, launch-speed): give a "
                         "number to qfamily")
    base = (_case(args, None, D.RAMP_DEG if args.ramp is None else args.ramp) if args.vary == "tw"
            else _case(args, args.tw, D.RAMP_DEG if args.ramp is None else args.ramp) if args.vary != "ramp"
            else _case(args, args.tw, D.RAMP_DEG))
    family = solve_family(base, args.vary, values, max_sink_ft=args.max_sink_ft, engine=_q_engine(args))
    frame = family.to_frame()
    if csv:
        _csv(frame, csv)
    _print_json(args, frame.to_dict(orient="records")) if args.json else print(output.family_text(family,
                                                                                              args.max_sink_ft))


TIME_DOMAIN = {"controller": None, "alpha_exit": 0.0, "q_exit": 0.0, "thrust_model": "constant", "t_max": D.T_MAX_S,
               "integrator": "rk4", "dt": D.DT_S, "exit_height_ft": D.EXIT_HEIGHT_FT, "engine": D.ENGINE}
"""The time-domain options and their defaults (their flags default to None, so that a command can tell
whether one was given)."""


def _time(args, name):
    value = getattr(args, name, None)  # a command without the time-domain flags flies with their defaults
    return TIME_DOMAIN[name] if value is None else value


def _flyout(args) -> Flyout:
    if _time(args, "integrator") == "dop853" and args.dt is not None:
        raise InputError("--integrator dop853 chooses its own steps (adaptive, to a tolerance): --dt is the RK4 "
                         "step and conflicts with it; give one of them")
    aircraft = load_aircraft(args.aircraft)
    # a law that sets the effector flies with the effector where it puts it (no controller)
    default = HeldEffector.name if LAWS[args.law].pitch_dynamics else DEFAULT_CONTROLLER
    controller = CONTROLLERS[_time(args, "controller") or default]()
    law = _law(args, lambda law: QCase(aircraft, aircraft.nominal_tw if args.tw is None else args.tw, args.ramp * DEG,
                                       law, Atmosphere(args.altitude_ft, args.temp_offset_c), args.weight_lb))
    return Flyout(aircraft, args.ramp * DEG, law, controller, _time(args, "alpha_exit") * DEG,
                  _time(args, "q_exit") * DEG, make_propulsion(_time(args, "thrust_model"), aircraft),
                  _time(args, "t_max"), args.max_sink_ft, _time(args, "exit_height_ft"))


def _effector_summary(flyout) -> dict:
    """The keys of a law that sets the effector (elevator_deg, q_exit_deg_s, ...) for the time-domain outputs."""
    if not type(flyout.law).pitch_dynamics:
        return {}
    return {**flyout.law.summary(flyout.ramp_rad), "psi_launch_deg": (flyout.ramp_rad + flyout.alpha_exit_rad) / DEG}


def cmd_simulate(args, outputs: OutputSet):
    csv, plot = _reserve(args, outputs, "csv", "plot")
    flyout = _flyout(args)
    atmosphere = Atmosphere(args.altitude_ft, args.temp_offset_c)
    runs = Runs.nominal(flyout, [args.v_exit_kt], args.tw, args.weight_lb, atmosphere)
    result = fly(flyout, runs, method=_time(args, "integrator"), dt=_time(args, "dt"), record=[0],
                 engine=_time(args, "engine"))
    history = result.histories[0]
    if csv:
        _csv(history.frame, csv)
    summary = {**output.simulate_summary(result), **_effector_summary(flyout), **_best_summary(args)}
    if plot:
        from .plots import flyout_figure, save_figure
        title = f"{output.simulate_title(result)}\noutcome: {output.verdict_text(summary)}"
        save_figure(flyout_figure(history, output.wrap(title, 110), flyout.exit_height_ft), plot.tmp)
    _print_json(args, summary) if args.json else print(output.simulate_text(result, summary))


def cmd_launch_speed(args, outputs: OutputSet):
    if args.method == "q":
        # the law's own inputs, and the engine (it flies the launch search of stick-fixed and scheduled)
        law_owns = (("alpha_exit", "q_exit") if LAWS[args.law].pitch_dynamics else ()) + ("engine",)
        given = [name for name in TIME_DOMAIN if getattr(args, name) is not None and name not in law_owns]
        if given:
            flags = ", ".join("--" + n.replace("_", "-") for n in given)
            raise InputError(f"--method q is the law flown exactly (the ideal controller's answer): {flags} "
                             f"{'belongs' if len(given) == 1 else 'belong'} to --method time")
        case = _case(args, args.tw, args.ramp)
        law = case.law
        sol = solve(case, max_sink_ft=args.max_sink_ft, engine=_q_engine(args))
        if not sol.feasible:
            raise InfeasibleError(_q_no_launch(args, sol))
        summary = {"method": "q", **sol.summary(), "max_sink_ft": args.max_sink_ft, **_best_summary(args),
                   "faster_exits": _q_faster_exits(args, sol)}
    else:
        flyout = _flyout(args)
        law = flyout.law
        atmosphere = Atmosphere(args.altitude_ft, args.temp_offset_c)
        found = launch_speed(flyout, args.tw, weight_lb=args.weight_lb, atmosphere=atmosphere,
                             max_sink_ft=args.max_sink_ft, method=_time(args, "integrator"), dt=_time(args, "dt"),
                             engine=_time(args, "engine"), progress=not args.quiet)
        if not found.found:
            raise InfeasibleError(found.reason)
        summary = {**found.summary(), "ramp_deg": args.ramp, "weight_lb": found.weight_lb,
                   "altitude_ft": args.altitude_ft, "temp_offset_c": args.temp_offset_c,
                   **_effector_summary(flyout), **_best_summary(args),
                   "faster_exits": faster_exits(flyout, args.tw, found.v_launch_kt, found.weight_lb, atmosphere,
                                                args.max_sink_ft, _time(args, "integrator"), _time(args, "dt"),
                                                _time(args, "engine"), progress=not args.quiet).summary()}
    _print_json(args, summary) if args.json else print(output.launch_speed_text(summary, law.option_values(
        args.ramp * DEG)))


def _study(args, **nominal):
    """The Monte Carlo study of the command line, and the nominal Q-domain launch speed."""
    if _time(args, "integrator") != "rk4":
        raise InputError(f"--integrator {args.integrator}: {args.command} flies its runs in RK4 batches (step --dt); "
                         "the DOP853 reference flies one fly-out at a time (simulate, launch-speed)")
    errors = ErrorModel(args.thrust_error_sigma, args.weight_error_sigma, args.speed_error_sigma_kt,
                        args.temp_offset_sigma_c)
    return nominal_study(_flyout(args), args.tw, errors, args.runs, args.seed,
                         weight_lb=args.weight_lb, atmosphere=Atmosphere(args.altitude_ft, args.temp_offset_c),
                         dt_s=_time(args, "dt"), **nominal)


def cmd_montecarlo(args, outputs: OutputSet):
    [plot] = _reserve(args, outputs, "plot")
    study, v_q = _study(args, margin_kt=args.margin_kt, v_exit_kt=args.v_exit_kt)
    result = run_study(study, chunk_runs=args.chunk_runs, workers=args.workers, scheduler=args.scheduler,
                       out=args.out, progress=not args.quiet, v_launch_kt_q=v_q, outputs=outputs,
                       engine=_time(args, "engine"))
    if plot:
        from .plots import montecarlo_figure, save_figure
        save_figure(montecarlo_figure(result), plot.tmp)
    summary = {**result.summary, "out": None if args.out is None else str(args.out)}
    _print_json(args, summary) if args.json else print(output.montecarlo_text(summary))


def cmd_margin(args, outputs: OutputSet):
    csv, plot = _reserve(args, outputs, "csv", "plot")
    study, _ = _study(args)
    result = margin_study(study, args.p_fail, workers=args.workers, scheduler=args.scheduler,
                          progress=not args.quiet, engine=_time(args, "engine"))
    if csv:
        _csv(result.curve, csv)
    if plot:
        from .plots import margin_figure, save_figure
        save_figure(margin_figure(result), plot.tmp)
    _print_json(args, result.summary) if args.json else print(output.margin_text(result.summary))


def cmd_figures(args, outputs: OutputSet):
    from validation.report.figures import make_figures
    bad = sorted(set(args.numbers or ()) - set(range(1, 34)))
    if bad:
        raise InputError(f"--numbers {' '.join(map(str, bad))}: the report has figures 1 to 33")
    paths = make_figures(args.out, args.numbers, progress=not args.quiet)
    print(f"{len(paths)} figures written to {args.out}/ (fig01.png ... fig33.png: the report's figures, "
          "from the Q-domain solver)" if args.numbers is None else "\n".join(str(p) for p in paths))


def cmd_crosscheck(args, outputs: OutputSet):
    from validation.jsbsim.compare import crosscheck
    [plot] = _reserve(args, outputs, "plot")
    if args.stock and load_aircraft(args.aircraft).name != "F-16":
        raise InputError("--stock flies JSBSim's shipped f16: use --aircraft F-16")
    case = _case(args, args.tw, args.ramp)  # the inputs' own checks (exit 2), before JSBSim starts
    if not args.stock:
        sol = solve(case)
        if not sol.feasible:
            raise InfeasibleError(sol.reason)
    result = crosscheck(args.aircraft, args.tw, args.ramp, case.law, stock=args.stock, verbose=args.verbose,
                        progress=not args.quiet)
    if plot:
        from validation.jsbsim.compare import crosscheck_figure

        from .plots import save_figure
        save_figure(crosscheck_figure(result), plot.tmp)
    _print_json(args, {**result, **_best_summary(args)}) if args.json else print(output.crosscheck_text(result))


def _cache_dir(args):
    """The report's cache folder: --cache-dir (checked: exit 2 if it cannot be used), else the user's cache (none
    with --no-cache)."""
    if args.no_cache:
        return None
    from validation.report.cache import default_cache_dir, usable_cache_dir
    return default_cache_dir() if args.cache_dir is None else usable_cache_dir(args.cache_dir)


def cmd_report(args, outputs: OutputSet):
    from validation.report.page import build_report
    result = build_report(args.out, quick=args.quick, workers=args.workers, outputs=outputs,
                          cache_dir=_cache_dir(args), progress=not args.quiet)
    print(output.report_text(result))


def cmd_demo(args, outputs: OutputSet):
    folder = None
    if not args.no_report:  # its folder, workers and cache are checked before anything is printed
        from validation.report.page import reserve_report_folder
        check_workers(args.workers, cluster=False)  # the report runs on local processes only
        folder = reserve_report_folder(outputs, args.out)
        cache_dir = _cache_dir(args)
    print(output.headline_text(solve_batch(headline_cases(D.RAMP_DEG * DEG))))
    if folder is not None:
        from validation.report.page import compute_report, write_report_into
        print("\nthe quick cross-validation report (time domain, JSBSim, Monte Carlo, figures on a reduced grid) ...",
              flush=True)
        data = compute_report(quick=True, workers=args.workers, cache_dir=cache_dir, progress=not args.quiet)
        print(output.report_text(write_report_into(data, folder)))
        print(f"the full report (every aircraft and law, all 33 figures; about {D.FULL_REPORT_MINUTES} minutes on 2 "
              f"cores the first time, seconds from its cache after): skijump report --out {args.out}-full")


FLAGS.update({"radius_ft": "--radius-ft", "arc_length_ft": "--ramp-length-ft", "deck_run_ft": "--deck-run-ft",
              "elevator_rad": "--elevator-deg", "deck_height_ft": "--deck-height-ft", "v0_kt": "--deck-run-ft"})


ROLLUP_LAW = "constant-psi"
"""The fly-out's law of a rollup unless --law says otherwise (the report's baseline: psi = the ramp angle)."""


def cmd_rollup(args, outputs: OutputSet):
    """Brake release -> deck -> ramp -> fly-out (ground.rollup), or the shortest deck run that flies out."""
    from ground import GroundRun, Rollup, fly_rollup, profile_of, shortest_deck_run
    from validation.report.ground_tradeoff import rollup_figure

    from .plots import save_figure

    if args.find_deck_run == (args.deck_run_ft is not None):
        raise InputError("give --deck-run-ft L, or --find-deck-run for the shortest deck run (one of them)")
    csv, plot = _reserve(args, outputs, "csv", "plot")
    aircraft = load_aircraft(args.aircraft)
    profile = profile_of(args.ramp_profile, None if args.ramp is None else args.ramp * DEG, args.radius_ft,
                         args.ramp_length_ft)
    args.law = args.law or ROLLUP_LAW
    if LAWS[args.law].pitch_dynamics:
        raise InputError(f"--law {args.law}: rollup flies the fly-out with a controller from the exit state of the "
                         "ground run; use --law constant-psi or optimum-alpha (--elevator-deg is held on the ground)")
    elevator = _elevator(args.elevator_deg)
    if elevator == "best":
        raise InputError("--elevator-deg best is searched for a Q-domain stick-fixed law; rollup holds a number")
    args.elevator_deg = D.ELEVATOR_HELD_DEG if elevator is None else elevator
    ground = GroundRun(aircraft, profile, args.elevator_deg * DEG, make_propulsion(args.thrust_model, aircraft))
    law_args = argparse.Namespace(**{**vars(args), "elevator_deg": None})  # the setting is the ground run's
    controller = CONTROLLERS[args.controller or DEFAULT_CONTROLLER]()
    rollup = Rollup(ground, _law(law_args), controller, args.deck_height_ft, args.max_sink_ft)
    atmosphere = Atmosphere(args.altitude_ft, args.temp_offset_c)
    if args.find_deck_run:
        found = shortest_deck_run(rollup, args.tw, args.weight_lb, atmosphere, args.integrator,
                                  progress=not args.quiet)
        if not found.found:
            raise InfeasibleError(found.reason)
        result = found.at
        summary = {**result.inputs(0), **found.summary()}
    else:
        result = fly_rollup(rollup, [args.deck_run_ft], args.tw, args.weight_lb, atmosphere, args.integrator,
                            record=[0])
        summary = {**result.inputs(0), **result.summary(0)}
    frame = result.frame(0)
    if csv:
        _csv(frame, csv)
    if plot:
        lines = output.rollup_text(summary).splitlines()
        outcome = next((line for line in lines if line.startswith("fly-out: ")), "")
        save_figure(rollup_figure(frame, output.wrap(lines[0], 110) + ("\n" + output.wrap(outcome, 110) if outcome
                                  else ""), -args.deck_height_ft), plot.tmp)
    _print_json(args, summary) if args.json else print(output.rollup_text(summary))


def _add_rollup(sub):
    p = sub.add_parser("rollup", help="brake release, deck run and ramp on the landing gear, then the fly-out")
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    p.add_argument("--tw", type=finite, help="thrust/weight (default: the aircraft's nominal)")
    p.add_argument("--ramp-profile", default="arc", metavar="arc|PATH",
                   help="arc (a circular arc: --ramp and --radius-ft or --ramp-length-ft) or a CSV table "
                        "distance_ft,height_ft from the ramp's start (a C2 spline through it); default arc")
    p.add_argument("--ramp", type=finite, metavar="DEG",
                   help="ramp exit angle, deg (no default: the arc needs it; a table's must match it)")
    p.add_argument("--radius-ft", type=finite, metavar="FT",
                   help="the arc's radius, ft (no default: give it or --ramp-length-ft)")
    p.add_argument("--ramp-length-ft", type=finite, metavar="FT",
                   help="the arc's length along the ramp, ft (no default: give it or --radius-ft)")
    p.add_argument("--deck-run-ft", type=finite, metavar="FT",
                   help="deck run from the main wheels at brake release to the ramp's start, ft (no default: give "
                        "it or --find-deck-run)")
    p.add_argument("--find-deck-run", action="store_true", help="find the shortest deck run that flies out")
    _add_law(p, required=False, exit_flags=False, default_law=ROLLUP_LAW)  # the exit state comes from the ground run
    p.add_argument("--controller", choices=list(CONTROLLERS), default=None,
                   help=f"the fly-out's pitch control (default {DEFAULT_CONTROLLER})")
    p.add_argument("--thrust-model", choices=list(THRUST_MODELS), default="constant",
                   help="constant thrust (default) or the aircraft file's thrust table")
    p.add_argument("--deck-height-ft", type=finite, default=D.EXIT_HEIGHT_FT, metavar="FT",
                   help=f"the deck above the surface below (the sea), ft (default {D.EXIT_HEIGHT_FT:g}): coming "
                        "down to it after the exit is an impact")
    p.add_argument("--max-sink-ft", type=finite, default=0.0, metavar="FT",
                   help="allowed height loss after the exit, ft (default 0: theta never below zero)")
    p.add_argument("--integrator", choices=METHODS, default="rk4", help="RK4 (default) or DOP853, both phases")
    _add_condition(p)
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.add_argument("--csv", type=path, metavar="PATH",
                   help="write the history (ground run with gear loads and strokes, then the fly-out)")
    p.add_argument("--plot", type=png_path, metavar="PATH.png", help="draw the history")
    _add_quiet(p)
    p.set_defaults(func=cmd_rollup)


def cmd_optimal(args, outputs: OutputSet):
    csv, plot = _reserve(args, outputs, "csv", "plot")
    from optimal import Mesh, OptimalCase, four_speeds
    from optimal.problem import check_alpha_max

    aircraft = load_aircraft(args.aircraft)
    if args.alpha_max is not None:  # its whole range (the stall's and the data's), before the law checks its own
        check_alpha_max(aircraft, args.alpha_max * DEG)
    law = make_law("optimum-alpha", alpha_max_deg=args.alpha_max)
    flyout = Flyout(aircraft, args.ramp * DEG, law, alpha_exit_rad=args.alpha_exit * DEG,
                    q_exit_rad_s=args.q_exit * DEG, max_sink_ft=args.max_sink_ft)
    case = OptimalCase(flyout, aircraft.nominal_tw if args.tw is None else args.tw, Mesh(args.nodes),
                       alpha_max_rad=None if args.alpha_max is None else args.alpha_max * DEG)
    speeds = four_speeds(case, progress=not args.quiet)
    sol = speeds.optimal
    if not sol.found:
        raise (InfeasibleError if sol.infeasible else RuntimeFailure)(
            f"{aircraft.name}, ramp {args.ramp:g} deg: no optimal launch speed: {sol.reason} "
            f"after {sol.iterations} iterations")
    if csv:
        _csv(sol.frame, csv)
    summary = speeds.summary()
    if plot:
        from validation.report.optimal_control import optimal_figure

        from .plots import save_figure
        save_figure(optimal_figure(sol, f"{aircraft.name}: T/W {case.tw:g}, ramp {args.ramp:g} deg"), plot.tmp)
    from .optimal_output import optimal_text
    if args.json:
        args.tw, args.alpha_max = case.tw, summary["alpha_max_deg"]  # the inputs echoed with their defaults
        _print_json(args, summary)
    else:
        print(optimal_text(summary))


def _add_optimal(sub):
    p = sub.add_parser("optimal", help="the lowest exit speed over every effector history (optimal control)")
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    p.add_argument("--tw", type=finite, help="thrust/weight (default: the aircraft's nominal)")
    p.add_argument("--ramp", type=finite, required=True, metavar="DEG", help="ramp exit angle, deg")
    p.add_argument("--alpha-max", type=finite, metavar="DEG",
                   help=f"alpha limit of the optimum and of the optimum-alpha law it is compared with, deg "
                        f"(default {D.ALPHA_MAX_DEG:g}; at most the aircraft's stall alpha)")
    p.add_argument("--alpha-exit", type=finite, default=0.0, metavar="DEG",
                   help="alpha at the ramp exit, deg (default 0)")
    p.add_argument("--q-exit", type=finite, default=0.0, metavar="DEG/S",
                   help="pitch rate at the ramp exit, deg/s (default 0)")
    p.add_argument("--max-sink-ft", type=finite, default=0.0,
                   help="height it may lose below its highest point, ft (default 0: theta never below zero)")
    p.add_argument("--nodes", type=whole, default=D.OPTIMAL_INTERVALS,
                   help=f"mesh intervals, 3 Radau collocation points each (default {D.OPTIMAL_INTERVALS}, at most "
                        f"{D.OPTIMAL_INTERVALS_MAX})")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.add_argument("--csv", type=path, metavar="PATH", help="write the optimal trajectory (every collocation point)")
    p.add_argument("--plot", type=png_path, metavar="PATH.png",
                   help="alpha, effector, theta and airspeed: optimal control against the default controller")
    _add_quiet(p)
    p.set_defaults(func=cmd_optimal)


def _add_flight(p):
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    p.add_argument("--tw", type=finite, required=True, help="thrust/weight at the ramp exit")
    p.add_argument("--ramp", type=finite, required=True, metavar="DEG", help="ramp exit angle, deg")
    _add_law(p, exit_flags=False)
    p.set_defaults(exit_in_flight=True)
    p.add_argument("--controller", choices=list(CONTROLLERS), default=None,
                   help=f"pitch control: {DEFAULT_CONTROLLER} (the dynamic-inversion pitch controller with the "
                        f"aircraft's effector limits; the default of every command that flies), ideal (the law "
                        "followed exactly, the Q domain's assumption) or held-effector (no controller: the laws "
                        "that set the effector, stick-fixed and scheduled, which fly it by default)")
    p.add_argument("--exit-height-ft", type=finite, default=None, metavar="FT",
                   help=f"height of the ramp exit above the surface, ft: coming down to it is an impact (default "
                        f"{D.EXIT_HEIGHT_FT:g}, about a carrier deck above the sea)")
    p.add_argument("--alpha-exit", type=finite, default=None, metavar="DEG",
                   help="alpha at the ramp exit, deg (default 0)")
    p.add_argument("--q-exit", type=finite, default=None, metavar="DEG/S",
                   help="pitch rate at the ramp exit, deg/s (default 0)")
    p.add_argument("--thrust-model", choices=list(THRUST_MODELS), default=None,
                   help="constant thrust (the report; the default) or the aircraft file's thrust table against "
                        "airspeed")
    p.add_argument("--t-max", type=finite, default=None, metavar="S", help=f"end of time, s (default {D.T_MAX_S:g})")
    p.add_argument("--integrator", choices=METHODS, default=None,
                   help="batch RK4 (the default) or the DOP853 reference")
    p.add_argument("--dt", type=finite, default=None, metavar="S", help=f"RK4 step, s (default {D.DT_S:g})")
    p.add_argument("--engine", choices=ENGINES, default=None,
                   help=f"the RK4 engine: compiled (the numba kernel; numpy where numba is missing, with a warning) "
                        f"or numpy (the reference; time histories are always its); it also flies the Q-domain launch "
                        f"search of stick-fixed and scheduled (--method q, --elevator-deg best) (default {D.ENGINE})")
    _add_condition(p)


def _add_quiet(p):
    p.add_argument("--quiet", action="store_true", help="no progress on stderr (default: a bar on a terminal, "
                   f"a line every {D.PROGRESS_LINE_EVERY_S:g} s elsewhere)")


def _add_errors(p, runs_default=None):
    p.add_argument("--runs", type=whole, required=runs_default is None, default=runs_default,
                   help="number of runs" + ("" if runs_default is None else f" (default {runs_default:,})"))
    p.add_argument("--seed", type=whole, default=0 if runs_default else None, required=runs_default is None,
                   help="random seed: with the run's index it fixes each run's errors" +
                        ("" if runs_default is None else " (default 0)"))
    p.add_argument("--thrust-error-sigma", type=finite, default=0.0,
                   help="1-sigma thrust error, fraction of the nominal (default 0)")
    p.add_argument("--weight-error-sigma", type=finite, default=0.0,
                   help="1-sigma weight error, fraction of the nominal (default 0)")
    p.add_argument("--speed-error-sigma-kt", type=finite, default=0.0,
                   help="1-sigma exit-speed error, kt (default 0)")
    p.add_argument("--temp-offset-sigma-c", type=finite, default=0.0,
                   help="1-sigma temperature error, deg C (default 0)")
    p.add_argument("--max-sink-ft", type=finite, default=0.0,
                   help="a run fails if it loses more height than this, ft (default 0: theta never below zero)")
    p.add_argument("--workers", type=whole, help="local workers: threads of the compiled kernel, processes with "
                   "--engine numpy (default: one per core)")
    p.add_argument("--scheduler", metavar="ADDRESS",
                   help="a Dask scheduler (tcp://host:8786) instead of local workers (default: local)")
    _add_quiet(p)


def _add_q_sink(p):
    p.add_argument("--max-sink-ft", type=finite, default=0.0,
                   help="stick-fixed, scheduled: allowed height loss below the highest point, ft (default 0: theta "
                        "never below zero; the ideal laws' Q-domain solution has only that criterion)")


def _add_q_engine(p):
    p.add_argument("--engine", choices=ENGINES, default=None,
                   help="stick-fixed, scheduled: what flies the Q-domain paths (the launch search's and the launch "
                        "path), compiled (numba; numpy where numba is missing, with a warning) or numpy (the "
                        f"reference); the ideal laws are solved by numpy either way (default {D.ENGINE})")


JSON_HELP = "print one JSON object (the result's keys and its inputs; see the README's vocabulary) instead of tables"


def _add_report_options(p):
    p.add_argument("--workers", type=whole, default=D.REPORT_WORKERS,
                   help=f"local worker processes (default {D.REPORT_WORKERS})")
    p.add_argument("--cache-dir", type=path, default=None, metavar="DIR",
                   help="where the sections' results are kept, keyed by their inputs and the code's version "
                        "(default: $XDG_CACHE_HOME/skijump or ~/.cache/skijump)")
    p.add_argument("--no-cache", action="store_true", help="compute every section afresh and keep nothing")
    _add_quiet(p)


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="skijump", description="Ski-jump fly-out performance (angles in degrees).")
    parser.add_argument("--version", action="version", version=f"skijump {__version__}")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    p = sub.add_parser("qsolve", help="exact Q-domain solution of one case")
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    p.add_argument("--tw", type=finite, required=True, help="thrust/weight")
    p.add_argument("--ramp", type=finite, required=True, metavar="DEG", help="ramp exit angle, deg")
    _add_law(p)
    _add_condition(p)
    _add_q_sink(p)
    _add_q_engine(p)
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.add_argument("--csv", type=path, metavar="PATH", help="write the whole path to this CSV file")
    p.set_defaults(func=cmd_qsolve)

    p = sub.add_parser("qfamily", help="a family of Q-domain solutions over T/W or ramp angle")
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    _add_law(p)
    p.add_argument("--vary", choices=list(VARIES), required=True,
                   help="tw, ramp, or for --law stick-fixed its setting (elevator, deg) or exit pitch rate (q-exit, "
                        "deg/s)")
    p.add_argument("--values", nargs="+", required=True, metavar="V",
                   help="values of the varied quantity (T/W; ramp, deg; elevator, deg; q-exit, deg/s): numbers "
                        "or START:STOP:STEP")
    p.add_argument("--tw", type=finite, help="fixed T/W for --vary ramp (default: the aircraft's nominal)")
    p.add_argument("--ramp", type=finite, metavar="DEG",
                   help=f"fixed ramp angle for --vary tw, deg (default {D.RAMP_DEG:g})")
    _add_condition(p)
    _add_q_sink(p)
    _add_q_engine(p)
    p.add_argument("--csv", type=path, metavar="PATH", help="write the family table to this CSV file")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(func=cmd_qfamily)

    p = sub.add_parser("simulate", help="a time-domain fly-out from the ramp exit")
    _add_flight(p)
    p.add_argument("--v-exit-kt", type=finite, required=True, help="true airspeed at the ramp exit, kt")
    p.add_argument("--max-sink-ft", type=finite, default=0.0,
                   help="allowed height loss, ft: more is the outcome sink (default 0: theta never below zero, "
                        "the report's criterion)")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.add_argument("--csv", type=path, metavar="PATH", help="write the time history to this CSV file")
    p.add_argument("--plot", type=png_path, metavar="PATH.png", help="write the time history as a figure")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("launch-speed", help="the smallest exit speed that flies away (Q domain or time domain)")
    _add_flight(p)
    p.add_argument("--method", choices=["q", "time"], required=True,
                   help="q: the Q domain, exact (the law flown exactly); time: a search with the time-domain "
                        "simulator and the controller")
    p.add_argument("--max-sink-ft", type=finite, default=0.0,
                   help="allowed height loss, ft (default 0: theta never below zero); with --method q for the laws "
                        "that set the effector (stick-fixed, scheduled)")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    _add_quiet(p)
    p.set_defaults(func=cmd_launch_speed)

    p = sub.add_parser("montecarlo", help="thrust, weight, speed and temperature errors around a fly-out")
    _add_flight(p)
    nominal = p.add_mutually_exclusive_group(required=True)
    nominal.add_argument("--v-exit-kt", type=finite, help="nominal exit speed, kt (true airspeed)")
    nominal.add_argument("--margin-kt", type=finite, help="nominal exit speed = Q-domain launch speed + this, kt")
    _add_errors(p)
    p.add_argument("--chunk-runs", type=whole, default=D.STUDY_CHUNK_RUNS,
                   help=f"runs per chunk (does not change the results; default {D.STUDY_CHUNK_RUNS})")
    p.add_argument("--out", type=path, metavar="runs.parquet|runs.csv", help="write every run to this file")
    p.add_argument("--plot", type=png_path, metavar="PATH.png", help="write the runs and their outcomes as a figure")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(func=cmd_montecarlo)

    p = sub.add_parser("margin", help="the margin above the Q-domain launch speed for a failure probability")
    _add_flight(p)
    p.add_argument("--p-fail", type=finite, required=True,
                   help="allowed failure probability, in (0, 1), met by the 95 %% upper bound")
    _add_errors(p, runs_default=D.MARGIN_RUNS)
    p.add_argument("--csv", type=path, metavar="PATH", help="write the curve p_fail(margin) to this CSV")
    p.add_argument("--plot", type=png_path, metavar="PATH.png", help="write the curve as a figure")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    p.set_defaults(func=cmd_margin)

    p = sub.add_parser("figures", help="the report's figures 1-33, regenerated from the Q-domain solver")
    p.add_argument("--out", type=path, required=True, help="folder for fig01.png ... fig33.png")
    p.add_argument("--numbers", type=whole, nargs="+", metavar="N", help="only these figures (1-33; default all)")
    _add_quiet(p)
    p.set_defaults(func=cmd_figures)

    p = sub.add_parser("crosscheck", help="cross-checks against an independent reference")
    refs = p.add_subparsers(dest="reference", required=True, parser_class=_Parser)
    p = refs.add_parser("jsbsim", help="the same fly-out in JSBSim (a generated model, or the stock f16)")
    p.add_argument("--aircraft", required=True, help="F-4, A-10, F-15, F-16 or the path of an aircraft .toml file")
    p.add_argument("--tw", type=finite, required=True, help="thrust/weight")
    p.add_argument("--ramp", type=finite, required=True, metavar="DEG", help="ramp exit angle, deg")
    p.add_argument("--law", choices=list(LAWS), required=True,
                   help="the law after the ramp: constant-psi, optimum-alpha (flown by the default pitch controller, "
                        "closed every JSBSim step), stick-fixed (the effector held at --elevator-deg) or scheduled "
                        "(the effector against Q); the last two are held in the JSBSim model, no controller")
    _add_effector_law(p, exit_flags=True)
    p.add_argument("--alpha-max", type=finite, metavar="DEG",
                   help=f"optimum-alpha: alpha limit, deg (default {D.ALPHA_MAX_DEG:g})")
    p.add_argument("--stock", action="store_true", help="JSBSim's shipped f16 (at 35,000 lb) instead of a model "
                   "generated from the aircraft file")
    p.add_argument("--verbose", action="store_true", help="let JSBSim print its messages")
    p.add_argument("--json", action="store_true", help=JSON_HELP)
    _add_quiet(p)
    p.add_argument("--plot", type=png_path, metavar="PATH.png", help="the two fly-outs against time")
    p.set_defaults(func=cmd_crosscheck, psi=None, alpha_trim=None, weight_lb=None, altitude_ft=0.0,
                   temp_offset_c=0.0)

    p = sub.add_parser("report", help="the cross-validation report: one HTML page and its tables as CSV")
    p.add_argument("--out", type=path, required=True, help="folder for index.html and the CSV files")
    p.add_argument("--quick", action="store_true", help="a reduced grid (under a minute; default: the full grid)")
    _add_report_options(p)
    p.set_defaults(func=cmd_report)

    _add_rollup(sub)

    p = sub.add_parser("demo", help="the headline analysis: launch and trim speeds of the four aircraft")
    p.add_argument("--out", type=path, default=Path("out"), help="output folder for the quick report (default out/)")
    p.add_argument("--no-report", action="store_true", help="the table only, without the report")
    _add_report_options(p)
    p.set_defaults(func=cmd_demo)
    _add_optimal(sub)
    return parser


def _command_parser(parser: argparse.ArgumentParser, args) -> argparse.ArgumentParser:
    """The parser of the command ``args`` were parsed for (``crosscheck jsbsim``'s for a nested one)."""
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for dest in ("command", "reference"):
                sub = action.choices.get(getattr(args, dest, None))
                if sub is not None:
                    return _command_parser(sub, args)
    return parser


class Terminated(BaseException):
    """SIGTERM, raised where the program is so that every clean-up on the way out runs (as for SIGINT)."""


def _terminate(signum, frame):
    raise Terminated()


def main(argv=None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    as_json = "--json" in argv
    try:
        parser = build_parser()
        args, unknown = parser.parse_known_args(argv)
        if unknown:  # said by the command's own parser, which names its help (skijump margin --help)
            _command_parser(parser, args).error(f"unrecognized arguments: {' '.join(unknown)}")
    except _UsageError as exc:
        _fail(str(exc), EXIT_USAGE, as_json)
    # Ctrl-C as KeyboardInterrupt and SIGTERM as Terminated from here on, so that every clean-up on the way out
    # runs (the console script's early handlers, skijump.entry, only covered the imports and the parsing)
    previous = {signal.SIGTERM: signal.signal(signal.SIGTERM, _terminate)}
    if signal.getsignal(signal.SIGINT) is not signal.SIG_IGN:  # a background job's ignored Ctrl-C stays ignored
        previous[signal.SIGINT] = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        with OutputSet() as outputs:  # committed together at the end, or not at all
            args.func(args, outputs)
        sys.stdout.flush()
    except InputError as exc:  # bad input: what is wrong and what is allowed, in the flags' names
        _fail(flag_message(str(exc)), EXIT_USAGE, as_json)
    except InfeasibleError as exc:
        _fail(flag_message(str(exc)), EXIT_INFEASIBLE, as_json)
    except RuntimeFailure as exc:  # e.g. JSBSim failed to load or to fly: the message names the model and the step
        _fail(str(exc), EXIT_FAILURE, as_json)
    except KeyboardInterrupt:
        _fail("interrupted", EXIT_INTERRUPTED, as_json)
    except Terminated:
        _fail("terminated", EXIT_TERMINATED, as_json)
    except BrokenPipeError:  # the reader went away (| head): stop quietly, without a message
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        raise SystemExit(EXIT_BROKEN_PIPE) from None
    except Exception as exc:  # an internal failure: one line, the traceback only on request
        if os.environ.get("SKIJUMP_DEBUG"):
            raise
        _fail(f"internal error: {type(exc).__name__}: {exc} (set SKIJUMP_DEBUG=1 for the traceback)",
              EXIT_FAILURE, as_json)
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
    return EXIT_OK


def entry() -> None:
    """The ``skijump`` command: ``main``, then exit with its status. Interrupted or terminated, the process
    ends at once once ``main`` has removed its outputs' temporaries and stopped its workers, without waiting
    for the interpreter's exit handlers (a process pool's threads, which an interrupt can leave waiting)."""
    try:
        code = main()
    except SystemExit as exc:
        code = exc.code
    if code in (EXIT_INTERRUPTED, EXIT_TERMINATED):
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(code)
    sys.exit(code)


if __name__ == "__main__":
    entry()
