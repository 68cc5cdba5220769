"""A fixed-mesh orthogonal collocation of a periodic orbit, as MATCONT discretises it (for ``matcont`` only).

Time is rescaled to τ ∈ [0, 1] (``u' = T f(u)``).  The mesh has ``ntst``
equal intervals; each carries ``ncol + 1`` equidistant nodes and ``ncol``
Gauss–Legendre collocation points.  A function is represented by its values
at the ``ntst·ncol + 1`` nodes and, inside an interval, by the Lagrange
polynomial through its nodes.  Integrals over [0, 1] are Newton–Cotes sums
over the nodes (MATCONT's ``wi``); pairings with a discrete adjoint are sums
over the collocation points.

This is not a solver: the cycle's nodal values are sampled from a periodic
orbit computed by shooting (exact to the integrator's tolerance), and the
collocation matrices of the linearised operator ``L = d/dτ − T f_x(u(τ))``
are built on them, so that MATCONT's normal-form formulas can be evaluated
as MATCONT evaluates them, on a mesh of one's choosing.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.polynomial.legendre import leggauss

from ..fields.flow import Flow
from ..fields.tensors import contract
from .shooting import PeriodicOrbit

__all__ = ["CollocatedCycle", "Mesh", "apply", "lagrange_matrices", "newton_cotes_weights"]


def lagrange_matrices(ncol: int):
    """``(values, derivatives)`` of the Lagrange basis on the nodes k/ncol at the Gauss points on [0, 1].

    ``values[k, c] = ℓ_k(z_c)`` (MATCONT's ``wt``), ``derivatives[k, c] = ℓ'_k(z_c)`` (``wpvec``).
    """
    nodes = np.linspace(0.0, 1.0, ncol + 1)
    gauss, weights = leggauss(ncol)
    z = (gauss + 1) / 2
    values = np.empty((ncol + 1, ncol))
    derivatives = np.empty((ncol + 1, ncol))
    for k in range(ncol + 1):
        others = np.delete(nodes, k)
        denominator = np.prod(nodes[k] - others)
        values[k] = np.prod(z[:, None] - others[None, :], axis=1) / denominator
        derivatives[k] = sum(np.prod(z[:, None] - np.delete(others, j)[None, :], axis=1)
                             for j in range(len(others))) / denominator
    return values, derivatives, weights / 2


def newton_cotes_weights(ncol: int) -> np.ndarray:
    """The closed (ncol + 1)-point Newton–Cotes weights on [0, 1] (exact for polynomials of degree ncol)."""
    nodes = np.linspace(0.0, 1.0, ncol + 1)
    vandermonde = np.vander(nodes, increasing=True).T
    moments = 1.0 / np.arange(1, ncol + 2)
    return np.linalg.solve(vandermonde, moments)


@dataclass(frozen=True)
class Mesh:
    """A collocation mesh as MATCONT's: ``ntst`` equal intervals of τ ∈ [0, 1], each with ``ncol`` Gauss points."""
    ntst: int
    ncol: int

    def __post_init__(self):
        if int(self.ntst) != self.ntst or self.ntst < 1 or int(self.ncol) != self.ncol or not 2 <= self.ncol <= 7:
            raise ValueError(f"a mesh needs ntst ≥ 1 and 2 ≤ ncol ≤ 7 (MATCONT's Newton–Cotes range), got "
                             f"{self.ntst} × {self.ncol}")

    @property
    def width(self) -> float:
        """The width 1/ntst of each interval in τ."""
        return 1.0 / self.ntst

    @property
    def nodes(self) -> np.ndarray:
        """τ of the ntst·ncol + 1 nodes."""
        return np.linspace(0.0, 1.0, self.ntst * self.ncol + 1)

    @cached_property
    def bases(self):
        """The Lagrange basis on an interval's nodes: values and derivatives at its collocation points, and weights."""
        return lagrange_matrices(self.ncol)

    @property
    def collocation_points(self) -> np.ndarray:
        """τ of the ntst·ncol collocation points, interval by interval."""
        z = (leggauss(self.ncol)[0] + 1) / 2
        return (np.arange(self.ntst)[:, None] + z[None, :]).ravel() * self.width

    @cached_property
    def quadrature(self) -> np.ndarray:
        """Weights of ∫₀¹ g dτ ≈ Σ_nodes weight·g (Newton–Cotes per interval, shared end nodes added)."""
        w = np.zeros(self.ntst * self.ncol + 1)
        local = newton_cotes_weights(self.ncol) * self.width
        for j in range(self.ntst):
            w[j * self.ncol:(j + 1) * self.ncol + 1] += local
        return w

    def at_collocation(self, nodal: np.ndarray) -> np.ndarray:
        """Values at the collocation points of a function given at the nodes (rows: nodes)."""
        values = self.bases[0]
        out = []
        for j in range(self.ntst):
            block = nodal[j * self.ncol:(j + 1) * self.ncol + 1]
            out.append(values.T @ block)
        return np.concatenate(out)


@dataclass
class CollocatedCycle:
    """A periodic orbit on a mesh: its nodal values, period and parameters."""

    mesh: Mesh
    nodal: np.ndarray
    """u at the nodes, shape (ntst·ncol + 1, n); the last row equals the first."""
    period: float
    parameters: np.ndarray

    @classmethod
    def from_orbit(cls, flow: Flow, orbit: PeriodicOrbit, mesh: Mesh, rtol: float = 1e-12) -> "CollocatedCycle":
        """Sample a shooting orbit at the nodes (each node integrated from the previous one)."""
        taus = mesh.nodes
        nodal = [orbit.state.copy()]
        for a, b in zip(taus[:-1], taus[1:]):
            nodal.append(flow.run(nodal[-1], (b - a) * orbit.period, orbit.parameters, rtol=rtol, atol=1e-15).x)
        nodal = np.array(nodal)
        nodal[-1] = nodal[0]
        return cls(mesh, nodal, orbit.period, np.array(orbit.parameters))

    @cached_property
    def at_collocation(self) -> np.ndarray:
        """The cycle's states at the collocation points."""
        return self.mesh.at_collocation(self.nodal)

    def linearised(self, field) -> np.ndarray:
        """The collocation rows of L v = v' − T f_x(u) v on the nodal values of v."""
        mesh, n = self.mesh, self.nodal.shape[1]
        values, derivatives, _ = mesh.bases
        size = (mesh.ntst * mesh.ncol + 1) * n
        L = np.zeros((mesh.ntst * mesh.ncol * n, size))
        points = self.at_collocation
        for j in range(mesh.ntst):
            for c in range(mesh.ncol):
                row = (j * mesh.ncol + c) * n
                A = field.jacobian(points[j * mesh.ncol + c], self.parameters)
                for k in range(mesh.ncol + 1):
                    column = (j * mesh.ncol + k) * n
                    L[row:row + n, column:column + n] += (derivatives[k, c] / mesh.width * np.eye(n)
                                                          - self.period * values[k, c] * A)
        return L

    def boundary(self, sign: int) -> np.ndarray:
        """Rows v(0) − sign·v(1) (sign +1: periodic; −1: antiperiodic)."""
        mesh, n = self.mesh, self.nodal.shape[1]
        size = (mesh.ntst * mesh.ncol + 1) * n
        rows = np.zeros((n, size))
        rows[:, :n] = np.eye(n)
        rows[:, size - n:] = -sign * np.eye(n)
        return rows

    def integral_row(self, nodal: np.ndarray) -> np.ndarray:
        """The row of ∫₀¹ ⟨g(τ), ·⟩ dτ for g given at the nodes (Newton–Cotes)."""
        return (self.mesh.quadrature[:, None] * nodal).ravel()

    def forms(self, field):
        """``(A, B, C)`` at each collocation point: the Jacobian and the second and third derivative tensors."""
        points = self.at_collocation
        return ([field.jacobian(x, self.parameters) for x in points],
                [field.derivative(x, self.parameters, 2) for x in points],
                [field.derivative(x, self.parameters, 3) for x in points])

    def rhs_at_collocation(self, field) -> np.ndarray:
        """f at the collocation points."""
        return np.array([field.rhs(x, self.parameters) for x in self.at_collocation])


def apply(tensors, *functions) -> np.ndarray:
    """A multilinear form applied pointwise: tensors and functions given at the collocation points."""
    return np.array([contract(T, *(f[k] for f in functions)) if T.ndim > 2 else T @ functions[0][k]
                     for k, T in enumerate(tensors)])
