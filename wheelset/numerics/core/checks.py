"""Argument checks, in one place: each returns the value as the library uses it, or raises an error that names the
argument, its value and its unit.

Booleans are refused wherever a number is asked for (``True`` is an ``int`` in Python, but never a step size).
"""
from __future__ import annotations

import math
import numbers

import numpy as np

__all__ = ["index", "interval", "non_negative", "positive", "real", "vector", "whole"]


def _unit(unit: str) -> str:
    return f" of {unit}" if unit else ""


def real(value, name: str, unit: str = "") -> float:
    """A finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {value!r}")
    return float(value)


def positive(value, name: str, unit: str = "") -> float:
    """A positive finite real number."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value <= 0:
        raise ValueError(f"{name} must be a positive number{_unit(unit)}, got {value!r}")
    return float(value)


def non_negative(value, name: str, unit: str = "") -> float:
    """A finite real number ≥ 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) or value < 0:
        raise ValueError(f"{name} must be a finite number ≥ 0{_unit(unit)}, got {value!r}")
    return float(value)


def whole(value, name: str, minimum: int = 0) -> int:
    """A whole number ≥ ``minimum`` (an integral float such as 3.0 is accepted)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value) \
            or int(value) != value or value < minimum:
        raise ValueError(f"{name} must be a whole number ≥ {minimum}, got {value!r}")
    return int(value)


def interval(value, name: str, unit: str = "", example: str = "(low, high)", positive_ends: bool = False):
    """A pair ``(low, high)`` of finite numbers with low < high (and both > 0 with ``positive_ends``)."""
    try:
        low, high = value
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a pair (low, high){_unit(unit)}, e.g. {example}; got {value!r}") from None
    check = positive if positive_ends else real
    low, high = (check(end, f"each end of {name}", unit) for end in (low, high))
    if not low < high:
        raise ValueError(f"{name} must be increasing (low, high){_unit(unit)}, got {value!r}")
    return low, high


def vector(value, size: int, name: str) -> np.ndarray:
    """A float vector of ``size`` finite entries."""
    try:
        array = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be {size} numbers, got {value!r}") from None
    if array.shape != (size,) or not np.isfinite(array).all():
        raise ValueError(f"{name} must be {size} finite numbers, got shape {array.shape}: {value!r}")
    return array


def index(value, size: int, name: str) -> int:
    """A position in a vector of ``size`` entries."""
    position = whole(value, name)
    if position >= size:
        raise ValueError(f"{name} must lie in 0..{size - 1}, got {value!r}")
    return position
