"""JSBSim as an independent reference integrator for ``sim/`` and the Q domain (issue 4).

``crosscheck(aircraft, tw, ramp_deg, law)`` writes the aircraft as a JSBSim model (``jsbsim.model``), flies
the same launch in ``sim/`` (DOP853 reference) and in JSBSim (``jsbsim.fly``) and returns, with units in the
key names:

* the launch speeds of the Q domain, of ``sim/`` (default controller) and of JSBSim (same controller, closed
  from Python each step), found by bisection with each as the integrator;
* the largest differences over time of theta, airspeed, height, alpha and psi between the two fly-outs at
  ``sim``'s launch speed;
* the two-step study: all of that again at dt/2, the observed order of convergence and the launch speed
  extrapolated to dt -> 0;
* what the world does: the launch-speed shift on JSBSim's Earth-sized sphere (g 32.147 ft/s^2) measured and
  predicted (the Q domain at that gravity), and the shift in JSBSim's standard atmosphere (density falling
  with height) instead of the constant sea-level density the SPEC and ``sim/`` fly in.

With ``stock=True`` the comparison is the shipped JSBSim f16 against the Q domain fed with its extracted data
(``stock_f16.gap_study``), with the gap taken apart.

``crosscheck_figure(result)`` draws theta, airspeed, height and alpha of both fly-outs against time.
"""

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from aircraft import DEG, Aircraft, InfeasibleError, InputError, load_aircraft
from aircraft.constants import G0_FT_S2, deg_out
from aircraft.progress import bar as progress_bar
from qdomain import ConstantPitch, Law, OptimumAlpha, QCase, as_law, make_law, solve, solve_batch
from qdomain.effector import StickFixed
from sim import Flyout, HeldEffector, PitchController, launch_speeds

from .fly import (
    COMPARED,
    DT_S,
    JSBSIM_NEAR_BRACKETING,
    PITCH_DYNAMICS_INTEGRATORS,
    JsbsimLaunchSpeed,
    JsbsimSetup,
    SessionPool,
    compare_histories,
    fly,
    launch_speed,
    model_files,
    open_loop,
    sim_history,
)
from .model import Planet, model_name
from .session import JsbsimError
from .stock_f16 import gap_study

__all__ = ["STICK_FIXED_CASES", "CrosscheckResult", "JsbsimError", "StickFixedCase", "compare_histories",
           "crosscheck", "crosscheck_figure", "flyout_of", "stick_fixed_integrator_study", "stick_fixed_rows"]


class CrosscheckResult(dict):
    """The cross-check as a dict of JSON-ready values (units in the key names). The time histories ride along
    as ``.histories`` (pandas frames: "sim", "jsbsim" and, for generated models, "jsbsim_half_dt"), outside
    the JSON."""

    def __init__(self, values: dict, histories: dict):
        super().__init__(values)
        self.histories = histories


def _need(found: JsbsimLaunchSpeed, what: str) -> float:
    if not found.found:
        raise JsbsimError(f"{what}: {found.reason}")
    return found.v_launch_kt


def gravity_prediction(ac: Aircraft, tw: float, ramp_rad: float, law, g_ft_s2: float) -> float:
    """Relative launch-speed change the Q domain predicts at gravity g instead of 32.174 ft/s^2: JSBSim keeps the
    mass (weight / 32.174) and the thrust, so the weight force is W g / g0 and T/W is tw g0 / g."""
    ratio = g_ft_s2 / G0_FT_S2
    base = solve(QCase(ac, tw, ramp_rad, law)).v_launch_kt
    other = solve(QCase(ac, tw / ratio, ramp_rad, law, weight_lb=ac.weight_lb * ratio)).v_launch_kt
    return float(other / base - 1.0)


def flyout_of(ac: Aircraft, ramp_rad: float, law: Law) -> Flyout:
    """The fly-out sim and JSBSim fly for ``law``: a law that sets the effector with no controller (the held
    effector; the law's exit alpha and pitch rate are the fly-out's exit state), the other laws with the
    default pitch controller."""
    exit_state = law.exit_conditions()
    if type(law).pitch_dynamics:
        return Flyout(ac, ramp_rad, law, HeldEffector(), *exit_state)
    return Flyout(ac, ramp_rad, law, PitchController())


def _law_keys(flyout: Flyout) -> dict:
    """A law that sets the effector: its own parameters (elevator_deg, alpha_exit_deg, q_exit_deg_s, ...) and
    the pitch attitude at the exit; the other laws: their alpha limit (None for constant psi)."""
    if not type(flyout.law).pitch_dynamics:
        return {"alpha_max_deg": flyout.law.summary(flyout.ramp_rad).get("alpha_max_deg")}
    return {**flyout.law.summary(flyout.ramp_rad),
            "psi_launch_deg": deg_out(flyout.theta_start_rad + flyout.alpha_exit_rad)}


def _controller_text(flyout: Flyout) -> str:
    if open_loop(flyout):
        return (f"none ({flyout.law.name}): the effector is in the JSBSim model (a setting written once before the "
                "run, or the schedule in Q evaluated by JSBSim), nothing writes it during the run; the aircraft's own "
                "pitching moment flies it")
    return ("default (dynamic inversion, 3 rad/s, zeta 0.9, 0.05 s effector lag), closed from Python every JSBSim "
            "step")


def crosscheck(aircraft: str | Path | Aircraft, tw: float, ramp_deg: float, law: Law | str = "constant-psi",
               stock: bool = False, verbose: bool = False, dt_s: float = DT_S, rel_tol: float = 1e-5,
               world_studies: bool = True, progress: bool = False) -> CrosscheckResult:
    """The whole cross-check of one case (see the module docstring).

    Parameters
    ----------
    aircraft : str, path or Aircraft
        A shipped name, an aircraft file or an ``Aircraft``; ignored with ``stock`` (the shipped JSBSim f16 at
        the report's 35,000 lb).
    tw : float
        Thrust/weight.
    ramp_deg : float
        Ramp exit angle, deg.
    law : Law or str
        The law, or a law's name with its default options. A law that sets the effector (stick fixed,
        scheduled) is flown with the effector held in the JSBSim model and sim's held effector, from its own
        exit alpha and pitch rate.
    dt_s : float
        JSBSim's step, s (also flown at half of it).
    rel_tol : float
        The launch-speed searches' bracket width relative to the speed (the answer is interpolated inside).
    world_studies : bool
        Also measure the Earth-sphere gravity and the standard atmosphere (two more searches).
    progress : bool
        Searches done, on stderr.

    Returns
    -------
    CrosscheckResult
        Speeds in kt, angles in deg, heights in ft (units in the keys); histories beside.

    Raises InputError for bad input, InfeasibleError for a case without a Q-domain launch speed, JsbsimError
    (one line) for a failure of JSBSim."""
    if not (dt_s > 0 and dt_s <= 0.05):
        raise InputError(f"JSBSim step {dt_s:g} s is not allowed: it must be in (0, 0.05] s")
    ramp = ramp_deg * DEG
    law = as_law(law)
    if stock:
        if law.held_attitude(ramp) is None:
            raise InputError("`stock` flies the shipped f16 with a pitch-attitude hold: use `law` constant-psi")
        with progress_bar(1, "crosscheck, stock f16", "studies", progress) as bar:
            bar.set_postfix_str("extraction, trim, and six launch-speed searches")
            values = gap_study(tw, ramp, dt_s, rel_tol, verbose)
            bar.update(1)
        values["ramp_deg"] = ramp_deg
        histories = values.pop("histories")
        return CrosscheckResult(values, histories)
    ac = aircraft if isinstance(aircraft, Aircraft) else load_aircraft(aircraft)
    flyout = flyout_of(ac, ramp, law)
    q = solve(QCase(ac, tw, ramp, flyout.law))
    if not q.feasible:
        raise InfeasibleError(f"{ac.name}: the Q-domain case is {q.reason}")
    bar = progress_bar(3 + 2 * world_studies, f"crosscheck {ac.name} {law.name}", "searches", progress)
    bar.set_postfix_str("time-domain search")
    v_sim_found = launch_speeds(flyout, [tw], rel_tol=1e-9)[0]
    if not v_sim_found.found:
        raise InfeasibleError(f"{ac.name}: sim finds no launch speed ({v_sim_found.reason})")
    v_sim = v_sim_found.v_launch_kt
    ref = sim_history(flyout, v_sim, tw)
    bar.update(1)
    study, histories = [], {}
    pool = SessionPool()
    for step in (dt_s, dt_s / 2):
        bar.set_postfix_str(f"JSBSim at {step:.4g} s")
        setup = JsbsimSetup.of(flyout, step, verbose)
        flight = fly(flyout, [v_sim], tw, setup, record=True, pool=pool)[0]
        found = launch_speed(flyout, tw, v_sim, setup, rel_tol=rel_tol, bracketing=JSBSIM_NEAR_BRACKETING, pool=pool)
        v_js = _need(found, f"{ac.name}: JSBSim launch-speed search at dt {step:g} s")
        study.append({"dt_s": step, **compare_histories(ref, flight.history), "v_launch_kt_jsbsim": v_js,
                      "launch_rel_diff_vs_sim": v_js / v_sim - 1.0,
                      "min_theta_deg_at_v_sim": flight.min_theta_rad / DEG, "flyouts": found.flyouts})
        histories["jsbsim" if step == dt_s else "jsbsim_half_dt"] = flight.history
        bar.update(1)
    coarse, fine = study
    order = {key: _order(coarse[key], fine[key]) for _, key in COMPARED}
    order["launch"] = _order(coarse["launch_rel_diff_vs_sim"], fine["launch_rel_diff_vs_sim"])
    # Richardson with the formal order 1 (the command held over a step; JSBSim's Euler attitude integration):
    # the order observed against sim would make the extrapolation land on sim by construction.
    v_extrapolated = 2.0 * fine["v_launch_kt_jsbsim"] - coarse["v_launch_kt_jsbsim"]
    histories["sim"] = ref
    result = {
        "aircraft": ac.name, "law": law.name, "tw": tw, "ramp_deg": ramp_deg, "stock": False,
        **_law_keys(flyout), "controller": _controller_text(flyout),
        "v_launch_kt_q": float(q.v_launch_kt), "v_launch_kt_sim": v_sim, "v_launch_kt_jsbsim": coarse[
            "v_launch_kt_jsbsim"],
        "v_exit_kt": v_sim, "jsbsim_dt_s": dt_s,
        **{k: coarse[k] for _, k in COMPARED}, "compared_until_s": coarse["compared_until_s"],
        "launch_rel_diff_jsbsim_vs_sim": coarse["launch_rel_diff_vs_sim"],
        "launch_rel_diff_jsbsim_vs_q": coarse["v_launch_kt_jsbsim"] / q.v_launch_kt - 1.0,
        "dt_study": study, "observed_order": order, "v_launch_kt_jsbsim_dt0": v_extrapolated,
        "launch_rel_diff_jsbsim_dt0_vs_sim": v_extrapolated / v_sim - 1.0,
        "jsbsim": {**JsbsimSetup.of(flyout, dt_s).describe(), "model": model_name(ac),
                   "model_path": str(model_files(flyout, Planet.flat()).model_path), "version": _jsbsim_version()},
    }
    if world_studies:
        bar.set_postfix_str("JSBSim's Earth sphere and standard atmosphere")
        result["world"] = _world_studies(ac, flyout, tw, ramp, law, dt_s, coarse["v_launch_kt_jsbsim"], rel_tol,
                                         verbose)
        bar.update(2)
    bar.close()
    return CrosscheckResult(result, histories)


def own_error(coarse: pd.DataFrame, fine: pd.DataFrame, col: str) -> float:
    """JSBSim's own error estimate at its step dt, from the same fly-out at dt/2: its error is first order
    here (the command held over a step, Euler's method for the attitude), so e(dt) ~ 2 max |x(dt) - x(dt/2)|
    at the dt sample times."""
    f = fine.set_index(np.round(fine["t_s"], 9))[col]
    c = coarse.set_index(np.round(coarse["t_s"], 9))[col]
    common = c.index.intersection(f.index)
    return 2.0 * float(np.max(np.abs(c[common] - f[common])))


def _order(coarse: float, fine: float) -> float:
    """Observed order of convergence from the errors at dt and dt/2 (NaN when undefined)."""
    if coarse == 0 or fine == 0 or not (math.isfinite(coarse) and math.isfinite(fine)):
        return math.nan
    return math.log2(abs(coarse) / abs(fine))


def _world_studies(ac, flyout, tw, ramp, law, dt_s, v_flat, rel_tol, verbose) -> dict:
    earth = Planet.jsbsim_earth()
    near = JSBSIM_NEAR_BRACKETING  # both shifts are about 0.1 %
    sphere = launch_speed(flyout, tw, v_flat, JsbsimSetup.of(flyout, dt_s, verbose, planet=earth), rel_tol=rel_tol,
                          bracketing=near)
    lapse = launch_speed(flyout, tw, v_flat, JsbsimSetup.of(flyout, dt_s, verbose, constant_density=False),
                         rel_tol=rel_tol, bracketing=near)
    v_sphere = _need(sphere, f"{ac.name}: JSBSim launch speed on the Earth sphere")
    v_lapse = _need(lapse, f"{ac.name}: JSBSim launch speed in the standard atmosphere")
    measured = v_sphere / v_flat - 1.0
    predicted = gravity_prediction(ac, tw, ramp, law, earth.surface_gravity_ft_s2)
    return {
        "planet_used": "flat: non-rotating sphere of 100 Earth radii, GM set for g = 32.174 ft/s^2 at sea level",
        "earth_sphere_gravity_ft_s2": earth.surface_gravity_ft_s2,
        "v_launch_kt_jsbsim_earth_sphere": v_sphere, "earth_sphere_shift_rel": measured,
        "earth_sphere_shift_rel_predicted_from_g": predicted,
        "earth_sphere_shift_rel_rest": measured - predicted,
        "v_launch_kt_jsbsim_standard_atmosphere": v_lapse, "standard_atmosphere_shift_rel": v_lapse / v_flat - 1.0,
    }


def _jsbsim_version() -> str:
    from .session import import_jsbsim
    return str(import_jsbsim().__version__)


def crosscheck_figure(result: CrosscheckResult):
    """Theta, airspeed, height and alpha of the sim and JSBSim fly-outs against time (matplotlib Figure)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    sim, js = result.histories["sim"], result.histories["jsbsim"]
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5), sharex=True)
    label_js = "JSBSim stock f16" if result.get("stock") else "JSBSim (generated model)"
    label_sim = "sim, extracted aircraft, exact attitude" if result.get("stock") else "sim (DOP853)"
    panels = [("theta_deg", "theta, climb angle (deg)", "max_dtheta_deg", "deg"),
              ("v_kt", "airspeed (kt)", "max_dv_kt", "kt"),
              ("h_ft", "height above the ramp exit (ft)", "max_dh_ft", "ft"),
              ("alpha_deg", "alpha (deg)", "max_dalpha_deg", "deg")]
    t_end = min(sim["t_s"].iloc[-1], js["t_s"].iloc[-1])
    shared = js[js["t_s"] <= t_end + 1e-12]
    for ax, (col, label, key, unit) in zip(axes.ravel(), panels, strict=True):
        ax.plot(sim["t_s"], sim[col], label=label_sim, lw=2.0, alpha=0.6)
        ax.plot(js["t_s"], js[col], "--", label=label_js, lw=1.2)
        ax.set_ylabel(label)
        ax.set_title(f"max |difference| {result[key]:.3g} {unit}", fontsize=9)
        ax.grid(True, alpha=0.3)
        twin = ax.twinx()  # the difference itself, too small to see between the curves
        twin.plot(shared["t_s"], shared[col] - np.interp(shared["t_s"], sim["t_s"], sim[col]), color="0.5", lw=0.8,
                  label="JSBSim - sim (right axis)")
        twin.set_ylabel(f"JSBSim - sim ({unit})", color="0.4", fontsize=8)
        twin.tick_params(axis="y", labelsize=7, colors="0.4")
    axes[0, 0].axhline(0.0, color="k", lw=0.8)
    axes[0, 0].legend(fontsize=8, loc="upper right")
    for ax in axes[1]:
        ax.set_xlabel("time from the ramp exit (s)")
    fig.suptitle(f"{result['aircraft']}, {result['law']}, T/W {result['tw']:g}, ramp {result['ramp_deg']:g} deg, "
                 f"exit {result['v_exit_kt']:.2f} kt: launch speed Q {result['v_launch_kt_q']:.2f}, sim "
                 f"{result['v_launch_kt_sim']:.2f}, JSBSim {result['v_launch_kt_jsbsim']:.2f} kt", fontsize=10)
    fig.tight_layout()
    return fig


REPORT_CASES = tuple((name, law) for name in ("F-4", "A-10", "F-15", "F-16") for law in ("constant-psi",
                                                                                             "optimum-alpha"))
"""The report's JSBSim cases: each shipped aircraft at its nominal T/W, ramp 15 deg, both laws."""
REPORT_CASES_QUICK = (("F-16", "constant-psi"), ("F-16", "optimum-alpha"))


def report_rows(quick: bool = False) -> tuple[pd.DataFrame, pd.DataFrame, list[str]]:
    """What the cross-validation report shows (validation/report/page.py): one row per case of
    ``REPORT_CASES`` with the launch speeds and the largest differences over the same fly-out; the stock f16's
    launch speeds and gap sources (kt), one row each; and notes. ``quick``: the F-16 only, brackets of 1e-4
    and no world studies."""
    rel_tol = 1e-4 if quick else 1e-5
    rows = []
    for name, law_name in REPORT_CASES_QUICK if quick else REPORT_CASES:
        ac = load_aircraft(name)
        r = crosscheck(ac, ac.nominal_tw, 15.0, make_law(law_name), rel_tol=rel_tol, world_studies=not quick)
        fine = r["dt_study"][1]
        world = r.get("world", {})
        h = r.histories
        rows.append({"aircraft": name, "law": r["law"], "tw": r["tw"], "ramp_deg": r["ramp_deg"],
                     "v_launch_kt_q": r["v_launch_kt_q"], "v_launch_kt_sim": r["v_launch_kt_sim"],
                     "v_launch_kt_jsbsim": r["v_launch_kt_jsbsim"], "v_launch_kt_jsbsim_half_dt":
                     fine["v_launch_kt_jsbsim"], "jsbsim_dt_s": r["jsbsim_dt_s"],
                     "max_dtheta_deg": r["max_dtheta_deg"], "max_dtheta_deg_half_dt": fine["max_dtheta_deg"],
                     "jsbsim_theta_error_deg": own_error(h["jsbsim"], h["jsbsim_half_dt"], "theta_deg"),
                     "max_dv_kt": r["max_dv_kt"], "max_dh_ft": r["max_dh_ft"], "max_dalpha_deg": r["max_dalpha_deg"],
                     "earth_sphere_shift_rel": world.get("earth_sphere_shift_rel", math.nan),
                     "earth_sphere_shift_rel_predicted_from_g": world.get("earth_sphere_shift_rel_predicted_from_g",
                                                                          math.nan),
                     "standard_atmosphere_shift_rel": world.get("standard_atmosphere_shift_rel", math.nan)})
    s = crosscheck("F-16", 0.57, 15.0, ConstantPitch(), stock=True, rel_tol=rel_tol)
    g = s["gap"]
    speeds = [("Q domain, elevator-0 polar extracted from JSBSim", s["v_launch_kt_q_clean"]),
              ("Q domain, trimmed polar (elevator for zero pitching moment, thrust line included)", s["v_launch_kt_q"]),
              ("JSBSim, extracted aircraft, exact attitude hold", s["v_launch_kt_jsbsim_exact_hold"]),
              ("sim, extracted aircraft with JSBSim's thrust against speed", s["v_launch_kt_sim"]),
              ("JSBSim stock f16, thrust servoed constant", s["v_launch_kt_jsbsim_constant_thrust"]),
              ("JSBSim stock f16, throttle fixed at the exit", s["v_launch_kt_jsbsim"])]
    gaps = [("trim elevator", g["trim_elevator_kt"]), ("JSBSim integration and world", g["jsbsim_integration_kt"]),
            ("pitch dynamics (trim drift with dynamic pressure)", g["pitch_dynamics_kt"]),
            ("thrust change with speed", g["thrust_change_with_speed_kt"]),
            ("flap switching, on the launch speed", g["flap_switching_on_launch_speed_kt"])]
    # launch speeds and the components of the gap between them in separate columns (both kt)
    stock = pd.DataFrame([{"item": what, "launch_speed_kt": v, "gap_component_kt": math.nan} for what, v in speeds]
                         + [{"item": f"gap: {what}", "launch_speed_kt": math.nan, "gap_component_kt": v}
                            for what, v in gaps])
    notes = [
        "JSBSim flies a non-rotating sphere of 100 Earth radii whose GM gives g = 32.174 ft/s^2, with the air held "
        "at the sea-level density: the SPEC's world. On JSBSim's Earth-sized sphere (32.147 ft/s^2) the launch "
        "speed is about 0.08 % lower, as the Q domain predicts from g; JSBSim's standard atmosphere (density "
        "falling over the climb) raises it by 0.07-0.14 % (validation/notes/jsbsim.md).",
        "JSBSim's error is first order in its step (the command is held over a step, the attitude integrated with "
        "Euler's method): every difference halves at dt/2.",
        f"Stock f16 at 35,000 lb (T/W 0.57): {s['v_launch_kt_jsbsim']:.2f} kt against {s['v_launch_kt_q']:.2f} kt "
        f"predicted from its own trimmed polar; attitude held to {s['flight']['max_psi_error_deg']:.4f} deg.",
    ]
    return pd.DataFrame(rows), stock, notes


@dataclass(frozen=True)
class StickFixedCase:
    """One stick-fixed comparison: the aircraft (a shipped name, a file or an ``Aircraft``), the effector
    setting held (deg), the exit pitch rate (deg/s), T/W (None: the aircraft's nominal), ramp (deg) and the exit
    alpha (deg)."""

    aircraft: str | Path | Aircraft
    elevator_deg: float
    q_exit_deg_s: float = 0.0
    tw: float | None = None
    ramp_deg: float = 15.0
    alpha_exit_deg: float = 0.0


STICK_FIXED_JSBSIM_REL_TOL = 1e-4
"""The JSBSim searches' last bracket, relative: 5 times inside the 0.05 % the comparison is held to; the
answer, interpolated linearly in the smallest theta inside it, is much closer than that (at 1e-5 the six
cases of tests/test_jsbsim_pitch.py move by less than 1e-9)."""


STICK_FIXED_CASES = (
    StickFixedCase("F-4", -7.0, 0.0, 0.52, 15.0),
    StickFixedCase("F-4", -5.0, 3.0, 0.52, 15.0),
    StickFixedCase("A-10", -6.0, 3.0, 0.45, 12.0),
    StickFixedCase("F-15", -15.0, 3.0, 0.71, 15.0),
    StickFixedCase("F-15", -10.0, 0.0, 0.71, 15.0),
    StickFixedCase("F-16", -2.2, 3.0, 0.57, 15.0),
)
"""Stick-fixed cases JSBSim is compared on: two settings and two exit rates on the F-4 and the F-15 (linear and
tabulated pitch models), one each on the A-10 and the F-16 (nearly neutral static stability); settings that
trim below the stall and fly away (tests/test_pitch_qdomain.py's). The A-10 decelerates off the ramp at its
nominal T/W 0.34, so it flies at 0.45 from 12 deg."""


def stick_fixed_rows(cases=STICK_FIXED_CASES, dt_s: float = DT_S, rel_tol: float = STICK_FIXED_JSBSIM_REL_TOL,
                     speeds_per_round: int = 4, verbose: bool = False, progress: bool = False,
                     integrators=PITCH_DYNAMICS_INTEGRATORS) -> pd.DataFrame:
    """The stick-fixed law flown by JSBSim (the effector held in the generated model, sim's world) beside the
    Q domain, one row per case.

    Parameters
    ----------
    cases : iterable of StickFixedCase or tuple
        Each ``(aircraft, elevator_deg, q_exit_deg_s[, tw, ramp_deg, alpha_exit_deg])`` (the fields of
        ``StickFixedCase``; deg, deg/s).
    dt_s : float
        JSBSim's step, s.
    rel_tol : float
        Last bracket of each JSBSim launch-speed search, relative (the answer interpolated inside it).
    speeds_per_round : int
        Exit speeds flown together in each round of a search (one JSBSim instance each, reused).
    progress : bool
        Cases done, on stderr.
    integrators : tuple or None
        JSBSim's integrators (``JsbsimSetup.integrators``; None: JSBSim's defaults, rectangular Euler for the
        rotation). Default: Adams-Bashforth 2 for the rotation, as every law that sets the effector flies.

    Returns
    -------
    pandas.DataFrame
        Columns aircraft, tw, ramp_deg, elevator_deg, alpha_exit_deg, q_exit_deg_s, psi_launch_deg,
        v_launch_kt_q, v_launch_kt_jsbsim (kt, true airspeed), launch_rel_diff_jsbsim_vs_q (JSBSim / Q - 1),
        jsbsim_dt_s, flyouts (JSBSim fly-outs of the search) and reason (why a case has no launch speed: the
        speeds are then NaN).

    Raises InputError for a case the law cannot fly (no pitch data, a setting outside the travel); JsbsimError
    for a failure of JSBSim."""
    if not (dt_s > 0 and dt_s <= 0.05):
        raise InputError(f"JSBSim step {dt_s:g} s is not allowed: it must be in (0, 0.05] s")
    cases = [c if isinstance(c, StickFixedCase) else StickFixedCase(*c) for c in cases]
    loaded: dict = {}
    qcases = []
    for c in cases:
        key = c.aircraft if isinstance(c.aircraft, Aircraft) else str(c.aircraft)
        ac = c.aircraft if isinstance(c.aircraft, Aircraft) else loaded.setdefault(key, load_aircraft(key))
        law = StickFixed(c.elevator_deg * DEG, c.alpha_exit_deg * DEG, c.q_exit_deg_s * DEG)
        qcases.append(QCase(ac, ac.nominal_tw if c.tw is None else c.tw, c.ramp_deg * DEG, law))
    sols = solve_batch(qcases)
    pool, rows = SessionPool(), []
    with progress_bar(len(cases), "JSBSim stick fixed", "cases", progress) as bar:
        for c, qc, sol in zip(cases, qcases, sols, strict=True):
            flyout = flyout_of(qc.aircraft, qc.ramp_rad, sol.case.law)
            row = {"aircraft": qc.aircraft.name, "tw": qc.tw, "ramp_deg": c.ramp_deg, "elevator_deg": c.elevator_deg,
                   "alpha_exit_deg": c.alpha_exit_deg, "q_exit_deg_s": c.q_exit_deg_s,
                   "psi_launch_deg": _law_keys(flyout)["psi_launch_deg"], "v_launch_kt_q": math.nan,
                   "v_launch_kt_jsbsim": math.nan, "launch_rel_diff_jsbsim_vs_q": math.nan, "jsbsim_dt_s": dt_s,
                   "flyouts": 0, "reason": ""}
            if not sol.feasible:
                row["reason"] = f"Q domain: {sol.reason}"
            else:
                setup = JsbsimSetup.of(flyout, dt_s, verbose, integrators=integrators)
                found = launch_speed(flyout, qc.tw, float(sol.v_launch_kt), setup, rel_tol, speeds_per_round,
                                     bracketing=JSBSIM_NEAR_BRACKETING, pool=pool)
                row.update(v_launch_kt_q=float(sol.v_launch_kt), flyouts=found.flyouts)
                if found.found:
                    row.update(v_launch_kt_jsbsim=found.v_launch_kt,
                               launch_rel_diff_jsbsim_vs_q=found.v_launch_kt / float(sol.v_launch_kt) - 1.0)
                else:
                    row["reason"] = f"JSBSim: {found.reason}"
            rows.append(row)
            bar.update(1)
    return pd.DataFrame(rows)


def stick_fixed_integrator_study(cases=STICK_FIXED_CASES, steps_s=(DT_S, DT_S / 2), rel_tol: float = 1e-6,
                                 progress: bool = False) -> pd.DataFrame:
    """``stick_fixed_rows`` with JSBSim's rotation integrated by its default rectangular Euler and by
    Adams-Bashforth 2, each at every step of ``steps_s`` (s): the table of validation/notes/jsbsim.md, one row
    per case, integrator (``jsbsim_rotation_integrator``: euler or ab2) and step."""
    frames = []
    for name, integrators in (("euler", None), ("ab2", PITCH_DYNAMICS_INTEGRATORS)):
        for step in steps_s:
            frame = stick_fixed_rows(cases, step, rel_tol, progress=progress, integrators=integrators)
            frame.insert(frame.columns.get_loc("jsbsim_dt_s"), "jsbsim_rotation_integrator", name)
            frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def main():
    """`python -m validation.jsbsim_crosscheck`: the numbers of validation/notes/jsbsim.md (four aircraft at
    their nominal T/W, ramp 15 deg, both laws; the stock f16), kept in validation/results/jsbsim_crosscheck.json."""
    import time

    from .. import keep
    runs = [(name, ConstantPitch()) for name in ("F-4", "A-10", "F-15", "F-16")] + [("F-16", OptimumAlpha())]
    rows, full = [], {}
    for name, law in runs:
        t0 = time.perf_counter()
        ac = load_aircraft(name)
        r = crosscheck(ac, ac.nominal_tw, 15.0, law)
        w = r["world"]
        rows.append((f"{name} {law.name}", r["v_launch_kt_q"], r["v_launch_kt_sim"], r["v_launch_kt_jsbsim"],
                     r["dt_study"][1]["v_launch_kt_jsbsim"], r["max_dtheta_deg"], r["dt_study"][1]["max_dtheta_deg"],
                     r["max_dv_kt"], r["max_dh_ft"], r["max_dalpha_deg"], 100 * w["earth_sphere_shift_rel"],
                     100 * w["earth_sphere_shift_rel_predicted_from_g"], 100 * w["standard_atmosphere_shift_rel"],
                     time.perf_counter() - t0))
        full[f"{name} {law.name}"] = dict(r)
    head = ("case", "V_q kt", "V_sim kt", "V_jsb kt", "V_jsb dt/2", "dth deg", "dth dt/2", "dV kt", "dh ft",
            "dalpha deg", "sphere %", "pred %", "std atm %", "s")
    print(" | ".join(head))
    for row in rows:
        print(" | ".join([row[0]] + [f"{x:.5g}" for x in row[1:]]))
    t0 = time.perf_counter()
    stock = crosscheck("F-16", 0.57, 15.0, ConstantPitch(), stock=True)
    print(f"\nstock f16 (T/W 0.57, ramp 15 deg, {time.perf_counter() - t0:.1f} s):")
    for key in ("v_launch_kt_q", "v_launch_kt_q_clean", "v_launch_kt_sim", "v_launch_kt_sim_constant_thrust",
                "v_launch_kt_jsbsim", "v_launch_kt_jsbsim_half_dt", "v_launch_kt_jsbsim_constant_thrust",
                "v_launch_kt_jsbsim_exact_hold", "max_dtheta_deg", "max_dv_kt", "max_dh_ft", "iyy_slug_ft2"):
        print(f"  {key}: {stock[key]:.6g}")
    for key, value in {**stock["gap"], **stock["flight"]}.items():
        print(f"  {key}: {value}")
    full["stock f16"] = dict(stock)
    print(f"kept in {keep('jsbsim_crosscheck', full)}")
    stick_fixed_main()


def stick_fixed_main():
    """The stick-fixed integrator study (``stick_fixed_integrator_study``), printed and kept in
    validation/results/jsbsim_stick_fixed.json."""
    import time

    from .. import keep
    t0 = time.perf_counter()
    study = stick_fixed_integrator_study(progress=True)
    cols = ["aircraft", "tw", "ramp_deg", "elevator_deg", "q_exit_deg_s", "jsbsim_rotation_integrator", "jsbsim_dt_s",
            "v_launch_kt_q", "v_launch_kt_jsbsim", "launch_rel_diff_jsbsim_vs_q", "flyouts"]
    print(f"\nstick fixed, JSBSim against the Q domain ({time.perf_counter() - t0:.1f} s):")
    print(study[cols].to_string(index=False))
    print(f"kept in {keep('jsbsim_stick_fixed', {'rows': study.to_dict(orient='records')})}")


if __name__ == "__main__":
    main()
