"""The report's stick-fixed section (issue 14): the pitching-moment equation (2.28) solved in the Q domain,
checked against independent evidence, and what it answers.

- the time domain flying the same law with the effector held (``sim.HeldEffector``, RK4 at ``DT_S``): its
  launch speed (the zero of its smallest theta between fly-outs either side) and time to trim against the
  Q domain's (``time_domain_rows``);
- the stiff-pitch limit: a pitch model trimmed at psi = ramp with ever stronger pitch damping tends to the
  constant-psi law (``stiff_limit_rows``), and the short period of the linear model at frozen speed, closed
  form against the oscillation of the Q-domain path (``short_period``), solved together
  (``pitch_model_checks``);
- where stick fixed needs more speed than constant psi, the moment balance that makes it (``moment_balance_rows``).

The derivation and the numbers these repeat: validation/notes/pitch-q-domain.md.
"""

import math
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from aircraft import DEG, load_aircraft
from aircraft.constants import G0_FT_S2, kt_to_fps
from aircraft.model import PitchData
from qdomain import ConstantPitch, QCase, solve, solve_batch
from qdomain.effector import StickFixed, moment_trim_alpha
from qdomain.equations import trim_q
from sim import Flyout, HeldEffector, Runs, fly, pitch_engine

DT_S = 0.004  # RK4 step: its error in theta is ~1e-9 rad on these fly-outs (tests/test_pitch_qdomain.py)
BRACKET_REL = 1e-5  # the RK4 fly-outs either side of the Q-domain launch speed (relative)
T_MAX_S = 40.0

TIME_CASES = {
    # aircraft: (T/W, ramp deg, elevator deg, exit pitch rate deg/s): a setting inside the trimmable range that
    # flies away, with the ramp's nose-up rate. The A-10 decelerates at its nominal T/W 0.34 (F -> 0 on the
    # way, infeasible in the Q domain): it flies at T/W 0.45 from 12 deg, as in the tests.
    "F-16": (0.57, 15.0, -2.0, 3.0),
    "F-4": (0.52, 15.0, -5.0, 3.0),
    "F-15": (0.71, 15.0, -10.0, 3.0),
    "A-10": (0.45, 12.0, -3.0, 3.0),
}

STIFF_AIRCRAFT, STIFF_TW, STIFF_RAMP_DEG = "F-4", 0.52, 15.0
STIFF_CM_ALPHA_PER_RAD = -0.3  # about the F-4's own -0.29
STIFF_FACTORS = (1.0, 10.0, 100.0)  # C_mq x these (seen: gap 9.9 %, 3.7 %, 0.47 %)
QUICK_STIFF_FACTORS = (1.0, 10.0)  # x100 takes the explicit integrator ~10 s alone

SHORT_PERIOD_AIRCRAFT, SHORT_PERIOD_TW, SHORT_PERIOD_RAMP_DEG = "F-4", 0.52, 15.0
SHORT_PERIOD_STIFFNESS = 20.0  # C_ma x this: a period of about 1 s, several cycles before trim
SHORT_PERIOD_TRIM_DEG = 8.0
SHORT_PERIOD_SAMPLES = 20001


def _held_flyout(ac, ramp_rad, law) -> Flyout:
    return Flyout(ac, ramp_rad, law, HeldEffector(), law.alpha_exit_rad, law.q_exit_rad_s, t_max_s=T_MAX_S)


def time_domain_rows(names) -> pd.DataFrame:
    """Each aircraft's case of ``TIME_CASES``: the Q-domain launch speed and time to trim against the RK4
    fly-out's (effector held, dt ``DT_S``, on the default engine: the compiled kernel flies it). The RK4
    launch speed is where its smallest theta crosses zero, interpolated linearly between fly-outs
    ``BRACKET_REL`` either side of the Q-domain speed (the smallest theta is smooth in the exit speed there:
    the interpolation error is ~BRACKET_REL^2); the time to trim is flown at the Q-domain launch speed.
    Speeds kt, times s, differences relative."""
    rows = []
    for name in names:
        tw, ramp, elevator, q_exit = TIME_CASES[name]
        ac = load_aircraft(name)
        law = StickFixed(elevator * DEG, 0.0, q_exit * DEG)
        sol = solve(QCase(ac, tw, ramp * DEG, law), record_path=False, engine=pitch_engine())
        row = {"aircraft": name, "tw": tw, "ramp_deg": ramp, "elevator_deg": elevator, "q_exit_deg_s": q_exit,
               "v_launch_kt_q": sol.v_launch_kt if sol.feasible else math.nan}
        if sol.feasible:
            flyout = _held_flyout(ac, ramp * DEG, sol.case.law)
            v = sol.v_launch_kt * np.array([1 - BRACKET_REL, 1 + BRACKET_REL, 1.0])
            met = fly(flyout, Runs.nominal(flyout, v, tw), dt=DT_S).metrics
            m_lo, m_hi = float(met.min_theta_rad[0]), float(met.min_theta_rad[1])
            completes = bool(met.outcome[1] == 0)  # the faster fly-out must fly out, or there is no crossing
            v_sim = v[0] + (v[1] - v[0]) * (-m_lo) / (m_hi - m_lo) if completes else math.nan
            row.update({"v_launch_kt_sim": v_sim, "launch_rel_diff_sim_vs_q": v_sim / sol.v_launch_kt - 1,
                        "min_theta_deg_below": m_lo / DEG, "min_theta_deg_above": m_hi / DEG,
                        "completes_above": completes, "time_to_trim_s": sol.time_to_trim_s,
                        "time_to_trim_s_sim": float(met.t_trim_s[2]),
                        "time_rel_diff_sim_vs_q": float(met.t_trim_s[2]) / sol.time_to_trim_s - 1})
        rows.append({**row, "reason": sol.reason})
    return pd.DataFrame(rows)


def _with_pitch(ac, moment):
    return replace(ac, pitch=PitchData(moment, ac.pitch.effector))


def stiff_cases(factors) -> list[QCase]:
    """The stiff-pitch limit's cases: the F-4 with C_m = C_ma (alpha - ramp) + C_mq qhat (+ its own C_md delta,
    held at 0), trimmed at alpha = ramp, i.e. at psi = ramp when theta = 0, its C_mq times each factor."""
    ac0 = load_aircraft(STIFF_AIRCRAFT)
    ramp = STIFF_RAMP_DEG * DEG
    own = ac0.pitch.moment
    models = [replace(own, cm0=-STIFF_CM_ALPHA_PER_RAD * ramp, cm_alpha_per_rad=STIFF_CM_ALPHA_PER_RAD,
                      cm_q_per_rad=own.cm_q_per_rad * f) for f in factors]
    return [QCase(_with_pitch(ac0, m), STIFF_TW, ramp, StickFixed(0.0)) for m in models]


def stiff_limit_rows(factors, solutions) -> pd.DataFrame:
    """As the damping grows, the pitch rate dies out and psi stays at its exit value ramp + 0: the constant-psi
    law. One row per factor (``solutions``: of ``stiff_cases(factors)``): the stick-fixed launch speed and its
    gap to constant psi (relative, signed: below it is negative)."""
    own = load_aircraft(STIFF_AIRCRAFT).pitch.moment
    v_cpsi = solve(QCase(load_aircraft(STIFF_AIRCRAFT), STIFF_TW, STIFF_RAMP_DEG * DEG, ConstantPitch())).v_launch_kt
    rows = []
    for f, sol in zip(factors, solutions, strict=True):
        v = sol.v_launch_kt if sol.feasible else math.nan
        rows.append({"aircraft": STIFF_AIRCRAFT, "tw": STIFF_TW, "ramp_deg": STIFF_RAMP_DEG, "cm_q_factor": f,
                     "cm_q_per_rad": own.cm_q_per_rad * f, "alpha_trim_deg": sol.case.alpha_trim_rad / DEG,
                     "v_launch_kt_q": v, "v_launch_kt_q_constant_psi": v_cpsi,
                     "gap_to_constant_psi": v / v_cpsi - 1, "reason": sol.reason})
    return pd.DataFrame(rows)


@dataclass(frozen=True)
class ShortPeriod:
    """The period (s) between the first two alpha maxima of the Q-domain path and the closed-form short period
    at the Q of their midpoint (frozen speed), and where it was taken."""

    period_path_s: float
    period_closed_s: float
    q_mid: float
    v_mid_kt: float
    damping_ratio: float

    def row(self) -> dict:
        return {"aircraft": SHORT_PERIOD_AIRCRAFT, "tw": SHORT_PERIOD_TW, "ramp_deg": SHORT_PERIOD_RAMP_DEG,
                "cm_alpha_factor": SHORT_PERIOD_STIFFNESS, "q": self.q_mid, "v_kt": self.v_mid_kt,
                "damping_ratio": self.damping_ratio, "period_path_s": self.period_path_s,
                "period_closed_s": self.period_closed_s,
                "period_rel_diff": self.period_path_s / self.period_closed_s - 1}


NO_PERIOD = ShortPeriod(math.nan, math.nan, math.nan, math.nan, math.nan)


def short_period_case() -> QCase:
    """The F-4 with C_ma x ``SHORT_PERIOD_STIFFNESS`` trimmed at ``SHORT_PERIOD_TRIM_DEG`` (a period of about 1 s:
    several cycles before trim), the effector held at 0."""
    ac0 = load_aircraft(SHORT_PERIOD_AIRCRAFT)
    lin = ac0.pitch.moment
    cma = SHORT_PERIOD_STIFFNESS * lin.cm_alpha_per_rad
    ac = _with_pitch(ac0, replace(lin, cm_alpha_per_rad=cma, cm0=-cma * SHORT_PERIOD_TRIM_DEG * DEG))
    return QCase(ac, SHORT_PERIOD_TW, SHORT_PERIOD_RAMP_DEG * DEG, StickFixed(0.0))


def short_period(sol) -> ShortPeriod:
    """The linear model's short period at frozen speed against the oscillation of ``sol`` (the solution of
    ``short_period_case()`` with its path).

    With the speed frozen, alpha' = q - a alpha and I q' = Q W c (C_ma alpha + C_mq q c / 2V), a = g N_alpha / V
    (N_alpha: the normal acceleration's slope in alpha, g per rad): omega_n^2 = -M_a - a M_q and
    2 zeta omega_n = a - M_q, with M_a = Q W c C_ma / I and M_q = Q W c C_mq c / (2 V I). The aircraft leaves the
    ramp at alpha 0 and oscillates about its trim; the period is taken between its first two alpha maxima on the
    Q-domain path (time by quadrature), the closed form at the Q of their midpoint.
    """
    if not sol.feasible:
        return NO_PERIOD
    p, case = sol.path, sol.case
    ac, lin = case.aircraft, case.aircraft.pitch.moment
    q = np.linspace(p.q[0], p.q[-1], SHORT_PERIOD_SAMPLES)
    y = p.dense(q)
    alpha, t = y[:, 1] - y[:, 0], y[:, 4] * case.time_scale_s
    peaks = np.nonzero((alpha[1:-1] > alpha[:-2]) & (alpha[1:-1] >= alpha[2:]))[0] + 1
    if peaks.size < 2:
        return NO_PERIOD
    qm = float(q[(peaks[0] + peaks[1]) // 2])
    a_m = moment_trim_alpha(ac, 0.0)
    v = float(kt_to_fps(case.v_kt(qm)))
    w, c, iyy = case.weight, ac.mean_chord_ft, ac.iyy_slug_ft2
    m_a = qm * w * c * lin.cm_alpha_per_rad / iyy
    m_q = qm * w * c * lin.cm_q_per_rad * c / (2 * v * iyy)
    n_alpha = case.tw * math.cos(a_m + ac.thrust_angle_rad) + float(ac.aero.lift_slope(a_m)) * qm
    a = G0_FT_S2 * n_alpha / v
    wn2, zeta_wn = -m_a - a * m_q, 0.5 * (a - m_q)
    return ShortPeriod(float(t[peaks[1]] - t[peaks[0]]), 2 * math.pi / math.sqrt(wn2 - zeta_wn ** 2), qm,
                       float(case.v_kt(qm)), zeta_wn / math.sqrt(wn2))


def pitch_model_checks(factors=STIFF_FACTORS) -> tuple[pd.DataFrame, ShortPeriod]:
    """The stiff-pitch limit's rows and the short period, their cases solved in one batch (they share the F-4's
    aerodynamics: the batch integrates them side by side, in about the time of the slowest), the launch search
    on the default engine."""
    stiff = stiff_cases(factors)
    sols = solve_batch([*stiff, short_period_case()], record_path=True, engine=pitch_engine())
    return stiff_limit_rows(factors, sols[:-1]), short_period(sols[-1])


LOWEST_THETA_SAMPLES = 401


def _lowest_theta(path) -> tuple[float, float, float]:
    """(Q, theta, alpha) at the lowest theta of a recorded path, from its interpolant between the samples either
    side of the lowest sample (rad)."""
    k = int(np.argmin(path.theta_rad))
    q = np.linspace(path.q[max(k - 1, 0)], path.q[min(k + 1, path.q.size - 1)], LOWEST_THETA_SAMPLES)
    y = path.dense(q)
    j = int(np.argmin(y[:, 0]))
    return float(q[j]), float(y[j, 0]), float(y[j, 1] - y[j, 0])


def moment_balance_rows(family: pd.DataFrame, solutions) -> pd.DataFrame:
    """For each aircraft and ramp where some fixed setting needs more speed than constant psi: the setting
    with the largest excess, and the moment balance that makes it. Constant psi holds psi = ramp, so where its
    theta comes down to 0 (its trim) alpha = ramp; the held setting instead gives C_m(alpha = ramp, delta, 0)
    != 0 there, and the nose moves until the moment balances (alpha near its moment trim). The lift at the
    point where the stick-fixed theta bottoms out is that of its alpha there, and the speed it needs there is
    the one theta = 0 asks for (N = 0); the exit must be fast enough to reach it. ``family``: rows of
    ``pitch_family.family_frame``, ``solutions`` its solutions with their paths, in its order. Angles deg,
    speeds kt."""
    more = family[family["feasible"].astype(bool) & (family["v_launch_kt_q"] > family["v_launch_kt_q_constant_psi"])]
    if more.empty:
        return pd.DataFrame()
    excess = more["v_launch_kt_q"] - more["v_launch_kt_q_constant_psi"]
    rows = []
    for i in excess.groupby([more["aircraft"], more["ramp_deg"]], sort=False).idxmax():
        r, sol = family.loc[i], solutions[family.index.get_loc(i)]
        ac, ramp, delta = sol.case.aircraft, r["ramp_deg"] * DEG, r["elevator_deg"] * DEG
        q_low, theta_low, alpha_low = _lowest_theta(sol.path)
        q_trim_cpsi = float(trim_q(ac.aero, sol.case.tw, ac.thrust_angle_rad, ramp))  # constant psi: alpha = ramp
        rows.append({"aircraft": r["aircraft"], "ramp_deg": r["ramp_deg"], "elevator_deg": r["elevator_deg"],
                     "v_launch_kt_q": sol.v_launch_kt, "v_launch_kt_q_constant_psi": r["v_launch_kt_q_constant_psi"],
                     "cm_at_ramp_alpha": float(ac.pitch.moment.cm(ramp, delta, 0.0)),
                     "alpha_trim_deg": sol.case.alpha_trim_rad / DEG,
                     "alpha_at_min_theta_deg": alpha_low / DEG, "min_theta_deg": theta_low / DEG,
                     "cl_at_min_theta": float(ac.aero.coefficients(alpha_low)[0]),
                     "cl_at_ramp_alpha": float(ac.aero.coefficients(ramp)[0]),
                     "v_at_min_theta_kt": float(sol.case.v_kt(q_low)),
                     "v_trim_kt_constant_psi": float(sol.case.v_kt(q_trim_cpsi))})
    return pd.DataFrame(rows)


def moment_balance_note(rows: pd.DataFrame) -> str:
    """The largest excess of ``moment_balance_rows`` in words and numbers."""
    r = rows.loc[(rows["v_launch_kt_q"] - rows["v_launch_kt_q_constant_psi"]).idxmax()]
    sense = "down" if r["cm_at_ramp_alpha"] < 0 else "up"
    return (f"Where stick fixed needs more speed than constant psi, the moment balance says why. {r['aircraft']}, "
            f"ramp {r['ramp_deg']:g} deg, elevator held at {r['elevator_deg']:.4g} deg: {r['v_launch_kt_q']:.4g} kt "
            f"against {r['v_launch_kt_q_constant_psi']:.4g} kt for constant psi. Constant psi comes down to theta 0 at "
            f"alpha = psi = {r['ramp_deg']:g} deg, C_L {r['cl_at_ramp_alpha']:.4g}; at that alpha the held elevator "
            f"gives C_m = {r['cm_at_ramp_alpha']:+.4g} (nose {sense}), so the nose moves until the moment balances, "
            f"near the moment trim at alpha {r['alpha_trim_deg']:.4g} deg. Where its theta stops falling (at "
            f"{r['min_theta_deg']:.2g} deg, N = 0) it flies at alpha {r['alpha_at_min_theta_deg']:.4g} deg, C_L "
            f"{r['cl_at_min_theta']:.4g}, and lift balances weight only at {r['v_at_min_theta_kt']:.4g} kt, against "
            f"{r['v_trim_kt_constant_psi']:.4g} kt for constant psi: the path accelerates from the exit to that "
            "point, so its exit speed must be higher too.")


def best_note(best: pd.DataFrame, searched: bool = True) -> str:
    """What bounds each best setting of ``pitch_family.best_frame`` (the effector's travel; a setting 1 deg more
    nose-up that does not fly: its trim is past the stall or its path overshoots it; or neither: an interior
    optimum), which ideal laws it beats, and which aircraft have no setting that flies. ``searched`` False: the
    rows are the lowest of a grid (``grid_best_frame``), and nothing is said of what bounds them."""
    parts = []
    for r in best.itertuples():
        where = f"{r.aircraft} {r.ramp_deg:g} deg"
        if not np.isfinite(r.v_launch_kt_q):
            parts.append(f"{where}: no setting flies ({r.reason})")
            continue
        ac = load_aircraft(r.aircraft)
        eff, delta = ac.pitch.effector, r.best_elevator_deg * DEG
        nose_up = -1.0 if float(ac.pitch.moment.cm_delta(r.alpha_trim_deg * DEG, delta)) < 0 else 1.0  # d delta
        at_travel = min(abs(delta - eff.delta_min_rad), abs(delta - eff.delta_max_rad)) < 1e-9
        rise_up = getattr(r, "launch_rise_1deg_below_kt" if nose_up < 0 else "launch_rise_1deg_above_kt", math.nan)
        trim = f"moment trim {r.alpha_trim_deg:.4g} deg, stall {ac.alpha_stall_rad / DEG:.4g} deg"
        bound = (f"lowest of the grid at {r.best_elevator_deg:.4g} deg ({trim})" if not searched
                 else f"at the end of the effector's travel ({trim})" if at_travel
                 else f"1 deg more nose-up does not fly ({trim})" if not np.isfinite(rise_up)
                 else f"an interior optimum ({trim})")
        beats = [name for name, v in (("constant psi", r.v_launch_kt_q_constant_psi),
                                      ("optimum alpha", r.v_launch_kt_q_optimum_alpha)) if r.v_launch_kt_q < v]
        parts.append(f"{where}: {bound}; {'below ' + ' and '.join(beats) if beats else 'above both ideal laws'}")
    return ("What bounds the best fixed setting, and which ideal laws it beats: " + "; ".join(parts) + ". A best "
            "setting bounded by the stall is only as good as the stall margin the operator accepts (these use the "
            "aircraft files' stall limits).")
