"""Newton's method onto a curve, and its tangent: the two operations every step of the loop repeats.

``correct`` solves ``F(u) = 0`` together with ``rᵀ W (u − u_pred) = 0``: the
point of the curve on the hyperplane through the prediction normal to ``r``
(``W`` the problem's diagonal metric).  With ``r`` the tangent this is the
pseudo-arclength corrector; with ``r`` a parameter's axis, the natural one.
"""
from __future__ import annotations

import math

import numpy as np

from ..core.errors import CorrectorFailure
from .problem import ContinuationProblem, Evaluation

__all__ = ["ANTICIPATION_LIMIT", "correct", "tangent", "weighted_norm"]

ANTICIPATION_LIMIT = 1e3
"""An anticipated convergence is accepted only within this many tolerances of the evaluated point,
so that the multipliers reported with an accepted point are accurate to about 1e3·tolerance."""


def weighted_norm(vector: np.ndarray, weights: np.ndarray) -> float:
    """√(vᵀ W v) for the diagonal metric ``weights``."""
    return float(np.sqrt(vector @ (weights * vector)))


def tangent(jacobian: np.ndarray, previous: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The unit tangent (weighted norm) of the curve, oriented like ``previous``."""
    bordered = np.vstack([jacobian, previous * weights])
    t = np.linalg.solve(bordered, np.concatenate([np.zeros(jacobian.shape[0]), [1.0]]))
    return t / weighted_norm(t, weights)


def correct(problem: ContinuationProblem, predicted: np.ndarray, direction: np.ndarray, tolerance: float,
            max_iterations: int, anticipate: bool = True) -> tuple[np.ndarray, Evaluation, int]:
    """Newton onto the curve on the hyperplane through ``predicted`` ⟂ ``direction``.

    Converged when the weighted step is below ``tolerance``; with
    ``anticipate``, also when quadratic convergence predicts the next step
    (‖Δ_k‖³/‖Δ_{k−1}‖²) below it and ‖Δ_k‖ is below ``ANTICIPATION_LIMIT``
    tolerances, which saves the iteration that would only confirm it (the
    returned evaluation is then that small step away from ``u``: close
    enough for tangents, multipliers and test-function signs, not for
    locating an event, which therefore calls with ``anticipate=False``).
    Also converged when the step stalls at the noise floor: the residual
    is at rounding level and further steps only wander.  Returns
    ``(u, evaluation, iterations)``; raises ``CorrectorFailure`` saying what
    it reached.
    """
    W = problem.weights
    u = predicted.copy()
    row = direction * W
    previous_step = previous_residual = math.inf
    for iteration in range(1, max_iterations + 1):
        evaluation = problem.evaluate(u)
        residual = np.append(evaluation.residual, row @ (u - predicted))
        residual_norm = problem.residual_norm(evaluation.residual)
        if not np.all(np.isfinite(residual)):
            raise CorrectorFailure(f"the residual is not finite after {iteration} Newton iterations")
        try:
            step = np.linalg.solve(np.vstack([evaluation.jacobian, row]), -residual)
        except np.linalg.LinAlgError as err:
            raise CorrectorFailure(f"singular Jacobian at Newton iteration {iteration}: {err}") from err
        u = u + step
        size = weighted_norm(step, W)
        if size < tolerance or (anticipate and iteration >= 2 and size < ANTICIPATION_LIMIT * tolerance
                                and size ** 3 < tolerance * previous_step ** 2):
            return u, evaluation, iteration
        if iteration >= 3 and residual_norm < 1e-11 and residual_norm > 0.1 * previous_residual \
                and size > 0.5 * previous_step and size < 1e3 * tolerance:
            return u - step, evaluation, iteration
        previous_step, previous_residual = size, residual_norm
    raise CorrectorFailure(f"Newton did not converge in {max_iterations} Newton iterations (last weighted step "
                           f"{size:.2e}, residual {residual_norm:.2e})")
