"""Events along a continued curve: test functions that change sign at special points, as objects.

The loop of ``palc`` evaluates each event's test function at every accepted
point, locates every crossing (``locate``) and asks the problem to build
the special point, with the coefficients the event computes there.  This
module holds the contract of an event (``Event``) and the events any curve
has:

* ``BranchPoint`` (BP): the determinant of the Jacobian bordered by the
  tangent changes sign.  At a fold it does not (the curve is regular
  there); at a branch point, such as a symmetry-breaking pitchfork of the
  symmetric cycles of an equivariant system continued over a whole period
  (a multiplier through +1 with no fold), it does;
* ``ParameterValue`` (UZ): a free parameter takes a chosen value (AUTO's
  UZR): a point to compare with another code, or to start from.

The events of branches of cycles are in ``cycle_events``, those of curves in
two parameters in ``codim2_events``.
"""
from __future__ import annotations

import numpy as np

from ..core.errors import RECOVERABLE, NotSimpleHopfError
from ..core.kinds import Kind

__all__ = ["BranchPoint", "Event", "ParameterValue", "normalised_determinant"]


class Event:
    """A test function along a curve, and what a zero of it is.  A subclass provides

    1. ``kind``: the ``Kind`` of the points it locates (a ``kinds.UserKind`` for a kind of the user's own);
    2. ``value(problem, state) -> float``: the test function at a ``problem.State`` (an accepted point or a
       trial point of a location), continuous along the curve, zero exactly at the special points; NaN where
       it is undefined (then no crossing is seen);

    and may override

    3. ``crossed(problem, before, after, old_state, new_state) -> bool``: whether a change of ``value`` between
       two accepted points is a crossing (default: two finite values of opposite signs);
    4. ``coefficients(problem, state) -> (coefficient, coefficient_invariant)``: the normal-form coefficients at
       a located point (default ``(None, None)``); a failure there is reported in the point's message, not
       raised;
    5. ``confirm(problem, located) -> Located``: a check of a converged location against what the event claims
       (a multiplier at −1, say), returning it unchanged or marked not converged with a message, or raising
       ``errors.TurnedBack`` where the crossing shows that the continuation turned back on itself (a turn of
       the tangent that is no fold: the loop then ends the side with that message);
    6. ``annotate(point)``: what the event adds to the special point the problem built (e.g. in which parameter
       a curve turns); by default the point as it is.

    An event may use ``state.u``, ``state.tangent``, ``state.evaluation`` and the interface every problem has
    (``problem.ContinuationProblem``), plus what its kind of problem declares (the events of cycles,
    ``cycle_events``, need a ``problem.CycleProblem``: ``flow`` and ``orbit(evaluation)``).
    """

    kind: Kind

    def value(self, problem, state) -> float:
        """The test function at ``state`` (rule 2)."""
        raise NotImplementedError

    def crossed(self, problem, before: float, after: float, old_state, new_state) -> bool:
        """Whether the change from ``before`` to ``after`` is a crossing (rule 3)."""
        return bool(np.isfinite(before) and np.isfinite(after) and before != 0 and np.sign(before) != np.sign(after))

    def coefficients(self, problem, state) -> tuple[float | None, float | None]:
        """Normal-form coefficients at the located point: ``(coefficient, coefficient_invariant)`` (rule 4)."""
        return None, None

    def confirm(self, problem, located):
        """A converged location, checked against what the event claims (rule 5)."""
        return located

    def annotate(self, point):
        """The special point with what the event adds to it (rule 6)."""
        return point

    def coefficients_reported(self, problem, located) -> tuple[tuple, str]:
        """The coefficients at a located point and its message, with any failure to compute them said there."""
        try:
            return self.coefficients(problem, located.state), located.message
        except (*RECOVERABLE, NotSimpleHopfError) as err:
            return (None, None), (located.message + "; " if located.message else "") + f"normal form not computed: {err}"


def normalised_determinant(matrix: np.ndarray) -> float:
    """det(A) / Π‖row‖: continuous, with the sign of det(A), and free of the rows' scales."""
    sign, logdet = np.linalg.slogdet(matrix)
    rows = np.linalg.norm(matrix, axis=1)
    if sign == 0 or np.any(rows == 0):
        return 0.0
    return float(sign * np.exp(logdet - np.sum(np.log(rows))))


class BranchPoint(Event):
    """BP: the tangent-bordered Jacobian is singular (two branches cross)."""

    kind = Kind.BP

    def value(self, problem, state) -> float:
        """The normalised determinant of the Jacobian bordered by the weighted tangent."""
        bordered = np.vstack([state.evaluation.jacobian, state.tangent * problem.weights])
        return normalised_determinant(bordered)


class ParameterValue(Event):
    """UZ: the free parameter ``parameter`` (its name, or its index in the parameter vector) equals ``value``."""

    kind = Kind.UZ

    def __init__(self, parameter, value: float):
        if not isinstance(parameter, (str, int, np.integer)) or isinstance(parameter, bool):
            raise TypeError(f"parameter must be a parameter's name or index, got {parameter!r}")
        self.parameter, self.target = parameter, float(value)

    def value(self, problem, state) -> float:
        """The free parameter's value minus the chosen one."""
        return float(state.u[problem.free_position(self.parameter)] - self.target)
