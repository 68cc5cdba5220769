"""Branch switching for cycles: onto the period-2 branch at a flip, onto the asymmetric branch at a
symmetry-breaking pitchfork of symmetric cycles.

At a flip the monodromy has an eigenvector v0 for −1: the doubled orbit, run twice round, is a point of the
period-2 branch's start, which leaves it along v0 carried round by the flow.  At a pitchfork of symmetric cycles
the half-period map H has an eigenvector for −1, so M = H² has one for +1 besides f: the asymmetric cycles leave
along it.  Both start with ``PeriodicOrbitProblem.start_along``; their ``first`` is the special point itself, so
the new branch is continued with ``continuation(problem, first, second, settings, start_is_special=True)`` (its
own zero is not found again in the first step), as ``branch_from`` does.
"""
from __future__ import annotations

import numpy as np

from ..fields.flow import Flow
from .cycle_points import SpecialCycle
from .cycles import PeriodicOrbitProblem, Scales
from .shooting import PeriodicOrbit, Shooting

__all__ = ["ASYMMETRY_FLOOR", "switch_at_flip", "switch_at_symmetry_breaking"]


def _sampled(flow: Flow, orbit: PeriodicOrbit, vector, duration: float, segments: int):
    """The orbit's state and ``vector``'s image under the flow at the starts of ``segments`` equal segments."""
    base, images = [], []
    for t in np.arange(segments) * duration / segments:
        run = flow.run(orbit.state, t, orbit.parameters, direction=vector)
        base.append(run.x)
        images.append(run.z1)
    return np.array(base), np.array(images)


def switch_at_flip(flow: Flow, pd: SpecialCycle, parameter_index, scales: Scales, amplitude: float,
                   segments: int = 1, **options):
    """The period-2 branch born at the flip ``pd``: ``(problem, first, second)``, from the doubled orbit along
    the flip eigenfunction (``scales.period`` is ignored: the doubled period sets it)."""
    orbit = pd.orbit
    values, vectors = np.linalg.eig(orbit.monodromy)
    v0 = np.real(vectors[:, int(np.argmin(np.abs(values + 1)))])
    v0 /= np.abs(v0).max()
    doubled_period = 2 * orbit.period
    shooting = Shooting(flow, segments)
    base, images = _sampled(flow, orbit, v0, doubled_period, segments)
    doubled = shooting.orbit(base, doubled_period, orbit.parameters)
    problem = PeriodicOrbitProblem(shooting, orbit.parameters, parameter_index,
                                   Scales(scales.state, doubled_period, scales.parameter), **options)
    direction = np.concatenate([images.ravel(), [0.0, 0.0]])
    return (problem, *problem.start_along(doubled, direction, amplitude, f"the flip at parameter {pd.parameter:.8g}"))


ASYMMETRY_FLOOR = 1e-2
"""A switch at a pitchfork lands on an asymmetric cycle only if ``|S x(T/2) − x(0)|`` (at the orbit's first point,
its components weighted as the step weighs them) exceeds this fraction of its step: on the asymmetric branch it
grows like the step (with m segments the first point carries about 1/√m of it), on the symmetric one it is the
corrector's error."""


def switch_at_symmetry_breaking(flow: Flow, sbp: SpecialCycle, parameter_index, scales: Scales,
                                amplitude: float, segments: int = 1, **options):
    """The asymmetric branch born at the pitchfork ``sbp`` of symmetric cycles: ``(problem, first, second)``.

    At the pitchfork the half-period map H has an eigenvector v for −1, so M = H² has v for +1 besides the
    trivial f: the asymmetric cycles leave the symmetric one along v, continued over whole periods (no symmetry).
    """
    orbit = sbp.orbit
    if orbit.half_map is None:
        raise ValueError("a symmetry-breaking pitchfork needs a symmetric cycle (one with a half-period map)")
    values, vectors = np.linalg.eig(orbit.half_map)
    v0 = np.real(vectors[:, int(np.argmin(np.abs(values + 1)))])
    v0 /= np.abs(v0).max()
    shooting = Shooting(flow, segments)
    base, images = _sampled(flow, orbit, v0, orbit.period, segments)
    whole = shooting.orbit(base, orbit.period, orbit.parameters)
    problem = PeriodicOrbitProblem(shooting, orbit.parameters, parameter_index, Scales(scales.state, orbit.period,
                                                                                      scales.parameter), **options)
    direction = np.concatenate([images.ravel(), [0.0, 0.0]])
    where = f"the pitchfork at parameter {sbp.parameter:.8g}"
    S = orbit.symmetry
    # the gap in the units of the step's size: each component weighted as the step weighs it
    units = np.sqrt(problem.weights[:flow.dim] / problem.weights[:flow.dim].max())

    def symmetric(candidate: PeriodicOrbit, size: float):
        # Newton may come back to the symmetric branch (the step's hyperplane cuts it too, as near a fold):
        # the cycle it reached is then its own mirror image half a period on, x(T/2) = S x(0).
        half = flow.run(candidate.state, candidate.period / 2, candidate.parameters).x
        gap = np.abs(units * (S @ half - candidate.state)).max()
        if gap < ASYMMETRY_FLOOR * abs(size):
            return (f"came back to the symmetric branch (|S x(T/2) − x(0)| = {gap:.1e}, below "
                    f"{ASYMMETRY_FLOOR:g} × the step)")
        return None
    return (problem, *problem.start_along(whole, direction, amplitude, where, reject=symmetric))
