"""Direct collocation on a uniform mesh with Radau IIA points, for a CasADi ``Opti`` problem.

Why collocation (not multiple shooting): the fly-out's binding constraint is a path constraint (theta >= 0
after the exit, touched once somewhere in the middle of the fly-out); collocation puts the state at every
collocation point in the NLP, so the path constraints hold at all of them, not only at shooting nodes, and
the NLP stays sparse with no integrator (and no integrator sensitivities) inside it. Radau IIA points
include each interval's end (continuity is the shared point itself), are stiffly accurate (the pitch mode
of a stable aircraft is fast at speed) and of order 2d - 1 (5 at the default degree 3).

Controls are constant over an interval (for the ski jump: the effector rate, so the effector position is
piecewise linear in time, as a rate-limited actuator moves). The final time is a decision variable: the
mesh is uniform in t / t_f.

The collocation equations of all intervals are one matrix product: with S the states at every point in
time order (column 0 the initial state, column k d + j collocation point j of interval k, column (k + 1) d
the end of interval k), ``S @ D == h * f(S[:, 1:], U)``, D holding the Lagrange derivative weights.
"""

from dataclasses import dataclass

import casadi as ca
import numpy as np

from aircraft import InputError, checks
from aircraft.defaults import OPTIMAL_INTERVALS_MAX

SCHEME = "radau"


@dataclass(frozen=True)
class Mesh:
    """``intervals`` uniform mesh intervals of ``degree`` Radau collocation points each."""

    intervals: int
    degree: int = 3

    def __post_init__(self):
        checks.integer("intervals", self.intervals, 4, OPTIMAL_INTERVALS_MAX)
        checks.integer("degree", self.degree, 1, 9)

    @property
    def tau(self) -> np.ndarray:
        """Points within an interval, as fractions of it: 0 and the collocation points (the last is 1)."""
        return np.append(0.0, ca.collocation_points(self.degree, SCHEME))

    @property
    def points(self) -> int:
        """The number of columns of S: the initial point and every collocation point."""
        return self.intervals * self.degree + 1

    @property
    def fractions(self) -> np.ndarray:
        """Each column of S as a fraction of the final time."""
        k = np.repeat(np.arange(self.intervals), self.degree)
        j = np.tile(np.arange(1, self.degree + 1), self.intervals)
        return np.append(0.0, (k + self.tau[j]) / self.intervals)

    @property
    def nodes(self) -> np.ndarray:
        """Columns of S at the mesh nodes (interval ends), the initial point first."""
        return np.arange(0, self.points, self.degree)

    def derivative_matrix(self) -> np.ndarray:
        """D (points, points - 1): column k d + j - 1 holds the derivative, at collocation point j of interval
        k, of the Lagrange polynomial through that interval's d + 1 points, times the interval length."""
        tau, d = self.tau, self.degree
        weights = np.zeros((d + 1, d + 1))  # weights[r, j]: derivative of basis r at point j
        for r in range(d + 1):
            basis = np.poly1d([1.0])
            for s in range(d + 1):
                if s != r:
                    basis *= np.poly1d([1.0, -tau[s]]) / (tau[r] - tau[s])
            weights[r] = np.polyder(basis)(tau)
        out = np.zeros((self.points, self.points - 1))
        for k in range(self.intervals):
            out[k * d: k * d + d + 1, k * d: k * d + d] = weights[:, 1:]
        return out


@dataclass(frozen=True, eq=False)
class Transcription:
    """The decision variables of a collocated trajectory (``scaled``: what IPOPT sees) and their physical
    values: ``states`` (n_x, points), ``controls`` (n_u, intervals), ``point_controls`` (n_u, points - 1: the
    control of each collocation point), ``t_final``."""

    mesh: Mesh
    scaled_states: ca.MX
    scaled_controls: ca.MX
    scaled_t_final: ca.MX
    states: ca.MX
    controls: ca.MX
    point_controls: ca.MX
    t_final: ca.MX


def collocate(opti: ca.Opti, dynamics: ca.Function, x_scale, u_scale, t_scale: float, mesh: Mesh) -> Transcription:
    """Add the trajectory's variables and collocation equations to ``opti``.

    Parameters
    ----------
    opti : casadi.Opti
    dynamics : casadi.Function
        (x (n_x), u (n_u)) -> dx/dt (n_x), physical units (per second).
    x_scale, u_scale : sequence of float
        Typical magnitude of each state and control: the variables IPOPT sees are the values over these.
    t_scale : float
        Typical final time, s.
    mesh : Mesh

    Returns
    -------
    Transcription
    """
    x_scale = np.asarray(x_scale, dtype=float)
    u_scale = np.asarray(u_scale, dtype=float)
    n_x, n_u, n, d = x_scale.size, u_scale.size, mesh.intervals, mesh.degree
    if dynamics.size1_in(0) != n_x or dynamics.size1_in(1) != n_u:
        raise InputError(f"dynamics take {dynamics.size1_in(0)} states and {dynamics.size1_in(1)} controls, "
                         f"scales give {n_x} and {n_u}")
    zs = opti.variable(n_x, mesh.points)
    us = opti.variable(n_u, n)
    ts = opti.variable()
    states = ca.diag(x_scale) @ zs
    controls = ca.diag(u_scale) @ us
    t_final = t_scale * ts
    point_controls = controls @ _sparse(np.kron(np.eye(n), np.ones((1, d))))
    rates = dynamics.map(n * d)(states[:, 1:], point_controls)
    h = t_final / n
    opti.subject_to(ca.vec(zs @ _sparse(mesh.derivative_matrix()) - ca.diag(1.0 / x_scale) @ (h * rates)) == 0)
    return Transcription(mesh, zs, us, ts, states, controls, point_controls, t_final)


def _sparse(matrix: np.ndarray) -> ca.DM:
    """A CasADi matrix holding only the nonzeros of ``matrix`` (a dense one makes every product dense)."""
    cols, rows = np.nonzero(matrix.T)  # column-major, CasADi's order of nonzeros
    return ca.DM(ca.Sparsity.triplet(*matrix.shape, rows.tolist(), cols.tolist()), matrix[rows, cols])
