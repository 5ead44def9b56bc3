"""One vocabulary: every JSON key and CSV column the project writes, with its unit and meaning.

Every command's JSON, every CSV file and every table of the report uses these names; the README's
vocabulary table is this table (tests/test_vocabulary.py holds the two together and checks that every key
a command writes is here). A name carries its unit (``_kt``, ``_deg``, ``_ft``, ``_s``, ``_lb``, ``_g``);
speeds are true airspeeds. ``decimals``: how tables for people show the quantity (files keep full precision).
"""

from dataclasses import dataclass

TRUE_AIRSPEED = "true airspeed"


@dataclass(frozen=True)
class Term:
    key: str
    unit: str
    meaning: str
    header: str  # a table header for people: words and the unit


UNIT_FORMATS = {"kt": "{:.2f}", "deg": "{:.3f}", "deg/s": "{:.3f}", "ft": "{:,.1f}", "s": "{:.2f}",
                "lb": "{:,.0f}",
                "g": "{:.3f}", "slug/ft^3": "{:.7f}", "C": "{:.1f}", "-": "{:.4g}", "rad": "{:.4f}", "runs": "{:,.0f}",
                "slug ft^2": "{:,.0f}", "runs/s": "{:,.0f}", "in": "{:.2f}", "ft/s^2": "{:.4f}", "lb/ft^2": "{:.1f}",
                "psf": "{:.1f}"}
"""How a table shows a quantity of each unit (fixed decimals per quantity; four significant figures for
numbers without a unit)."""


def _terms(rows):
    out = {}
    for key, unit, meaning, header in rows:
        if key in out:
            raise ValueError(f"vocabulary: {key} twice")
        out[key] = Term(key, unit, meaning, header)
    return out


TERMS = _terms([
    # the case (inputs, echoed by every command)
    ("aircraft", "", "aircraft name (or its file's name)", "aircraft"),
    ("law", "", "the law after the ramp: constant-psi or optimum-alpha (angle of attack), stick-fixed or scheduled "
                "(the effector, flown by the pitching moment)", "law"),
    ("controller", "", "pitch control in the time domain: default (dynamic inversion with the effector's limits), "
                       "ideal (the law flown exactly) or held-effector (none: the laws that set the effector)",
     "controller"),
    ("tw", "-", "thrust/weight at the ramp exit", "T/W"),
    ("ramp_deg", "deg", "ramp exit angle = flight-path angle theta at the exit", "ramp (deg)"),
    ("psi_deg", "deg", "pitch attitude psi = theta + alpha", "psi (deg)"),
    ("alpha_max_deg", "deg", "optimum alpha: the alpha limit", "alpha max (deg)"),
    ("alpha_trim_deg", "deg", "alpha at the trim point", "alpha trim (deg)"),
    ("weight_lb", "lb", "aircraft weight", "weight (lb)"),
    ("altitude_ft", "ft", "pressure altitude of the ramp exit", "altitude (ft)"),
    ("temp_offset_c", "C", "temperature offset from ISA", "ISA offset (C)"),
    ("density_slug_ft3", "slug/ft^3", "air density", "air density (slug/ft^3)"),
    ("integrator", "", "time-domain integrator: rk4 (fixed step) or dop853 (adaptive reference)", "integrator"),
    ("engine", "", "RK4 engine: compiled (the numba kernel) or numpy (the reference)", "engine"),
    ("dt_s", "s", "RK4 step", "step (s)"),
    ("t_max_s", "s", "end of simulated time", "end of time (s)"),
    ("exit_height_ft", "ft", "height of the ramp exit above the surface (coming down to it is an impact)",
     "exit height (ft)"),
    ("alpha_exit_deg", "deg", "alpha at the ramp exit", "alpha at exit (deg)"),
    ("q_exit_deg_s", "deg/s", "pitch rate at the ramp exit", "pitch rate at exit (deg/s)"),
    ("thrust_model", "", "constant thrust (the report) or the aircraft file's thrust table against airspeed",
     "thrust model"),
    ("max_sink_ft", "ft", "height loss allowed below the highest point reached (0: theta never below zero)",
     "sink allowed (ft)"),
    ("sink_ft", "ft", "height lost below the highest point reached so far: a fly-out's, or the Q-domain launch "
                "path's (a law that sets the effector, with a sink allowed: equal to max_sink_ft, or less where "
                "the surface decides)", "sink (ft)"),
    ("stall_alpha_deg", "deg", "stall alpha of the aircraft", "stall alpha (deg)"),
    ("method", "", "launch-speed method: q (Q domain, exact) or time (time-domain search)", "method"),
    ("rows", "", "the rows of a result that is a table (a family: one row a member)", "rows"),
    ("inputs", "", "the command's inputs, defaults filled in (the keys of this table, degrees)", "inputs"),
    ("thrust_error_sigma", "-", "input: 1-sigma thrust error, fraction", "thrust error sigma"),
    ("weight_error_sigma", "-", "input: 1-sigma weight error, fraction", "weight error sigma"),
    ("speed_error_sigma_kt", "kt", "input: 1-sigma exit-speed error", "speed error sigma (kt)"),
    ("temp_offset_sigma_c", "C", "input: 1-sigma temperature error", "temperature error sigma (C)"),
    ("vary", "", "input: the quantity a family varies (tw, ramp, or for stick fixed elevator or q-exit)", "varied"),
    ("values", "", "input: the family's values (T/W; ramp or elevator in deg; q-exit in deg/s)", "values"),
    ("csv", "", "input: the CSV file written", "csv"), ("plot", "", "input: the figure written", "plot"),
    ("verbose", "", "input: JSBSim prints its messages", "verbose"),
    # Q-domain solution
    ("feasible", "", "the Q domain has a launch speed for this case", "feasible"),
    ("reason", "", "why a case has no launch speed", "reason"),
    ("level_at_launch", "", "the aircraft is already trimmed at the launch point", "level at launch"),
    ("q_launch", "-", "nondimensional dynamic pressure Q = rho V^2 S / (2 W) at the launch point", "Q at launch"),
    ("q_trim", "-", "Q at the trim point (level flight at alpha trim)", "Q at trim"),
    ("v_launch_kt_q", "kt", "launch speed from the Q domain: the smallest ramp-exit speed whose theta never goes "
                            "below zero (true airspeed)", "launch speed, Q domain (kt)"),
    ("v_launch_kt_sim", "kt", "launch speed from the time-domain simulator with the stated controller",
     "launch speed, time domain (kt)"),
    ("v_launch_kt_jsbsim", "kt", "launch speed from JSBSim flying the same case", "launch speed, JSBSim (kt)"),
    ("v_trim_kt", "kt", "trim speed (true airspeed)", "trim speed (kt)"),
    ("alpha_launch_deg", "deg", "alpha at the launch point", "alpha at launch (deg)"),
    ("accel_along_g", "g", "acceleration along the flight path", "along-path accel (g)"),
    ("accel_normal_g", "g", "acceleration normal to the flight path", "normal accel (g)"),
    ("dtheta_dq", "rad", "d theta / d Q at the point (rad per unit Q)", "dtheta/dQ (rad)"),
    ("distance_to_trim_ft", "ft", "distance along the path from the launch point to trim", "to trim, path (ft)"),
    ("horizontal_distance_to_trim_ft", "ft", "horizontal distance to trim", "to trim, horizontal (ft)"),
    ("height_gain_ft", "ft", "height gained from the launch point to trim", "height gain (ft)"),
    ("time_to_trim_s", "s", "time from the launch point to trim", "to trim (s)"),
    # path columns (Q-domain path and time history)
    ("q", "-", "input: an effector schedule's Q column (q,delta_deg)", "Q"),
    ("v_kt", "kt", "true airspeed", "airspeed (kt)"),
    ("theta_deg", "deg", "flight-path (climb) angle", "theta (deg)"),
    ("alpha_deg", "deg", "angle of attack", "alpha (deg)"),
    ("t_s", "s", "time from the ramp exit", "time (s)"),
    ("distance_ft", "ft", "distance along the path", "distance (ft)"),
    ("x_ft", "ft", "horizontal distance from the ramp exit", "x (ft)"),
    ("height_ft", "ft", "input: a ramp profile table's height above the ramp's start (distance_ft,height_ft)",
     "height (ft)"),
    ("h_ft", "ft", "height above the ramp exit", "height (ft)"),
    ("level_flight", "", "the path point is the trim point", "level flight"),
    ("q_deg_s", "deg/s", "pitch rate", "pitch rate (deg/s)"),
    ("q_nd", "-", "nondimensional dynamic pressure Q at the path or time point", "Q"),
    ("nz_g", "g", "load factor", "load factor (g)"),
    ("delta_deg", "deg", "effector (elevator) position, + trailing edge down", "effector (deg)"),
    ("delta_cmd_deg", "deg", "effector command", "effector command (deg)"),
    ("saturated", "", "the effector is at its travel or rate limit", "saturated"),
    # fly-out metrics
    ("v_exit_kt", "kt", "airspeed at the ramp exit (true airspeed)", "exit speed (kt)"),
    ("outcome", "", "flyaway, sink, impact, stall, timeout or diverged: the criterion that decided the fly-out",
     "outcome"),
    ("min_theta_deg", "deg", "lowest flight-path angle after the exit", "min theta (deg)"),
    ("drop_below_exit_ft", "ft", "lowest point below the ramp exit", "below exit (ft)"),
    ("max_alpha_deg", "deg", "highest alpha", "max alpha (deg)"),
    ("max_nz_g", "g", "highest load factor", "max load factor (g)"),
    ("t_trim_s", "s", "time to the trim speed", "to trim (s)"),
    ("x_trim_ft", "ft", "horizontal distance to the trim speed", "to trim (ft)"),
    ("t_end_s", "s", "time the fly-out was decided", "end (s)"),
    ("saturation_s", "s", "time the effector spent at a limit", "effector saturated (s)"),
    ("found", "", "the search found a launch speed", "found"),
    # optimal control (skijump optimal)
    ("v_launch_kt_optimal", "kt", "least ramp-exit speed over every effector history within the effector's travel "
                                  "and rate limits (optimal control, CasADi + IPOPT)",
     "launch speed, optimal control (kt)"),
    ("v_launch_kt_q_optimum_alpha", "kt", "the report's bound: the Q-domain optimum-alpha launch speed (unlimited "
                                          "pitch authority), same alpha limit",
     "optimum alpha, Q domain: the bound (kt)"),
    ("v_launch_kt_controller", "kt", "time-domain launch speed of the default controller flying the optimum-alpha law",
     "launch speed, default controller (kt)"),
    ("v_launch_kt_constant_psi", "kt", "time-domain launch speed of the default controller flying constant psi = ramp",
     "launch speed, constant psi (kt)"),
    ("v_launch_kt_reference_following", "kt", "time-domain launch speed of the reference-following controller on the "
                                              "optimal trajectory (its effector history fed forward + attitude "
                                              "feedback)", "launch speed, reference following (kt)"),
    ("q_launch_optimal", "-", "Q at the optimal-control launch speed", "Q at launch, optimal"),
    ("controller_max_alpha_deg", "deg", "largest alpha of the default controller's fly-out at its launch speed",
     "controller's max alpha (deg)"),
    ("reachable_share_of_bound", "-", "share of the gap between the default controller and the Q-domain bound that "
                                      "optimal control closes (1: all)", "share of the gap closed"),
    ("solver_status", "", "IPOPT's return status in words (only 'solve succeeded' is an answer)", "solver status"),
    ("iterations", "-", "IPOPT iterations", "iterations"),
    ("solve_time_s", "s", "wall time of the IPOPT solve", "solve time (s)"),
    ("nodes", "-", "mesh intervals of the collocation (3 Radau points each)", "mesh intervals"),
    ("collocation_degree", "-", "Radau collocation points per mesh interval", "collocation degree"),
    ("t_final_s", "s", "optimal control: time from the ramp exit to the end condition (the trim speed)",
     "final time (s)"),
    ("delta_rate_deg_s", "deg/s", "effector rate (the optimal control's control, constant over a mesh interval)",
     "effector rate (deg/s)"),
    ("bracket_kt", "kt", "the search's final bracket [fails, flies] (true airspeed)", "bracket (kt)"),
    ("flyouts", "runs", "fly-outs the search flew", "fly-outs"),
    ("faster_exits", "", "qsolve, launch-speed, margin (its nominal run): exits faster than the launch speed "
                         "flown with the same law, controller (the Q domain's: ideal) and criterion, to check "
                         "that they pass too",
     "faster exits"),
    ("checked", "runs", "faster exits flown (evenly spaced)", "checked"),
    ("v_exit_kt_low", "kt", "the slowest faster exit flown (true airspeed)", "slowest checked (kt)"),
    ("v_exit_kt_high", "kt", "the fastest faster exit flown (true airspeed)", "fastest checked (kt)"),
    ("all_fly_away", "", "every faster exit flown passes the launch-speed criterion", "all fly away"),
    ("failing", "runs", "faster exits that fail the launch-speed criterion", "failing"),
    ("v_fail_kt_low", "kt", "the slowest failing faster exit (true airspeed; null: none fails)",
     "slowest failing (kt)"),
    ("v_fail_kt_high", "kt", "the fastest failing faster exit (true airspeed; null: none fails): every exit "
                             "flown above it passes", "fastest failing (kt)"),
    ("failing_outcomes", "runs", "failing faster exits by outcome", "failing by outcome"),
    # Monte Carlo and margin
    ("run", "", "run index (with the seed it fixes the run's errors)", "run"),
    ("seed", "", "random seed", "seed"),
    ("runs", "runs", "number of runs", "runs"),
    ("workers", "", "local worker processes", "workers"),
    ("scheduler", "", "Dask scheduler address", "scheduler"),
    ("chunk_runs", "runs", "runs per unit of work (does not change results)", "runs per chunk"),
    ("thrust_error", "-", "a run's thrust error, fraction of the nominal", "thrust error (fraction)"),
    ("weight_error", "-", "a run's weight error, fraction of the nominal", "weight error (fraction)"),
    ("speed_error_kt", "kt", "a run's exit-speed error", "exit-speed error (kt)"),
    ("temp_error_c", "C", "a run's temperature error", "temperature error (C)"),
    ("errors_1sigma", "", "1-sigma of each error (thrust and weight as fractions, speed kt, temperature C)",
     "errors (1 sigma)"),
    ("failed", "", "the run did not fly away", "failed"),
    ("failures", "runs", "runs that did not fly away", "failures"),
    ("p_fail", "-", "failure probability (share of runs that fail)", "p_fail"),
    ("ci_low", "-", "lower end of the 95 % interval of p_fail", "95 % low"),
    ("ci_high", "-", "upper end of the 95 % interval of p_fail", "95 % high"),
    ("ci_method", "", "how the interval is computed (Wilson score)", "interval"),
    ("outcomes", "runs", "runs by outcome", "outcomes"),
    ("flyaway", "runs", "runs that flew away", "flyaway"),
    ("sink", "runs", "runs that lost more height than allowed", "sink"),
    ("impact", "runs", "runs that came down to the surface", "impact"),
    ("stall", "runs", "runs that passed the stall alpha", "stall"),
    ("timeout", "runs", "runs not complete by the end of time", "timeout"),
    ("diverged", "runs", "runs whose state stopped being finite", "diverged"),
    ("percentiles", "", "percentiles (p1 ... p99) of each run metric, in its unit", "percentiles"),
    ("p1", "", "1st percentile", "p1"), ("p5", "", "5th percentile", "p5"), ("p50", "", "median", "p50"),
    ("p90", "", "90th percentile", "p90"), ("p95", "", "95th percentile", "p95"),
    ("p99", "", "99th percentile", "p99"),
    ("sensitivity", "", "what drives the failures: one row per error", "sensitivity"),
    ("error", "", "an error's name", "error"),
    ("sigma", "", "its 1 sigma, in its unit", "1 sigma"),
    ("corr_with_failure", "-", "correlation of the error with failure", "corr. with failure"),
    ("mean_z_of_failures", "-", "mean of the error over the failed runs, in sigmas", "mean of failures (sigma)"),
    ("p_fail_lowest_tenth", "-", "p_fail of the runs with the lowest tenth of this error", "p_fail, lowest 10 %"),
    ("p_fail_highest_tenth", "-", "p_fail of the runs with the highest tenth of this error",
     "p_fail, highest 10 %"),
    ("share", "-", "its share of the failures explained", "share"),
    ("elapsed_s", "s", "wall time", "wall time (s)"),
    ("runs_per_s", "runs/s", "runs flown per second of wall time", "runs/s"),
    ("out", "", "the file every run was written to", "out"),
    ("v_exit_kt_nominal", "kt", "nominal exit speed of the study (true airspeed)", "nominal exit speed (kt)"),
    ("margin_kt", "kt", "exit speed above the Q-domain launch speed", "margin (kt)"),
    ("p_fail_target", "-", "allowed failure probability (met by the 95 % upper bound)", "p_fail target"),
    ("p_fail_at_margin", "-", "p_fail of the runs at the margin found", "p_fail at the margin"),
    ("p_fail_at_zero_margin", "-", "p_fail at the Q-domain launch speed", "p_fail at zero margin"),
    ("never_fly", "runs", "runs that fail at any exit speed up to the search limit", "never fly"),
    ("critical_margin_kt", "kt", "the margin a run needs", "critical margin (kt)"),
    ("critical_margin_percentiles_kt", "kt", "percentiles of the critical margin", "critical margin (kt)"),
    ("v_needed_kt", "kt", "exit speed a run needs (its launch speed)", "speed needed (kt)"),
    # JSBSim cross-check
    ("stock", "", "JSBSim's shipped f16 instead of a generated model", "stock f16"),
    ("jsbsim_dt_s", "s", "JSBSim's step", "JSBSim step (s)"),
    ("jsbsim_rotation_integrator", "", "JSBSim's integrator of the angular rates and the attitude: euler (its "
                                       "default, rectangular) or ab2 (Adams-Bashforth 2)",
     "JSBSim rotation integrator"),
    ("max_dtheta_deg", "deg", "largest |theta difference| between the two fly-outs at the same exit speed",
     "max |d theta| (deg)"),
    ("max_dv_kt", "kt", "largest |airspeed difference|", "max |d V| (kt)"),
    ("max_dh_ft", "ft", "largest |height difference|", "max |d h| (ft)"),
    ("max_dalpha_deg", "deg", "largest |alpha difference|", "max |d alpha| (deg)"),
    ("max_dpsi_deg", "deg", "largest |pitch-attitude difference|", "max |d psi| (deg)"),
    ("compared_until_s", "s", "the fly-outs are compared up to this time", "compared until (s)"),
    ("launch_rel_diff_jsbsim_vs_sim", "-", "JSBSim's launch speed over the simulator's, minus 1",
     "JSBSim / sim - 1"),
    ("launch_rel_diff_jsbsim_vs_q", "-", "JSBSim's launch speed over the Q domain's, minus 1", "JSBSim / Q - 1"),
    ("dt_study", "", "the cross-check at JSBSim's step and at half of it", "step study"),
    ("observed_order", "-", "observed order of each difference in JSBSim's step", "observed order"),
    ("v_launch_kt_jsbsim_dt0", "kt", "JSBSim's launch speed extrapolated to a zero step", "JSBSim at step 0 (kt)"),
    ("launch_rel_diff_jsbsim_dt0_vs_sim", "-", "that over the simulator's, minus 1", "JSBSim(step 0) / sim - 1"),
    ("launch_rel_diff_vs_sim", "-", "JSBSim's launch speed at this step over the simulator's, minus 1",
     "JSBSim / sim - 1"),
    ("min_theta_deg_at_v_sim", "deg", "JSBSim's lowest theta at the simulator's launch speed",
     "JSBSim min theta at the sim's speed (deg)"),
    ("jsbsim", "", "JSBSim's settings: step, planet, gravity, density, integrators, model, version", "JSBSim"),
    ("world", "", "launch speed on JSBSim's Earth-sized sphere and in its standard atmosphere", "world"),
    ("gap", "kt", "stock f16: the launch-speed gap between JSBSim and the Q domain by source", "gap (kt)"),
    ("v_launch_kt_q_clean", "kt", "stock f16: Q-domain launch speed with the elevator-0 polar",
     "Q domain, elevator 0 (kt)"),
    ("v_launch_kt_sim_constant_thrust", "kt", "stock f16: simulator at constant thrust", "sim, constant thrust (kt)"),
    ("v_launch_kt_jsbsim_constant_thrust", "kt", "stock f16: JSBSim with thrust servoed constant",
     "JSBSim, constant thrust (kt)"),
    ("v_launch_kt_jsbsim_exact_hold", "kt", "stock f16: JSBSim with the attitude held exactly",
     "JSBSim, exact hold (kt)"),
    ("v_launch_kt_jsbsim_half_dt", "kt", "JSBSim at half its step", "JSBSim, half step (kt)"),
    ("shipped_weight_lb", "lb", "stock f16: its weight as shipped", "shipped weight (lb)"),
    ("weight_added_as", "", "stock f16: how the weight was added", "weight added as"),
    ("cg_in", "in", "stock f16: centre of gravity (x, y, z) in JSBSim's structural frame", "CG (in)"),
    ("iyy_slug_ft2", "slug ft^2", "pitch moment of inertia", "Iyy (slug ft^2)"),
    ("planet", "", "JSBSim's world: flat (a sphere of 100 Earth radii) or earth", "planet"),
    ("gravity_ft_s2", "ft/s^2", "gravity", "g (ft/s^2)"),
    ("extraction", "", "stock f16: aerodynamics and thrust read from JSBSim at the launch speed", "extraction"),
    ("flight", "", "stock f16: how the attitude hold flew (errors, elevator, thrust, flap switching)", "flight"),
    # the ground run (skijump rollup)
    ("deck_height_ft", "ft", "rollup: height of the deck (the ramp's foot) above the surface", "deck height (ft)"),
    ("deck_run_ft", "ft", "rollup: deck run from the main wheels at brake release to the ramp's start",
     "deck run (ft)"),
    ("elevator_deg", "deg", "effector setting held (+ trailing edge down)", "elevator (deg)"),
    ("find_deck_run", "", "input: search the shortest deck run that flies out", "find deck run"),
    ("deck_run_min_ft", "ft", "rollup --find-deck-run: the shortest deck run that flies out (the bracket's upper end)",
     "shortest deck run (ft)"),
    ("bracket_ft", "ft", "rollup --find-deck-run: the final bracket of the shortest deck run (fails, flies out)",
     "bracket (ft)"),
    ("rollups", "runs", "rollup --find-deck-run: the ground runs and fly-outs flown by the search", "rollups flown"),
    ("elevator_schedule", "", "input: scheduled law: the CSV file of the effector against Q (q,delta_deg)",
     "elevator schedule"),
    ("elevator_best_bracket_deg", "deg", "--elevator-deg best: the final bracket of the best setting",
     "best setting bracket (deg)"),
    ("elevator_search_cases", "runs", "--elevator-deg best: the settings solved by the search", "settings solved"),
    ("elevator_trimmable_deg", "deg", "--elevator-deg best: the settings with a moment trim below the stall",
     "trimmable settings (deg)"),
    ("launch_rise_1deg_above_kt", "kt", "how much the launch speed rises 1 deg above the best setting (how flat the "
                                        "optimum is; none where that is outside the trimmable range)",
     "rise 1 deg above (kt)"),
    ("launch_rise_1deg_below_kt", "kt", "how much it rises 1 deg below the best setting", "rise 1 deg below (kt)"),
    # the report's stick-fixed section (validation/report/stick_fixed.py)
    ("best_elevator_deg", "deg", "the fixed setting with the lowest launch speed (--elevator-deg best)",
     "best elevator (deg)"),
    ("v_launch_kt_q_constant_psi", "kt", "Q-domain launch speed of the constant-psi law (psi = the ramp angle), same "
                                         "case", "constant psi, Q domain (kt)"),
    ("launch_rel_diff_sim_vs_q", "-", "the simulator's launch speed over the Q domain's, minus 1", "sim / Q - 1"),
    ("min_theta_deg_below", "deg", "the RK4 fly-out just below the Q-domain launch speed: its lowest theta",
     "min theta, just below (deg)"),
    ("min_theta_deg_above", "deg", "the RK4 fly-out just above it: its lowest theta", "min theta, just above (deg)"),
    ("completes_above", "", "the RK4 fly-out just above the Q-domain launch speed flies out", "flies out above"),
    ("time_to_trim_s_sim", "s", "the simulator's time from the exit to trim", "to trim, sim (s)"),
    ("time_rel_diff_sim_vs_q", "-", "the simulator's time to trim over the Q domain's, minus 1",
     "sim / Q - 1, time to trim"),
    ("cm_q_factor", "-", "stiff-pitch limit: the model's C_mq over the aircraft's own", "C_mq factor"),
    ("cm_q_per_rad", "-", "pitch damping C_mq of the model, per unit qhat = q c / 2V", "C_mq (per qhat)"),
    ("gap_to_constant_psi", "-", "stick-fixed launch speed over constant psi's, minus 1",
     "stick fixed / constant psi - 1"),
    ("cm_alpha_factor", "-", "short period: the model's C_m_alpha over the aircraft's own", "C_m_alpha factor"),
    ("damping_ratio", "-", "short period: damping ratio of the frozen-speed linear model", "damping ratio"),
    ("period_path_s", "s", "short period: time between the first two alpha maxima of the Q-domain path",
     "period, Q-domain path (s)"),
    ("period_closed_s", "s", "short period in closed form at frozen speed (the Q of those maxima's midpoint)",
     "period, closed form (s)"),
    ("period_rel_diff", "-", "path period over the closed form's, minus 1", "path / closed form - 1"),
    ("cm_at_ramp_alpha", "-", "C_m at alpha = the ramp angle, the held setting, no pitch rate (where constant psi's "
                              "theta reaches 0)", "C_m at alpha = ramp"),
    ("alpha_at_min_theta_deg", "deg", "stick fixed at its launch speed: alpha where theta is lowest",
     "alpha at lowest theta (deg)"),
    ("cl_at_min_theta", "-", "lift coefficient there", "C_L at lowest theta"),
    ("cl_at_ramp_alpha", "-", "lift coefficient at alpha = the ramp angle", "C_L at alpha = ramp"),
    ("v_at_min_theta_kt", "kt", "stick fixed at its launch speed: the speed where theta is lowest",
     "speed at lowest theta (kt)"),
    ("v_trim_kt_constant_psi", "kt", "trim speed of constant psi (where its theta reaches 0)",
     "trim speed, constant psi (kt)"),
    ("psi_launch_deg", "deg", "pitch attitude at the launch point", "psi at launch (deg)"),
    ("elevator_trim_deg", "deg", "the effector setting that trims: scheduled law, the schedule's last setting; stock "
                                 "f16, one per alpha of the extracted polar", "trim elevator (deg)"),
    ("ramp_profile", "", "rollup: arc, or the path of a (distance, height) profile", "ramp profile"),
    ("ramp_source", "", "rollup: where the ramp profile comes from", "ramp source"),
    ("radius_ft", "ft", "rollup: the arc's radius", "radius (ft)"),
    ("ramp_length_ft", "ft", "rollup: the ramp's length along the deck", "ramp length (ft)"),
    ("ramp_height_ft", "ft", "rollup: the ramp's height at its exit above the deck", "ramp height (ft)"),
    ("ground_end", "", "rollup: how the ground run ended: exit (the last wheel left the ramp), lifted, stopped, "
                       "timeout", "ground run ended"),
    ("t_ground_s", "s", "rollup: time from brake release to the last wheel off the ramp", "ground run (s)"),
    ("x_exit_ft", "ft", "rollup: distance from brake release to the exit", "to the exit (ft)"),
    ("h_exit_ft", "ft", "rollup: CG height at the exit above the deck", "CG height at exit (ft)"),
    ("theta_exit_deg", "deg", "flight-path angle at the exit", "theta at exit (deg)"),
    ("psi_exit_deg", "deg", "pitch attitude at the exit", "psi at exit (deg)"),
    ("static_nose_load_lb", "lb", "nose gear load at rest", "nose static load (lb)"),
    ("static_main_load_lb", "lb", "main gear load at rest (all main struts)", "main static load (lb)"),
    ("peak_nose_load_lb", "lb", "highest nose gear load on the run", "peak nose load (lb)"),
    ("peak_main_load_lb", "lb", "highest main gear load on the run", "peak main load (lb)"),
    ("peak_load_ratio_nose", "-", "peak nose load over its static load", "peak nose / static"),
    ("peak_load_ratio_main", "-", "peak main load over its static load", "peak main / static"),
    ("peak_nose_ramp_ft", "ft", "where on the ramp (distance from its start) the nose load peaks",
     "nose peak at (ft)"),
    ("peak_main_ramp_ft", "ft", "where on the ramp the main load peaks", "main peak at (ft)"),
    ("peak_nose_t_s", "s", "when the nose load peaks", "nose peak at (s)"),
    ("peak_main_t_s", "s", "when the main load peaks", "main peak at (s)"),
    ("max_nose_stroke_ft", "ft", "largest nose strut stroke", "nose stroke (ft)"),
    ("max_main_stroke_ft", "ft", "largest main strut stroke", "main stroke (ft)"),
    ("nose_bottomed", "", "the nose oleo reached its full stroke", "nose bottomed"),
    ("main_bottomed", "", "the main oleo reached its full stroke", "main bottomed"),
    ("flyout_drop_below_exit_ft", "ft", "the fly-out after the ramp: lowest point below the exit",
     "fly-out below exit (ft)"),
    ("flyout_max_alpha_deg", "deg", "the fly-out: highest alpha", "fly-out max alpha (deg)"),
    ("flyout_max_nz_g", "g", "the fly-out: highest load factor", "fly-out max load factor (g)"),
    ("flyout_sink_ft", "ft", "the fly-out: height lost", "fly-out sink (ft)"),
    ("flyout_min_theta_deg", "deg", "the fly-out: lowest theta", "fly-out min theta (deg)"),
    ("flyout_saturation_s", "s", "the fly-out: time the effector spent at a limit", "fly-out saturated (s)"),
    ("flyout_t_end_s", "s", "the fly-out: time it was decided", "fly-out end (s)"),
    ("flyout_t_trim_s", "s", "the fly-out: time to the trim speed", "fly-out to trim (s)"),
    ("flyout_x_trim_ft", "ft", "the fly-out: horizontal distance to the trim speed", "fly-out to trim (ft)"),
    ("phase", "", "rollup history: ground (deck and ramp, on the gear) or flyout", "phase"),
    ("nose_x_ft", "ft", "rollup history: the nose wheel's distance from brake release", "nose wheel x (ft)"),
    ("main_x_ft", "ft", "rollup history: the main wheels' distance from brake release", "main wheels x (ft)"),
    ("nose_load_lb", "lb", "rollup history: nose gear load", "nose load (lb)"),
    ("main_load_lb", "lb", "rollup history: main gear load", "main load (lb)"),
    ("nose_load_ratio", "-", "rollup history: nose load over its static load", "nose / static"),
    ("main_load_ratio", "-", "rollup history: main load over its static load", "main / static"),
    ("nose_stroke_ft", "ft", "rollup history: nose strut stroke", "nose stroke (ft)"),
    ("main_stroke_ft", "ft", "rollup history: main strut stroke", "main stroke (ft)"),
    ("energy_ft_lb", "ft lb", "rollup history: kinetic plus potential plus strut energy", "energy (ft lb)"),
    ("item", "", "what a row is", "item"),
    # the cross-validation report's tables
    ("section", "", "report: the section a check belongs to", "section"),
    ("check", "", "report: what a check compares, in words", "check"),
    ("value", "", "report: the measured value of a check, in its unit", "value"),
    ("allowed", "", "report: the range a check's value must be in", "allowed"),
    ("unit", "", "the unit of a row's value", "unit"),
    ("result", "", "report: pass, 'differs, explained' or FAIL", "result"),
    ("explanation", "", "report: why a known disagreement with the report is not a failure", "explanation"),
    ("key", "", "report: a check's or a number's identifier", "key"),
    ("where", "", "report: where in the report a number is stated", "where in the report"),
    ("quantity", "", "report: what a number is", "quantity"),
    ("report", "", "report: the report's value", "report's value"),
    ("reading_precision", "", "report: how precisely the report's value can be read off its plot",
     "reading precision"),
    ("solver", "", "report: the solver's value", "solver's value"),
    ("difference", "", "report: solver minus the report", "solver - report"),
    ("verdict", "", "report: agrees, or differs (with the explanation)", "verdict"),
    ("v_launch_kt_ideal", "kt", "launch speed, time domain, ideal controller", "launch speed, ideal (kt)"),
    ("v_launch_kt_default", "kt", "launch speed, time domain, default controller", "launch speed, default (kt)"),
    ("gap_ideal", "-", "time domain (ideal controller) over the Q domain, minus 1", "ideal / Q - 1"),
    ("gap_default", "-", "time domain (default controller) over the Q domain, minus 1", "default / Q - 1"),
    ("q_min_on_path", "-", "lowest Q along the path (below Q at launch: the aircraft decelerates first)",
     "lowest Q on the path"),
    ("accel_along_g_at_launch", "g", "along-path acceleration at the launch point", "along accel at launch (g)"),
    ("max_dtheta_deg_half_dt", "deg", "max |theta difference| at half JSBSim's step", "max |d theta|, half step (deg)"),
    ("jsbsim_theta_error_deg", "deg", "JSBSim's own theta error at its step, from its run at half the step",
     "JSBSim's own theta error (deg)"),
    ("earth_sphere_shift_rel", "-", "launch speed on JSBSim's Earth sphere over the flat world's, minus 1",
     "Earth sphere shift"),
    ("earth_sphere_shift_rel_predicted_from_g", "-", "that shift predicted by the Q domain from the gravity",
     "Earth sphere shift, predicted"),
    ("standard_atmosphere_shift_rel", "-", "launch speed in JSBSim's standard atmosphere over constant density, "
                                           "minus 1", "standard atmosphere shift"),
    ("margin_kt_for_p_fail", "kt", "margin for the target failure probability", "margin for the target (kt)"),
    ("ci_high_at_margin", "-", "upper end of the 95 % interval of p_fail at that margin", "95 % high at the margin"),
    ("p_fail_flown_at_margin", "-", "p_fail of the same runs flown at that margin", "p_fail flown at the margin"),
    ("p_fail_fresh_seed", "-", "p_fail of fresh runs (another seed) flown at that margin", "p_fail, fresh runs"),
    ("ci_fresh_seed_low", "-", "lower end of their 95 % interval", "fresh runs: 95 % low"),
    ("ci_fresh_seed_high", "-", "upper end of their 95 % interval", "fresh runs: 95 % high"),
    ("p_fail_at_0_kt_margin", "-", "p_fail at zero margin", "p_fail at 0 kt"),
    ("p_fail_at_2.5_kt_margin", "-", "p_fail at 2.5 kt margin", "p_fail at 2.5 kt"),
    ("p_fail_at_5_kt_margin", "-", "p_fail at 5 kt margin", "p_fail at 5 kt"),
    ("p_fail_at_10_kt_margin", "-", "p_fail at 10 kt margin", "p_fail at 10 kt"),
    ("launch_speed_kt", "kt", "a launch speed (true airspeed)", "launch speed (kt)"),
    ("gap_component_kt", "kt", "a component of the gap between two launch speeds", "gap component (kt)"),
    # crosscheck jsbsim: JSBSim's settings (under "jsbsim") and the world studies (under "world")
    ("planet_radius_ft", "ft", "JSBSim: radius of its planet (the flat world: 100 Earth radii)", "planet radius (ft)"),
    ("constant_density", "", "JSBSim: the air held at the sea-level density (true) or its standard atmosphere",
     "constant density"),
    ("integrators", "", "JSBSim: its integrator for each of rate/rotational, rate/translational, "
                        "position/rotational, position/translational (JSBSim's codes: 1 rect. Euler, 2 trapezoidal, "
                        "3 Adams-Bashforth 2, 4 Adams-Bashforth 3)", "integrators"),
    ("rate/rotational", "", "JSBSim: integrator code for the body rates (under integrators)", "rate/rotational"),
    ("rate/translational", "", "JSBSim: integrator code for the velocities (under integrators)",
     "rate/translational"),
    ("position/rotational", "", "JSBSim: integrator code for the attitude (under integrators)",
     "position/rotational"),
    ("position/translational", "", "JSBSim: integrator code for the position (under integrators)",
     "position/translational"),
    ("model", "", "JSBSim: the model's name", "model"),
    ("model_path", "", "JSBSim: the model file flown (generated in the cache folder)", "model file"),
    ("version", "", "JSBSim: its version", "version"),
    ("launch", "-", "observed order of the launch speed's difference in JSBSim's step (under observed_order)",
     "launch speed"),
    ("planet_used", "", "world study: the world the other launch speeds were flown in", "planet used"),
    ("earth_sphere_gravity_ft_s2", "ft/s^2", "world study: gravity at sea level on JSBSim's Earth-sized sphere",
     "Earth sphere g (ft/s^2)"),
    ("v_launch_kt_jsbsim_earth_sphere", "kt", "world study: JSBSim's launch speed on its Earth-sized sphere",
     "JSBSim, Earth sphere (kt)"),
    ("earth_sphere_shift_rel_rest", "-", "world study: the Earth-sphere shift less the part predicted from gravity",
     "Earth sphere shift, rest"),
    ("v_launch_kt_jsbsim_standard_atmosphere", "kt", "world study: JSBSim's launch speed in its standard atmosphere",
     "JSBSim, standard atmosphere (kt)"),
    # crosscheck jsbsim --stock: what was read from the stock f16 ("extraction"), how it flew ("flight") and the gap
    ("mach", "-", "stock f16: Mach number at the extraction speed", "Mach"),
    ("qbar_psf", "psf", "stock f16: dynamic pressure at the extraction speed", "dynamic pressure (psf)"),
    ("throttle_cmd_norm", "-", "stock f16: throttle command (0-1) that gives the thrust asked at the extraction speed",
     "throttle"),
    ("thrust_lb", "lb", "thrust", "thrust (lb)"),
    ("cm_thrust", "-", "stock f16: pitching-moment coefficient of the thrust at the extraction speed",
     "C_m of thrust"),
    ("cl", "-", "stock f16: lift coefficient at each alpha_deg, elevator 0", "C_L"),
    ("cd", "-", "stock f16: drag coefficient at each alpha_deg, elevator 0", "C_D"),
    ("cl_trim", "-", "stock f16: lift coefficient at each alpha_deg, trimmed (elevator for zero pitching moment)",
     "C_L trimmed"),
    ("cd_trim", "-", "stock f16: drag coefficient at each alpha_deg, trimmed", "C_D trimmed"),
    ("lef_deg", "deg", "stock f16: leading-edge flap deflection at each alpha_deg", "leading-edge flap (deg)"),
    ("thrust_ratio_at_1p5_v", "-", "stock f16: thrust at 1.5 times the extraction speed over thrust at it, "
                                   "fixed throttle", "thrust ratio at 1.5 V"),
    ("v_trim_kt_q", "kt", "stock f16: the Q domain's trim speed with the trimmed polar", "trim speed, Q domain (kt)"),
    ("elevator_trim_at_v_trim_deg", "deg", "stock f16: trim elevator at each alpha_deg at that trim speed",
     "trim elevator at V trim (deg)"),
    ("max_psi_error_deg", "deg", "stock f16: largest error of the attitude hold", "max psi error (deg)"),
    ("max_elevator_from_launch_trim_deg", "deg", "stock f16: largest elevator departure from its trim at the launch "
                                                 "speed", "max elevator from trim (deg)"),
    ("thrust_end_over_start", "-", "stock f16: thrust at the end of the fly-out over thrust at its start",
     "thrust end / start"),
    ("elevator_saturation_s", "s", "stock f16: time the elevator spent at a stop", "elevator at a stop (s)"),
    ("flap_switch_t_s", "s", "stock f16: time the leading-edge flap first deployed (NaN: never)",
     "flap deploys at (s)"),
    ("total_kt", "kt", "gap: JSBSim's stock f16 launch speed less the Q domain's with the elevator-0 polar",
     "total gap (kt)"),
    ("trim_elevator_kt", "kt", "gap: the trimmed polar's Q-domain launch speed less the elevator-0 one's",
     "trim elevator (kt)"),
    ("jsbsim_integration_kt", "kt", "gap: JSBSim flying the extracted aircraft, exact hold, less the Q domain",
     "JSBSim integration and world (kt)"),
    ("pitch_dynamics_kt", "kt", "gap: the stock f16 at constant thrust less the exact hold", "pitch dynamics (kt)"),
    ("trim_drift_bound_kt", "kt", "gap: the Q domain with the polar trimmed at the trim speed less at the launch "
                                  "speed (bounds the trim drift with dynamic pressure)", "trim drift bound (kt)"),
    ("thrust_change_with_speed_kt", "kt", "gap: the stock f16 at fixed throttle less at constant thrust",
     "thrust change with speed (kt)"),
    ("thrust_change_with_speed_kt_sim", "kt", "gap: the same in the simulator (thrust table less constant thrust)",
     "thrust change with speed, sim (kt)"),
    ("flap_locked_v_launch_kt_q", "kt", "gap: Q-domain launch speed with the leading-edge flap locked deployed",
     "flap locked, Q domain (kt)"),
    ("flap_locked_v_launch_kt_jsbsim", "kt", "gap: JSBSim's launch speed with the flap locked deployed",
     "flap locked, JSBSim (kt)"),
    ("flap_switching_on_launch_speed_kt", "kt", "gap: JSBSim's launch speed less the flap-locked one",
     "flap switching on the launch speed (kt)"),
    ("flap_switching_on_gap_kt", "kt", "gap: the JSBSim-Q gap less the flap-locked gap",
     "flap switching on the gap (kt)"),
    # the report's ground tables
    ("project", "", "report: the project's own number (against JSBSim's in the column jsbsim)", "project"),
    ("t_jsbsim_s", "s", "report, ground run: time to reach the speed v_kt in JSBSim", "JSBSim time (s)"),
    ("x_jsbsim_ft", "ft", "report, ground run: distance rolled to that speed in JSBSim", "JSBSim distance (ft)"),
    ("nose_jsbsim_lb", "lb", "report, ground run: nose-gear load at that speed in JSBSim", "JSBSim nose load (lb)"),
    ("main_jsbsim_lb", "lb", "report, ground run: main-gear load at that speed in JSBSim", "JSBSim main load (lb)"),
    ("t_project_s", "s", "report, ground run: time to reach the speed v_kt in the project's ground model",
     "project time (s)"),
    ("x_project_ft", "ft", "report, ground run: distance rolled to that speed, project", "project distance (ft)"),
    ("nose_project_lb", "lb", "report, ground run: nose-gear load at that speed, project", "project nose load (lb)"),
    ("main_project_lb", "lb", "report, ground run: main-gear load at that speed, project", "project main load (lb)"),
    ("centripetal_g", "g", "report, ground trade-off: V^2 / (R g) on the ramp's arc at the exit speed",
     "centripetal (g)"),
])
"""key -> Term."""


def header(key: str) -> str:
    """A table header for people (words and unit); an unknown key is shown with its underscores as spaces."""
    term = TERMS.get(key)
    return term.header if term is not None else key.replace("_", " ")


def decimals(key: str) -> str:
    """The format of a quantity in a table for people."""
    term = TERMS.get(key)
    return UNIT_FORMATS.get(term.unit if term is not None else "-", "{:.4g}")


def markdown_table() -> str:
    """The README's vocabulary table."""
    lines = ["| key | unit | meaning |", "|---|---|---|"]
    lines += [f"| `{t.key}` | {t.unit or ''} | {t.meaning} |" for t in TERMS.values()]
    return "\n".join(lines)


def _write_readme(readme) -> None:
    """Put the table between the README's vocabulary markers."""
    import re
    text = readme.read_text(encoding="utf-8")
    start = re.search(r"<!-- vocabulary:[^\n]*-->\n", text)
    end = text.index("<!-- /vocabulary -->")
    readme.write_text(text[:start.end()] + markdown_table() + "\n" + text[end:], encoding="utf-8")


if __name__ == "__main__":
    from pathlib import Path
    _write_readme(Path(__file__).resolve().parents[1] / "README.md")
