"""Result types of continuation: points, special points and branches, each with a status (no units here).

Modelled on ``scipy.integrate.solve_ivp``'s result and BifurcationKit's
``ContResult``: a ``Branch`` says why it ended in ``status`` (a ``Status``)
and ``message`` (a sentence saying where and what was tried), keeps the
settings it ran with, a description of its problem and counters of the work
done, and knows where on it each special point lies (``Special.index``).
Special points carry ``converged`` and the ``bracket`` their location ended
in, so that a location that failed is reported, never raised.  Each result
prints as a one-line summary; the arrays stay in its attributes.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields
from enum import Enum

import numpy as np

from ..core.kinds import Kind

__all__ = ["Branch", "Counts", "End", "Special", "Status", "recast"]


class Status(Enum):
    """Why a branch (or one side of a curve) ended."""

    LEFT_DOMAIN = "left the domain"
    """It left the box of its free parameters (``ContinuationSettings.bounds``)."""
    MAX_POINTS = "max points"
    """It reached the number of points it was allowed."""
    STOPPED = "stopped"
    """A stop condition ended it and said why (``stop_after``, an amplitude limit, a homoclinic approach, ...)."""
    CLOSED = "closed"
    """The curve came back to its first point: a closed loop."""
    COMPLETED = "completed"
    """A sampled curve covered its whole range (nothing was continued)."""
    FAILED = "failed"
    """The corrector failed with every step down to the minimum: see the message."""

    @property
    def success(self) -> bool:
        """False only for ``FAILED``."""
        return self is not Status.FAILED


@dataclass(frozen=True)
class Counts:
    """The work a continuation did."""

    evaluations: int = 0
    """Calls of ``problem.evaluate``."""
    newton_iterations: int = 0
    rejected_steps: int = 0
    """Steps retried shorter (corrector failures, turns, multiplier jumps)."""
    locations: int = 0
    integrations: int = 0
    """Integrations of the flow (for problems that integrate one), and their accepted steps."""
    integration_steps: int = 0

    def __add__(self, other: "Counts") -> "Counts":
        return Counts(*(getattr(self, f.name) + getattr(other, f.name) for f in fields(self)))


def _short(value) -> str:
    return "—" if value is None else f"{value:.6g}"


@dataclass(frozen=True, repr=False)
class Special:
    """What a located special point carries besides the point itself (the base of a problem's special points:
    ``cycle_points.SpecialCycle`` and ``SpecialCurvePoint``)."""

    kind: Kind = Kind.BP
    coefficient: float | None = None
    """The normal-form coefficient in MATCONT's normalisation (LPC: b; PD: c with ∫₀¹|v|²dτ = 1; see
    ``periodic_normal_form`` for how MATCONT's printed PD value differs; CPC: c)."""
    coefficient_invariant: float | None = None
    """The coefficient free of conventions where one exists (LPC: b again, which is invariant), else the
    most invariant form (PD: c with ∫₀ᵀ|v|²dt = 1, independent of phase and time scale)."""
    converged: bool = True
    """Whether the location converged; if not, the point is the best estimate inside ``bracket``."""
    bracket: tuple = ()
    """The free parameters at the two ends of the location's final bracket: one value per end on a branch in
    one parameter, a pair per end on a curve in two."""
    message: str = ""
    bracket_values: tuple[float, float] = (np.nan, np.nan)
    """The event's test function at the two ends of the final bracket (opposite signs, or one of them 0)."""
    index: int = -1
    """Where on its branch it lies: between ``branch.points[index − 1]`` and ``branch.points[index]``."""

    def __repr__(self) -> str:
        state = "converged" if self.converged else "NOT converged"
        return f"{type(self).__name__}({self.kind} at {self.where()}, {state}, coefficient {_short(self.coefficient)})"


@dataclass(frozen=True)
class End:
    """How one side of a curve ended."""

    status: Status
    message: str


@dataclass(repr=False)
class Branch:
    """A continued branch (or curve): its points, its located special points, why it ended, and its story."""

    points: list
    special: list
    status: Status
    message: str
    settings: object = None
    """The ``ContinuationSettings`` it ran with."""
    problem: str = ""
    """What was continued (``problem.describe_problem()``)."""
    counts: Counts = field(default_factory=Counts)
    ends: tuple = ()
    """For a curve continued on both sides: the ``End`` of the side behind its first point, then ahead."""
    source: object = field(default=None, repr=False, compare=False)
    """The problem that was continued: what a restart from one of its points reuses (``restart``)."""

    @property
    def success(self) -> bool:
        """False if the branch ended in a failure."""
        return self.status.success

    def of_kind(self, kind: Kind) -> list:
        """The special points of that kind, in order along the branch."""
        return [s for s in self.special if s.kind is kind]

    def __getstate__(self) -> dict:
        """A branch sent to another process (a forked pool's result) leaves its ``source`` behind: the problem
        holds compiled code, which does not pickle; a restart needs the branch in the process that made it."""
        return {**self.__dict__, "source": None}

    def column(self, name: str, special: bool = False) -> np.ndarray:
        """One value per point as an array, by the points' field or property ``name`` (``"parameter"``,
        ``"period"``, ``"amplitude"``, ``"stable"``, ``"multipliers"``, …; a wheelset branch's ``"speed_kmh"``), of
        the special points with ``special``: ``branch.column("period")`` for ``[p.period for p in branch.points]``."""
        rows = self.special if special else self.points
        if rows and not hasattr(rows[0], name):
            names = [f.name for f in fields(rows[0])]
            raise AttributeError(f"the points have no column {name!r}; their fields are {names}")
        return np.array([getattr(row, name) for row in rows])

    def pieces(self, kind: Kind) -> list[list]:
        """The points cut at each special point of ``kind`` (e.g. the stable and unstable parts between folds)."""
        cuts = [0] + [s.index for s in self.of_kind(kind)] + [len(self.points)]
        return [self.points[a:b] for a, b in zip(cuts, cuts[1:])]

    def __repr__(self) -> str:
        special = ", ".join(f"{s.kind} at {s.where()}" if hasattr(s, "where") else repr(s) for s in self.special)
        special = special or "no special points"
        return (f"Branch({len(self.points)} points, {special}; {self.status.value}: {self.message}; "
                f"{self.counts.evaluations} evaluations)")


def recast(point, kind: type):
    """The same point as an object of ``kind`` (a subclass with the same fields, e.g. the wheelset's km/h types)."""
    return kind(**{f.name: getattr(point, f.name) for f in fields(point)})
