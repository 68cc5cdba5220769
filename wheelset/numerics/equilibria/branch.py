"""Branches of equilibria in one parameter, through the one loop, with their folds, Hopf points and branch points.

The curve is ``F(u) = f(x, p) = 0`` in ``u = (x, α)`` ∈ ℝⁿ⁺¹, ``α`` one entry of the parameter vector ``p``; its
Jacobian is ``[f_x, f_α]`` (exact, from the field).  The events a branch watches (rule 6 of
``continuation.problem``):

* ``LimitPoint`` (LP, a fold of equilibria): the tangent's ``α`` component changes sign.  Its coefficient is
  ``a = ½ ⟨p, D²f[q, q]⟩`` with ``f_x q = 0``, ``f_xᵀ p = 0``, ``‖q‖ = 1``, ``⟨p, q⟩ = 1`` (MATCONT's
  normalisation; Kuznetsov, *Elements of Applied Bifurcation Theory*, §3.2): the normal form ``ξ' = β + aξ²``.
  The sign of ``a`` depends on the orientation of ``q``, which is not canonical; ``|a|`` is invariant.
* ``HopfCrossing`` (H): the bialternate test ``∏_{i<j} (λᵢ + λⱼ)`` (each factor divided by ``|λᵢ| + |λⱼ|``, so
  that the test is free of the spectrum's scale) changes sign, which it does where a pair ``λ, −λ`` appears: a
  Hopf pair ``±iω`` or a neutral saddle ``±ν``.  Only a crossing across which the number of eigenvalues with
  positive real part changes by two is a Hopf point; a neutral saddle changes none and is not reported.  Its
  coefficients: Re c₁ with ⟨q, q⟩ = 1 (MATCONT's first Lyapunov coefficient) and Kuznetsov's l₁ = Re c₁/ω
  (``normal_form``).
* ``events.BranchPoint`` (BP): the tangent-bordered Jacobian is singular, where two branches of equilibria cross.

Every crossing is located, so a branch reports every Hopf point it passes (``locate_hopf`` finds the first only).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..continuation.corrector import correct, tangent
from ..continuation.events import BranchPoint, Event
from ..continuation.palc import continuation
from ..continuation.problem import ContinuationProblem, Evaluation, free_position
from ..continuation.results import Branch, Special
from ..continuation.settings import ContinuationSettings
from ..core.checks import positive, vector
from ..core.errors import CorrectorFailure, StartError
from ..core.kinds import Kind
from ..fields.tensors import contract
from .hopf import hopf_point_at, with_parameter

__all__ = ["EquilibriumPoint", "EquilibriumProblem", "HopfCrossing", "LimitPoint", "SpecialEquilibrium",
           "fold_coefficient", "from_equilibrium"]


@dataclass(frozen=True)
class EquilibriumPoint:
    """An equilibrium on a branch in one parameter."""

    parameter: float
    """Value of the continued parameter."""
    state: np.ndarray = field(repr=False)
    eigenvalues: np.ndarray = field(repr=False)
    """Of ``f_x`` at the point, from the corrector's last evaluation."""
    parameters: np.ndarray = field(repr=False)
    """The full parameter vector."""

    @property
    def unstable_dimension(self) -> int:
        """How many eigenvalues have a positive real part."""
        return int(np.sum(self.eigenvalues.real > 0))

    @property
    def stable(self) -> bool:
        """Every eigenvalue in the open left half-plane."""
        return bool(np.all(self.eigenvalues.real < 0))

    def where(self) -> str:
        """Where the point lies, for summaries."""
        return f"parameter {self.parameter:.8g}"

    def __repr__(self) -> str:
        return f"{type(self).__name__}({self.where()}, {'stable' if self.stable else 'unstable'})"


@dataclass(frozen=True, repr=False)
class SpecialEquilibrium(Special, EquilibriumPoint):
    """A located fold (LP), Hopf point (H) or branch point (BP) of equilibria."""


def fold_coefficient(field, state, parameters) -> float:
    """``a = ½ ⟨p, D²f[q, q]⟩`` at a fold of equilibria, ``‖q‖ = 1``, ``⟨p, q⟩ = 1`` (module docstring)."""
    A = field.jacobian(state, parameters)
    right, left = np.linalg.svd(A)[2][-1], np.linalg.svd(A.T)[2][-1]
    q = right / np.linalg.norm(right)
    p = left / (left @ q)
    return float(0.5 * p @ contract(field.derivative(state, parameters, 2), q, q))


class LimitPoint(Event):
    """LP: the tangent's parameter component changes sign."""

    kind = Kind.LP

    def value(self, problem, state) -> float:
        """The continued parameter's component of the unit tangent."""
        return float(state.tangent[-1])

    def coefficients(self, problem, state):
        """``(a, |a|)``: ``a`` of the fold's normal form, and its size, free of the orientation of ``q``."""
        a = fold_coefficient(problem.field, *problem.split(state.u))
        return a, abs(a)


def bialternate_test(eigenvalues: np.ndarray) -> float:
    """``∏_{i<j} (λᵢ + λⱼ) / (|λᵢ| + |λⱼ|)``: real for a real matrix, zero where two eigenvalues sum to zero."""
    i, j = np.triu_indices(len(eigenvalues), 1)
    sums, sizes = eigenvalues[i] + eigenvalues[j], np.abs(eigenvalues[i]) + np.abs(eigenvalues[j])
    return float(np.prod(np.where(sizes > 0, sums / np.where(sizes > 0, sizes, 1.0), 0.0)).real)


class HopfCrossing(Event):
    """H: a pair of eigenvalues ``±iω`` crosses the imaginary axis (a neutral saddle ``±ν`` is not one)."""

    kind = Kind.H

    def value(self, problem, state) -> float:
        """The scaled bialternate test of ``f_x`` (module docstring)."""
        return bialternate_test(np.linalg.eigvals(state.evaluation.data))

    def crossed(self, problem, before, after, old_state, new_state) -> bool:
        """A sign change across which two eigenvalues change the sign of their real part."""
        if not super().crossed(problem, before, after, old_state, new_state):
            return False
        unstable = [int(np.sum(np.linalg.eigvals(s.evaluation.data).real > 0)) for s in (old_state, new_state)]
        return abs(unstable[1] - unstable[0]) == 2

    def coefficients(self, problem, state):
        """Re c₁ (⟨q, q⟩ = 1) and Kuznetsov's l₁ = Re c₁/ω of the normal form at the located point."""
        hopf = hopf_point_at(problem.field, *problem.split(state.u), problem.parameter_index)
        return hopf.lyapunov, hopf.lyapunov_kuznetsov


class EquilibriumProblem(ContinuationProblem):
    """Equilibria ``f(x, p) = 0`` of ``field`` with the parameter ``parameter`` (a name or an index) free.

    ``u = (x, α)``; an evaluation's ``data`` is ``f_x``.  The other entries of the parameter vector stay at
    ``parameters``.  ``parameter_scale`` is the size of a unit of arclength in ``α`` (``from_equilibrium`` makes it
    the width of the settings' box, so that a parameter in newtons weighs as one in m/s).
    """

    def __init__(self, field, parameters, parameter, parameter_scale: float = 1.0):
        self.field = field
        self.parameter_index = field.parameter_index(parameter)
        self.parameters = vector(parameters, len(field.parameter_names), "parameters")
        self.free = (field.dim,)
        self.weights = np.append(np.ones(field.dim), 1.0 / positive(parameter_scale, "parameter_scale") ** 2)

    def split(self, u) -> tuple[np.ndarray, np.ndarray]:
        """``(x, p)`` of ``u``: the state and the full parameter vector."""
        return np.asarray(u[:-1], dtype=float), with_parameter(self.parameters, self.parameter_index, u[-1])

    def evaluate(self, u) -> Evaluation:
        """``f`` and ``[f_x, f_α]`` at ``u`` (rule 3)."""
        x, p = self.split(u)
        fx = self.field.jacobian(x, p)
        fa = self.field.parameter_jacobian(x, p, [self.parameter_index])
        return Evaluation(np.array(u, dtype=float), self.field.rhs(x, p), np.hstack([fx, fa]), fx)

    def _point(self, evaluation: Evaluation, u) -> dict:
        x, p = self.split(u)
        return dict(parameter=float(u[-1]), state=x, eigenvalues=np.linalg.eigvals(evaluation.data), parameters=p)

    def point(self, evaluation, u) -> EquilibriumPoint:
        """The ``EquilibriumPoint`` at an accepted ``u`` (rule 4)."""
        return EquilibriumPoint(**self._point(evaluation, u))

    def special_point(self, located, kind, coefficients, message) -> SpecialEquilibrium:
        """The ``SpecialEquilibrium`` of a located event (rule 5)."""
        bracket = (float(located.bracket[0][0]), float(located.bracket[1][0]))
        return SpecialEquilibrium(**self._point(located.state.evaluation, located.state.u), kind=kind,
                                  coefficient=coefficients[0], coefficient_invariant=coefficients[1],
                                  converged=located.converged, bracket=bracket, message=message,
                                  bracket_values=located.bracket_values)

    def events(self) -> tuple:
        """LP, H and BP (rule 6)."""
        return LimitPoint(), HopfCrossing(), BranchPoint()

    def describe(self, u) -> str:
        """The parameter's name and value (rule 11)."""
        return f"{self.field.parameter_names[self.parameter_index]} = {u[-1]:.8g}"

    def describe_problem(self) -> str:
        """Which equilibria, with which parameter free (rule 12)."""
        return (f"equilibria of a {self.field.dim}-dimensional field, parameter "
                f"{self.field.parameter_names[self.parameter_index]} free")

    def free_position(self, parameter) -> int:
        """Where the free parameter sits in ``u`` (rule 13)."""
        return free_position(self.field, (self.parameter_index,), self.free, parameter)

    def start(self, state, settings: ContinuationSettings, direction: float = 1.0) -> tuple[Evaluation, Evaluation]:
        """The equilibrium near ``state`` at the given parameters, corrected, and its neighbour one step along the
        branch towards increasing (``direction`` > 0) or decreasing parameter."""
        u = np.append(vector(state, self.field.dim, "state"), self.parameters[self.parameter_index])
        along = np.zeros_like(u)
        along[-1] = 1.0 if direction > 0 else -1.0
        tolerance, iterations = settings.newton_tolerance, 3 * settings.newton_iterations
        try:
            u, first, _ = correct(self, u, along, tolerance, iterations, anticipate=False)
        except CorrectorFailure as err:
            raise StartError(f"no equilibrium found near the given state at {self.describe(u)}: {err}; give a "
                             f"state nearer one (Newton runs at the fixed parameter)") from err
        t = tangent(first.jacobian, along, self.weights)
        try:
            second = correct(self, u + settings.step * t, t, tolerance, iterations, anticipate=False)[1]
        except CorrectorFailure as err:
            raise StartError(f"could not take the first step from the equilibrium at {self.describe(u)}: {err}; "
                             f"try a smaller settings.step") from err
        return first, second


def from_equilibrium(field, state, parameters, parameter, settings: ContinuationSettings | None = None,
                     direction: float = 1.0, **loop) -> Branch:
    """The branch of equilibria through the one near ``state`` at ``parameters``, ``parameter`` (a name or an
    index) free, continued towards increasing parameter (``direction`` > 0) or decreasing, within the box of
    ``settings.bounds``, whose width is the parameter's scale; ``loop`` goes to ``continuation`` (``events``,
    ``stop``, ``progress``, …)."""
    settings = ContinuationSettings() if settings is None else settings
    scale = float(settings.bounds[0][1] - settings.bounds[0][0]) if settings.bounds else 1.0
    problem = EquilibriumProblem(field, parameters, parameter, scale)
    return continuation(problem, *problem.start(state, settings, direction), settings, **loop)
