"""The interface between a continuation problem and the one pseudo-arclength loop (``palc``).

A problem is a smooth map ``F: ℝ^{N+1} → ℝ^N`` whose zero set is a curve:
the branch of cycles in one parameter (``cycles.PeriodicOrbitProblem``),
or a curve of folds, flips or tori of cycles in two parameters
(``minaug``).  The loop needs only what ``ContinuationProblem`` declares;
everything a problem knows beyond that (monodromy matrices, bordering
vectors, the phase-condition anchor) travels in its ``Evaluation.data``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np


@dataclass
class Evaluation:
    """``F`` and ``F_u`` at ``u``, with whatever the problem computed on the way (``data``)."""

    u: np.ndarray
    residual: np.ndarray
    jacobian: np.ndarray
    data: Any = None


class ContinuationProblem:
    """What the continuation loop asks of a problem.

    ``weights`` is the diagonal of the metric in which arclength is measured,
    one entry per unknown (so that states, period and parameters of very
    different sizes weigh alike).  ``residual_norm`` is the scale-free size
    of a residual (used to recognise Newton's noise floor).
    """

    weights: np.ndarray
    free: tuple[int, ...]
    """Positions, in ``u``, of the free parameters."""

    def evaluate(self, u: np.ndarray) -> Evaluation:
        raise NotImplementedError

    def residual_norm(self, residual: np.ndarray) -> float:
        return float(np.linalg.norm(residual))

    def accept(self, u: np.ndarray, evaluation: Evaluation) -> None:
        """Called once ``u`` is accepted (update anchors, bordering vectors, ...)."""

    def step_change(self, previous: Evaluation, current: Evaluation) -> float:
        """How much of what one step may change (e.g. a Floquet multiplier) the step from ``previous`` used.

        Above 1 the step may have hidden something and is retried shorter;
        the loop also aims the next step at 80 % of the allowance.  0: no limit.
        """
        return 0.0

    def free_values(self, u: np.ndarray) -> np.ndarray:
        """The free parameters' values at ``u``."""
        return np.asarray(u)[list(self.free)]

    def point(self, evaluation: Evaluation, u: np.ndarray):
        """The result object for an accepted ``u`` (``evaluation`` is the last one of its corrector)."""
        raise NotImplementedError

    def describe(self, u: np.ndarray) -> str:
        """A short label of the position on the branch, for progress reports."""
        return ", ".join(f"{v:.6g}" for v in self.free_values(u))
