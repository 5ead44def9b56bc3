"""The fly-out's outcome rules, in one place: every engine (the batch RK4 engine, the DOP853
reference, the JSBSim fly-outs) feeds a ``FlyoutMonitor`` its samples, and the monitor keeps the
metrics and decides when and how each run ends.

Rules (Outcome):
* stall: alpha above the aircraft's stall limit.
* sink: the height lost below the highest point reached so far exceeds the allowed sink.
* flyaway (complete): past the trim speed, climbing, and theta >= 0 (``completion_margin`` >= 0),
  not at the first sample.
* timeout: none of these by the end of time; diverged: the state stopped being finite.

Extremes between samples: with rates (theta', vy) the minimum of theta and the troughs and peaks of
height are located on the cubic Hermite interpolant of the step, so to O(dt^4); without rates (JSBSim)
the minimum of theta is the vertex of the parabola through the last three samples and heights are
taken at the samples. The trim-speed crossing is interpolated linearly in Q between samples.

``pass_margin`` is the one pass/fail test of a fly-out that every launch-speed search uses.
"""

from dataclasses import dataclass

import numpy as np

from .results import OUTCOMES, Metrics, Outcome

__all__ = ["OUTCOMES", "FlyoutMonitor", "Outcome", "Sample", "completion_margin", "hermite_min", "pass_margin",
           "stall_margin"]


@dataclass(frozen=True, eq=False)
class Sample:
    """Every active run at one time. Angles in rad, heights and distances in ft, rates per s.
    ``theta_dot`` and ``vy`` may be None (an engine that gives no rates)."""

    theta: np.ndarray
    h: np.ndarray
    x: np.ndarray
    q_nd: np.ndarray
    alpha: np.ndarray
    nz: np.ndarray
    saturated: np.ndarray
    finite: np.ndarray
    theta_dot: np.ndarray | None = None
    vy: np.ndarray | None = None

    def take(self, idx) -> "Sample":
        return Sample(*(None if v is None else v[idx] for v in (
            self.theta, self.h, self.x, self.q_nd, self.alpha, self.nz, self.saturated, self.finite, self.theta_dot,
            self.vy)))


_FLYAWAY, _SINK, _STALL, _DIVERGED = int(Outcome.FLYAWAY), int(Outcome.SINK), int(Outcome.STALL), int(Outcome.DIVERGED)


def stall_margin(alpha, stall_rad):
    """> 0 past the stall limit (rad)."""
    return alpha - stall_rad


def completion_margin(theta, theta_dot, q_nd, q_trim):
    """>= 0 where the fly-out is complete: past the trim speed, climbing, theta >= 0 (1 s scales theta')."""
    return np.minimum(np.minimum(theta_dot, theta), (q_nd - q_trim) / q_trim)


def pass_margin(metrics: Metrics, max_sink_ft: float) -> np.ndarray:
    """>= 0 where a fly-out meets the criterion: its smallest theta (rad) when no sink is allowed, else
    the allowance less its sink (ft). A stall or a divergence fails whatever the climb angle."""
    ok = np.isin(metrics.outcome, (Outcome.FLYAWAY, Outcome.SINK, Outcome.TIMEOUT))
    value = metrics.min_theta_rad if max_sink_ft == 0 else max_sink_ft - metrics.max_sink_ft
    return np.where(ok, value, -np.inf)


def _cubic(y0, d0, y1, d1, h):
    """Coefficients of the cubic Hermite on s in [0, 1] through (y0, y0'), (y1, y1') over a step h."""
    b = h * d0
    c = 3.0 * (y1 - y0) - 2.0 * h * d0 - h * d1
    e = 2.0 * (y0 - y1) + h * d0 + h * d1
    return y0, b, c, e


def hermite_min(y0, d0, y1, d1, h):
    """Smallest value of the cubic Hermite interpolant on the step (elementwise)."""
    a, b, c, e = _cubic(y0, d0, y1, d1, h)
    best = np.minimum(y0, y1)
    with np.errstate(divide="ignore", invalid="ignore"):
        disc = np.sqrt(np.maximum(c * c - 3.0 * e * b, 0.0))
        for root in ((-c + disc) / (3.0 * e), (-c - disc) / (3.0 * e),
                     np.where(e == 0.0, -b / (2.0 * c), np.nan)):
            inside = np.isfinite(root) & (root > 0.0) & (root < 1.0)
            s = np.where(inside, root, 0.0)
            value = a + s * (b + s * (c + s * e))
            best = np.where(inside, np.minimum(best, value), best)
    return best


class FlyoutMonitor:
    """Metrics and outcomes of a batch of fly-outs, fed one sample of every active run at a time.

    ``observe`` takes the next sample; ``keep`` says which runs go on; ``release(gone)`` hands back the
    metrics of runs that leave the batch (and forgets them); ``finish(t)`` those still flying at the end
    of time. With ``stop_when_done=False`` runs go on after their end (the benchmark's fixed workload);
    their outcome is still that of their first end.
    """

    def __init__(self, q_trim, stall_rad: float, max_sink_ft: float, stop_when_done: bool = True):
        n = np.size(q_trim)
        self.q_trim = np.asarray(q_trim, dtype=float)
        self.stall_rad, self.max_sink_ft, self.stop_when_done = stall_rad, max_sink_ft, stop_when_done
        self.met = Metrics.empty(n)
        self.h_max = np.zeros(n)
        self.ended = np.zeros(n, dtype=bool)
        self.keep = np.ones(n, dtype=bool)
        self.prev: Sample | None = None
        self.prev_theta2 = np.full(n, np.nan)  # theta two samples back (the parabola without rates)

    def observe(self, t: float, dt_before: float, s: Sample, dt_after: float, end: Outcome | None = None):
        """Sample ``s`` of every active run at time t, ``dt_before`` after the previous one; ``dt_after``
        until the next (0 at the last). ``end``: the engine stopped every run here on a condition it
        located itself (its own event functions, built from the rules above)."""
        met, qt, p = self.met, self.q_trim, self.prev
        theta_low, h_low, h_high = s.theta, s.h, s.h
        if p is not None:
            if s.theta_dot is not None:
                turning = (p.theta_dot < 0) & (s.theta_dot >= 0)
                if turning.any():
                    theta_low = np.where(turning, hermite_min(p.theta, p.theta_dot, s.theta, s.theta_dot,
                                                              dt_before), s.theta)
            else:  # the parabola through the last three samples: its vertex, where the middle one is lowest
                th0, th1, th2 = self.prev_theta2, p.theta, s.theta
                curv = th0 - 2.0 * th1 + th2
                vertex = (th1 <= th0) & (th1 < th2) & (curv > 0)
                with np.errstate(divide="ignore", invalid="ignore"):
                    theta_low = np.where(vertex, th1 - (th2 - th0) ** 2 / (8.0 * curv), np.inf)
            if s.vy is not None:
                trough, peak = (p.vy < 0) & (s.vy >= 0), (p.vy > 0) & (s.vy <= 0)
                if trough.any():
                    h_low = np.where(trough, hermite_min(p.h, p.vy, s.h, s.vy, dt_before), s.h)
                if peak.any():
                    h_high = np.where(peak, -hermite_min(-p.h, -p.vy, -s.h, -s.vy, dt_before), s.h)
            first_trim = (s.q_nd >= qt) & (p.q_nd < qt)
            if first_trim.any():
                first_trim &= np.isnan(met.t_trim_s)
                with np.errstate(divide="ignore", invalid="ignore"):
                    frac = np.clip((qt - p.q_nd) / (s.q_nd - p.q_nd), 0.0, 1.0)
                met.t_trim_s[first_trim] = (t - dt_before + frac * dt_before)[first_trim]
                met.x_trim_ft[first_trim] = (p.x + frac * (s.x - p.x))[first_trim]
        else:  # launched at or above the trim speed
            fast = s.q_nd >= qt
            met.t_trim_s[fast], met.x_trim_ft[fast] = 0.0, 0.0
        np.fmax(self.h_max, h_high, out=self.h_max)
        np.fmax(met.max_alpha_rad, s.alpha, out=met.max_alpha_rad)
        np.fmax(met.max_nz_g, s.nz, out=met.max_nz_g)
        np.fmin(met.min_theta_rad, np.fmin(theta_low, s.theta), out=met.min_theta_rad)
        np.fmax(met.max_sink_ft, self.h_max - h_low, out=met.max_sink_ft)
        np.fmax(met.drop_below_exit_ft, -h_low, out=met.drop_below_exit_ft)
        if dt_after > 0:
            met.saturation_s[s.saturated] += dt_after

        finite = s.finite
        stalled = finite & (s.alpha > self.stall_rad)
        sank = finite & ~stalled & (met.max_sink_ft > self.max_sink_ft)
        if end is not None:  # the engine's own located end: complete (unless a rule says otherwise), stall, ...
            done = finite & ~stalled & ~sank & (end == _FLYAWAY)
            stop = np.ones(finite.shape, dtype=bool)
            reached = done & np.isnan(met.t_trim_s)  # complete means past the trim speed: by now at the latest
            met.t_trim_s[reached], met.x_trim_ft[reached] = t, s.x[reached]
            otherwise = int(end)
        else:
            if p is not None:
                climbing = s.theta_dot >= 0 if s.theta_dot is not None else s.theta >= p.theta
                done = finite & (s.q_nd >= qt) & climbing & (s.theta >= 0)
            else:
                done = np.zeros(finite.shape, dtype=bool)
            stop = ~finite | stalled | sank | done
            otherwise = _FLYAWAY
        if not self.stop_when_done:
            stop &= ~self.ended
        if stop.any():
            cause = np.where(done, _FLYAWAY, otherwise)
            cause = np.where(~finite, _DIVERGED, np.where(stalled, _STALL, np.where(sank, _SINK, cause)))
            met.outcome[stop] = cause[stop]
            met.t_end_s[stop] = t
            self.ended |= stop
        self.keep = ~self.ended if self.stop_when_done else finite
        self.prev_theta2 = p.theta if p is not None else self.prev_theta2
        self.prev = s

    def release(self, gone) -> Metrics:
        """The metrics of the runs ``gone`` (a mask of the active runs); the monitor keeps the others."""
        out = self.met.take(gone)
        stay = ~gone
        self.met, self.h_max, self.ended = self.met.take(stay), self.h_max[stay], self.ended[stay]
        self.q_trim, self.keep, self.prev_theta2 = self.q_trim[stay], self.keep[stay], self.prev_theta2[stay]
        if self.prev is not None:
            self.prev = self.prev.take(stay)
        return out

    def finish(self, t_end: float) -> Metrics:
        """The metrics of every run still in the batch; those that never ended time out at ``t_end``."""
        self.met.t_end_s[~self.ended] = t_end  # outcome stays TIMEOUT
        return self.met
