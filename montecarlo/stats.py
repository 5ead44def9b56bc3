"""Failure probability with its confidence interval, percentiles, and which error drives failures."""

import math

import numpy as np
import pandas as pd

Z95 = 1.959963984540054  # two-sided 95 %
CI_METHOD = "Wilson score, 95 % two-sided"


def wilson_interval(failures, runs, z: float = Z95):
    """Wilson score interval for a binomial proportion (elementwise); runs > 0."""
    k, n = np.asarray(failures, dtype=float), np.asarray(runs, dtype=float)
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2.0 * n)) / denom
    half = z * np.sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n)) / denom
    # with no failure (or no success) the end is 0 (1) exactly: centre and half are then equal, but rounded
    low = np.where(k == 0, 0.0, np.clip(centre - half, 0.0, 1.0))
    high = np.where(k == n, 1.0, np.clip(centre + half, 0.0, 1.0))
    return (low, high) if low.ndim else (float(low), float(high))


def min_runs_to_show(p_fail: float, z: float = Z95) -> int:
    """Runs needed so that zero failures puts the Wilson upper bound at p_fail: z^2 (1 - p) / p."""
    return math.ceil(z * z * (1.0 - p_fail) / p_fail)


PERCENTILES = (1, 5, 50, 95, 99)
METRICS = ("sink_ft", "min_theta_deg", "max_alpha_deg", "max_nz_g", "t_trim_s", "x_trim_ft", "saturation_s")


def percentiles(table: pd.DataFrame) -> dict:
    out = {}
    for m in METRICS:
        v = table[m].to_numpy(dtype=float)
        v = v[np.isfinite(v)]
        out[m] = {f"p{p}": (float(np.percentile(v, p)) if v.size else None) for p in PERCENTILES}
    return out


def sensitivity(table: pd.DataFrame, sigmas: dict) -> list[dict]:
    """For each sampled error (in units of its sigma): its correlation with failure, the mean error of
    the failed runs, and the failure probability in its lowest and highest tenth."""
    failed = table["failed"].to_numpy(dtype=float)
    rows = []
    for name, sigma in sigmas.items():
        if sigma <= 0:
            continue
        z = table[name].to_numpy(dtype=float) / sigma
        corr = float(np.corrcoef(z, failed)[0, 1]) if failed.std() > 0 and z.std() > 0 else 0.0
        lo, hi = np.quantile(z, [0.1, 0.9])
        rows.append({"error": name, "sigma": sigma, "corr_with_failure": corr,
                     "mean_z_of_failures": float(z[failed > 0].mean()) if failed.any() else None,
                     "p_fail_lowest_tenth": float(failed[z <= lo].mean()),
                     "p_fail_highest_tenth": float(failed[z >= hi].mean())})
    total = sum(abs(r["corr_with_failure"]) for r in rows) or 1.0
    for r in rows:
        r["share"] = abs(r["corr_with_failure"]) / total
    return sorted(rows, key=lambda r: -abs(r["corr_with_failure"]))
