"""Curves of Neimark–Sacker (torus) bifurcations of cycles in two parameters, minimally augmented.

The condition is that ``e^{±iθ}`` (κ = cos θ) be multipliers: ``A = M̂² − 2κM̂ + I`` singular, with
``M̂ = M − f(φ_end) ĉᵀ`` the monodromy with its trivial multiplier moved to 0 (Wielandt deflation, so that
at κ = 1, R1, only the critical pair makes ``A`` singular).  Its kernel is two-dimensional, so ``A`` is
bordered twice and two entries of the 2 × 2 ``Σ`` are set to zero: the pair whose gradients are the best
conditioned at the start (MATCONT's choice).  κ is the curve's extra unknown; BifurcationKit's
``MinAugNS`` on shooting and MATCONT's NS curve.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import StartError
from ..core.kinds import Kind
from ..periodic.cycle_events import complex_pairs
from ..periodic.shooting import PeriodicOrbit, monodromy_product
from .bordered import bordered_solve
from .codim2_events import torus_curve_events
from .curves import CurveProblem

__all__ = ["TorusCurveProblem", "torus_angle"]

ENTRIES = ((0, 0), (0, 1), (1, 0), (1, 1))


def torus_angle(orbit: PeriodicOrbit) -> float:
    """κ = cos θ of the complex pair of multipliers nearest the unit circle (a torus curve's extra unknown)."""
    pairs = complex_pairs(orbit.nontrivial_multipliers)
    if pairs.size == 0:
        raise StartError("a torus curve needs a cycle with a complex pair of multipliers")
    return float(pairs[np.argmin(np.abs(np.abs(pairs) - 1))].real)



class TorusCurveProblem(CurveProblem):
    """A curve of tori of cycles (NS); unknowns ``(X, T, p_a, p_b, κ)``."""

    kind = Kind.NS
    critical = 3
    pinned = (1.0,)
    extra = 1
    integrates_along_null_vector = False

    def __init__(self, *args, **options):
        super().__init__(*args, **options)
        self.pair = ENTRIES[0], ENTRIES[3]

    def deflation(self, p) -> np.ndarray:
        """ĉ with ĉᵀf(x_ref) = 1: M̂ = M − f(φ_end) ĉᵀ moves the trivial multiplier 1 to 0 and keeps the others."""
        normal = self.flow.rhs(self.reference, p)
        return normal / (normal @ normal)

    def condition(self, points, period, p, segments, jacobian, kappa, pair=None):
        """Rows (σ_{ij}, its gradient) of the doubly bordered ``M̂² − 2κM̂ + I`` for the entries ``pair``."""
        n, m = self.n, self.m
        c = self.deflation(p)
        M = monodromy_product([s.monodromy for s in segments]) - np.outer(segments[-1].f, c)
        A = M @ M - 2 * kappa * M + np.eye(n)
        V, S, W = bordered_solve(A, *self.borders)
        # d(A y) = dM̂[M̂ y] + M̂ dM̂[y] − 2κ dM̂[y], each dM̂[·] by the tangent field from that direction.
        rows, values = [], []
        for (i, j) in (self.pair if pair is None else pair):
            wi, vj = W[:, i], V[:, j]
            grad = np.zeros(n * m + 4)
            for y, weight in ((M @ vj, wi), (vj, M.T @ wi - 2 * kappa * wi)):
                grad[:n * m + 3] += self._product_gradient(points, period, p, segments, y, weight, c)
            grad[-1] = -2 * wi @ M @ vj
            rows.append(-grad)
            values.append(S[i, j])
        return rows, values, A, V, S, W

    def _product_gradient(self, points, period, p, segments, y, w, c):
        """Gradient w.r.t. (X, T, p_a, p_b) of wᵀ M̂(u) y, M̂ = M_{m−1}⋯M_0 − f(φ_end)ĉᵀ, from the tangent field
        along y's images (and, for the deflation, the end point's own variation)."""
        n, m = self.n, self.m
        g = np.zeros(n * m + 3)
        last = segments[-1]
        # −(ĉᵀy) wᵀ d f(φ_end), with dφ_end = M_{m−1} dx_{m−1} + f_end dT/m + s_{m−1} dp.
        row = -(c @ y) * (w @ last.jacobian_end)
        g[(m - 1) * n:m * n] += row @ last.monodromy
        g[n * m] += row @ last.f / m
        g[n * m + 1:] += row @ last.sensitivity
        images = [y]
        for s in segments[:-1]:
            images.append(s.monodromy @ images[-1])
        lefts = [w]
        for s in reversed(segments[1:]):
            lefts.append(s.monodromy.T @ lefts[-1])
        lefts = lefts[::-1]
        for i, (s, d, left) in enumerate(zip(segments, images, lefts)):
            run = self.tangent_flow.run(np.concatenate([points[i], d]), period / m, p, monodromy=True,
                                        sensitivities=self.indices, rtol=self.shooting.rtol, atol=self.shooting.atol)
            g[i * n:(i + 1) * n] = left @ run.monodromy[n:, :n]
            g[n * m] += left @ s.jacobian_end @ run.x[n:] / m
            g[n * m + 1:] += left @ run.sensitivity[n:]
        return g

    def operator_at(self, orbit, kappa):
        """M̃² − 2κM̃ + I at ``orbit`` (M̃ the monodromy deflated of its trivial multiplier), with two null vectors."""
        M = orbit.monodromy - np.outer(self.flow.rhs(orbit.state, orbit.parameters), self.deflation(orbit.parameters))
        return M @ M - 2 * kappa * M + np.eye(self.n), 2

    def initial_extra(self, orbit: PeriodicOrbit) -> float:
        """κ at ``orbit``: the cosine of its complex pair nearest the unit circle."""
        return torus_angle(orbit)

    def start(self, orbit, extra=None):
        """As every curve, and then the pair of entries of Σ whose gradients are the best conditioned there."""
        evaluation = super().start(orbit, extra)
        self.pair = self.best_pair(evaluation.u)
        return self.evaluate(evaluation.u)

    def best_pair(self, u):
        """The two entries of Σ whose gradient rows are the best conditioned pair at ``u``."""
        points, period, p, kappa = self.unpack(u)
        segments = self.segment_runs(points, period, p, self.directions)
        _, jacobian = self.shooting.assemble(points, p, segments, 2, self.reference)
        best, chosen = -1.0, self.pair
        for a in range(4):
            for b in range(a + 1, 4):
                pair = (ENTRIES[a], ENTRIES[b])
                rows = np.array(self.condition(points, period, p, segments, jacobian, kappa, pair)[0])
                s = np.linalg.svd(rows, compute_uv=False)
                if s[-1] / s[0] > best:
                    best, chosen = s[-1] / s[0], pair
        return chosen

    def events(self) -> tuple:
        """R1, R2, LPNS, PDNS and the turning points (``codim2_events.torus_curve_events``)."""
        return torus_curve_events()
