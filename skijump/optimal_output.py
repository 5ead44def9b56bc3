"""What ``skijump optimal`` prints and draws: the four launch speeds side by side, and the optimal alpha,
delta and theta histories against the default controller's (the greedy optimum-alpha law, flown at the
controller's own launch speed)."""

from .tables import Column, format_table

SPEED_COLUMNS = [Column("method", "method"), Column("v_launch_kt", "launch speed (kt)", "{:.2f}"),
                 Column("vs_bound", "vs Q-domain bound", "{:+.2%}"), Column("note", "note")]


def optimal_text(s: dict) -> str:
    """The table of the four speeds, the solver's status and what share of the bound is reachable."""
    bound = s["v_launch_kt_q_optimum_alpha"]

    def row(method, key, note=""):
        v = s[key]
        return {"method": method, "v_launch_kt": v, "note": note,
                "vs_bound": None if v is None or bound is None else v / bound - 1}

    rows = [row("Q domain, optimum alpha (unlimited pitch authority)", "v_launch_kt_q_optimum_alpha",
                "the report's bound"),
            row("optimal control (effector within travel and rate)", "v_launch_kt_optimal",
                f"IPOPT: {s['solver_status']}, {s['iterations']} iterations, {s['nodes']} intervals"),
            row("default controller, optimum-alpha law", "v_launch_kt_controller",
                f"its alpha reaches {s['controller_max_alpha_deg']:.2f} deg"),
            row("default controller, constant psi = ramp", "v_launch_kt_constant_psi",
                f"alpha up to about {s['ramp_deg']:g} deg, above the limit" if s["ramp_deg"] > s["alpha_max_deg"]
                else ""),
            row("reference following (optimal delta fed forward + attitude feedback)",
                "v_launch_kt_reference_following", "the optimum as a technique")]
    sink = "theta never below 0" if s["max_sink_ft"] == 0 else f"sink <= {s['max_sink_ft']:g} ft"
    head = (f"{s['aircraft']}: T/W {s['tw']:g}, ramp {s['ramp_deg']:g} deg, alpha_exit {s['alpha_exit_deg']:g} deg, "
            f"q_exit {s['q_exit_deg_s']:g} deg/s, alpha <= {s['alpha_max_deg']:g} deg, {sink}")
    lines = [head, "", format_table(rows, SPEED_COLUMNS)]
    share = s.get("reachable_share_of_bound")
    if share is not None and share > 1:  # faster than the law flown exactly: the law is no bound here
        lines += ["", f"optimal control is {bound - s['v_launch_kt_optimal']:.2f} kt faster than the optimum-alpha "
                      "law flown exactly: that law chooses alpha point by point and is not a bound on every "
                      f"effector history (t_f {s['t_final_s']:.2f} s to the trim speed)"]
    elif share is not None:
        lines += ["", f"optimal control closes {share:.1%} of the gap between the default controller and the "
                      f"report's bound (t_f {s['t_final_s']:.2f} s to the trim speed)"]
    if s["controller_max_alpha_deg"] > s["alpha_max_deg"] + 1e-6:
        lines.append(f"(the default controller overshoots the alpha limit of {s['alpha_max_deg']:g} deg, which "
                     "optimal control keeps: it may then be the faster of the two)")
    return "\n".join(lines)
