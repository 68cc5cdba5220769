"""Events of codimension 2 along curves of folds, flips and tori of cycles (``curves``, ``torus``).

They need a curve problem: besides the interface of every problem they use
its ``pinned`` multipliers and the ``curves.CurveData`` of its evaluations
(``v``, ``w``, ``shooting_jacobian``).

* on a fold curve: the cusp of cycles CPC (the LPC coefficient b through 0;
  its coefficient c of ``dξ/dt = cξ³``, see ``periodic_normal_form``), the
  fold–flip LPPD (``det(M + I)``), the 1:1 resonance R1 (``⟨w, v⟩``: the
  zero of A becomes defective, multiplier 1 of algebraic multiplicity 3)
  and the fold–Neimark–Sacker LPNS (a complex pair of multipliers on the
  unit circle);
* on a flip curve: LPPD (the full shooting Jacobian singular: a multiplier
  +1 besides the trivial one), the generalised flip GPD (the PD coefficient
  through 0), the 1:2 resonance R2 (``⟨w, v⟩`` of the flip system) and PDNS;
* on a torus curve: R1 (κ → 1), R2 (κ → −1), LPNS and PDNS;
* on every curve: turning points (TP) in each free parameter.

The coefficients reported are those of ``periodic_normal_form``: b and c are
invariant (the period fixes the scale of ξ), the PD coefficient is given with
``∫₀¹|v|²dτ = 1``.  MATCONT prints b and c the same way (its ``nf_CPC`` as
published pairs B with a stale vector, so a CPC value printed by it may
differ), but multiplies its PD value by a factor that depends on the
coordinates (``matcont``).
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from ..continuation import events as ev
from ..core.errors import RECOVERABLE
from ..core.kinds import Kind
from ..periodic.cycle_events import NeimarkSacker
from ..periodic.periodic_normal_form import cusp_coefficient, flip_coefficients, fold_coefficient

__all__ = ["Cusp", "FlipOnTorus", "FoldFlipOnFlip", "FoldFlipOnFold", "FoldOnTorus", "GeneralisedFlip",
           "MultiplierMinusOne", "Resonance", "SecondMultiplierOne", "TorusOnCurve", "TorusResonance", "TurningPoint", "flip_curve_events", "fold_curve_events",
           "merge_turning_points", "torus_curve_events"]


def square_shooting_jacobian(state) -> np.ndarray:
    """The shooting Jacobian w.r.t. (X, T) at a curve's state: singular where a second multiplier is +1."""
    jacobian = state.evaluation.data.shooting_jacobian
    return jacobian[:, :jacobian.shape[0]]


class TurningPoint(ev.Event):
    """TP: the curve turns in one of its free parameters (its tangent component changes sign)."""

    kind = Kind.TP

    def __init__(self, which: int):
        self.which = which

    def value(self, problem, state) -> float:
        """The tangent's component along free parameter ``which``."""
        return float(state.tangent[problem.free[self.which]])

    def annotate(self, point):
        """The point with ``turning`` set to the parameter the curve turns in."""
        return replace(point, turning=self.which)


class Cusp(ev.Event):
    """CPC on a fold curve: the LPC coefficient b changes sign."""

    kind = Kind.CPC

    def value(self, problem, state) -> float:
        """The LPC coefficient b of the fold cycle; NaN where it cannot be computed."""
        try:
            return fold_coefficient(problem.flow, problem.orbit(state.evaluation))
        except RECOVERABLE:
            return np.nan

    def coefficients(self, problem, state):
        """c of dξ/dt = cξ³ at the cusp (``periodic_normal_form.cusp_coefficient``), invariant: (c, c)."""
        c = cusp_coefficient(problem.flow, problem.orbit(state.evaluation))
        return c, c


class MultiplierMinusOne(ev.Event):
    """A Floquet multiplier through −1 on a curve that does not pin one: the normalised det(M + I)."""

    def value(self, problem, state) -> float:
        """The normalised det(M + I)."""
        M = problem.orbit(state.evaluation).monodromy
        return ev.normalised_determinant(M + np.eye(M.shape[0]))


class SecondMultiplierOne(ev.Event):
    """A second Floquet multiplier +1 on a curve that does not pin one: the full shooting Jacobian singular."""

    def value(self, problem, state) -> float:
        """The normalised determinant of the square shooting Jacobian ∂(residual, phase)/∂(X, T)."""
        return ev.normalised_determinant(square_shooting_jacobian(state))


class FoldFlipOnFold(MultiplierMinusOne):
    """LPPD on a fold curve: a multiplier −1 (det(M + I) = 0)."""

    kind = Kind.LPPD


class FoldFlipOnFlip(SecondMultiplierOne):
    """LPPD on a flip curve: the full shooting Jacobian is singular (a multiplier +1 besides the trivial one)."""

    kind = Kind.LPPD


class Resonance(ev.Event):
    """R1 on a fold curve, R2 on a flip curve: ⟨w, v⟩ = 0, the critical multiplier becomes defective."""

    def __init__(self, kind: Kind):
        self.kind = kind

    def value(self, problem, state) -> float:
        """cos∠(w, v) of the curve's left and right null vectors: zero where the critical multiplier becomes defective."""
        data = state.evaluation.data
        v, w = np.asarray(data.v), np.asarray(data.w)
        return float(w @ v / (np.linalg.norm(w) * np.linalg.norm(v)))


class TorusResonance(ev.Event):
    """R1 (κ → 1) or R2 (κ → −1) on a torus curve."""

    def __init__(self, kind: Kind, target: float):
        self.kind, self.target = kind, target

    def value(self, problem, state) -> float:
        """κ − target, κ = cos θ the torus curve's extra unknown."""
        return float(state.u[-1] - self.target)


class TorusOnCurve(ev.Event):
    """LPNS on a fold curve, PDNS on a flip curve: a complex pair of multipliers reaches the unit circle (the
    multipliers the curve pins set aside)."""

    def __init__(self, kind: Kind):
        self.kind = kind

    def value(self, problem, state) -> float:
        """The Neimark–Sacker test with the curve's pinned multipliers set aside."""
        return NeimarkSacker(problem.pinned).value(problem, state)

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        """As ``events.NeimarkSacker.crossed``, with the pinned multipliers set aside."""
        return NeimarkSacker(problem.pinned).crossed(problem, before, after, old_state, new_state)


class FoldOnTorus(SecondMultiplierOne):
    """LPNS on a torus curve: a multiplier +1 besides the trivial one (the full shooting Jacobian singular)."""

    kind = Kind.LPNS
    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        # At R1 (κ = 1) the pair is 1, 1 and this test vanishes too: that is R1, not LPNS.
        """A sign change that is not the resonance R1 (κ through 1 in the same step)."""
        resonant = np.sign(old_state.u[-1] - 1) != np.sign(new_state.u[-1] - 1)
        return super().crossed(problem, before, after, old_state, new_state) and not resonant


class FlipOnTorus(MultiplierMinusOne):
    """PDNS on a torus curve: a multiplier −1."""

    kind = Kind.PDNS


class GeneralisedFlip(ev.Event):
    """GPD on a flip curve: the PD coefficient changes sign.

    It also changes sign, through a pole, where the flip curve meets a fold
    (LPPD: the h2 of the flip normal form solves a system with a multiplier
    1 in it); a sign change in a step where the fold-flip test changes sign
    too is that pole, not a GPD.  The GPD's own coefficient, the quintic one of the flip normal form, is
    not computed (it needs fifth derivatives along the cycle): ``coefficient`` is None.
    """

    kind = Kind.GPD
    fold = FoldFlipOnFlip()

    def value(self, problem, state) -> float:
        """The PD coefficient (without extrapolation); NaN where it cannot be computed."""
        try:
            return flip_coefficients(problem.flow, problem.orbit(state.evaluation), extrapolate=False).rescaled
        except RECOVERABLE:
            return np.nan

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        """A sign change that is not the pole at a fold–flip (the fold test keeps its sign in the step)."""
        if not super().crossed(problem, before, after, old_state, new_state):
            return False
        return np.sign(self.fold.value(problem, old_state)) == np.sign(self.fold.value(problem, new_state))


def _turning() -> tuple:
    return TurningPoint(0), TurningPoint(1)


def fold_curve_events() -> tuple:
    """The events watched along a fold curve."""
    return (Cusp(), FoldFlipOnFold(), Resonance(Kind.R1), TorusOnCurve(Kind.LPNS)) + _turning()


def flip_curve_events() -> tuple:
    """The events watched along a flip curve."""
    return (FoldFlipOnFlip(), GeneralisedFlip(), Resonance(Kind.R2), TorusOnCurve(Kind.PDNS)) + _turning()


def torus_curve_events() -> tuple:
    """The events watched along a torus curve."""
    return (TorusResonance(Kind.R1, 1.0), TorusResonance(Kind.R2, -1.0), FoldOnTorus(), FlipOnTorus()) + _turning()


def merge_turning_points(special, tolerance: float = 1e-4, scale=None) -> list:
    """Drop a TP that coincides with another codimension-2 point (at a cusp both parameters turn at once): within
    ``tolerance`` of it relative to its parameters, or, with ``scale`` (one size per free parameter), relative to
    those sizes (for points at a parameter's zero)."""
    others = [s for s in special if s.kind is not Kind.TP]
    return [s for s in special if s.kind is not Kind.TP or not any(
        np.all(np.abs(np.asarray(s.free) - o.free) <= tolerance * (np.maximum(np.abs(o.free), 1e-12) if scale is None
                                                                    else np.asarray(scale))) for o in others)]
