"""The contract between a continuation problem, the one loop that continues it (``palc``) and its events.

A problem is a smooth map ``F: ℝ^{N+1} → ℝ^N`` whose zero set is a curve:
the branch of cycles in one parameter (``cycles.PeriodicOrbitProblem``),
a curve of folds, flips or tori of cycles in two parameters (``curves``,
``torus``), or anything a user writes to this contract.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

__all__ = ["ContinuationProblem", "CycleProblem", "Evaluation", "State"]


@dataclass
class Evaluation:
    """``F`` and ``F_u`` at ``u``, with whatever the problem computed on the way (``data``, its own type)."""

    u: np.ndarray
    residual: np.ndarray
    """F(u), shape (N,)."""
    jacobian: np.ndarray
    """F_u(u), shape (N, N + 1)."""
    data: Any = None
    """What the problem's events need beyond F and F_u (e.g. ``cycles.CycleData``); documented by the problem."""


@dataclass
class State:
    """A point of the curve as the loop and the events see it: ``u``, its unit tangent and its evaluation."""

    u: np.ndarray
    tangent: np.ndarray
    """Unit tangent in the weighted norm, oriented along the direction of continuation."""
    evaluation: Evaluation
    """The corrector's last evaluation (within the anticipation limit of ``u``; ``corrector.correct``)."""


class ContinuationProblem:
    """What the loop and the events ask of a problem.  A subclass provides

    1. ``weights``, shape (N + 1,): the diagonal of the metric in which arclength is measured, one entry per
       unknown (so that states, period and parameters of very different sizes weigh alike);
    2. ``free``: the positions in ``u`` of the free parameters, in the order of the settings' ``bounds``;
    3. ``evaluate(u) -> Evaluation``: ``F(u)``, ``F_u(u)`` and the problem's ``data``.  It must not change the
       problem (the loop evaluates trial points it then rejects); where ``F`` cannot be evaluated it raises
       ``errors.CorrectorFailure`` (or ``errors.IntegrationError``), and the loop shortens its step;
    4. ``point(evaluation, u)``: the result object for an accepted ``u`` (``evaluation`` is its corrector's
       last, at most ``corrector.ANTICIPATION_LIMIT`` tolerances from ``u``);
    5. ``special_point(located, kind, coefficients, message)``: the result object for a located event
       (``located`` a ``locate.Located``; ``coefficients`` the pair of ``Event.coefficients``), a frozen
       dataclass with an ``index`` field, which the loop sets to where the point lies on the curve (the
       ``results`` types have one);

    and may override

    6. ``events()``: the events the loop watches by default (``events.Event``); none here;
    7. ``accept(u, evaluation)``: called once for each accepted point, in the order of the curve (also for the
       first point of each side): the one place where a problem may update its own state (a phase-condition
       anchor, bordering vectors);
    8. ``residual_norm(residual)``: the scale-free size of a residual, used to recognise Newton's noise floor
       (default: the 2-norm);
    9. ``step_change(previous, current)``: how much of what one step may change the step used (above 1 the
       step is retried shorter; default 0, no limit);
    10. ``stop(point, points) -> str | None``: the problem's own end condition, given the new point and the
        points of this side so far; a message ends the side with status ``STOPPED``;
    11. ``describe(u)``: a short label of a position, for messages and progress;
    12. ``describe_problem()``: a line saying what the problem is, kept by the branch;
    13. ``free_position(parameter)``: the position in ``u`` of a free parameter given by its name or its index
        in the parameter vector (what ``events.ParameterValue`` asks; default: none can be named);
    14. ``work()``: counters of the problem's own work so far, ``(integrations, integration steps)``, which the
        branch's ``Counts`` report as differences (default ``(0, 0)``);
    15. ``advice(points) -> str | None``: given the points of a side that ran out of points or whose corrector
        failed, why that may have happened and the likely fix, which the loop adds to the side's message
        (default none).

    The loop uses nothing else; an event may use, besides a ``State``, only this interface and what its own
    kind of problem declares (cycle events: ``CycleProblem``).
    """

    weights: np.ndarray
    free: tuple[int, ...]

    def evaluate(self, u: np.ndarray) -> Evaluation:
        """``F`` and ``F_u`` at ``u`` (rule 3)."""
        raise NotImplementedError

    def point(self, evaluation: Evaluation, u: np.ndarray):
        """The result for an accepted ``u`` (rule 4)."""
        raise NotImplementedError

    def special_point(self, located, kind, coefficients, message: str):
        """The result for a located event (rule 5)."""
        raise NotImplementedError

    def events(self) -> tuple:
        """The events watched by default (rule 6)."""
        return ()

    def accept(self, u: np.ndarray, evaluation: Evaluation) -> None:
        """Called once ``u`` is accepted (rule 7)."""

    def residual_norm(self, residual: np.ndarray) -> float:
        """The scale-free size of a residual (rule 8)."""
        return float(np.linalg.norm(residual))

    def step_change(self, previous: Evaluation, current: Evaluation) -> float:
        """How much of its allowance the step from ``previous`` to ``current`` used (rule 9)."""
        return 0.0

    def stop(self, point, points) -> str | None:
        """The problem's own reason to end a side of the curve here, or None (rule 10)."""
        return None

    def free_values(self, u: np.ndarray) -> np.ndarray:
        """The free parameters' values at ``u``."""
        return np.asarray(u)[list(self.free)]

    def describe(self, u: np.ndarray) -> str:
        """A short label of the position ``u`` (rule 11)."""
        return ", ".join(f"{v:.6g}" for v in self.free_values(u))

    def describe_problem(self) -> str:
        """What the problem is, in a line (rule 12)."""
        return type(self).__name__

    def work(self) -> tuple[int, int]:
        """``(integrations, integration steps)`` so far (rule 14)."""
        return 0, 0

    def advice(self, points) -> str | None:
        """Why a side may have stalled or failed, and the likely fix, or None (rule 15)."""
        return None

    def free_position(self, parameter) -> int:
        """The position in ``u`` of the free parameter ``parameter`` (rule 13)."""
        raise TypeError(f"{type(self).__name__} does not name its free parameters (rule 13, free_position): "
                        f"cannot find parameter {parameter!r}")


def free_position(field, indices, free, parameter) -> int:
    """Rule 13 for a problem of ``field`` whose free parameters ``indices`` (of the parameter vector) sit at the
    positions ``free`` of ``u``."""
    index = field.parameter_index(parameter)
    if index not in indices:
        raise ValueError(f"parameter {field.parameter_names[index]!r} is not free here; the free parameters are "
                         f"{[field.parameter_names[i] for i in indices]}")
    return free[list(indices).index(index)]


class CycleProblem(Protocol):
    """What the events of cycles (``events.Fold`` and the rest) need of their problem, besides rules 1–12."""

    flow: Any
    """The compiled flow (``flow.Flow``) of the field."""

    def orbit(self, evaluation: Evaluation):
        """The periodic orbit (``shooting.PeriodicOrbit``) computed by ``evaluation``."""
