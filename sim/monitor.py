"""The fly-out's outcome rules, in one place: every engine (the batch RK4 engine, the DOP853
reference, the JSBSim fly-outs) feeds a ``FlyoutMonitor`` its samples, and the monitor keeps the
metrics and decides when and how each run ends.

Rules (``Criteria``; outcome names say which criterion decided):
* impact: the aircraft comes down to the surface, ``exit_height_ft`` below the ramp exit (ends the run).
* stall: alpha above the aircraft's stall limit (ends the run).
* complete: past the trim speed with theta >= 0, and either climbing and accelerating along the path
  (theta' >= 0 and F >= 0) or settling into a steady climb (|F| and |N| below STEADY_G, thrust at least
  the drag so that its energy does not fall), all held for ``hold_s``
  (``completion_margin`` >= 0 throughout); and never where the law's trimmed condition cannot be held
  (thrust below drag in level flight at the trim point, F_trim < 0: the Q domain's "infeasible"), however
  the flight looks for a while: an aircraft whose trim point decelerates ends up descending. Accelerating
  matters: above the trim speed, an aircraft that climbs while it slows down (a zoom, or thrust below drag)
  is not flying away, it is on its way back down. The run ends: flyaway, or sink if it lost more height
  than allowed on the way.
* sink: the height lost below the highest point so far exceeded ``max_sink_ft`` (0: theta went below
  zero, the report's criterion, read from theta itself: a dip too brief to lose a measurable height is one).
  It does not end the run: the run goes on to impact, stall or completion, so that an aircraft that hits
  the sea is reported as an impact, not as a sink.
* timeout: not complete by the end of time (sink if it sank); diverged: the state stopped being finite.

Extremes between samples: with rates (theta', vy) the minimum of theta and the troughs and peaks of
height are located on the cubic Hermite interpolant of the step, so to O(dt^4); without rates (JSBSim)
the minimum of theta is the vertex of the parabola through the last three samples, heights are taken at
the samples, and climbing and accelerating are read from successive samples. The trim-speed crossing is
interpolated linearly in Q between samples.

``pass_margin`` is the one pass/fail test of a fly-out that every launch-speed search uses.
"""

from dataclasses import dataclass

import numpy as np

from aircraft.defaults import COMPLETION_HOLD_S, EXIT_HEIGHT_FT, STEADY_G

from .results import OUTCOMES, Metrics, Outcome

__all__ = ["OUTCOMES", "Criteria", "FlyoutMonitor", "Outcome", "Sample", "completion_margin", "hermite_min",
           "pass_margin", "stall_margin"]


@dataclass(frozen=True)
class Criteria:
    """What decides a fly-out: the stall limit (rad), the allowed sink (ft), the height of the ramp exit
    above the surface (ft) and how long completion must hold (s)."""

    stall_rad: float
    max_sink_ft: float = 0.0
    exit_height_ft: float = EXIT_HEIGHT_FT
    hold_s: float = COMPLETION_HOLD_S

    @classmethod
    def of(cls, flyout) -> "Criteria":
        return cls(flyout.aircraft.alpha_stall_rad, flyout.max_sink_ft, flyout.exit_height_ft)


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
    along_g: np.ndarray | None = None

    def take(self, idx) -> "Sample":
        return Sample(*(None if v is None else v[idx] for v in (
            self.theta, self.h, self.x, self.q_nd, self.alpha, self.nz, self.saturated, self.finite, self.theta_dot,
            self.vy, self.along_g)))


_FLYAWAY, _SINK, _STALL, _TIMEOUT, _DIVERGED, _IMPACT = (int(o) for o in (
    Outcome.FLYAWAY, Outcome.SINK, Outcome.STALL, Outcome.TIMEOUT, Outcome.DIVERGED, Outcome.IMPACT))


def stall_margin(alpha, stall_rad):
    """> 0 past the stall limit (rad)."""
    return alpha - stall_rad


def completion_margin(theta, theta_dot, q_nd, q_trim, along_g, nz_g, trim_along_g):
    """>= 0 where the conditions of completion hold (see the module docstring; 1 s scales theta', and the
    normal acceleration is N = nz - cos theta); completion needs them held for ``hold_s``. ``trim_along_g``:
    F at the law's trim point (sim.dynamics.Plant)."""
    return completion_margin_of(theta, np.sin(theta), np.cos(theta), theta_dot, q_nd, q_trim, along_g, nz_g,
                                trim_along_g)


def completion_margin_of(theta, sin_theta, cos_theta, theta_dot, q_nd, q_trim, along_g, nz_g, trim_along_g):
    """``completion_margin`` given sin and cos of theta: the one formula, which the compiled kernel compiles
    too (it has them from the velocity, vy / V and vx / V)."""
    climbing_out = np.minimum(theta_dot, along_g)
    not_losing_energy = along_g + sin_theta  # (T - D) / W
    steady = np.minimum(STEADY_G - np.maximum(np.abs(along_g), np.abs(nz_g - cos_theta)), not_losing_energy)
    past_trim = np.minimum(np.minimum(theta, (q_nd - q_trim) / q_trim), trim_along_g)
    return np.minimum(past_trim, np.maximum(climbing_out, steady))


def pass_margin(metrics: Metrics, max_sink_ft: float) -> np.ndarray:
    """>= 0 where a fly-out meets the criterion: its smallest theta (rad) when no sink is allowed, else
    the allowance less its sink (ft). Only a completed fly-out passes: an impact, a stall, a divergence or a
    timeout (not complete by the end of time) fails whatever the climb angle; a sink's margin is < 0."""
    ok = np.isin(metrics.outcome, (Outcome.FLYAWAY, Outcome.SINK))
    value = metrics.min_theta_rad if max_sink_ft == 0 else max_sink_ft - metrics.sink_ft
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

    Parameters
    ----------
    q_trim : array_like
        Per run, the law's trim Q (nondimensional dynamic pressure), which completion must reach.
    trim_along_g : array_like
        Per run, the acceleration along the path at the law's trim point in level flight, g
        (``sim.dynamics.Plant.trim_along_g``): below zero no flight can complete (thrust below drag there).
    criteria : Criteria
        Stall alpha, sink allowance and surface.
    stop_when_done : bool
        False: runs go on after their end.
    """

    def __init__(self, q_trim, trim_along_g, criteria: Criteria, stop_when_done: bool = True):
        n = np.size(q_trim)
        self.q_trim = np.asarray(q_trim, dtype=float)
        self.trim_along_g = np.broadcast_to(np.asarray(trim_along_g, dtype=float), self.q_trim.shape).copy()
        self.criteria, self.stop_when_done = criteria, stop_when_done
        self.met = Metrics.empty(n)
        self.h_max = np.zeros(n)
        self.ended = np.zeros(n, dtype=bool)
        self.sank = np.zeros(n, dtype=bool)  # the sink allowance was exceeded at some time
        self.ok_since = np.full(n, np.nan)  # when the conditions of completion began to hold (NaN: they do not)
        self.keep = np.ones(n, dtype=bool)
        self.prev: Sample | None = None
        self.prev_theta2 = np.full(n, np.nan)  # theta two samples back (the parabola without rates)

    def observe(self, t: float, dt_before: float, s: Sample, dt_after: float, end: Outcome | None = None):
        """Sample ``s`` of every active run at time t, ``dt_before`` after the previous one; ``dt_after``
        until the next (0 at the last). ``end``: the engine stopped every run here on a condition it
        located itself (with ``stall_margin`` and ``completion_margin`` as its event functions, the
        surface, or the end of time)."""
        met, qt, p, c = self.met, self.q_trim, self.prev, self.criteria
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
        np.fmax(met.sink_ft, self.h_max - h_low, out=met.sink_ft)
        np.fmax(met.drop_below_exit_ft, -h_low, out=met.drop_below_exit_ft)
        if dt_after > 0:
            met.saturation_s[s.saturated] += dt_after

        finite = s.finite
        impact = finite & (h_low <= -c.exit_height_ft)
        stalled = finite & ~impact & (s.alpha > c.stall_rad)
        self.sank |= finite & ((met.sink_ft > c.max_sink_ft) | ((c.max_sink_ft == 0) & (met.min_theta_rad < 0)))
        if s.theta_dot is not None:
            holding = finite & (completion_margin(s.theta, s.theta_dot, s.q_nd, qt, s.along_g, s.nz,
                                                  self.trim_along_g) >= 0)
        elif p is not None:  # no rates: climbing and accelerating between the last two samples
            holding = finite & (s.q_nd >= qt) & (s.theta >= 0) & (s.theta >= p.theta) & (s.q_nd >= p.q_nd) & (
                self.trim_along_g >= 0)
        else:
            holding = np.zeros(finite.shape, dtype=bool)
        self.ok_since = np.where(holding, np.where(np.isnan(self.ok_since), t, self.ok_since), np.nan)
        if end is not None:  # the engine's own located end (its rules are these; it located them)
            stop = np.ones(finite.shape, dtype=bool)
            done = np.full(finite.shape, end == _FLYAWAY)
            otherwise = int(end)
        else:
            done = holding & (t - self.ok_since >= c.hold_s - 1e-9)
            stop = ~finite | impact | stalled | done
            otherwise = _TIMEOUT
        if not self.stop_when_done:
            stop &= ~self.ended
        if stop.any():
            cause = np.where(done, _FLYAWAY, otherwise)
            cause = np.where((cause == _FLYAWAY) | (cause == _TIMEOUT), np.where(self.sank, _SINK, cause), cause)
            cause = np.where(~finite, _DIVERGED, np.where(impact, _IMPACT, np.where(stalled, _STALL, cause)))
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
        self.sank, self.ok_since = self.sank[stay], self.ok_since[stay]
        self.q_trim, self.keep, self.prev_theta2 = self.q_trim[stay], self.keep[stay], self.prev_theta2[stay]
        self.trim_along_g = self.trim_along_g[stay]
        if self.prev is not None:
            self.prev = self.prev.take(stay)
        return out

    def finish(self, t_end: float) -> Metrics:
        """The metrics of every run still in the batch; those that never ended time out at ``t_end`` (or, if
        they sank more than allowed, end as sink)."""
        open_ = ~self.ended
        self.met.t_end_s[open_] = t_end
        self.met.outcome[open_ & self.sank] = _SINK  # the others stay TIMEOUT
        return self.met
