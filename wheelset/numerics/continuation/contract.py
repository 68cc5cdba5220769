"""The contracts of ``problem.ContinuationProblem`` and ``events.Event``, checked by the loop when it starts and
when it builds a special point: a broken rule fails there, by its number, rather than deep inside numpy.

``check_start(problem, first, second, events, settings)`` checks rules 1–3 of the problem on its two starting
evaluations, that ``settings.bounds`` has one pair per free parameter, and rules 1–2 of every event;
``check_special_point(problem, point)`` checks rule 5 on a point the problem built.
"""
from __future__ import annotations

from dataclasses import fields, is_dataclass

import numpy as np

from ..core.errors import ContractError
from ..core.kinds import is_kind
from .problem import ContinuationProblem, Evaluation

__all__ = ["check_special_point", "check_start"]

REQUIRED = ("evaluate", "point", "special_point")
"""The methods of rules 3–5, which a problem must define."""


def _broken(rule: int, what: str, text: str) -> ContractError:
    return ContractError(f"{what} breaks rule {rule} of its contract: {text}")


def _check_evaluation(problem, evaluation, size: int, where: str) -> None:
    name = type(problem).__name__
    if not isinstance(evaluation, Evaluation):
        raise _broken(3, name, f"{where} is a {type(evaluation).__name__}, not a problem.Evaluation")
    residual, jacobian = np.asarray(evaluation.residual), np.asarray(evaluation.jacobian)
    if residual.shape != (size - 1,):
        raise _broken(3, name, f"{where}: the residual has shape {residual.shape}; with {size} unknowns it must "
                               f"have {size - 1} equations, shape ({size - 1},)")
    if jacobian.shape != (size - 1, size):
        raise _broken(3, name, f"{where}: the Jacobian has shape {jacobian.shape}; it must be "
                               f"({size - 1}, {size}), one row per equation and one column per unknown")


def check_start(problem, first, second, events, settings) -> None:
    """Rules 1–3 of ``problem`` on its starting evaluations, the box, and rules 1–2 of ``events``."""
    name = type(problem).__name__
    for rule, method in enumerate(REQUIRED, start=3):
        implementation = getattr(type(problem), method, None)
        if implementation is None or implementation is getattr(ContinuationProblem, method):
            raise _broken(rule, name, f"it has no method {method}()")
    size = len(np.asarray(first.u)) if isinstance(first, Evaluation) else None
    _check_evaluation(problem, first, size or 0, "the first evaluation")
    _check_evaluation(problem, second, size, "the second evaluation")
    weights = getattr(problem, "weights", None)
    if weights is None:
        raise _broken(1, name, "it has no weights (one positive number per unknown)")
    weights = np.asarray(weights, dtype=float)
    if weights.shape != (size,) or not np.all(np.isfinite(weights)) or np.any(weights <= 0):
        raise _broken(1, name, f"weights must be {size} positive finite numbers, one per unknown; got shape "
                               f"{weights.shape}")
    free = getattr(problem, "free", None)
    if not isinstance(free, tuple) or not free or not all(isinstance(k, (int, np.integer)) and 0 <= k < size
                                                          for k in free):
        raise _broken(2, name, f"free must be a non-empty tuple of positions in u (0 to {size - 1}), got {free!r}")
    if settings.bounds is not None and len(settings.bounds) != len(free):
        raise ContractError(f"the settings' bounds give {len(settings.bounds)} pairs for the {len(free)} free "
                            f"parameters of {name}: one (low, high) pair per free parameter")
    for event in events:
        label = type(event).__name__
        if not is_kind(getattr(event, "kind", None)):
            raise _broken(1, f"the event {label}", f"its kind must be a Kind or a UserKind, got "
                                                   f"{getattr(event, 'kind', None)!r}")
        if not callable(getattr(event, "value", None)):
            raise _broken(2, f"the event {label}", "it has no method value(problem, state)")


def check_special_point(problem, point) -> None:
    """Rule 5: a special point is a frozen dataclass with ``index`` and ``kind`` fields."""
    name = type(problem).__name__
    if not is_dataclass(point) or isinstance(point, type):
        raise _broken(5, name, f"special_point returned a {type(point).__name__}, not a dataclass instance")
    names = {f.name for f in fields(point)}
    missing = [field for field in ("index", "kind") if field not in names]
    if missing:
        raise _broken(5, name, f"its special point ({type(point).__name__}) has no field "
                               f"{' or '.join(missing)}: the loop sets index, and kind says what the point is")
    if not point.__dataclass_params__.frozen:
        raise _broken(5, name, f"its special point ({type(point).__name__}) must be a frozen dataclass")
