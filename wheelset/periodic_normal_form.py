"""Normal-form coefficients of fold (LPC) and flip (PD) bifurcations of cycles (generic).

Both come from the Poincaré map ``P`` on the hyperplane Σ through the cycle
point ``x*``, normal to ``n = f(x*)``, whose derivatives follow from the
variational equations of ``compiled`` (first and second order, exact) and a
Richardson-extrapolated central difference of the second derivative for the third.

Along a direction ``v`` in Σ, with ``z1 = φ_x v``, ``z2 = φ_xx[v, v]`` at the
return time τ, ``f_e = f(φ)`` and ``J_e = f_x(φ)``:

    τ'  = −⟨n, z1⟩ / ⟨n, f_e⟩,
    P'' = Π (J_e f_e τ'² + 2 J_e z1 τ' + z2),   Π = I − f_e nᵀ / ⟨n, f_e⟩.

LPC.  In the periodic normal form of Kuznetsov, Govaerts, Doedel & Dhooge
(SIAM J. Numer. Anal. 43, 2005), ``dτ/dt = 1 − ξ + aξ², dξ/dt = bξ²``: the
coordinate ξ is fixed by the period (a cycle at ξ has return time T(1 + ξ)),
so on the centre manifold of P, with ``P v = v`` and ``⟨w, v⟩ = 1``,

    b = ⟨w, P''[v, v]⟩ / (2 τ'[v]),

independent of how ``v`` is scaled.  This is the coefficient MATCONT prints.

PD.  With ``P v = −v``, ``|v| = 1`` and ``⟨w, v⟩ = 1``, the flip coefficient of
the map ``x ↦ −x + c_map x³`` is
``c_map = ⟨w, P'''[v,v,v]⟩/6 + ⟨w, P''[v, (I − P')⁻¹ P''[v,v]]⟩/2``.  The
periodic normal form ``dξ/dt = c ξ³`` has ``c = −c_map |Π v0|² / T`` when the
antiperiodic eigenfunction ``v0(τ)`` is normalised by ``∫₀¹ |v0|² dτ = 1`` in
rescaled time (MATCONT's normalisation of ``v``); ``coefficient_invariant``
below.  MATCONT also scales its discrete adjoint by a mesh-dependent 1-norm,
so its printed PD value can differ from this by a factor; see the book.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .compiled import CompiledFlow
from .shooting import PeriodicOrbit


@dataclass(frozen=True)
class PoincareMap:
    """Derivatives of the return map of ``orbit`` on the hyperplane through ``orbit.state``."""

    flow: CompiledFlow
    orbit: PeriodicOrbit
    rtol: float = 1e-12
    atol: float = 1e-15

    @property
    def normal(self) -> np.ndarray:
        return self.flow.rhs(self.orbit.state, self.orbit.parameters)

    def projector(self, f_end) -> np.ndarray:
        n = self.normal
        return np.eye(len(n)) - np.outer(f_end, n) / (n @ f_end)

    def jacobian(self) -> np.ndarray:
        """P' as an n×n matrix (it maps f to 0 and Σ into Σ)."""
        return self.projector(self.normal) @ self.orbit.monodromy

    def return_time(self, x) -> float:
        """Time of first return of ``x`` to the hyperplane (Newton from the period).

        Converged when the Newton step is below 1e-13 τ, or when it stops
        shrinking below 1e-9 τ: there the integrator's own error (rtol) is the
        floor and further steps only wander in that noise.
        """
        n, x_star, p = self.normal, self.orbit.state, self.orbit.parameters
        tau = self.orbit.period
        previous = np.inf
        for _ in range(30):
            run = self.flow.flow(x, tau, p, rtol=self.rtol, atol=self.atol)
            g = n @ (run["x"] - x_star)
            step = -g / (n @ run["f"])
            tau += step
            if abs(step) < 1e-13 * tau or (abs(step) < 1e-9 * tau and abs(step) >= 0.5 * previous):
                return tau
            previous = abs(step)
        raise RuntimeError(f"return time to the Poincaré section did not converge: last Newton step "
                           f"{step:.3g} s at τ = {tau:.12g} s after 30 iterations, from a point "
                           f"{np.linalg.norm(np.asarray(x) - x_star):.3g} from the cycle")

    def second_derivative(self, direction, base=None):
        """``(P''[v, v], τ'[v])`` at ``base`` (default the cycle point) along ``direction``."""
        if base is None:
            base, tau = self.orbit.state, self.orbit.period
        else:
            base = np.asarray(base, dtype=float)
            tau = self.return_time(base)
        p = self.orbit.parameters
        run = self.flow.flow(base, tau, p, direction=direction, rtol=self.rtol, atol=self.atol)
        f_end, z1, z2 = run["f"], run["z1"], run["z2"]
        J = self.flow.jacobian(run["x"], p)
        n = self.normal
        tau1 = -(n @ z1) / (n @ f_end)
        return self.projector(f_end) @ (J @ f_end * tau1 ** 2 + 2 * J @ z1 * tau1 + z2), tau1


def _critical_vectors(A: np.ndarray, multiplier: float, flow_direction: np.ndarray):
    """Right and left eigenvectors of P' for the eigenvalue nearest ``multiplier``, ⟨w, v⟩ = 1, |v| = 1.

    P' maps the flow direction to 0; that trivial eigenvalue is never the critical one.
    """
    values, right = np.linalg.eig(A)
    along_flow = np.abs(np.real(right).T @ flow_direction) / np.linalg.norm(flow_direction) > 1 - 1e-8
    distance = np.where(along_flow, np.inf, np.abs(values - multiplier))
    k = int(np.argmin(distance))
    v = np.real(right[:, k])
    v /= np.linalg.norm(v)
    values_left, left = np.linalg.eig(A.T)
    w = np.real(left[:, int(np.argmin(np.abs(values_left - multiplier)))])
    return v, w / (w @ v), float(np.real(values[k]))


def fold_coefficient(flow: CompiledFlow, orbit: PeriodicOrbit) -> float:
    """The LPC coefficient b of the formula above, evaluated on ``orbit``.

    Exact only at the fold itself.  Near it, the error is proportional to the
    distance along the branch, which moves like the square root of the parameter
    distance; ``continuation`` therefore averages orbits on both sides of the fold.
    """
    poincare = PoincareMap(flow, orbit)
    v, w, _ = _critical_vectors(poincare.jacobian(), 1.0, poincare.normal)
    second, tau1 = poincare.second_derivative(v)
    return float(w @ second / (2 * tau1))


@dataclass(frozen=True)
class FlipCoefficients:
    map_coefficient: float
    """c_map of the Poincaré map x ↦ −x + c_map x³, x the unit coordinate along v."""
    coefficient_invariant: float
    """c of dξ/dt = c ξ³ with ∫₀¹|v0|²dτ = 1 (MATCONT's normalisation of the eigenfunction)."""


def flip_coefficients(flow: CompiledFlow, orbit: PeriodicOrbit, relative_step: float = 1e-4) -> FlipCoefficients:
    """Normal-form coefficients at a period-doubling (flip) of cycles."""
    poincare = PoincareMap(flow, orbit)
    A = poincare.jacobian()
    v, w, _ = _critical_vectors(A, -1.0, poincare.normal)
    B_vv, _ = poincare.second_derivative(v)
    h2 = np.linalg.solve(np.eye(len(v)) - A, B_vv)
    h2 = poincare.projector(poincare.normal) @ h2
    B_vh = 0.5 * (poincare.second_derivative(v + h2)[0] - B_vv - poincare.second_derivative(h2)[0])
    def central(eps):
        return (poincare.second_derivative(v, orbit.state + eps * v)[0]
                - poincare.second_derivative(v, orbit.state - eps * v)[0]) / (2 * eps)

    eps = relative_step * max(np.abs(orbit.points).max(), 1e-12)
    C_vvv = (4 * central(eps / 2) - central(eps)) / 3  # Richardson: O(ε⁴)
    c_map = float(w @ C_vvv / 6 + w @ B_vh / 2)

    values, right = np.linalg.eig(orbit.monodromy)
    v0 = np.real(right[:, int(np.argmin(np.abs(values + 1.0)))])
    energy = flow.flow(orbit.state, orbit.period, orbit.parameters, direction=v0)["energy"]
    v0 = v0 / np.sqrt(energy / orbit.period)
    section = poincare.projector(poincare.normal) @ v0
    return FlipCoefficients(c_map, -c_map * float(section @ section) / orbit.period)
