"""Result types of continuation: points, special points and branches, with a status (no units).

Modelled on ``scipy.integrate.solve_ivp``'s result: a ``Branch`` says why it
ended in ``status`` (an integer) and ``message`` (a sentence saying where and
what was tried), and ``success`` is ``status >= 0``.  Special points carry
``converged`` and the ``bracket`` their location ended in, so that a location
that failed is reported, never raised.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .shooting import PeriodicOrbit

STATUS_LEFT_DOMAIN = 0
"""The branch left the parameter range (or box) it was asked to cover."""
STATUS_MAX_POINTS = 1
"""The branch reached the number of points it was allowed."""
STATUS_STOPPED = 2
"""A stop condition asked for the end (``stop_after`` special points, an amplitude limit, ...)."""
STATUS_CLOSED = 3
"""The curve came back to its first point: a closed loop."""
STATUS_FAILED = -1
"""The corrector failed with every step down to the minimum: see ``message``."""

STATUS_NAMES = {STATUS_LEFT_DOMAIN: "left the domain", STATUS_MAX_POINTS: "max points", STATUS_STOPPED: "stopped",
                STATUS_CLOSED: "closed", STATUS_FAILED: "failed"}


@dataclass(frozen=True)
class CyclePoint:
    """A periodic orbit on a branch continued in one parameter."""

    parameter: float
    """Value of the continued parameter."""
    period: float
    amplitude: float
    """max |x_c| along the orbit, for the problem's amplitude component."""
    multipliers: np.ndarray
    """Floquet multipliers, from the monodromy of the corrector's last evaluation: within about
    1e3 Newton tolerances of the cycle, so accurate to about 1e-6 of the spectral radius on a
    branch point, and to rounding at a located special point (whose corrector runs to the end)."""
    stable: bool
    orbit: PeriodicOrbit = field(repr=False)

    @property
    def parameters(self) -> np.ndarray:
        """The full parameter vector of the orbit."""
        return self.orbit.parameters


@dataclass(frozen=True)
class SpecialCycle(CyclePoint):
    """A located bifurcation of cycles on a one-parameter branch."""

    kind: str = ""
    """"LPC" (fold), "PD" (flip), "NS" (Neimark–Sacker) or "BP" (branch point)."""
    coefficient: float | None = None
    """The normal-form coefficient in MATCONT's normalisation (LPC: b; PD: c with ∫₀¹|v|²dτ = 1; see
    ``periodic_normal_form`` for how MATCONT's printed PD value differs)."""
    coefficient_invariant: float | None = None
    """The coefficient free of conventions where one exists (LPC: b again, which is invariant), else the
    most invariant form (PD: c with ∫₀ᵀ|v|²dt = 1, independent of phase and time scale)."""
    converged: bool = True
    """Whether the location converged; if not, the point is the best estimate inside ``bracket``."""
    bracket: tuple[float, float] = (np.nan, np.nan)
    """Continued-parameter values at the two ends of the final bracket of the location."""
    message: str = ""
    bracket_values: tuple[float, float] = (np.nan, np.nan)
    """The event's test function at the two ends of the final bracket (opposite signs, or one of them 0)."""


@dataclass(frozen=True)
class CurvePoint:
    """A point of a curve of codimension-1 bifurcations continued in two parameters."""

    free: np.ndarray
    """Values of the two free parameters."""
    period: float
    amplitude: float
    multipliers: np.ndarray
    orbit: PeriodicOrbit | None = field(repr=False)
    extra: float | None = None
    """The curve's own extra unknown, if any (NS: cos θ of the critical pair e^{±iθ}; Hopf: ω)."""
    critical: int | None = None
    """How many multipliers the curve's defining condition puts on the unit circle, the trivial one
    included (fold and flip: 2, torus: 3); ``stable`` needs it."""

    @property
    def parameters(self) -> np.ndarray:
        return self.orbit.parameters if self.orbit is not None else np.asarray(self.free)

    @property
    def parameter(self) -> tuple[float, float]:
        """The two free parameters' values (the one-parameter ``CyclePoint.parameter``, now a pair)."""
        return float(self.free[0]), float(self.free[1])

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


@dataclass(frozen=True)
class SpecialCurvePoint(CurvePoint):
    """A codimension-2 point located on a curve (CPC, LPPD, GPD, R1, R2, LPNS, PDNS, GH, TP)."""

    kind: str = ""
    coefficient: float | None = None
    coefficient_invariant: float | None = None
    converged: bool = True
    bracket: tuple = ()
    """The free-parameter values at the two ends of the final bracket."""
    message: str = ""
    turning: int | None = None
    """For a TP: which free parameter (0 or 1) the curve turns in."""


@dataclass
class Branch:
    """A continued branch (or curve): its points, its located special points, and why it ended."""

    points: list
    special: list
    status: int
    message: str

    @property
    def success(self) -> bool:
        return self.status >= 0

    @property
    def status_name(self) -> str:
        return STATUS_NAMES.get(self.status, str(self.status))
