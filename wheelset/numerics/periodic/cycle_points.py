"""The points of branches of cycles and of curves of their bifurcations in two parameters.

A ``CyclePoint`` is a periodic orbit on a branch in one parameter, a ``CurvePoint`` one on a curve of fold,
flip or torus bifurcations in two; each keeps its ``shooting.PeriodicOrbit``.  Their special points add what
``results.Special`` carries (kind, coefficients, convergence, bracket, where on the branch).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..continuation.results import Special
from .shooting import PeriodicOrbit

__all__ = ["CurvePoint", "CyclePoint", "SpecialCurvePoint", "SpecialCycle"]


@dataclass(frozen=True)
class CyclePoint:
    """A periodic orbit on a branch continued in one parameter."""

    parameter: float
    """Value of the continued parameter."""
    period: float
    amplitude: float
    """max ``|x_c|`` along the orbit, for the problem's amplitude component."""
    multipliers: np.ndarray = field(repr=False)
    """Floquet multipliers, from the monodromy of the corrector's last evaluation: within about
    1e3 Newton tolerances of the cycle, so accurate to about 1e-6 of the spectral radius on a
    branch point, and to rounding at a located special point (whose corrector runs to the end)."""
    stable: bool
    orbit: PeriodicOrbit = field(repr=False)

    @property
    def parameters(self) -> np.ndarray:
        """The full parameter vector of the orbit."""
        return self.orbit.parameters

    def where(self) -> str:
        """Where the point lies, for summaries (the edge says it in its units)."""
        return f"parameter {self.parameter:.8g}"

    def __repr__(self) -> str:
        return (f"{type(self).__name__}({self.where()}, period {self.period:.6g}, amplitude {self.amplitude:.4g}, "
                f"{'stable' if self.stable else 'unstable'})")


@dataclass(frozen=True, repr=False)
class SpecialCycle(Special, CyclePoint):
    """A located bifurcation of cycles on a one-parameter branch."""


@dataclass(frozen=True)
class CurvePoint:
    """A point of a curve of codimension-1 bifurcations continued in two parameters."""

    free: np.ndarray
    """Values of the two free parameters."""
    period: float
    amplitude: float
    multipliers: np.ndarray = field(repr=False)
    orbit: PeriodicOrbit | None = field(repr=False)
    extra: float | None = None
    """The curve's own extra unknown, if any (NS: cos θ of the critical pair e^{±iθ})."""
    critical: int | None = None
    """How many multipliers the curve's defining condition puts on the unit circle, the trivial one
    included (fold and flip: 2, torus: 3); ``stable`` needs it."""

    @property
    def parameters(self) -> np.ndarray:
        """The full parameter vector."""
        return self.orbit.parameters if self.orbit is not None else np.asarray(self.free)

    @property
    def stable(self) -> bool:
        """Stable apart from the critical multipliers: every other one strictly inside the unit circle.

        On the curve the cycle is not hyperbolic, so this says whether it is stable on the side of
        the curve where its critical multiplier moves inside.
        """
        if self.critical is None:
            raise ValueError("this curve point does not say how many of its multipliers are critical")
        others = sorted(np.asarray(self.multipliers), key=lambda mu: abs(abs(mu) - 1.0))[self.critical:]
        return bool(all(abs(mu) < 1.0 for mu in others))

    def where(self) -> str:
        """Where the point lies, for summaries (the edge says it in its units)."""
        return "(" + ", ".join(f"{v:.8g}" for v in self.free) + ")"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.where()}, period {self.period:.6g}, amplitude {self.amplitude:.4g})"


@dataclass(frozen=True, repr=False)
class SpecialCurvePoint(Special, CurvePoint):
    """A codimension-2 point located on a curve (CPC, LPPD, GPD, R1, R2, LPNS, PDNS, TP)."""

    turning: int | None = None
    """For a TP: which free parameter (0 or 1) the curve turns in."""
