"""An orbit diagram against the continuation, and how asymmetric a cycle is (Beyond the paper).

A stepped orbit diagram (``WheelsetModel.orbit_diagram``) gives, at each speed, y at successive maxima, the
Poincaré section ẏ = 0 going down.  A settled step is *explained* by a cycle of the continuation when it has the
cycle's period (``numerics.period_on_section``, values within ``attractor_map.DISTINCT_FRACTION`` of the amplitude
counted as one, the attractor map's rule) and its section values agree with the cycle's to that tolerance.  The reference cycles are the branch's stable ones
at exactly that speed, corrected by shooting (``continuation.cycle_at``) and cut by the same section; for an
equivariant model their mirror images Sx(t), whose maxima are minus the cycle's minima, are references too.

``asymmetry`` measures how far a cycle is from its own mirror image: min over time shifts s of
max_t |y(t) + y(t + s)|, divided by max |y| (0 for a symmetric cycle, x(t + T/2) = S x(t)).
"""
from __future__ import annotations

import numpy as np

from ..continuation import cycle_at
from ..numerics.dynamics.simulation import period_on_section, poincare_section
from ..units import MM_PER_M
from .attractor_map import DISTINCT_FRACTION

__all__ = ["asymmetry", "explained_by", "period", "section_values", "stable_cycles_at", "unexplained"]


def _tolerance(values: np.ndarray) -> float | None:
    """``DISTINCT_FRACTION`` of the step's amplitude; None where no value is finite or all are 0 (at rest)."""
    finite = np.abs(values[np.isfinite(values)])
    return DISTINCT_FRACTION * finite.max() if finite.size and finite.max() > 0 else None


def period(values) -> int:
    """The period of a step's section values (mm or m): the number of distinct ones, those within
    ``DISTINCT_FRACTION`` of the amplitude counted as one; 0 where the motion has died out (no finite value)."""
    values = np.asarray(values, dtype=float)
    tolerance = _tolerance(values)
    return 0 if tolerance is None else period_on_section(values, tolerance)


def section_values(model, cycle, crossings: int, mirrored: bool = False) -> np.ndarray:
    """y (mm) at ``crossings`` successive maxima of the cycle (a point of a branch, or a ``PeriodicOrbit``; of its
    mirror image, if ``mirrored``)."""
    orbit = getattr(cycle, "orbit", cycle)
    cut = poincare_section(model.field, orbit.state, orbit.parameters, component=1, crossings=crossings,
                           upward=mirrored)
    return MM_PER_M * (-1.0 if mirrored else 1.0) * cut[:, 0]


def stable_cycles_at(model, branch, speed_kmh: float, crossings: int, mirrored: bool = False) -> list[np.ndarray]:
    """The sorted section values (mm) of each stable cycle of ``branch`` at exactly ``speed_kmh``, corrected by
    shooting from the branch points on either side (and of its mirror image, with ``mirrored``)."""
    found = []
    for a, b in zip(branch.points[:-1], branch.points[1:]):
        if min(a.speed_kmh, b.speed_kmh) < speed_kmh < max(a.speed_kmh, b.speed_kmh) and (a.stable or b.stable):
            cycle = cycle_at(model, a, speed_kmh=speed_kmh, other=b)
            if cycle.stable:
                found += [np.sort(section_values(model, cycle, crossings, m)) for m in sorted({False, mirrored})]
    return found


def explained_by(values, references) -> tuple[int | None, float | None]:
    """(index, largest difference) of the reference whose values a step's section ``values`` repeat: the same
    period, and its last period of values within ``DISTINCT_FRACTION`` of the amplitude; (None, None) if none
    does (or the motion has died out)."""
    values = np.asarray(values, dtype=float)
    k, tolerance = period(values), _tolerance(values)
    if tolerance is None:
        return None, None
    for j, reference in enumerate(references):
        if len(reference) == k:
            difference = float(np.abs(np.sort(values[-k:]) - reference).max())
            if difference < tolerance:
                return j, difference
    return None, None


def unexplained(speeds, diagram, references, settled) -> tuple[list, list]:
    """The settled steps (their speeds) that no reference explains, and ``explained_by`` of every step;
    ``references`` maps each speed to its reference values."""
    found = [explained_by(values, references[v]) for v, values in zip(speeds, diagram)]
    return [v for v, (j, _), ok in zip(speeds, found, settled) if ok and j is None], found


def asymmetry(model, cycle, samples: int = 400) -> float:
    """min over shifts s of max_t |y(t) + y(t + s)| / max |y|, over one period sampled ``samples`` times."""
    run = model.simulate(cycle.orbit.state, speed=cycle.speed, t_end=cycle.period, samples=samples + 1)
    y = run.y[0, :-1]
    return min(np.abs(y + np.roll(y, k)).max() for k in range(samples)) / np.abs(y).max()
