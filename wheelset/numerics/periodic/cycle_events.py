"""The events of a branch of cycles: folds, flips, tori and pitchforks of cycles, with their coefficients.

On a branch of cycles (one parameter, ``cycles``):

* ``Fold`` (LPC): the parameter component of the tangent changes sign;
* ``PeriodDoubling`` (PD): ``det(M + I)`` changes sign (a multiplier through −1);
* ``NeimarkSacker`` (NS): a complex pair of multipliers crosses the unit
  circle, ``|μ|² − 1`` of the pair nearest it; a real pair ν, 1/ν (a
  neutral saddle, where the bialternate product also vanishes) is not a
  crossing, and neither is a change in the number of complex pairs.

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

On any branch of cycles, ``PeriodValue`` (UZ) marks where the period takes a chosen value (AUTO's UZR on
PAR(11)): a point to compare with another code along a branch whose period grows without bound (towards a
homoclinic orbit), where the parameter alone does not name a point.

Each needs a ``problem.CycleProblem`` (``flow`` and ``orbit(evaluation)``); the generic
``events.BranchPoint`` completes a branch's events.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..continuation.events import Event, normalised_determinant
from ..core.checks import positive
from ..core.errors import TurnedBack
from ..core.kinds import Kind
from .periodic_normal_form import flip_coefficients, fold_coefficient

__all__ = ["FOLD_TOLERANCE", "Fold", "NeimarkSacker", "PeriodDoubling", "PeriodValue", "SymmetryBreaking", "complex_pairs", "without"]

CRITICAL_TOLERANCE = 1e-6
"""How close to its critical value (−1 for PD and SBP) the multiplier of a located point must be."""
FOLD_TOLERANCE = 1e-2
"""How close to +1 the second multiplier of a located fold must be.  At a fold the two multipliers at +1 split
like the square root of the location's error (with ``locate_tolerance`` 1e-9, a few times 1e-5: this leaves a
factor of some hundreds), so a turn with no second multiplier near +1 is not a fold of cycles but the
continuation turning back on itself."""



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

    def confirm(self, problem, located):
        """``located`` if a multiplier besides the trivial one lies within ``FOLD_TOLERANCE`` of +1; else the
        turn is no fold of cycles but the continuation turning back on itself: ``TurnedBack``."""
        multipliers = problem.orbit(located.state.evaluation).multipliers
        second = without(multipliers, [1.0])
        nearest = second[int(np.argmin(np.abs(second - 1.0)))]
        if abs(nearest - 1.0) <= FOLD_TOLERANCE:
            return located
        test = "the bordered determinant" if self.bordered else "the tangent's parameter component"
        raise TurnedBack(f"the continuation turned back on itself at {problem.describe(located.state.u)}: {test} "
                         f"changed sign, but no multiplier besides the trivial one is near +1 (the nearest is "
                         f"{complex(nearest):.6g}), so this is no fold of cycles")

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


class PeriodValue(Event):
    """UZ: the period equals ``value`` (a full period, also for a symmetric cycle continued over half of one)."""

    kind = Kind.UZ

    def __init__(self, value: float):
        self.target = positive(value, "value", "time units")

    def value(self, problem, state) -> float:
        """The period minus the chosen one."""
        return float(problem.orbit(state.evaluation).period - self.target)
