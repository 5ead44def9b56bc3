"""Single reference fly-outs with scipy's solve_ivp (DOP853), events located by its root finder.

The same equations as the batch engine (sim.dynamics.rates) and the same outcome rules (sim.monitor):
solve_ivp locates, as events, the monitor's stall and completion conditions (terminal), the minima of
the flight-path angle (theta' = 0 rising), the trim-speed crossing and vy = 0 (the peaks and troughs
sink is measured between); the monitor is then fed the solution at those events and every SAMPLE_S
between them, with rates. For checking the batch engine and for single runs where the step should
not matter.
"""

import numpy as np
import pandas as pd
from scipy.integrate import solve_ivp

from .dynamics import VY, Plant, history_rows, initial_state, rates
from .engine import FlyoutResult, sample_of
from .monitor import FlyoutMonitor, Outcome, completion_margin, stall_margin
from .results import HISTORY_COLUMNS, History, Metrics
from .setup import Flyout, Runs

RTOL, ATOL = 1e-10, 1e-10
SAMPLE_S = 1e-3  # spacing of the dense-output samples fed to the monitor (maxima of alpha and load factor)


def _one(flyout: Flyout, run: Runs, rtol, atol, history_dt):
    plant = Plant.of(flyout, run)
    q_trim = float(plant.q_trim[0])
    stall = flyout.aircraft.alpha_stall_rad

    def point(t, y):
        return rates(flyout, plant, np.asarray(y, dtype=float).reshape(-1, 1), with_point=True)

    def fun(t, y):
        return rates(flyout, plant, np.asarray(y, dtype=float).reshape(-1, 1))[0][:, 0]

    def ev_stall(t, y):
        return float(stall_margin(point(t, y)[1].alpha[0], stall))

    def ev_done(t, y):
        p = point(t, y)[1]
        return float(completion_margin(p.theta[0], p.theta_dot[0], p.q_nd[0], q_trim)) if t > 0 else -1.0

    def ev_theta_min(t, y):
        return float(point(t, y)[1].theta_dot[0])

    def ev_trim(t, y):
        return float(point(t, y)[1].q_nd[0] - q_trim)

    def ev_level(t, y):
        return float(y[VY])

    ev_stall.terminal, ev_stall.direction = True, 1.0
    ev_done.terminal, ev_done.direction = True, 1.0
    ev_theta_min.direction = 1.0
    ev_trim.direction = 1.0
    y0 = initial_state(flyout, plant)[:, 0]
    sol = solve_ivp(fun, (0.0, flyout.t_max_s), y0, method="DOP853", rtol=rtol, atol=atol, dense_output=True,
                    events=[ev_stall, ev_done, ev_theta_min, ev_trim, ev_level])
    t_end = float(sol.t[-1])
    if sol.status == 1:
        end = Outcome.STALL if sol.t_events[0].size else Outcome.FLYAWAY
    elif sol.status == 0:
        end = Outcome.TIMEOUT
    else:
        end = Outcome.DIVERGED
    # The monitor's samples: a fine grid and the located events, in time order.
    events = np.concatenate([sol.t_events[k] for k in (2, 3, 4)])
    ts = np.unique(np.concatenate([np.arange(0.0, t_end, SAMPLE_S), events[events < t_end], [t_end]]))
    ys = sol.sol(ts)
    _, pts = rates(flyout, plant.take(np.zeros(ts.size, dtype=int)), ys, with_point=True)
    monitor = FlyoutMonitor(plant.q_trim, stall, flyout.max_sink_ft)
    samples = sample_of(ys, pts)
    for k in range(ts.size):
        last = k == ts.size - 1
        monitor.observe(float(ts[k]), float(ts[k] - ts[k - 1]) if k else 0.0, samples.take(slice(k, k + 1)),
                        0.0 if last else float(ts[k + 1] - ts[k]), end if last else None)
        if not monitor.keep[0]:
            break
    metrics = monitor.finish(t_end)
    history = None
    if history_dt:
        th = np.append(np.arange(0.0, t_end, history_dt), t_end)
        yh = sol.sol(th)
        _, ph = rates(flyout, plant.take(np.zeros(th.size, dtype=int)), yh, with_point=True)
        history = History(pd.DataFrame(history_rows(flyout, th, yh, ph), columns=HISTORY_COLUMNS))
    return metrics, history, sol


def fly_dop853(flyout: Flyout, runs: Runs, rtol: float = RTOL, atol: float = ATOL, record=(),
               history_dt: float = 0.01) -> FlyoutResult:
    """Fly each run with DOP853 (one solve_ivp call per run): the reference integrator."""
    n = len(runs)
    met = Metrics.empty(n)
    histories = {}
    for i in range(n):
        metrics, history, _ = _one(flyout, runs.take([i]), rtol, atol, history_dt if i in record else None)
        met.put([i], metrics)
        if history is not None:
            histories[i] = history
    return FlyoutResult(flyout, runs, met, histories, "dop853", None)


def dense_solution(flyout: Flyout, run: Runs, rtol: float = RTOL, atol: float = ATOL):
    """The solve_ivp solution of one run (for comparisons against the batch engine's states)."""
    return _one(flyout, run, rtol, atol, None)[2]
