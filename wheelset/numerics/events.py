"""Events along a continued curve: test functions that change sign at bifurcations, as objects.

Each event has a ``kind``, a continuous ``value`` (its test function at an
accepted point), ``crossed`` (whether a change between two points is a real
crossing) and ``describe`` (the normal-form coefficients at the located
point, ``(coefficient, coefficient_invariant)``).  The loop in ``palc``
locates every crossing and asks the problem to build the special point.

On a branch of cycles (one parameter):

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

* ``Fold`` again: the square Jacobian of the half-period equations,
  ``∂(S φ(T/2) − x_0, phase)/∂(x, T)``, is singular exactly where ``H`` has
  a second +1 (a Jordan block with the trivial one); its determinant is the
  test, never the eigenvalues one by one, which split like the square root
  of the error there;
* ``SymmetryBreaking`` (SBP): ``det(H + I)`` changes sign, an eigenvalue of
  ``H`` through −1: a pitchfork, where the pair of asymmetric cycles
  ``x(t)``, ``S x(t + T/2)`` branches off;
* ``NeimarkSacker`` on the eigenvalues of ``H``.  A flip of a symmetric cycle
  (``M = H²`` through −1) needs ``H``'s pair at ±i: codimension 2, not watched.

The codimension-2 events of curves in two parameters are in ``minaug``.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from .periodic_normal_form import NormalFormError, flip_coefficients, fold_coefficient


class Event:
    """A test function along a curve."""

    kind = "event"

    def value(self, problem, state) -> float:
        raise NotImplementedError

    def crossed(self, before: float, after: float, old_state, new_state) -> bool:
        return bool(np.isfinite(before) and np.isfinite(after) and before != 0 and np.sign(before) != np.sign(after))

    def describe(self, problem, state) -> tuple[float | None, float | None]:
        """Normal-form coefficients at the located point: ``(coefficient, coefficient_invariant)``."""
        return None, None

    def confirm(self, problem, located):
        """A converged location, checked against what the event claims (e.g. a multiplier at −1); by default as is.

        Returns the ``Located`` unchanged, or marked not converged with a message saying why.
        """
        return located

    def special_point(self, problem, located):
        message = located.message
        try:
            coefficient, invariant = self.describe(problem, located.state)
        except (NormalFormError, np.linalg.LinAlgError, ArithmeticError, RuntimeError) as err:
            coefficient = invariant = None
            message = (message + "; " if message else "") + f"normal form not computed: {err}"
        return problem.special_point(self.kind, located, coefficient, invariant, message)


def normalised_determinant(matrix: np.ndarray) -> float:
    """det(A) / Π‖row‖: continuous, with the sign of det(A), and free of the rows' scales."""
    sign, logdet = np.linalg.slogdet(matrix)
    rows = np.linalg.norm(matrix, axis=1)
    if sign == 0 or np.any(rows == 0):
        return 0.0
    return float(sign * np.exp(logdet - np.sum(np.log(rows))))


class Fold(Event):
    """LPC: a turning point of the branch in its parameter.

    The test is the parameter component of the tangent; with ``bordered``, the normalised determinant of the
    square Jacobian ∂F/∂(X, T) (for symmetric cycles, where no pitchfork makes that matrix singular too).
    """

    kind = "LPC"

    def __init__(self, position: int = -1, coefficients: bool = True, bordered: bool = False):
        self.position, self.coefficients, self.bordered = position, coefficients, bordered

    def value(self, problem, state) -> float:
        if self.bordered:
            jacobian = state.evaluation.jacobian
            return normalised_determinant(jacobian[:, :jacobian.shape[0]])
        return float(state.tangent[self.position])

    def describe(self, problem, state):
        if not self.coefficients:
            return None, None
        b = fold_coefficient(problem.flow, problem.orbit(state.evaluation))
        return b, b


class PeriodDoubling(Event):
    """PD: a Floquet multiplier through −1."""

    kind = "PD"

    def __init__(self, coefficients: bool = True):
        self.coefficients = coefficients

    def value(self, problem, state) -> float:
        M = problem.orbit(state.evaluation).monodromy
        return float(np.linalg.det(M + np.eye(M.shape[0])))

    def describe(self, problem, state):
        if not self.coefficients:
            return None, None
        flip = flip_coefficients(problem.flow, problem.orbit(state.evaluation))
        return flip.rescaled, flip.physical

    def confirm(self, problem, located):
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

    kind = "NS"

    def __init__(self, critical=(1.0,)):
        self.critical = tuple(critical)

    def pairs(self, state) -> np.ndarray:
        orbit = state.evaluation.data.orbit
        multipliers = orbit.multipliers if orbit.half_map is None else orbit.half_multipliers
        return complex_pairs(without(multipliers, self.critical))

    def value(self, problem, state) -> float:
        pairs = self.pairs(state)
        if pairs.size == 0:
            return np.nan
        nearest = pairs[np.argmin(np.abs(np.abs(pairs) - 1.0))]
        return float(abs(nearest) ** 2 - 1.0)

    def crossed(self, before, after, old_state, new_state) -> bool:
        if not super().crossed(before, after, old_state, new_state):
            return False
        return self.pairs(old_state).size == self.pairs(new_state).size


CRITICAL_TOLERANCE = 1e-6
"""How close to its critical value (−1 for PD and SBP) the multiplier of a located point must be."""


def confirm_multiplier(located, multipliers, target: float, name: str):
    """``located``, or a copy marked not converged if no multiplier lies within ``CRITICAL_TOLERANCE`` of ``target``."""
    nearest = multipliers[int(np.argmin(np.abs(multipliers - target)))]
    if abs(nearest - target) <= CRITICAL_TOLERANCE:
        return located
    return replace(located, converged=False,
                   message=(located.message + "; " if located.message else "") +
                   f"the bracket converged, but the {name} nearest {target:+g} is {complex(nearest):.8g}")


class SymmetryBreaking(Event):
    """SBP: an eigenvalue of the half-period map H through −1, a symmetry-breaking pitchfork of symmetric cycles."""

    kind = "SBP"

    def value(self, problem, state) -> float:
        H = problem.orbit(state.evaluation).half_map
        return normalised_determinant(H + np.eye(H.shape[0]))

    def confirm(self, problem, located):
        return confirm_multiplier(located, problem.orbit(located.state.evaluation).half_multipliers, -1.0,
                                  "eigenvalue of the half-period map")


class BranchPoint(Event):
    """BP: the tangent-bordered Jacobian is singular (two branches cross)."""

    kind = "BP"

    def value(self, problem, state) -> float:
        bordered = np.vstack([state.evaluation.jacobian, state.tangent * problem.weights])
        return normalised_determinant(bordered)
