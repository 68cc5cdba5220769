"""Units at the wheelset's edges: the library works in m/s and N; km/h and MN appear only in tables, plots and keywords.

Every function that takes a speed or a creep coefficient in a non-SI unit
says so in its keyword (``speed_kmh=``, ``f11_mn=``).  Speeds convert here;
creep coefficients in ``parameters.check_creep_coefficient``, which also
checks their range.
"""
import math

import numpy as np

KMH_PER_MS = 3.6


def kmh_to_ms(speed_kmh: float) -> float:
    """Convert a speed from km/h to m/s."""
    return speed_kmh / KMH_PER_MS


def ms_to_kmh(speed: float) -> float:
    """Convert a speed from m/s to km/h."""
    return speed * KMH_PER_MS


def n_to_mn(value: float) -> float:
    """Convert a force coefficient from N to MN."""
    return value / 1e6


def check_range(value, name: str, unit: str, example: str) -> tuple[float, float]:
    """A range ``(low, high)`` of two positive finite numbers, low < high, or an error that names it."""
    try:
        lo, hi = value
    except (TypeError, ValueError):
        raise TypeError(f"{name} must be a pair (low, high) in {unit}, e.g. {example}; got {value!r}") from None
    for bound in (lo, hi):
        if isinstance(bound, bool) or not isinstance(bound, (int, float, np.integer, np.floating)) \
                or not math.isfinite(bound) or bound <= 0:
            raise ValueError(f"{name} must be two positive numbers of {unit}, got {value!r}")
    if not lo < hi:
        raise ValueError(f"{name} must be increasing (low, high), got {value!r}")
    return float(lo), float(hi)
