"""Normal-form coefficients of bifurcations of cycles: fold (LPC), flip (PD) and cusp of cycles (CPC).

All come from the Poincaré map ``P`` on the hyperplane Σ through the cycle
point ``x*``, normal to ``n = f(x*)``.  Its first and second derivatives
follow from the variational equations (exact); the third is a
Richardson-extrapolated central difference of the second.

Along a direction ``v`` in Σ, with ``z1 = φ_x v``, ``z2 = φ_xx[v, v]`` at the
return time τ, ``f_e = f(φ)`` and ``J_e = f_x(φ)``:

    τ'  = −⟨n, z1⟩ / ⟨n, f_e⟩,
    P'' = Π (J_e f_e τ'² + 2 J_e z1 τ' + z2),   Π = I − f_e nᵀ / ⟨n, f_e⟩.

**LPC.**  In the periodic normal form of Kuznetsov, Govaerts, Doedel & Dhooge
(SIAM J. Numer. Anal. 43, 2005), ``dτ/dt = 1 − ξ + aξ², dξ/dt = bξ²``, the
coordinate ξ is fixed by the period (a cycle at ξ returns after T(1 + ξ)), so
on the centre manifold of P, with ``P'v = v`` and ``⟨w, v⟩ = 1``,

    b = ⟨w, P''[v, v]⟩ / (2 τ'[v]),

independent of how ``v`` is scaled.  This is what MATCONT's ``nf_LPC`` prints.

**CPC.**  Where b = 0 the normal form is ``dξ/dt = cξ³`` with the same ξ; a
near-identity change ξ → ξ + αξ² moves a but not c, so c is invariant too.
On the centre manifold the map is ``y ↦ y + β3 y³`` with
``β3 = ⟨w, P'''[v,v,v]⟩/6 + ⟨w, P''[v, h2]⟩/2``, ``(I − P')h2 = P''[v,v]``,
``⟨w, h2⟩ = 0``; and ξ = τ'y/T to first order, so ``c = β3 T / τ'²``.
MATCONT's ``nf_CPC`` computes the same c in the collocation setting (with
a = 0), except that one public copy pairs B with a stale vector where it
should use h2, so its printed value can differ.

**PD.**  With ``P'v = −v``, ``|v| = 1`` and ``⟨w, v⟩ = 1``, the flip coefficient
of the map ``x ↦ −x + c_map x³`` is
``c_map = ⟨w, P'''[v,v,v]⟩/6 + ⟨w, P''[v, (I − P')⁻¹ P''[v,v]]⟩/2``; it does
not depend on the sign of v but on its length (unit here, the Euclidean
norm of the state).  The periodic normal form ``dξ/dt = c ξ³`` has
``c = −c_map |Π v0|² / T`` when the antiperiodic eigenfunction ``v0(τ)`` is
normalised by ``∫₀¹ |v0|² dτ = 1`` in rescaled time, as MATCONT normalises
``v``, and ``c/T`` when ``∫₀ᵀ |v0|² dt = 1`` in physical time, which does not
depend on where the section is nor on the time scale.  MATCONT's printed value is not this
number: ``nf_PD`` scales its discrete adjoint by a 1-norm and multiplies
where it should divide by ⟨w, v⟩ (see ``matcont``), so the two differ by a
factor that depends on the coordinates.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import NormalFormError
from ..fields.flow import Flow
from .shooting import PeriodicOrbit

__all__ = ["FlipCoefficients", "PoincareMap", "cusp_coefficient", "flip_coefficients", "fold_coefficient"]


@dataclass(frozen=True)
class PoincareMap:
    """Derivatives of the return map of ``orbit`` on the hyperplane through ``orbit.state``."""

    flow: Flow
    orbit: PeriodicOrbit
    rtol: float = 1e-12
    atol: float = 1e-15

    @property
    def normal(self) -> np.ndarray:
        """The hyperplane's normal: f at the section point."""
        return self.flow.rhs(self.orbit.state, self.orbit.parameters)

    def projector(self, f_end) -> np.ndarray:
        """The projection along f(φ) onto the hyperplane ⟂ the normal (maps a variation of the end point to one on Σ)."""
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
            run = self.flow.run(x, tau, p, rtol=self.rtol, atol=self.atol)
            g = n @ (run.x - x_star)
            step = -g / (n @ run.f)
            tau += step
            if not tau > 0:
                # Far from the cycle, the first crossing of the section is not near the period.
                raise NormalFormError(f"return time to the Poincaré section: Newton left τ > 0 (τ = {tau:.3g}) from "
                                      f"a point {np.linalg.norm(np.asarray(x) - x_star):.3g} from the cycle")
            if abs(step) < 1e-13 * tau or (abs(step) < 1e-9 * tau and abs(step) >= 0.5 * previous):
                return tau
            previous = abs(step)
        raise NormalFormError(f"return time to the Poincaré section did not converge: last Newton step "
                              f"{step:.3g} at τ = {tau:.12g} after 30 iterations, from a point "
                              f"{np.linalg.norm(np.asarray(x) - x_star):.3g} from the cycle")

    def second_derivative(self, direction, base=None):
        """``(P''[v, v], τ'[v])`` at ``base`` (default the cycle point) along ``direction``."""
        if base is None:
            base, tau = self.orbit.state, self.orbit.period
        else:
            base = np.asarray(base, dtype=float)
            tau = self.return_time(base)
        p = self.orbit.parameters
        run = self.flow.run(base, tau, p, direction=direction, rtol=self.rtol, atol=self.atol)
        J = self.flow.jacobian(run.x, p)
        n = self.normal
        tau1 = -(n @ run.z1) / (n @ run.f)
        return self.projector(run.f) @ (J @ run.f * tau1 ** 2 + 2 * J @ run.z1 * tau1 + run.z2), tau1

    def mixed_second_derivative(self, u, v, B_uu=None, B_vv=None) -> np.ndarray:
        """``P''[u, v]`` by polarisation of the quadratic form."""
        B_uu = self.second_derivative(u)[0] if B_uu is None else B_uu
        B_vv = self.second_derivative(v)[0] if B_vv is None else B_vv
        return 0.5 * (self.second_derivative(u + v)[0] - B_uu - B_vv)

    def third_derivative(self, v, relative_step: float = 1e-4, extrapolate: bool = True) -> np.ndarray:
        """P'''[v, v, v]: central differences of P''[v, v] along v, Richardson-extrapolated to O(ε⁴)
        (or, with ``extrapolate=False``, the plain O(ε²) difference: half the work, for sign tests)."""
        def central(eps):
            return (self.second_derivative(v, self.orbit.state + eps * v)[0]
                    - self.second_derivative(v, self.orbit.state - eps * v)[0]) / (2 * eps)

        eps = relative_step * max(np.abs(self.orbit.points).max(), 1e-12)
        return (4 * central(eps / 2) - central(eps)) / 3 if extrapolate else central(eps)


def critical_vectors(A: np.ndarray, multiplier: float, flow_direction: np.ndarray):
    """Right and left eigenvectors of P' for the eigenvalue nearest ``multiplier``, ⟨w, v⟩ = 1, ``|v|`` = 1.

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


def fold_coefficient(flow: Flow, orbit: PeriodicOrbit) -> float:
    """The LPC coefficient b of the formula above, evaluated on ``orbit`` (exact at a fold)."""
    poincare = PoincareMap(flow, orbit)
    v, w, _ = critical_vectors(poincare.jacobian(), 1.0, poincare.normal)
    second, tau1 = poincare.second_derivative(v)
    return float(w @ second / (2 * tau1))


def cusp_coefficient(flow: Flow, orbit: PeriodicOrbit) -> float:
    """The CPC coefficient c of ``dξ/dt = cξ³`` (module docstring), evaluated at a cusp of cycles."""
    poincare = PoincareMap(flow, orbit)
    A = poincare.jacobian()
    v, w, _ = critical_vectors(A, 1.0, poincare.normal)
    B_vv, tau1 = poincare.second_derivative(v)
    n = len(v)
    # (I − P')h2 = P''[v,v] − ⟨w, P''[v,v]⟩v on the complement of v (⟨w, h2⟩ = 0), h2 in Σ.
    normal = poincare.normal / np.linalg.norm(poincare.normal)
    bordered = np.zeros((n + 2, n + 2))
    bordered[:n, :n] = np.eye(n) - A
    bordered[:n, n] = v
    bordered[:n, n + 1] = normal
    bordered[n, :n] = w
    bordered[n + 1, :n] = normal
    rhs = np.concatenate([B_vv - (w @ B_vv) * v, [0.0, 0.0]])
    h2 = np.linalg.solve(bordered, rhs)[:n]
    beta3 = w @ poincare.third_derivative(v) / 6 + w @ poincare.mixed_second_derivative(v, h2, B_uu=B_vv) / 2
    return float(beta3 * orbit.period / tau1 ** 2)


@dataclass(frozen=True)
class FlipCoefficients:
    """The flip coefficient of a cycle in three normalisations (of the map, and of the flow in τ and in t)."""
    map_coefficient: float
    """c_map of the Poincaré map x ↦ −x + c_map x³, x the unit coordinate along v at the section point
    (it depends on where on the cycle the section is)."""
    rescaled: float
    """c of dξ/dt = c ξ³ with ∫₀¹|v0(τ)|²dτ = 1 in rescaled time τ = t/T (MATCONT's normalisation of v)."""
    physical: float
    """c with ∫₀ᵀ|v0(t)|²dt = 1: independent of the section point and of the time scale (= rescaled / T)."""


def flip_coefficients(flow: Flow, orbit: PeriodicOrbit, extrapolate: bool = True) -> FlipCoefficients:
    """Normal-form coefficients at a period-doubling (flip) of cycles (``extrapolate``: see ``third_derivative``)."""
    poincare = PoincareMap(flow, orbit)
    A = poincare.jacobian()
    v, w, _ = critical_vectors(A, -1.0, poincare.normal)
    B_vv, _ = poincare.second_derivative(v)
    h2 = poincare.projector(poincare.normal) @ np.linalg.solve(np.eye(len(v)) - A, B_vv)
    B_vh = poincare.mixed_second_derivative(v, h2, B_uu=B_vv)
    c_map = float(w @ poincare.third_derivative(v, extrapolate=extrapolate) / 6 + w @ B_vh / 2)

    values, right = np.linalg.eig(orbit.monodromy)
    v0 = np.real(right[:, int(np.argmin(np.abs(values + 1.0)))])
    energy = flow.run(orbit.state, orbit.period, orbit.parameters, direction=v0).energy
    v0 = v0 / np.sqrt(energy / orbit.period)
    section = poincare.projector(poincare.normal) @ v0
    rescaled = -c_map * float(section @ section) / orbit.period
    return FlipCoefficients(c_map, rescaled, rescaled / orbit.period)
