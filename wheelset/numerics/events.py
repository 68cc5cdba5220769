"""Events along a continued curve: test functions that change sign at special points, as objects.

The loop of ``palc`` evaluates each event's test function at every accepted
point, locates every crossing (``locate``) and asks the problem to build
the special point, with the coefficients the event computes there.

On a branch of cycles (one parameter, ``cycles``):

* ``Fold`` (LPC): the parameter component of the tangent changes sign;
* ``PeriodDoubling`` (PD): ``det(M + I)`` changes sign (a multiplier through −1);
* ``NeimarkSacker`` (NS): a complex pair of multipliers crosses the unit
  circle, ``|μ|² − 1`` of the pair nearest it; a real pair ν, 1/ν (a
  neutral saddle, where the bialternate product also vanishes) is not a
  crossing, and neither is a change in the number of complex pairs;
* ``BranchPoint`` (BP): the determinant of the Jacobian bordered by the
  tangent changes sign.  At a fold it does not (the curve is regular
  there); at a branch point, such as a symmetry-breaking pitchfork of the
  symmetric cycles of an equivariant system continued over a whole period
  (a multiplier through +1 with no fold), it does.

On a branch of symmetric cycles (``shooting``: half a period, ``H = S Φ(T/2)``):

* ``Fold`` again, its test the determinant of the square Jacobian of the
  half-period equations, ``∂(S φ(T/2) − x_0, phase)/∂(x, T)``, singular
  exactly where ``H`` has a second +1 (a Jordan block with the trivial one):
  never the eigenvalues one by one, which split like the square root of the
  error there;
* ``SymmetryBreaking`` (SBP): ``det(H + I)`` changes sign, an eigenvalue of
  ``H`` through −1: a pitchfork, where the pair of asymmetric cycles
  ``x(t)``, ``S x(t + T/2)`` branches off;
* ``NeimarkSacker`` on the eigenvalues of ``H``.  A flip of a symmetric cycle
  (``M = H²`` through −1) needs ``H``'s pair at ±i: codimension 2, not watched.

On any curve, ``ParameterValue`` (UZ) marks where a free parameter takes a chosen value (AUTO's UZR): a point
to compare with another code, or to start from.

The codimension-2 events of curves in two parameters are in ``codim2_events``.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .errors import RECOVERABLE, NotSimpleHopfError
from .kinds import Kind
from .periodic_normal_form import flip_coefficients, fold_coefficient

__all__ = ["BranchPoint", "Event", "Fold", "NeimarkSacker", "ParameterValue", "PeriodDoubling", "SymmetryBreaking",
           "complex_pairs", "normalised_determinant", "without"]

CRITICAL_TOLERANCE = 1e-6
"""How close to its critical value (−1 for PD and SBP) the multiplier of a located point must be."""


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
       (a multiplier at −1, say), returning it unchanged or marked not converged with a message;
    6. ``annotate(point)``: what the event adds to the special point the problem built (e.g. in which parameter
       a curve turns); by default the point as it is.

    An event may use ``state.u``, ``state.tangent``, ``state.evaluation`` and the interface every problem has
    (``problem.ContinuationProblem``), plus what its kind of problem declares: the events of this module need a
    ``problem.CycleProblem`` (``flow`` and ``orbit(evaluation)``).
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


def confirm_multiplier(located, multipliers, target: float, name: str):
    """``located``, or a copy marked not converged if no multiplier lies within ``CRITICAL_TOLERANCE`` of ``target``."""
    nearest = multipliers[int(np.argmin(np.abs(multipliers - target)))]
    if abs(nearest - target) <= CRITICAL_TOLERANCE:
        return located
    return replace(located, converged=False,
                   message=(located.message + "; " if located.message else "") +
                   f"the bracket converged, but the {name} nearest {target:+g} is {complex(nearest):.8g}")


class Fold(Event):
    """LPC: a turning point of the branch in its parameter.

    The test is the parameter component of the tangent; with ``bordered``, the normalised determinant of the
    square Jacobian ∂F/∂(X, T) (for symmetric cycles, where no pitchfork makes that matrix singular too).
    """

    kind = Kind.LPC

    def __init__(self, position: int = -1, coefficients: bool = True, bordered: bool = False):
        self.position, self.with_coefficients, self.bordered = position, coefficients, bordered

    def value(self, problem, state) -> float:
        """The tangent's parameter component, or with ``bordered`` the normalised determinant of ∂F/∂(X, T)."""
        if self.bordered:
            jacobian = state.evaluation.jacobian
            return normalised_determinant(jacobian[:, :jacobian.shape[0]])
        return float(state.tangent[self.position])

    def coefficients(self, problem, state):
        """b of the LPC normal form dξ/dt = bξ² (``periodic_normal_form.fold_coefficient``), invariant: (b, b)."""
        if not self.with_coefficients:
            return None, None
        b = fold_coefficient(problem.flow, problem.orbit(state.evaluation))
        return b, b


class PeriodDoubling(Event):
    """PD: a Floquet multiplier through −1."""

    kind = Kind.PD

    def __init__(self, coefficients: bool = True):
        self.with_coefficients = coefficients

    def value(self, problem, state) -> float:
        """det(M + I): zero where a Floquet multiplier is −1."""
        M = problem.orbit(state.evaluation).monodromy
        return float(np.linalg.det(M + np.eye(M.shape[0])))

    def coefficients(self, problem, state):
        """The PD coefficient with ∫₀¹|v|²dτ = 1 (MATCONT's scale) and with ∫₀ᵀ|v|²dt = 1 (invariant)."""
        if not self.with_coefficients:
            return None, None
        flip = flip_coefficients(problem.flow, problem.orbit(state.evaluation))
        return flip.rescaled, flip.physical

    def confirm(self, problem, located):
        """Marks the point not converged unless a Floquet multiplier lies within ``CRITICAL_TOLERANCE`` of −1."""
        return confirm_multiplier(located, problem.orbit(located.state.evaluation).multipliers, -1.0,
                                  "Floquet multiplier")


def complex_pairs(multipliers: np.ndarray, tolerance: float = 1e-8) -> np.ndarray:
    """The upper members of the non-real conjugate pairs among ``multipliers``."""
    return multipliers[multipliers.imag > tolerance * np.maximum(1.0, np.abs(multipliers))]


def without(multipliers: np.ndarray, critical) -> np.ndarray:
    """The multipliers with the one nearest each value in ``critical`` removed (e.g. the trivial 1)."""
    rest = np.asarray(multipliers)
    for value in critical:
        rest = np.delete(rest, int(np.argmin(np.abs(rest - value))))
    return rest


class NeimarkSacker(Event):
    """NS: a complex pair of multipliers e^{±iθ} through the unit circle.

    ``critical`` are the multipliers the curve itself pins (the trivial 1 on a
    branch; 1, 1 on a fold curve, whose Jordan block rounding splits into a
    complex pair 1 ± iε; 1, −1 on a flip curve); they are set aside first.
    """

    kind = Kind.NS

    def __init__(self, critical=(1.0,)):
        self.critical = tuple(critical)

    def pairs(self, problem, state) -> np.ndarray:
        """The complex pairs, after the critical multipliers are set aside (of H for a symmetric cycle)."""
        orbit = problem.orbit(state.evaluation)
        multipliers = orbit.multipliers if orbit.half_map is None else orbit.half_multipliers
        return complex_pairs(without(multipliers, self.critical))

    def value(self, problem, state) -> float:
        """``|μ|² − 1`` of the complex pair nearest the unit circle; NaN without a complex pair."""
        pairs = self.pairs(problem, state)
        if pairs.size == 0:
            return np.nan
        nearest = pairs[np.argmin(np.abs(np.abs(pairs) - 1.0))]
        return float(abs(nearest) ** 2 - 1.0)

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        """A sign change with the same number of complex pairs at both ends (not a pair forming or splitting)."""
        if not super().crossed(problem, before, after, old_state, new_state):
            return False
        return self.pairs(problem, old_state).size == self.pairs(problem, new_state).size


class SymmetryBreaking(Event):
    """SBP: an eigenvalue of the half-period map H through −1, a symmetry-breaking pitchfork of symmetric cycles."""

    kind = Kind.SBP

    def value(self, problem, state) -> float:
        """The normalised det(H + I): zero where the half-period map has an eigenvalue −1."""
        H = problem.orbit(state.evaluation).half_map
        return normalised_determinant(H + np.eye(H.shape[0]))

    def confirm(self, problem, located):
        """Marks the point not converged unless an eigenvalue of H lies within ``CRITICAL_TOLERANCE`` of −1."""
        return confirm_multiplier(located, problem.orbit(located.state.evaluation).half_multipliers, -1.0,
                                  "eigenvalue of the half-period map")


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
