"""Time domain against Q domain: launch speeds over a grid, and the optimum-alpha gap against the
controller's bandwidth, and the Q domain through its turning point. `python -m validation.report.time_domain`
prints the tables of
validation/notes/time-vs-q.md and keeps them in validation/results/time_vs_q.json.
"""

from dataclasses import replace

import numpy as np
import pandas as pd

from aircraft import DEG, PitchEffector, load_aircraft, shipped_aircraft_names
from qdomain import ConstantPitch, OptimumAlpha, QCase, solve_batch
from sim import Flyout, Ideal, PitchController, launch_speeds

from .. import keep

LAWS_COMPARED = (ConstantPitch(), OptimumAlpha(15 * DEG))
BANDWIDTHS_RAD_S = (1.0, 2.0, 3.0, 4.0, 8.0, 16.0)


NOMINAL_AND_ONE = "nominal-and-1"


def _tws(ac, which):
    return [ac.nominal_tw, 1.0] if which == NOMINAL_AND_ONE else [ac.nominal_tw]


class _GridRows:
    """Picklable: the grid rows of one aircraft (for worker processes)."""

    def __init__(self, ramps_deg, tws, laws, rel_tol):
        self.args = (ramps_deg, tws, laws, rel_tol)

    def __call__(self, name):
        return _grid_rows(name, *self.args)


def launch_speed_grid(names=None, ramps_deg=(8.0, 12.0, 15.0), tws=NOMINAL_AND_ONE, laws=LAWS_COMPARED, rel_tol=1e-7,
                      workers=1) -> pd.DataFrame:
    """Q-domain, ideal-controller and default-controller launch speeds, one row per case; the
    aircraft are flown in ``workers`` processes. ``tws``: "nominal-and-1" or "nominal"."""
    from montecarlo.execute import run_local
    names = list(names or shipped_aircraft_names())
    parts = run_local(_GridRows(tuple(ramps_deg), tws, laws, rel_tol), names, workers)
    return pd.DataFrame([row for part in parts for row in part])


def _grid_rows(name, ramps_deg, which_tws, laws, rel_tol):
    ac = load_aircraft(name)
    tws = _tws(ac, which_tws)
    rows = []
    for law in laws:
        for ramp in ramps_deg:
            q = solve_batch([QCase(ac, tw, ramp * DEG, law) for tw in tws])
            ideal = launch_speeds(Flyout(ac, ramp * DEG, law, Ideal()), tws, dt=0.05, rel_tol=rel_tol)
            default = launch_speeds(Flyout(ac, ramp * DEG, law, PitchController()), tws, rel_tol=rel_tol)
            for tw, qs, li, ld in zip(tws, q, ideal, default, strict=True):
                v_q = qs.v_launch_kt if qs.feasible else np.nan
                rows.append({"aircraft": name, "law": law.name, "ramp_deg": ramp, "tw": tw, "v_launch_kt_q": v_q,
                             "v_launch_kt_ideal": li.v_launch_kt, "v_launch_kt_default": ld.v_launch_kt,
                             "gap_ideal": li.v_launch_kt / v_q - 1, "gap_default": ld.v_launch_kt / v_q - 1})
    return rows


TURNING_CASES = (("A-10", 0.34, 18.0), ("A-10", 0.34, 20.0))
"""The Q domain through its turning point: the A-10 decelerates after these ramps before it accelerates."""


def turning_point_rows(cases=TURNING_CASES, dt: float = 0.01) -> pd.DataFrame:
    """Constant psi through the Q domain's turning point: the Q-domain launch speed against the ideal time
    domain (RK4 at ``dt``), with the lowest Q on the path (below the launch Q: the aircraft decelerates first)."""
    rows = []
    for name, tw, ramp in cases:
        ac = load_aircraft(name)
        q = solve_batch([QCase(ac, tw, ramp * DEG, ConstantPitch())], record_path=True)[0]
        ideal = launch_speeds(Flyout(ac, ramp * DEG, ConstantPitch(), Ideal()), [tw], dt=dt, rel_tol=1e-10)[0]
        rows.append({"aircraft": name, "law": ConstantPitch.name, "ramp_deg": ramp, "tw": tw,
                     "v_launch_kt_q": q.v_launch_kt,
                     "q_launch": q.q_launch, "q_min_on_path": q.path.q_min, "accel_along_g_at_launch": q.accel_along_g,
                     "v_launch_kt_ideal": ideal.v_launch_kt, "gap_ideal": ideal.v_launch_kt / q.v_launch_kt - 1})
    return pd.DataFrame(rows)


def turning_point_convergence(dts=(0.005, 0.0025, 0.00125, 0.000625)) -> pd.DataFrame:
    """Optimum alpha through a turning point (A-10, T/W 0.34, 18 deg): the law's alpha jumps where F first
    turns positive for some alpha, so RK4 converges to first order; the ideal time-domain launch speed against
    the Q domain's as dt halves."""
    ac = load_aircraft("A-10")
    law = OptimumAlpha(15 * DEG)
    v_q = solve_batch([QCase(ac, 0.34, 18 * DEG, law)])[0].v_launch_kt
    fo = Flyout(ac, 18 * DEG, law, Ideal())
    rows = []
    for dt in dts:
        v = launch_speeds(fo, [0.34], dt=dt, rel_tol=1e-10, guess_kt=[v_q])[0].v_launch_kt
        rows.append({"dt_s": dt, "v_launch_kt_q": v_q, "v_launch_kt_ideal": v, "gap_ideal": v / v_q - 1})
    return pd.DataFrame(rows)


def bandwidth_sweep(names=None, bandwidths=BANDWIDTHS_RAD_S, ramp_deg=15.0) -> pd.DataFrame:
    """Optimum-alpha gap (time-domain over Q-domain launch speed - 1) against the attitude loop's
    bandwidth, with the aircraft's effector limits and with them lifted."""
    rows = []
    law = OptimumAlpha(15 * DEG)
    for name in names or shipped_aircraft_names():
        ac = load_aircraft(name)
        v_q = solve_batch([QCase(ac, ac.nominal_tw, ramp_deg * DEG, law)])[0].v_launch_kt
        free = replace(ac, pitch=replace(ac.pitch, effector=PitchEffector(-1.5, 1.5, 100.0)))
        for limits, plane in (("aircraft", ac), ("lifted", free)):
            if limits == "lifted" and not hasattr(ac.pitch.moment, "cm0"):
                continue  # a C_m table is held beyond its deflection range: lifting the limits means nothing
            for w in bandwidths:
                fo = Flyout(plane, ramp_deg * DEG, law, PitchController(omega_rad_s=w))
                v = launch_speeds(fo, [ac.nominal_tw], rel_tol=1e-6)[0].v_launch_kt
                rows.append({"aircraft": name, "effector_limits": limits, "omega_rad_s": w, "v_launch_kt_q": v_q,
                             "v_time_kt": v, "gap": v / v_q - 1})
    return pd.DataFrame(rows)


def main():
    grid = launch_speed_grid(workers=2)
    sweep = bandwidth_sweep()
    turning, convergence = turning_point_rows(), turning_point_convergence()
    pd.set_option("display.width", 200)
    print(grid.to_string(index=False, float_format=lambda x: f"{x:.6g}"))
    print()
    print(sweep.pivot_table(index=["aircraft", "effector_limits"], columns="omega_rad_s", values="gap")
          .to_string(float_format=lambda x: f"{100 * x:.2f}%"))
    print()
    print(turning.to_string(index=False, float_format=lambda x: f"{x:.9g}"))
    print()
    print(convergence.to_string(index=False, float_format=lambda x: f"{x:.9g}"))
    path = keep("time_vs_q", {"grid": grid.to_dict(orient="records"),
                              "bandwidth_sweep": sweep.to_dict(orient="records"),
                              "turning_point": turning.to_dict(orient="records"),
                              "turning_point_optimum_alpha_convergence": convergence.to_dict(orient="records")})
    print(f"kept in {path}")


if __name__ == "__main__":
    main()
