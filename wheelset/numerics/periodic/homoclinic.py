"""Where a branch of cycles ends without a bifurcation of cycles: the approach to a homoclinic or heteroclinic orbit.

As a cycle approaches an orbit that connects a saddle equilibrium x* to itself
(homoclinic) or to another (heteroclinic; for a symmetric cycle, x* to S x*),
its period grows without bound while the parameter converges (Kuznetsov,
*Elements*, §6.2): the cycle spends ever longer near x*, where the flow is
slow.  Near a saddle-focus the parameter converges in wiggles, and each
wiggle is a genuine fold of cycles (Shilnikov), infinitely many of them.
A continuation cannot follow that to its end, so it stops, and says so,
once the cycle passes within ``distance`` of an equilibrium, relative to its
own size:

    d = min_t ‖x(t) − x*‖_W / max_t ‖x(t) − x*‖_W

(``W`` the problem's metric of the state), after the period has grown by a
factor ``growth`` since the branch began.  x* is found by Newton's method on
``f(x) = 0`` from the slowest point of the sampled orbit.  The orbit is first
sampled coarsely (``COARSE`` points, cheap enough for every point of a branch),
and finely (``SAMPLES``) only where the coarse distance is within ``MARGIN`` of
the threshold: sampled uniformly in time, an orbit near a saddle puts most of its
samples near it, where it is slow, so the coarse distance is already close.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fields.flow import Flow
from .shooting import PeriodicOrbit

__all__ = ["Approach", "HomoclinicStop", "approach", "equilibrium_near"]

DISTANCE = 4e-3
"""Default relative distance below which a cycle is taken to approach a homoclinic or heteroclinic orbit."""
GROWTH = 1.5
"""Default factor by which the period must have grown since the start of the branch before the test runs."""
SAMPLES = 200
"""Points sampled along the computed part of the orbit, for the distance the branch's end reports."""
COARSE = 40
"""Points of the first, coarse sampling."""
MARGIN = 10.0
"""The coarse distance below ``MARGIN`` times the threshold calls for the fine sampling."""


@dataclass(frozen=True)
class Approach:
    """An equilibrium a cycle passes close to."""

    equilibrium: np.ndarray
    eigenvalues: np.ndarray
    distance: float
    """min ‖x(t) − x*‖ / max ‖x(t) − x*‖ in the problem's metric."""


def sample(flow: Flow, orbit: PeriodicOrbit, span: float, samples: int = SAMPLES) -> np.ndarray:
    """States along the computed part of ``orbit`` (each segment of duration ``span`` from its point)."""
    per_segment = max(samples // len(orbit.points), 2)
    return np.concatenate([flow.sample(x, span, orbit.parameters, per_segment)
                           for x in orbit.points])


def equilibrium_near(flow: Flow, start, parameters, iterations: int = 30, tolerance: float = 1e-12):
    """Newton's method on f(x) = 0 from ``start``; the equilibrium, or None if it does not converge."""
    x = np.array(start, dtype=float)
    scale = max(np.linalg.norm(x), 1e-300)
    for _ in range(iterations):
        try:
            step = np.linalg.solve(flow.jacobian(x, parameters), -flow.rhs(x, parameters))
        except np.linalg.LinAlgError:
            return None
        x = x + step
        if not np.all(np.isfinite(x)):
            return None
        if np.linalg.norm(step) <= tolerance * scale:
            return x
    return None


def approach(flow: Flow, orbit: PeriodicOrbit, span: float, weights, samples: int = SAMPLES,
             iterations: int = 30) -> Approach | None:
    """The equilibrium the orbit passes closest to (from its slowest sampled point), or None if Newton finds none
    in ``iterations``."""
    states = sample(flow, orbit, span, samples)
    speeds = np.array([np.linalg.norm(flow.rhs(x, orbit.parameters)) for x in states])
    x_star = equilibrium_near(flow, states[int(np.argmin(speeds))], orbit.parameters, iterations)
    if x_star is None:
        return None
    offsets = np.sqrt(((states - x_star) ** 2 * np.asarray(weights)).sum(axis=1))
    eigenvalues = np.linalg.eigvals(flow.jacobian(x_star, orbit.parameters))
    return Approach(x_star, eigenvalues[np.argsort(-eigenvalues.real)], float(offsets.min() / offsets.max()))


class HomoclinicStop:
    """The end condition of a branch of cycles (``problem``'s ``stop``): once its cycles approach an
    equilibrium, it says so; it keeps no state (the first cycle of the side is ``points[0]``)."""

    def __init__(self, flow: Flow, problem, distance: float = DISTANCE, growth: float = GROWTH):
        self.flow, self.problem = flow, problem
        self.distance, self.growth = distance, growth

    def __call__(self, point, points) -> str | None:
        """A message if ``point`` is close to a homoclinic or heteroclinic orbit, else None."""
        first_period = points[0].period
        if point.period < self.growth * first_period:
            return None
        span, weights = self.problem.shooting.span(point.period), self.problem.weights[:self.flow.dim]
        # Near a saddle Newton converges in a few steps from the slowest point; far from one it need not.
        coarse = approach(self.flow, point.orbit, span, weights, COARSE, iterations=8)
        if coarse is None or coarse.distance >= MARGIN * self.distance:
            return None
        found = approach(self.flow, point.orbit, span, weights)
        if found is None or found.distance >= self.distance:
            return None
        where = self.problem.describe(self.problem.pack(point.orbit))
        unstable = ", ".join(f"{mu:.4g}" for mu in found.eigenvalues if mu.real > 0)
        state = np.array2string(found.equilibrium, precision=6)
        return (f"the cycles approach a homoclinic or heteroclinic orbit at {where}: the period has grown to "
                f"{point.period:.6g} ({point.period / first_period:.2f} × the first cycle's) and the cycle passes "
                f"within {found.distance:.1e} of its size of the equilibrium x* = {state}"
                f" (unstable eigenvalues {unstable or 'none'})")
