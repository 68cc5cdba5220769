"""Physical parameters of the wheelset (paper Table 1) and the coefficients a1..a7 of eq.(4).

All quantities are SI.  The model of eq.(3) depends on them only through
``a1 .. a7``; eq.(26) also needs the mass ``m`` (the lateral force F_T is
divided by it).

Table 1's values were lost from our copy of the paper (see the book's page
"Recovering Table 1").  Two stand-ins are stored, by name:

* ``Parameters.reconstruction()``: the member of a one-parameter family of
  ``(a1..a7, m)`` that reproduces Table 2 (to its lower bound) and the three
  Hopf coefficients of §4.2 and §5 in MATCONT's convention, on the branch
  ``a1 < a5`` of eq.(8), at the family coordinate ``r0·b`` given by the
  standard ``r0 = 0.46 m`` and ``b = 0.7465 m``, with q of eq.(8) at its
  Table 2 optimum and δ2 as printed; ``L = 1 m`` (only ``k1x·L²`` enters).
* ``Parameters.calibrated()``: the same family, with the three directions
  those numbers leave soft (r0·b, q, δ2/δ1) fitted to the three §5.1 numbers
  made its inputs (LPC1, LPC2, PD1; ``reproduction.calibration`` says how they were chosen).

``Parameters.paper()`` is the calibrated set: it reproduces everything the
reconstruction does, three more numbers by construction, and it moves every
independent §5 prediction we compare closer to the paper (the book's
calibration table); the reconstruction stays available for comparison.
"""
from __future__ import annotations

import json
import math
from dataclasses import dataclass, fields
from importlib import resources

from .numerics.core.checks import non_negative, positive, real
from .units import check_creep_coefficient

RECONSTRUCTION_FILE = "table1_reconstruction.json"
CALIBRATION_FILE = "table1_calibrated.json"

DELTA1 = -1.6e11
"""Cubic coefficient δ1 of the lateral force F_T of eq.(26) as printed, N/m³."""
DELTA2 = 1.6e15
"""Quintic coefficient δ2 of the lateral force F_T of eq.(26) as printed, N/m⁵."""

UNITS = {"m": "kg", "J": "kg m²", "k1x": "N/m", "k1y": "N/m", "b": "m", "L": "m", "W": "N", "r0": "m", "f11": "N",
         "f22": "N", "delta1": "N/m³", "delta2": "N/m⁵"}
"""The SI unit of each field of ``Parameters``."""


@dataclass(frozen=True)
class Parameters:
    """Wheelset parameters of Table 1, SI units."""

    m: float
    """Mass of the wheelset, kg."""
    J: float
    """Yaw moment of inertia of the wheelset, kg m²."""
    k1x: float
    """Primary longitudinal stiffness, N/m."""
    k1y: float
    """Primary lateral stiffness, N/m."""
    b: float
    """Half the distance between the wheels' rolling circles, m."""
    L: float
    """Half the lateral spacing of the primary suspension, m."""
    W: float
    """Axle load, N."""
    r0: float
    """Nominal wheel rolling radius, m."""
    f11: float
    """Longitudinal creep coefficient, N."""
    f22: float
    """Lateral creep coefficient, N."""
    delta1: float = DELTA1
    """Cubic coefficient δ1 of the lateral wheel–rail force F_T = δ1 y³ + δ2 y⁵ of eq.(26), N/m³."""
    delta2: float = DELTA2
    """Quintic coefficient δ2 of F_T, N/m⁵ (printed to two digits; the calibration frees δ2/δ1)."""

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if f.name in ("delta1", "delta2"):
                real(value, f"parameter {f.name}", UNITS[f.name])
            elif f.name == "k1x":
                non_negative(value, "stiffness k1x", UNITS[f.name])
            else:
                positive(value, f"parameter {f.name}", UNITS[f.name])
        check_creep_coefficient(self.f11, "f11")
        check_creep_coefficient(self.f22, "f22")

    # Coefficients of eq.(4). a1, a2, a5, a6 in 1/s²; a3, a7 in m/s² (divided
    # by the speed in the model); a4 in 1/(m s²).
    @property
    def a1(self) -> float:
        return self.k1y / self.m

    @property
    def a2(self) -> float:
        return self.W / (self.m * self.b)

    @property
    def a3(self) -> float:
        return 2 * self.f22 / self.m

    @property
    def a4(self) -> float:
        return 2 * self.f11 * self.b / (self.r0 * self.J)

    @property
    def a5(self) -> float:
        return self.k1x * self.L ** 2 / self.J

    @property
    def a6(self) -> float:
        return self.W * self.b / self.J

    @property
    def a7(self) -> float:
        return 2 * self.f11 * self.b ** 2 / self.J

    @property
    def coefficients(self) -> tuple[float, ...]:
        """``(a1, ..., a7)`` of eq.(4)."""
        return (self.a1, self.a2, self.a3, self.a4, self.a5, self.a6, self.a7)

    def replace(self, **changes) -> "Parameters":
        """A copy with some fields changed (validated again)."""
        values = {f.name: getattr(self, f.name) for f in fields(self)}
        unknown = set(changes) - set(values)
        if unknown:
            raise ValueError(f"unknown parameters {sorted(unknown)}")
        values.update(changes)
        return Parameters(**values)

    @classmethod
    def from_coefficients(cls, a, m: float, b: float, r0: float, L: float = 1.0, delta1: float = DELTA1,
                          delta2: float = DELTA2) -> "Parameters":
        """Physical parameters whose eq.(4) coefficients are ``a = (a1..a7)``.

        ``m``, ``b``, ``r0`` and ``L`` cannot be recovered from ``a`` and are
        chosen by the caller; ``a7/a4 = r0·b`` must hold.
        """
        a1, a2, a3, a4, a5, a6, a7 = (float(x) for x in a)
        if not math.isclose(a7 / a4, r0 * b, rel_tol=1e-9):
            raise ValueError(f"a7/a4 = {a7 / a4:.9g} must equal r0·b = {r0 * b:.9g}")
        W = a2 * m * b
        J = W * b / a6
        return cls(m=m, J=J, k1x=a5 * J / L ** 2, k1y=a1 * m, b=b, L=L, W=W, r0=r0,
                   f11=a7 * J / (2 * b ** 2), f22=a3 * m / 2, delta1=delta1, delta2=delta2)

    @classmethod
    def stored(cls, name: str) -> "Parameters":
        """A parameter set stored in ``wheelset/data`` (``RECONSTRUCTION_FILE`` or ``CALIBRATION_FILE``)."""
        data = json.loads(resources.files("wheelset.data").joinpath(name).read_text())
        return cls.from_coefficients(data["a"], data["m"], data["b"], data["r0"], data["L"],
                                     data.get("delta1", DELTA1), data.get("delta2", DELTA2))

    @classmethod
    def reconstruction(cls) -> "Parameters":
        """The reconstruction of Table 1 fitted to Table 2 and the three Hopf values only (r0 = 0.46 m).

        Kept by name: the results of the book before the calibration are these.
        """
        return cls.stored(RECONSTRUCTION_FILE)

    @classmethod
    def calibrated(cls) -> "Parameters":
        """The reconstruction with its three soft directions (r0·b, q of eq.(8), δ2/δ1) fitted to the
        §5.1 inputs LPC1, LPC2 and PD1 (``reproduction.calibration``)."""
        return cls.stored(CALIBRATION_FILE)

    @classmethod
    def paper(cls) -> "Parameters":
        """The best known stand-in for Table 1: ``calibrated()`` (see the module docstring)."""
        return cls.calibrated()
