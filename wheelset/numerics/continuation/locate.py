"""Locating an event between two accepted points of a curve: the zero of its test function along the arclength.

The Illinois method (regula falsi with halved weights) on ``s ∈ (0, h)``,
the arclength from the step's start, each trial point corrected onto the
curve on the hyperplane through the prediction ``u + s·t``.  A trial whose
corrector fails (or carries it out of the step) is replaced by the bracket's midpoint, and if that fails too
the location ends, not converged, with the bracket it reached: a location
reports, it never raises, except where the event's ``confirm`` finds that the continuation turned back on itself
(``errors.TurnedBack``), which ends the side.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.errors import RECOVERABLE, CorrectorFailure
from .corrector import correct, tangent, weighted_norm
from .problem import State

__all__ = ["Located", "locate"]


@dataclass
class Located:
    """The outcome of locating an event between two accepted points."""

    state: State
    converged: bool
    bracket: tuple
    """The free parameters' values at the two ends of the final bracket."""
    message: str
    bracket_values: tuple = (np.nan, np.nan)
    """The event's test function at the two ends of the final bracket (opposite signs, or one of them 0)."""
    position: float = np.nan
    """Where in the step (arclength from its start) the point lies: events found in one step are ordered by it."""


def _trial(problem, event, start: State, s: float, h: float, settings) -> tuple[State, float]:
    """The point of the curve at arclength ``s`` from ``start``, corrected tightly, and the test function there.

    A corrector that carries the trial farther than the step's length ``h`` has left the bracket (near a
    singular point it can converge onto a distant part of the curve): that counts as its failure."""
    prediction = start.u + s * start.tangent
    u, evaluation, _ = correct(problem, prediction, start.tangent, 1e-2 * settings.newton_tolerance,
                               3 * settings.newton_iterations, anticipate=False)
    moved = weighted_norm(u - prediction, problem.weights)
    if moved > h:
        raise CorrectorFailure(f"the corrector carried the trial point {moved:.2g} away, beyond the step's length "
                               f"{h:.2g}: it left the bracket")
    state = State(u, tangent(evaluation.jacobian, start.tangent, problem.weights), evaluation)
    return state, event.value(problem, state)


def _verdict(problem, ends: dict, a: float, s: float, h: float, settings) -> tuple[bool, str]:
    """Whether a bracket that shrank to [a, s] converged.

    It can also shrink onto a jump: trial points that the corrector carried onto a crossing branch lie close in
    arclength but far apart in state.  (The test function itself is no guide: at a genuine branch point the
    tangent, and with it the BP test function, is ill-conditioned.)  Beside a branch point the two branches are
    close, so ends on both still locate it, to their gap: accepted up to a thousandth of the step, and said.
    """
    gap = weighted_norm(ends[s] - ends[a], problem.weights)
    if gap <= 10 * (abs(s - a) + settings.newton_tolerance):
        return True, ""
    converged = gap <= 1e-3 * h
    return converged, (f"the bracket shrank in arclength to {abs(s - a):.2g} but its ends lie {gap:.2g} apart "
                       f"(the step was {h:.2g}): the corrector reached two branches there"
                       + (", so the point is located only to that gap" if converged else ""))


def locate(problem, event, start: State, end: np.ndarray, h: float, g0: float, g1: float, settings) -> Located:
    """The zero of ``event``'s test function on the arclength ``s ∈ (0, h)`` from ``start`` (module docstring)."""
    a, b, ga, gb = 0.0, h, g0, g1
    ends, values = {0.0: start.u, h: end}, {0.0: g0, h: g1}
    best, converged, message = None, False, f"no convergence in {settings.locate_iterations} iterations"
    for _ in range(settings.locate_iterations):
        s = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
        if not min(a, b) < s < max(a, b):
            s = 0.5 * (a + b)
        try:
            state, g = _trial(problem, event, start, s, h, settings)
        except RECOVERABLE:
            s = 0.5 * (a + b)
            try:
                state, g = _trial(problem, event, start, s, h, settings)
            except RECOVERABLE as err:
                message = f"the corrector failed inside the bracket ({err})"
                break
        best, ends[s], values[s] = state, state.u, g
        if np.sign(g) == np.sign(gb):
            ga *= 0.5
        else:
            a, ga = b, gb
        width = abs(s - b)
        b, gb = s, g
        if g == 0 or width <= settings.locate_tolerance * h:
            converged, message = _verdict(problem, ends, a, s, h, settings)
            break
    lower, upper = sorted((a, b))
    located = Located(best if best is not None else start, converged,
                      (problem.free_values(ends[lower]), problem.free_values(ends[upper])), message,
                      (float(values[lower]), float(values[upper])), 0.5 * (a + b))
    return event.confirm(problem, located) if located.converged else located
