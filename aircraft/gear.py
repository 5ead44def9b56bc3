"""Landing gear: each unit's position relative to the CG, its oleo and tyre, and its force law.

A unit (the nose gear, or the main gear: ``count`` identical struts side by side) is a massless
oleo-pneumatic strut in series with a tyre, plus a damper, touching the surface at one contact point
(body axes: ``x_ft`` forward of the CG, ``z_ft`` below it, at the fully extended strut).

Spring (per strut) against the compression d (ft) of the contact point into the surface:

* the tyre alone carries the load until it reaches the oleo's preload P (F = k_t d);
* then oleo and tyre in series: F = k_eff (d + P / k), k_eff = k k_t / (k + k_t), until the
  oleo has used its stroke S;
* past full stroke the oleo is bottomed and the tyre alone stiffens it: F = P + k S + k_t (d - d_S).

A rigid tyre (``tyre_lb_ft`` None: the stiffness of the whole unit is the oleo's, as in JSBSim's BOGEY
contacts) has no tyre-only range; past full stroke it keeps the oleo's stiffness (the stroke is then
reported as bottomed). Damping ``damping_lb_s_ft`` times the compression rate acts while in contact
(a simplification: the damper sees the rate of the whole unit's compression, not the oleo's alone),
and the unit never pulls: its load is max(0, spring + damping). A unit off the surface carries nothing.
Rolling friction is ``rolling_friction`` times the load, against the rolling direction.
"""

from dataclasses import dataclass

import numpy as np


def spring_force_lb(d_ft, stiffness_lb_ft, preload_lb, stroke_ft, tyre_compliance_ft_lb):
    """The strut's spring force at compression d (module docstring), elementwise; parameters may be arrays
    (one row per unit). Tyre alone F1 = d / c_t, oleo and tyre in series F2 = (d + P / k) / (c_t + 1 / k),
    bottomed F3 = P + k S + (d - d_S) / c_t: F = max(min(F1, F2), F3) (c_t = 0, a rigid tyre: F = F2)."""
    d = np.asarray(d_ft, dtype=float)
    k, p, s, ct = stiffness_lb_ft, preload_lb, stroke_ft, np.asarray(tyre_compliance_ft_lb, dtype=float)
    rigid = ct == 0.0
    ct_safe = np.where(rigid, 1.0, ct)
    f2 = (d + p / k) / (ct + 1.0 / k)
    f1 = np.where(rigid, np.inf, d / ct_safe)
    d_full = (p + k * s) * ct + s
    f3 = np.where(rigid, -np.inf, p + k * s + (d - d_full) / ct_safe)
    return np.where(d > 0.0, np.maximum(np.minimum(f1, f2), f3), 0.0)


@dataclass(frozen=True)
class GearUnit:
    """One gear unit. Lengths ft, forces lb, stiffness lb/ft, damping lb/(ft/s), all per strut."""

    name: str
    x_ft: float  # forward of the CG (body axis), ft
    z_ft: float  # below the CG (body axis), ft, at the contact point of the extended strut
    count: int  # struts side by side (2 for a main gear)
    preload_lb: float
    stiffness_lb_ft: float
    damping_lb_s_ft: float
    stroke_ft: float
    rolling_friction: float
    tyre_lb_ft: float | None = None  # None: rigid tyre

    @property
    def tyre_compliance_ft_lb(self) -> float:
        """1 / tyre stiffness, ft/lb (0: a rigid tyre)."""
        return 0.0 if self.tyre_lb_ft is None else 1.0 / self.tyre_lb_ft

    def _series(self):
        k, p, s = self.stiffness_lb_ft, self.preload_lb, self.stroke_ft
        if self.tyre_lb_ft is None:
            return k, p, s, 0.0, s  # k_eff = k, tyre range 0, full stroke at d = S
        kt = self.tyre_lb_ft
        return k * kt / (k + kt), p, s, p / kt, (p + k * s) / kt + s

    def spring_lb(self, d_ft):
        """Spring force of one strut at compression d (0 for d <= 0), lb, elementwise."""
        return spring_force_lb(d_ft, self.stiffness_lb_ft, self.preload_lb, self.stroke_ft,
                               self.tyre_compliance_ft_lb)

    def spring_energy_ft_lb(self, d_ft):
        """Energy stored in one strut at compression d (the integral of ``spring_lb``), ft lb."""
        d = np.maximum(np.asarray(d_ft, dtype=float), 0.0)
        k, p, s = self.stiffness_lb_ft, self.preload_lb, self.stroke_ft
        k_eff, _, _, d_tyre, d_full = self._series()
        if self.tyre_lb_ft is None:
            return p * d + 0.5 * k * d * d
        kt = self.tyre_lb_ft
        e_tyre = 0.5 * kt * np.minimum(d, d_tyre) ** 2
        d2 = np.clip(d, d_tyre, d_full)
        e_oleo = 0.5 * k_eff * ((d2 + p / k) ** 2 - (d_tyre + p / k) ** 2)
        d3 = np.maximum(d, d_full)
        f_full = p + k * s
        e_bottom = f_full * (d3 - d_full) + 0.5 * kt * (d3 - d_full) ** 2
        return e_tyre + e_oleo + e_bottom

    def stroke_of(self, spring_lb):
        """The oleo's stroke under a spring force (per strut), ft, 0 to the full stroke."""
        return np.clip((np.asarray(spring_lb) - self.preload_lb) / self.stiffness_lb_ft, 0.0, self.stroke_ft)

    def compression_at(self, load_lb) -> float:
        """The compression d (ft) at which one strut's spring carries ``load_lb`` (the inverse of
        ``spring_lb``; on the preload step of a rigid tyre, 0)."""
        k, p, s = self.stiffness_lb_ft, self.preload_lb, self.stroke_ft
        f = float(load_lb)
        if self.tyre_lb_ft is None:
            return max(f - p, 0.0) / k
        return f / self.tyre_lb_ft + min(max((f - p) / k, 0.0), s)


@dataclass(frozen=True)
class LandingGear:
    """The nose and main units of an aircraft."""

    nose: GearUnit
    main: GearUnit

    @property
    def units(self) -> tuple[GearUnit, GearUnit]:
        return self.nose, self.main

    def static_split_lb(self, weight_lb: float) -> tuple[float, float]:
        """Loads (lb, whole unit) of nose and main at rest on level ground with the body axis level: the
        weight split by the CG's position between them (moments about the CG)."""
        a_n, a_m = self.nose.x_ft, -self.main.x_ft
        return weight_lb * a_m / (a_n + a_m), weight_lb * a_n / (a_n + a_m)
