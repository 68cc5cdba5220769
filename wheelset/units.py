"""Units at the wheelset's edge: the library works in m/s, N and m; km/h, MN and mm appear only here, in tables,
plots and in keywords that say the unit (``speed_kmh=``, ``f11_mn=``).

Every conversion of the package is one of the functions below.  ``speed_from`` and ``f11_from`` read the
pair of keywords a function takes for one quantity (the unit-named one and its SI twin) and check the value's
range; ``keywords_only`` makes a function refuse the positional call of its former signature with a message
that names the keyword to use instead.
"""
from __future__ import annotations

import functools
import math
import numbers

from .numerics.core.checks import interval

KMH_PER_MS = 3.6
N_PER_MN = 1e6
MM_PER_M = 1e3
MRAD_PER_RAD = 1e3
"""The factors, for arrays: ``MM_PER_M * run.y[0]`` is a displacement in mm, ``MRAD_PER_RAD * run.y[2]`` a yaw
angle in mrad."""

CREEP_RANGE_N = (1e4, 1e8)
"""Physical range of a creep coefficient (N): from the §5.2 scans (0.29 MN) to far above any wheelset's."""


def kmh_to_ms(speed_kmh: float) -> float:
    """A speed in km/h, in m/s."""
    return speed_kmh / KMH_PER_MS


def ms_to_kmh(speed: float) -> float:
    """A speed in m/s, in km/h."""
    return speed * KMH_PER_MS


def mn_to_n(value_mn: float) -> float:
    """A force coefficient in MN, in N."""
    return value_mn * N_PER_MN


def n_to_mn(value: float) -> float:
    """A force coefficient in N, in MN."""
    return value / N_PER_MN


def m_to_mm(length: float) -> float:
    """A length in m, in mm (amplitudes are plotted in mm)."""
    return length * MM_PER_M


def mm_to_m(length_mm: float) -> float:
    """A length in mm, in m."""
    return length_mm / MM_PER_M


GRAVITY = 9.81
"""m/s², the g of an axle load W/g."""


def tonnes_from_weight(weight: float) -> float:
    """The mass (t) whose weight is ``weight`` (N): an axle load W/g in tonnes."""
    return weight / GRAVITY / 1e3


def check_speed(speed, name: str = "speed", unit: str = "m/s") -> float:
    """A positive finite speed, or a ``ValueError`` that names it with its unit."""
    if isinstance(speed, bool) or not isinstance(speed, numbers.Real) or not math.isfinite(speed) or speed <= 0:
        raise ValueError(f"{name} must be a positive number of {unit}, got {speed!r}")
    return float(speed)


def check_creep_coefficient(value, name: str = "f11", unit: str = "N") -> float:
    """A creep coefficient given in ``unit`` ("N" or "MN") inside ``CREEP_RANGE_N``, returned in N.

    Out of range is a ``ValueError`` that quotes the value in the unit it was
    given and, where the number read in the other unit would be in range,
    names the slip.
    """
    scales = {"N": 1.0, "MN": N_PER_MN}
    if unit not in scales:
        raise ValueError(f"unit must be 'N' or 'MN', got {unit!r}")
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"the creep coefficient {name} must be a finite number of {unit}, got {value!r}")
    lo, hi = (bound / scales[unit] for bound in CREEP_RANGE_N)
    if not lo <= value <= hi:
        base = name.removesuffix("_mn").removesuffix("_n")
        other = "MN" if unit == "N" else "N"
        hint = ""
        if CREEP_RANGE_N[0] <= value * scales[other] <= CREEP_RANGE_N[1]:
            hint = (f"; {value:g} {other} would be {value * scales[other] / scales[unit]:g} {unit}"
                    + (f" (use {base}_mn= where a function takes MN)" if unit == "N" else f" ({name} takes MN)"))
        raise ValueError(f"the creep coefficient {name} = {value:g} {unit} is outside the physical range "
                         f"{lo:g}–{hi:g} {unit}{hint}")
    return float(value) * scales[unit]


def speed_from(speed_kmh=None, speed=None, *, required: bool = True) -> float | None:
    """The speed in m/s from exactly one of ``speed_kmh=`` (km/h) and ``speed=`` (m/s)."""
    if speed_kmh is not None and speed is not None:
        raise TypeError("give the speed once: speed_kmh= (km/h) or speed= (m/s), not both")
    if speed_kmh is not None:
        return kmh_to_ms(check_speed(speed_kmh, "speed_kmh", "km/h"))
    if speed is not None:
        return check_speed(speed)
    if required:
        raise TypeError("give the speed as speed_kmh= (km/h) or speed= (m/s)")
    return None


def f11_from(f11_mn=None, f11=None) -> float | None:
    """f11 in N from at most one of ``f11_mn=`` (MN) and ``f11=`` (N); None if neither is given."""
    if f11_mn is not None and f11 is not None:
        raise TypeError("give f11 once: f11_mn= (MN) or f11= (N), not both")
    if f11_mn is not None:
        return check_creep_coefficient(f11_mn, "f11_mn", "MN")
    if f11 is not None:
        return check_creep_coefficient(f11, "f11", "N")
    return None


RADIUS_DIFFERENCE_RANGE_M = (-0.005, 0.005)
"""Accepted rolling-radius differences Δr₀ (m): ±5 mm, far beyond a worn or mismatched wheelset's (< 1 mm)."""


def radius_difference_from(radius_difference_mm=None, radius_difference=None) -> float | None:
    """Δr₀ in m from at most one of ``radius_difference_mm=`` (mm) and ``radius_difference=`` (m)."""
    if radius_difference_mm is not None and radius_difference is not None:
        raise TypeError("give the radius difference once: radius_difference_mm= (mm) or radius_difference= (m)")
    if radius_difference_mm is None and radius_difference is None:
        return None
    name, value, unit, factor = (("radius_difference_mm", radius_difference_mm, "mm", MM_PER_M)
                                 if radius_difference is None else ("radius_difference", radius_difference, "m", 1.0))
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number ({unit}), got {value!r}")
    lo, hi = (factor * end for end in RADIUS_DIFFERENCE_RANGE_M)
    if not lo <= value <= hi:
        raise ValueError(f"{name} = {value!r} {unit} is outside the accepted {lo:g}–{hi:g} {unit} (a rolling-radius "
                         "difference of a wheelset)")
    return float(value) / factor


def radius_difference_range(radius_difference_mm, name: str = "radius_difference_mm") -> tuple[float, float]:
    """A range of Δr₀ ``(low, high)`` in mm, returned in m."""
    low, high = interval(radius_difference_mm, name, "mm", "(0, 1)")
    return mm_to_m(low), mm_to_m(high)


def speed_range(speed_kmh, name: str = "speed_kmh") -> tuple[float, float]:
    """A speed range ``(low, high)`` in km/h, returned in m/s."""
    low, high = interval(speed_kmh, name, "km/h", "(100, 160)", positive_ends=True)
    return kmh_to_ms(low), kmh_to_ms(high)


def f11_range(f11_mn, name: str = "f11_mn") -> tuple[float, float]:
    """A range of f11 ``(low, high)`` in MN, returned in N."""
    low, high = interval(f11_mn, name, "MN", "(0.2, 2.0)", positive_ends=True)
    return mn_to_n(low), mn_to_n(high)


def keywords_only(*instead: str, keep: int = 0):
    """Refuse positional arguments beyond the first ``keep`` with a ``TypeError`` naming the keywords ``instead``.

    The package's functions take speeds and creep coefficients only as keywords that say their unit; a call
    written for an older signature (``model.eigenvalues(30.0)``) then says what to write.
    """
    def decorate(function):
        @functools.wraps(function)
        def wrapper(*args, **kwargs):
            # Methods count ``self`` among their positional arguments.
            allowed = keep + (1 if function.__qualname__ != function.__name__ else 0)
            if len(args) > allowed:
                extra = ", ".join(repr(a) for a in args[allowed:])
                raise TypeError(f"{function.__name__}() takes these as keywords that say their unit: "
                                f"{', '.join(k + '=' for k in instead)} (got the positional {extra})")
            return function(*args, **kwargs)
        return wrapper
    return decorate
