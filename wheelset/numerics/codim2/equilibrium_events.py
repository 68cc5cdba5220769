"""Events of codimension 2 along curves of folds and of Hopf points of equilibria (``equilibrium_curves``).

They need an ``equilibrium_curves.EquilibriumCurve`` (its ``split``, ``field``, ``oriented_left``) and the
``CurveData`` of its evaluations (``jacobian``):

* on a fold curve: BT (``BogdanovTakensOnFold``: the product of the eigenvalues other than the zero one, the
  coefficient of λ in the characteristic polynomial, through 0), CP (``CuspOfEquilibria``: ``½⟨p, D²f[v, v]⟩``
  through 0, ``p`` the unit left null vector oriented along the curve, that is the fold coefficient ``a`` of
  ``⟨p, v⟩ = 1`` times ``⟨p, v⟩``; with its coefficient ``c = ⅙⟨p, D³f[v, v, v] + 3 D²f[v, h₂]⟩``,
  ``f_x h₂ = −D²f[v, v]``, ``⟨p, h₂⟩ = 0``, MATCONT's ``nf_CP`` with ``‖v‖`` as the curve has it) and ZH
  (``FoldHopfOnFold``: a pair of the other eigenvalues through the imaginary axis, by the bialternate test of
  ``equilibria.branch``; a neutral saddle is not one);
* on a Hopf curve: BT (κ through 0), GH (Re c₁ through 0 where κ > 0, with MATCONT's ``l₂`` of
  ``normal_form``), ZH (``det f_x`` through 0 where κ > 0) and HH (a second pair through the imaginary axis).
"""
from __future__ import annotations

import numpy as np

from ..continuation.events import Event
from ..core.errors import NotSimpleHopfError
from ..core.kinds import Kind
from ..equilibria.branch import bialternate_test
from ..equilibria.normal_form import first_lyapunov_coefficient, second_lyapunov_coefficient
from ..fields.tensors import contract
from ..periodic.cycle_events import without

__all__ = ["BogdanovTakensOnFold", "BogdanovTakensOnHopf", "CuspOfEquilibria", "DoubleHopf", "FoldHopfOnFold",
           "FoldHopfOnHopf", "GeneralisedHopf"]


class _PairCrossing(Event):
    """A pair of the eigenvalues other than the curve's critical ones through the imaginary axis (module
    docstring): the bialternate test of the rest, a crossing where two of them change the sign of their real
    part."""

    def rest(self, problem, state) -> np.ndarray:
        raise NotImplementedError

    def value(self, problem, state) -> float:
        """The scaled bialternate test of the eigenvalues other than the critical ones."""
        rest = self.rest(problem, state)
        return bialternate_test(rest) if rest is not None and rest.size >= 2 else np.nan

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        """A sign change across which two of the other eigenvalues change the sign of their real part."""
        if not super().crossed(problem, before, after, old_state, new_state):
            return False
        counts = [int(np.sum(self.rest(problem, s).real > 0)) for s in (old_state, new_state)]
        return abs(counts[1] - counts[0]) == 2


def _eigenvalues(state) -> np.ndarray:
    return np.linalg.eigvals(state.evaluation.data.jacobian)


class BogdanovTakensOnFold(Event):
    """BT on a fold curve: a second zero eigenvalue."""

    kind = Kind.BT

    def value(self, problem, state) -> float:
        """The product of the eigenvalues other than the zero one."""
        return float(np.prod(without(_eigenvalues(state), [0.0])).real)


def _forms(problem, u):
    x, v, _, p = problem.split(u)
    tensors = [problem.field.derivative(x, p, k) for k in (2, 3)]
    return x, v, p, tensors


class CuspOfEquilibria(Event):
    """CP: the fold coefficient ``a = ½⟨p, D²f[v, v]⟩`` through 0 on a fold curve."""

    kind = Kind.CP

    def value(self, problem, state) -> float:
        """``½⟨p, D²f[v, v]⟩`` with the unit left null vector ``p`` oriented along the curve: ``a`` times
        ``⟨p, v⟩``, which is finite at a Bogdanov–Takens point, where ``a`` of ``⟨p, v⟩ = 1`` is not."""
        x, v, _, p_ = problem.split(state.u)
        left = problem.oriented_left(state.evaluation.data.jacobian)
        return float(0.5 * left @ contract(problem.field.derivative(x, p_, 2), v, v))

    def coefficients(self, problem, state):
        """``c = ⅙⟨p, D³f[v, v, v] + 3 D²f[v, h₂]⟩`` (MATCONT's ``nf_CP``), twice: it has no other normalisation."""
        x, v, p_, (D2, D3) = _forms(problem, state.u)
        A = state.evaluation.data.jacobian
        left = np.linalg.svd(A.T)[2][-1]
        left = left / (left @ v)
        n = problem.n
        bordered = np.block([[A, v[:, None]], [left[None, :], np.zeros((1, 1))]])
        h2 = np.linalg.solve(bordered, np.concatenate([-contract(D2, v, v), [0.0]]))[:n]
        c = float(left @ (contract(D3, v, v, v) + 3.0 * contract(D2, v, h2)) / 6.0)
        return c, c


class FoldHopfOnFold(_PairCrossing):
    """ZH on a fold curve: a pair ±iω beside the zero eigenvalue."""

    kind = Kind.ZH

    def rest(self, problem, state):
        return without(_eigenvalues(state), [0.0])


class BogdanovTakensOnHopf(Event):
    """BT on a Hopf curve: κ = ω² through 0 (the curve goes on as neutral saddles)."""

    kind = Kind.BT

    def value(self, problem, state) -> float:
        """κ."""
        return float(problem.split(state.u)[2][0])


class GeneralisedHopf(Event):
    """GH (Bautin): Re c₁ through 0 on a Hopf curve, where κ > 0."""

    kind = Kind.GH

    def value(self, problem, state) -> float:
        """Re c₁ (⟨q, q⟩ = 1); NaN on the neutral saddles' part."""
        x, _, (kappa,), p = problem.split(state.u)
        if kappa <= 0:
            return np.nan
        D2, D3 = (problem.field.derivative(x, p, k) for k in (2, 3))
        try:
            return first_lyapunov_coefficient(state.evaluation.data.jacobian, lambda a, b: contract(D2, a, b),
                                              lambda a, b, c: contract(D3, a, b, c)).lyapunov
        except NotSimpleHopfError:
            return np.nan

    def coefficients(self, problem, state):
        """MATCONT's ``l₂ = Re G32/12`` and Kuznetsov's ``l₂/ω``."""
        x, _, (kappa,), p = problem.split(state.u)
        tensors = [problem.field.derivative(x, p, k) for k in (2, 3, 4, 5)]
        forms = [lambda *w, T=T: contract(T, *w) for T in tensors]
        l2 = second_lyapunov_coefficient(state.evaluation.data.jacobian, *forms)
        return l2, l2 / np.sqrt(kappa)


class FoldHopfOnHopf(Event):
    """ZH on a Hopf curve: a zero eigenvalue beside the pair ±i√κ."""

    kind = Kind.ZH

    def value(self, problem, state) -> float:
        """``det f_x`` divided by the product of the eigenvalues' sizes (its sign); NaN where κ ≤ 0 (near BT)."""
        if problem.split(state.u)[2][0] <= 0:
            return np.nan
        eigenvalues = _eigenvalues(state)
        return float(np.prod(eigenvalues / np.maximum(np.abs(eigenvalues), 1e-300)).real)


class DoubleHopf(_PairCrossing):
    """HH on a Hopf curve: a second pair of eigenvalues through the imaginary axis."""

    kind = Kind.HH

    def rest(self, problem, state):
        kappa = problem.split(state.u)[2][0]
        if kappa <= 0:
            return None
        omega = np.sqrt(kappa)
        return without(_eigenvalues(state), [1j * omega, -1j * omega])

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        if self.rest(problem, old_state) is None or self.rest(problem, new_state) is None:
            return False
        return super().crossed(problem, before, after, old_state, new_state)
