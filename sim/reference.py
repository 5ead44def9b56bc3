"""Single reference fly-outs with scipy's solve_ivp (DOP853), events located by its root finder.

The same equations as the batch engine (sim.dynamics.rates) and the same outcome rules (sim.monitor).
solve_ivp locates, as events, the monitor's conditions: the stall limit, the surface, the start of the
conditions of completion (``completion_margin`` rising through zero) and, while they hold, their break
(falling through zero); completion is their holding for the monitor's hold time, flown as its own
segment. It also locates the minima of the flight-path angle (theta' = 0 rising), the trim-speed
crossing and vy = 0 (the peaks and troughs sink is measured between). The monitor is then fed the
solution at those events and every SAMPLE_S between them, with rates. For checking the batch engine and
for single runs where the step should not matter.
"""

from dataclasses import dataclass

import numpy as np
from scipy.integrate import solve_ivp

from .dynamics import VY, H, Plant, history_rows, initial_state, rates
from .engine import FlyoutResult, sample_of
from .monitor import Criteria, FlyoutMonitor, Outcome, completion_margin, stall_margin
from .results import History, Metrics
from .setup import Flyout, Runs

RTOL, ATOL = 1e-10, 1e-10
SAMPLE_S = 1e-3  # spacing of the dense-output samples fed to the monitor (maxima of alpha and load factor)


@dataclass(frozen=True, eq=False)
class PiecewiseSolution:
    """solve_ivp segments flown one after the other: the dense solution across them, the located events by
    name (``events["theta_min"]``, ``"trim"``, ``"level"``: times), and how the run ended."""

    segments: tuple
    events: dict
    end: Outcome

    @property
    def t_end(self) -> float:
        return float(self.segments[-1].t[-1])

    def sol(self, t):
        """The state (7,) or (7, len(t)) at times inside the flown span."""
        t = np.asarray(t, dtype=float)
        starts = np.array([seg.t[0] for seg in self.segments])
        k = np.clip(np.searchsorted(starts, np.atleast_1d(t), side="right") - 1, 0, len(self.segments) - 1)
        out = np.empty((7, k.size))
        for j in np.unique(k):
            out[:, k == j] = self.segments[j].sol(np.atleast_1d(t)[k == j])
        return out[:, 0] if t.ndim == 0 else out


def _solve(flyout: Flyout, plant: Plant, rtol, atol) -> PiecewiseSolution:
    crit = Criteria.of(flyout)
    q_trim, trim_along_g = float(plant.q_trim[0]), float(plant.trim_along_g[0])

    def point(t, y):
        return rates(flyout, plant, np.asarray(y, dtype=float).reshape(-1, 1), with_point=True)[1]

    def fun(t, y):
        return rates(flyout, plant, np.asarray(y, dtype=float).reshape(-1, 1))[0][:, 0]

    def completion(t, y):
        p = point(t, y)
        return float(completion_margin(p.theta[0], p.theta_dot[0], p.q_nd[0], q_trim, p.along_g[0],
                                       p.load_factor_g[0], trim_along_g))

    def ev_stall(t, y):
        return float(stall_margin(point(t, y).alpha[0], crit.stall_rad))

    def ev_impact(t, y):
        return float(y[H] + crit.exit_height_ft)

    def ev_start(t, y):
        return completion(t, y)

    def ev_break(t, y):
        return completion(t, y)

    def ev_theta_min(t, y):
        return float(point(t, y).theta_dot[0])

    def ev_trim(t, y):
        return float(point(t, y).q_nd[0] - q_trim)

    def ev_level(t, y):
        return float(y[VY])

    ev_stall.terminal, ev_stall.direction = True, 1.0
    ev_impact.terminal, ev_impact.direction = True, -1.0
    ev_start.terminal, ev_start.direction = True, 1.0
    ev_break.terminal, ev_break.direction = True, -1.0
    ev_theta_min.direction = 1.0
    ev_trim.direction = 1.0
    located = {"theta_min": ev_theta_min, "trim": ev_trim, "level": ev_level}
    t0, y0 = 0.0, initial_state(flyout, plant)[:, 0]
    holding_since = 0.0 if completion(t0, y0) >= 0 else None
    segments, found = [], {k: [] for k in located}
    while True:
        if holding_since is None:
            span, terminal = (t0, flyout.t_max_s), [ev_stall, ev_impact, ev_start]
        else:
            span, terminal = (t0, min(holding_since + crit.hold_s, flyout.t_max_s)), [ev_stall, ev_impact, ev_break]
        sol = solve_ivp(fun, span, y0, method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                        events=[*terminal, *located.values()])
        segments.append(sol)
        for k, name in enumerate(located):
            found[name].append(sol.t_events[len(terminal) + k])
        t0, y0 = float(sol.t[-1]), sol.y[:, -1]
        if sol.status == 0:  # the segment's end: the hold completed, or the end of time
            done = holding_since is not None and t0 >= holding_since + crit.hold_s - 1e-9
            end = Outcome.FLYAWAY if done else Outcome.TIMEOUT
            break
        if sol.status < 0:
            end = Outcome.DIVERGED
            break
        fired = [k for k in range(len(terminal)) if sol.t_events[k].size]
        if fired[0] == 0:
            end = Outcome.STALL
            break
        if fired[0] == 1:
            end = Outcome.IMPACT
            break
        holding_since = t0 if holding_since is None else None  # the conditions began, or broke: go on
    events = {k: np.concatenate(v) for k, v in found.items()}
    return PiecewiseSolution(tuple(segments), events, end)


def _one(flyout: Flyout, run: Runs, rtol, atol, history_dt):
    plant = Plant.of(flyout, run)
    sol = _solve(flyout, plant, rtol, atol)
    t_end = sol.t_end
    # The monitor's samples: a fine grid and the located events, in time order.
    events = np.concatenate(list(sol.events.values()))
    ts = np.unique(np.concatenate([np.arange(0.0, t_end, SAMPLE_S), events[events < t_end], [t_end]]))
    ys = sol.sol(ts)
    _, pts = rates(flyout, plant.take(np.zeros(ts.size, dtype=int)), ys, with_point=True)
    monitor = FlyoutMonitor(plant.q_trim, plant.trim_along_g, Criteria.of(flyout))
    samples = sample_of(ys, pts)
    for k in range(ts.size):
        last = k == ts.size - 1
        monitor.observe(float(ts[k]), float(ts[k] - ts[k - 1]) if k else 0.0, samples.take(slice(k, k + 1)),
                        0.0 if last else float(ts[k + 1] - ts[k]), sol.end if last else None)
        if not monitor.keep[0]:
            break
    metrics = monitor.finish(t_end)
    history = None
    if history_dt:
        th = np.append(np.arange(0.0, t_end, history_dt), t_end)
        yh = sol.sol(th)
        _, ph = rates(flyout, plant.take(np.zeros(th.size, dtype=int)), yh, with_point=True)
        history = History.of(history_rows(flyout, th, yh, ph))
    return metrics, history, sol


def fly_dop853(flyout: Flyout, runs: Runs, rtol: float = RTOL, atol: float = ATOL, record=(),
               history_dt: float = 0.01) -> FlyoutResult:
    """Fly each run with DOP853 (solve_ivp, segment after segment): the reference integrator."""
    n = len(runs)
    met = Metrics.empty(n)
    histories = {}
    for i in range(n):
        metrics, history, _ = _one(flyout, runs.take([i]), rtol, atol, history_dt if i in record else None)
        met.put([i], metrics)
        if history is not None:
            histories[i] = history
    return FlyoutResult(flyout, runs, met, histories, "dop853", None)


def dense_solution(flyout: Flyout, run: Runs, rtol: float = RTOL, atol: float = ATOL) -> PiecewiseSolution:
    """The solve_ivp solution of one run (for comparisons against the batch engine's states)."""
    return _solve(flyout, Plant.of(flyout, run), rtol, atol)
