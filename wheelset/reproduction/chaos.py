"""The book's two verdicts of chaos beyond the paper, to the standard of ``numerics.dynamics.chaos``.

* ``TYPE_B``: type B 0.35 with the lateral force (*Beyond the paper*, section 2) at 156.5 km/h, above the
  accumulation of its period-doubling cascade, from 4 mm and 3 mm displacements;
* ``WEAR``: eq.(27) with the lateral force and a rolling-radius difference of −0.25 mm at 143.0 km/h (*Asymmetric
  wear*, section 7), from the attractor map's 1 mm kick beside the offset equilibrium and from a kick 20 µm larger.

Each verdict starts its runs after ``TRANSIENT`` seconds, averages Benettin's method over ``time`` (the pages:
``PAGE_RUN``; ``tests/test_chaos.py``: ``LONG_RUN``), re-orthonormalising every ``INTERVAL`` (short enough that
the most contracting direction, near −53 s⁻¹, shrinks by e^−5 between two, far above the integration's error), and
checks the sum of the exponents against the closed-form divergence −(a3 + a7)/v (``linear.divergence``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .. import conicity, linear
from ..model import WheelsetModel
from ..numerics.dynamics.chaos import ChaosEvidence, chaos_evidence
from ..units import kmh_to_ms, m_to_mm
from .tables import Table

__all__ = ["Case", "INTERVAL", "LONG_RUN", "PAGE_RUN", "SEPARATION_RUN", "TRANSIENT", "TYPE_B", "WEAR", "evidence",
           "table"]

PAGE_RUN = 500.0
"""Seconds of Benettin's method on the pages."""
LONG_RUN = 4000.0
"""Seconds of Benettin's method in ``tests/test_chaos.py``."""
SEPARATION_RUN = 100.0
"""Seconds of the second method (two trajectories by LSODA, about a hundred times slower per second)."""
TRANSIENT = 40.0
INTERVAL = 0.1
BOUND = 0.008
"""|y| (m) within which the motion must stay: eq.(27)'s fit and the flange."""


@dataclass(frozen=True)
class Case:
    """A point of a model at which a verdict is given, and the displacements its runs start from."""

    name: str
    speed_kmh: float
    radius_difference_mm: float
    kicks: tuple[float, ...]
    """Lateral displacements (m) beside the equilibrium the runs start from."""
    even: bool
    """Type B 0.35 (an even conicity), else eq.(27)."""

    @property
    def model(self) -> WheelsetModel:
        return _model(self.even)

    @property
    def at(self) -> dict:
        """The keywords of the point: ``model.simulate(x, **case.at, ...)``."""
        return {"speed_kmh": self.speed_kmh, "radius_difference_mm": self.radius_difference_mm}

    def parameters(self) -> np.ndarray:
        return self.model.parameter_vector(**self.at)

    def starts(self) -> list[np.ndarray]:
        rest = self.model.equilibrium(**self.at)
        return [rest + np.array([kick, 0.0, 0.0, 0.0]) for kick in self.kicks]

    def divergence(self) -> float:
        return linear.divergence(self.model.parameters.coefficients, kmh_to_ms(self.speed_kmh))


@lru_cache(maxsize=None)
def _model(even: bool) -> WheelsetModel:
    shape = conicity.type_b(0.35) if even else conicity.type_b_extended()
    return WheelsetModel(conicity=shape, lateral_force=True)


TYPE_B = Case("type B 0.35, 156.5 km/h", 156.5, 0.0, (4e-3, 3e-3), even=True)
WEAR = Case("eq.(27), 143.0 km/h, Δr₀ = −0.25 mm", 143.0, -0.25, (1e-3, 1.02e-3), even=False)


def evidence(case: Case, time: float = PAGE_RUN, separation_time: float = SEPARATION_RUN) -> ChaosEvidence:
    """The evidence for chaos at ``case`` (``numerics.chaos_evidence``: y at the maxima of y as the section)."""
    return chaos_evidence(case.model.flow, case.starts(), case.parameters(), time=time,
                          separation_time=separation_time, component=0, section_component=1, interval=INTERVAL,
                          transient=TRANSIENT, bound=BOUND, divergence=case.divergence(), workers=2)


def table(found: ChaosEvidence) -> Table:
    """The criteria and the numbers that decide each, as the pages show them."""
    return Table(("criterion", "holds", "what decides it"),
                 [(c.name, "yes" if c.holds else "NO", c.detail) for c in found.criteria])


def section_range_mm(found: ChaosEvidence) -> tuple[float, float]:
    """The smallest and largest maximum of y (mm) on the section."""
    return m_to_mm(float(found.section.min())), m_to_mm(float(found.section.max()))
