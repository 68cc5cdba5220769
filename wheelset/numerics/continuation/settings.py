"""The settings of a continuation, kept apart from the problem and from the loop (``palc``).

Step sizes are measured in the problem's weighted arclength (``problem.weights``); ``bounds`` are in the
units of the problem's free parameters, one ``(low, high)`` pair per free parameter, in the order of
``problem.free``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, replace
from enum import Enum

from ..core.checks import interval, positive, whole

__all__ = ["ContinuationSettings", "Predictor"]


class Predictor(Enum):
    """How the next point is predicted (and so which hyperplane the corrector works on)."""

    PSEUDO_ARCLENGTH = "pseudo-arclength"
    """Along the tangent; corrected on the hyperplane normal to it: passes folds."""
    NATURAL = "natural"
    """The first free parameter alone is stepped and held while the rest is corrected: the method that fails
    at a fold (where the curve turns in that parameter), kept for teaching."""


NUMERIC = ("step", "min_step", "max_step", "newton_tolerance", "locate_tolerance", "growth", "min_turn_cosine")
WHOLE = ("max_points", "newton_iterations", "locate_iterations")


@dataclass(frozen=True)
class ContinuationSettings:
    """Step sizes, tolerances, limits and the domain of a continuation."""

    step: float = 0.02
    """The first step."""
    min_step: float = 1e-5
    """Below this the loop gives up (status ``FAILED``)."""
    max_step: float = 0.3
    max_points: int = 400
    newton_tolerance: float = 1e-9
    """Converged when the weighted Newton step is below this."""
    newton_iterations: int = 8
    locate_tolerance: float = 1e-9
    """A location stops when its arclength bracket is below this fraction of the step."""
    locate_iterations: int = 40
    growth: float = 1.5
    """Factor by which the step grows after an easy step (at most 3 Newton iterations)."""
    min_turn_cosine: float = 0.95
    """A step whose tangent turns by more than arccos of this (18°) is retried shorter: the curve bends
    there, and a long step may have crossed a fold onto another part of it (and over any event between)."""
    bounds: tuple | None = None
    """The box of the free parameters, ((low, high), ...) in the order of ``problem.free``; None: unbounded."""
    both_sides: bool = False
    """Continue also backwards from the first point, and join the two halves (as BifurcationKit's ``bothside``)."""
    predictor: Predictor = Predictor.PSEUDO_ARCLENGTH
    stop_after: int | None = None
    """End after this many special points (as MATCONT stops at a bifurcation); None: never."""

    def __post_init__(self):
        for name in NUMERIC:
            positive(getattr(self, name), f"continuation setting {name}")
        for name in WHOLE:
            whole(getattr(self, name), f"continuation setting {name}", minimum=1)
        if self.max_points < 2:
            raise ValueError(f"max_points must be at least 2 (the two starting points), got {self.max_points}")
        if not self.min_step <= self.step <= self.max_step:
            raise ValueError(f"the steps must satisfy min_step ≤ step ≤ max_step, got {self.min_step} ≤ "
                             f"{self.step} ≤ {self.max_step}")
        if self.growth <= 1:
            raise ValueError(f"growth must be larger than 1, got {self.growth}")
        if self.min_turn_cosine >= 1:
            raise ValueError(f"min_turn_cosine must be below 1, got {self.min_turn_cosine}")
        if self.bounds is not None:
            object.__setattr__(self, "bounds", tuple(interval(b, "each pair of bounds") for b in self.bounds))
        if self.stop_after is not None:
            whole(self.stop_after, "continuation setting stop_after", minimum=1)
        if not isinstance(self.predictor, Predictor):
            raise TypeError(f"predictor must be a Predictor, got {self.predictor!r}")

    def replace(self, **changes) -> "ContinuationSettings":
        """A copy with some settings changed (validated again)."""
        unknown = set(changes) - {f.name for f in fields(self)}
        if unknown:
            raise ValueError(f"unknown continuation settings {sorted(unknown)}")
        return replace(self, **changes)

    def on_edge(self, values) -> bool:
        """True if some free parameter of ``values`` sits on its bound (never, without bounds)."""
        return self.bounds is not None and any(v in (low, high) for v, (low, high) in zip(values, self.bounds))

    def inside(self, values) -> bool:
        """True if the free parameters' ``values`` lie in ``bounds`` (always, without bounds)."""
        if self.bounds is None:
            return True
        return all(low <= v <= high for v, (low, high) in zip(values, self.bounds)) and all(map(math.isfinite, values))
