"""MATCONT's normal-form coefficients of cycles, computed as its source computes them (for comparison only).

MATCONT (``LimitCycle/nf_PD.m``, ``nf_LPC.m``) works on the orthogonal
collocation of ``collocation``.  Its printed coefficients differ from the
invariant ones of ``periodic_normal_form`` in ways this module reproduces on
a mesh of one's choosing:

* **PD** (``nf_PD``).  v solves L v = 0 with v(1) = −v(0) and is scaled to
  ∫₀¹|v|²dτ = 1 (Newton–Cotes over the nodes); the discrete adjoint ŵ (one
  vector per collocation point) is scaled by its 1-norm, ‖ŵ‖₁ = 1; a periodic
  adjoint ψ with ψ·f = ½ gives a = ψ·B(v, v) and h2 from
  h2' − T A h2 = B(v, v) − 2a f, h2 periodic, ψ·h2 = 0.  It then prints

      c = ⅓ (ŵ·v) ŵ·[C(v,v,v)/T + 3B(v, h2) − 6a A v / T],

  where its manual's normalisation ⟨v*, v⟩ = ½ would give
  ``c_intended = ŵ·[...] / (6 ŵ·v)``: the printed value is
  ``2 (ŵ·v)² c_intended``.  ŵ·v is a ratio of integrals weighted by the
  1-norm of the adjoint in the model's coordinates, so the printed number
  depends on the coordinates (and, through the discretisation, a little on
  the mesh), not only on the dynamics.
* **LPC** (``nf_LPC``): b = ŵ·[B(v,v) + 2Av] / (2 ŵ·v) with v' − TAv = Tf,
  ∫⟨f, v⟩ = 0: a ratio, invariant; it must agree with ours.

All pairings ``ŵ·g`` are sums over the collocation points of ŵ_{j,c}·g(ζ_{j,c}).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import lu_factor, lu_solve

from ..fields.flow import Flow
from .collocation import CollocatedCycle, Mesh, apply
from .shooting import PeriodicOrbit

__all__ = ["PeriodDoublingAsMatcont", "cusp", "fold", "period_doubling"]


def _bordered(matrix: np.ndarray, column: np.ndarray, row: np.ndarray) -> np.ndarray:
    size = matrix.shape[0]
    out = np.zeros((size + 1, size + 1))
    out[:size, :size] = matrix
    out[:size, size] = column
    out[size, :size] = row
    return out


def _null_pair(matrix: np.ndarray, iterations: int = 8, tolerance: float = 1e-13):
    """Right and left null vectors of a nearly singular matrix (the borders MATCONT finds by solving).

    Inverse iteration on one LU factorisation, until both directions settle to ``tolerance`` (a full SVD of
    the collocation matrix costs 50 times more); the SVD's singular vectors where they do not settle, as at a
    cusp of cycles, where the multiplier 1 is defective and the smallest singular values are close."""
    factors = lu_factor(matrix)
    right, left = np.ones(matrix.shape[0]), np.ones(matrix.shape[0])
    for _ in range(iterations):
        new_right, new_left = lu_solve(factors, right), lu_solve(factors, left, trans=1)
        new_right /= np.linalg.norm(new_right)
        new_left /= np.linalg.norm(new_left)
        settled = max(1 - abs(new_right @ right), 1 - abs(new_left @ left)) < tolerance
        right, left = new_right, new_left
        if settled:
            return right, left
    U, _, Vh = np.linalg.svd(matrix)
    return Vh[-1], U[:, -1]


def _collocated(flow: Flow, orbit: PeriodicOrbit, mesh: Mesh):
    """What every MATCONT routine starts from: the field, the cycle on the mesh, its dimension, period and the
    linearised collocation equations."""
    cycle = CollocatedCycle.from_orbit(flow, orbit, mesh)
    return flow.field, cycle, cycle.nodal.shape[1], cycle.period, cycle.linearised(flow.field)


@dataclass(frozen=True)
class PeriodDoublingAsMatcont:
    """MATCONT's PD coefficient at a flip, as ``nf_PD`` computes it, with the intended value and the factor between
    them.
    """
    printed: float
    """The value ``nf_PD`` returns (what the paper prints)."""
    intended: float
    """With the manual's normalisation ⟨v*, v⟩ = ½ of the adjoint instead."""
    adjoint_pairing: float
    """ŵ·v, with ‖ŵ‖₁ = 1: printed = 2 (ŵ·v)² intended."""


def period_doubling(flow: Flow, orbit: PeriodicOrbit, mesh: Mesh) -> PeriodDoublingAsMatcont:
    """``nf_PD`` of MATCONT at a flip ``orbit`` (from shooting), evaluated on ``mesh``."""
    field, cycle, n, T, L = _collocated(flow, orbit, mesh)
    collocation_rows = L.shape[0]
    anti = np.vstack([L, cycle.boundary(-1)])
    right, left = _null_pair(anti)
    system = _bordered(anti, left, cycle.integral_row(right.reshape(-1, n)))
    rhs = np.zeros(system.shape[0])
    rhs[-1] = 1.0
    v = np.linalg.solve(system, rhs)[:-1].reshape(-1, n)
    v /= np.sqrt(cycle.mesh.quadrature @ np.sum(v ** 2, axis=1))
    w = np.linalg.solve(system.T, rhs)[:collocation_rows].reshape(-1, n)
    w /= np.abs(w).sum()
    A, B, C = cycle.forms(field)
    f = cycle.rhs_at_collocation(field)
    vc = mesh.at_collocation(v)

    # The periodic adjoint ψ (ψ·f = ½) and h2.
    periodic = np.vstack([L, cycle.boundary(1)])
    p_right, p_left = _null_pair(periodic)
    psi = np.linalg.solve(_bordered(periodic, p_left, p_right).T, rhs)[:collocation_rows].reshape(-1, n)
    psi /= 2 * np.sum(psi * f)
    Bvv = apply(B, vc, vc)
    a = float(np.sum(psi * Bvv))
    h2_system = _bordered(periodic, p_left, _pairing_row(mesh, psi, n))
    h2_rhs = np.concatenate([(Bvv - 2 * a * f).ravel(), np.zeros(n + 1)])
    h2 = np.linalg.solve(h2_system, h2_rhs)[:-1].reshape(-1, n)
    h2c = mesh.at_collocation(h2)

    bracket = apply(C, vc, vc, vc) / T + 3 * apply(B, vc, h2c) - 6 * a * apply(A, vc) / T
    wv = float(np.sum(w * vc))
    wr = float(np.sum(w * bracket))
    return PeriodDoublingAsMatcont(wv * wr / 3, wr / (6 * wv), wv)


def fold(flow: Flow, orbit: PeriodicOrbit, mesh: Mesh) -> float:
    """``nf_LPC`` of MATCONT at a fold ``orbit``: b = ŵ·[B(v,v) + 2Av] / (2 ŵ·v)."""
    field, cycle, n, T, L = _collocated(flow, orbit, mesh)
    collocation_rows = L.shape[0]
    f_nodes = np.array([field.rhs(x, cycle.parameters) for x in cycle.nodal])
    f = cycle.rhs_at_collocation(field)
    column = np.concatenate([-f.ravel(), np.zeros(n)])
    jac = np.zeros((L.shape[1] + 1, L.shape[1] + 1))
    jac[:collocation_rows, :-1] = L
    jac[:collocation_rows + n, -1] = column
    jac[collocation_rows:collocation_rows + n, :-1] = cycle.boundary(1)
    jac[-1, :-1] = cycle.integral_row(f_nodes)
    right, left = _null_pair(jac)
    system = _bordered(jac, left, right)
    rhs = np.zeros(system.shape[0])
    rhs[-1] = 1.0
    ext = np.linalg.solve(system, rhs)
    v = (T / ext[-2]) * ext[:-2].reshape(-1, n)
    w = np.linalg.solve(system.T, rhs)[:collocation_rows].reshape(-1, n)
    A, B, _ = cycle.forms(field)
    vc = mesh.at_collocation(v)
    return float(np.sum(w * (apply(B, vc, vc) + 2 * apply(A, vc))) / (2 * np.sum(w * vc)))


def _pairing_row(mesh: Mesh, weights: np.ndarray, n: int) -> np.ndarray:
    """The row of y ↦ Σ_{j,c} weights_{j,c}·y(ζ_{j,c}) on nodal values y (weights: one n-vector per point)."""
    values = mesh.bases[0]
    row = np.zeros((mesh.ntst * mesh.ncol + 1) * n)
    for j in range(mesh.ntst):
        for c in range(mesh.ncol):
            for k in range(mesh.ncol + 1):
                node = j * mesh.ncol + k
                row[node * n:(node + 1) * n] += values[k, c] * weights[j * mesh.ncol + c]
    return row


def _gauss_phase_row(mesh: Mesh, f: np.ndarray, n: int) -> np.ndarray:
    """The row of v ↦ Σ_j Δ_j Σ_c σ_c ⟨f(ζ_{j,c}), v(ζ_{j,c})⟩ (``nf_CPC``'s phase condition)."""
    sigma = mesh.bases[2]
    return _pairing_row(mesh, f * np.tile(sigma, mesh.ntst)[:, None] * mesh.width, n)


def cusp(flow: Flow, orbit: PeriodicOrbit, mesh: Mesh, stale: bool = True) -> float:
    """``nf_CPC`` of MATCONT at a cusp of cycles ``orbit``, evaluated on ``mesh``.

    It computes c = (1/6) φ₁*·[C(v,v,v) + 3B(v,h2) + 3A h2 + 3B(v,v) + 6Av] (a = 0 in its normal form) with
    v' − TAv = Tf, ⟨f, v⟩ = 0, φ₁*·v = 1, the generalised adjoint φ₂* and h2 from
    h2' − TAh2 = T[B(v,v) + 2Av + 2f], φ₂*·h2 = 0.  The public ``nf_CPC`` builds B(v, h2) from a stale
    vector: at every collocation point it uses B(v, ·) of the *last* collocation point of the last
    interval, applied to v there, instead of B(h2, ·); ``stale=True`` reproduces that, ``False`` the
    formula as meant (which equals the invariant c of ``periodic_normal_form.cusp_coefficient``).
    """
    field, cycle, n, T, L = _collocated(flow, orbit, mesh)
    rows = L.shape[0]
    f = cycle.rhs_at_collocation(field)
    periodic = np.vstack([L, cycle.boundary(1)])
    q, p = _null_pair(periodic)
    square = np.vstack([periodic, _gauss_phase_row(mesh, f, n)])
    J = np.hstack([square, np.append(p, 0.0)[:, None]])
    rhs = np.zeros(J.shape[0])
    rhs[:rows] = T * f.ravel()
    v = np.linalg.solve(J, rhs)[:-1].reshape(-1, n)
    vc = mesh.at_collocation(v)
    unit = np.zeros(J.shape[0])
    unit[-1] = 1.0
    jace = J.copy()
    jace[-1, :-1] = q
    w1 = np.linalg.solve(jace.T, unit)[:rows].reshape(-1, n)
    w1 /= np.sum(w1 * vc)
    jacee = jace.copy()
    jacee[:, -1] = np.concatenate([vc.ravel(), np.zeros(n + 1)])
    w2 = np.linalg.solve(jacee.T, np.append(T * _pairing_row(mesh, w1, n), 0.0))[:rows].reshape(-1, n)
    A, B, C = cycle.forms(field)
    Av, Bvv = apply(A, vc), apply(B, vc, vc)
    jace[-1, :-1] = _pairing_row(mesh, w2, n)
    h2 = np.linalg.solve(jace, np.concatenate([(T * Bvv + 2 * T * (Av + f)).ravel(), np.zeros(n + 1)]))[:-1]
    h2c = mesh.at_collocation(h2.reshape(-1, n))
    if stale:
        last = B[-1]
        Bh2v = np.array([np.einsum("ijk,j,k->i", last, vc[-1], vc[k]) for k in range(len(vc))])
    else:
        Bh2v = apply(B, h2c, vc)
    total = apply(C, vc, vc, vc) + 3 * Bh2v + 3 * apply(A, h2c) + 3 * Bvv + 6 * Av
    return float(np.sum(w1 * total) / 6)
