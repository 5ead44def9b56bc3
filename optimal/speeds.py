"""The four launch speeds side by side: the report's bound (Q domain, optimum alpha, unlimited pitch
authority), optimal control (the lowest exit speed over every effector history within the limits), the
default controller flying the optimum-alpha law, and constant psi flown with the default controller; beside
them the launch speed of ``sim.ReferenceFollowing`` on the optimal trajectory (feed-forward of its effector
history, the default controller's dynamic inversion closed on its attitude)."""

import math
from dataclasses import dataclass, replace

from aircraft.constants import deg_out
from aircraft.progress import bar as progress_bar
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve
from sim import PitchController, launch_speed

from .problem import OptimalCase, OptimalSolution, solve_optimal, warm_start


def nan(v):
    """None for a speed that was not found (JSON has no NaN)."""
    return None if not math.isfinite(v) else v


@dataclass(frozen=True, eq=False)
class FourSpeeds:
    """Launch speeds in kt (NaN where a method found none; ``reasons`` says why)."""

    case: OptimalCase
    optimal: OptimalSolution
    v_q_optimum_alpha_kt: float
    v_controller_kt: float
    v_constant_psi_kt: float
    v_reference_following_kt: float
    reasons: dict

    def summary(self) -> dict:
        """Inputs and the four speeds; keys as ``skijump optimal --json``."""
        c, f = self.case, self.case.flyout
        o = self.optimal
        return {
            "aircraft": f.aircraft.name, "tw": c.tw, "ramp_deg": deg_out(f.ramp_rad),
            "alpha_exit_deg": deg_out(f.alpha_exit_rad), "q_exit_deg_s": deg_out(f.q_exit_rad_s),
            "max_sink_ft": f.max_sink_ft, "alpha_max_deg": deg_out(c.alpha_limit_rad), "nodes": c.mesh.intervals,
            "collocation_degree": c.mesh.degree, "found": o.found, "solver_status": o.status,
            "iterations": o.iterations, "solve_time_s": o.solve_time_s,
            "v_launch_kt_optimal": nan(o.v_launch_kt), "q_launch_optimal": nan(o.q_launch),
            "t_final_s": o.t_final_s if o.found else None,
            "v_launch_kt_q_optimum_alpha": nan(self.v_q_optimum_alpha_kt),
            "v_launch_kt_controller": nan(self.v_controller_kt),
            "controller_max_alpha_deg": float(self.optimal.warm.frame["alpha_deg"].max()),
            "v_launch_kt_constant_psi": nan(self.v_constant_psi_kt),
            "v_launch_kt_reference_following": nan(self.v_reference_following_kt),
            "reachable_share_of_bound": nan(self.reachable_share),
            "reason": "; ".join(f"{k}: {v}" for k, v in self.reasons.items() if v),
        }

    @property
    def reachable_share(self) -> float:
        """How much of the gap between the default controller and the report's bound optimal control closes
        (0: none, 1: all of it)."""
        gap = self.v_controller_kt - self.v_q_optimum_alpha_kt
        return (self.v_controller_kt - self.optimal.v_launch_kt) / gap if gap > 0 else math.nan


def four_speeds(case: OptimalCase, progress: bool = False) -> FourSpeeds:
    """Solve ``case`` by optimal control and beside it the Q-domain bound and the two controller speeds.

    The optimal problem, the Q domain and the controller all fly the optimum-alpha law with the case's alpha
    limit as its alpha_max (and trim alpha); constant psi holds psi = the ramp angle. ``progress``: the steps
    done on stderr.
    """
    f = case.flyout
    law = OptimumAlpha(case.alpha_limit_rad)
    case = replace(case, flyout=replace(f, law=law))
    with progress_bar(5, "optimal", "steps", progress) as bar:
        bar.set_postfix_str("warm start: the default controller's launch speed")
        warm = warm_start(case)
        bar.update(1)
        bar.set_postfix_str("optimal control (IPOPT)")
        sol = solve_optimal(case, warm)
        bar.update(1)
        ac = f.aircraft
        bar.set_postfix_str("Q domain")
        q = solve(QCase(ac, case.tw, f.ramp_rad, law, case.atmosphere,
                        ac.weight_lb if case.weight_lb is None else case.weight_lb))
        bar.update(1)
        bar.set_postfix_str("constant psi")
        psi = launch_speed(replace(f, law=ConstantPitch(), controller=PitchController()), case.tw,
                           weight_lb=case.weight_lb, atmosphere=case.atmosphere, max_sink_ft=f.max_sink_ft)
        bar.update(1)
        reasons = {"optimal": sol.reason, "q_optimum_alpha": q.reason, "controller": warm.controller_reason
                   if not warm.controller_found else "", "constant_psi": "" if psi.found else psi.reason}
        v_follow = math.nan
        bar.set_postfix_str("the optimum followed as a reference")
        if sol.found:  # the optimum made a technique: its reference followed by feed-forward and feedback
            follow = launch_speed(replace(case.flyout, controller=sol.reference_following()), case.tw,
                                  weight_lb=case.weight_lb, atmosphere=case.atmosphere, max_sink_ft=f.max_sink_ft,
                                  guess_kt=sol.v_launch_kt)
            v_follow = follow.v_launch_kt if follow.found else math.nan
            reasons["reference_following"] = "" if follow.found else follow.reason
        bar.update(1)
    return FourSpeeds(case, sol, q.v_launch_kt if q.feasible else math.nan, warm.controller_v_launch_kt,
                      psi.v_launch_kt if psi.found else math.nan, v_follow, reasons)
