"""Units at the wheelset's edges: the library works in m/s and N; km/h and MN appear only in tables, plots and keywords.

Every function that takes a speed or a creep coefficient in a non-SI unit
says so in its keyword (``speed_kmh=``, ``f11_mn=``), and converts here.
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


def mn_to_n(value_mn, name: str = "f11_mn") -> float:
    """Convert a force coefficient from MN to N, rejecting anything that is not a finite number."""
    if isinstance(value_mn, bool) or not isinstance(value_mn, (int, float, np.integer, np.floating)) \
            or not math.isfinite(value_mn):
        raise ValueError(f"{name} must be a number of MN, got {value_mn!r}")
    return float(value_mn) * 1e6


def n_to_mn(value: float) -> float:
    """Convert a force coefficient from N to MN."""
    return value / 1e6
