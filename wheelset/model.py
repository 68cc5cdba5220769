"""The simplified, smoothed wheelset: eq.(3), and eq.(26) with the lateral force F_T.

State ``x = (y, ẏ, ψ, ψ̇)`` (m, m/s, rad, rad/s); speed ``v`` in m/s.

    ẋ1 = x2
    ẋ2 = −a1 x1 − a2 λ(x1) x1 − a3 x2 / v + a3 x3 − F_T(x1)/m
    ẋ3 = x4
    ẋ4 = −a4 λ(x1) x1 − a5 x3 + a6 λ(x1) x3 − a7 x4 / v

with a1..a7 of eq.(4) and, for eq.(26), ``F_T = δ1 x1³ + δ2 x1⁵``.  The
field is built symbolically once (sympy) with the speed ``v`` and the
longitudinal creep coefficient ``f11`` as parameters (§5.2 varies f11), so
that the Jacobian and the forms B, C, ... are exact.  The generic numerics
see only ``model.field``, a ``SymbolicVectorField``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from . import hopf as generic_hopf
from . import linear
from .conicity import type_b
from .parameters import Parameters
from .units import kmh_to_ms, ms_to_kmh
from .vector_field import SymbolicVectorField

DELTA1 = -1.6e11
"""Cubic coefficient δ1 of the lateral force F_T of eq.(26), N/m³."""
DELTA2 = 1.6e15
"""Quintic coefficient δ2 of the lateral force F_T of eq.(26), N/m⁵."""

SPEED = 0
F11 = 1
"""Indices of the speed and of f11 in the field's parameter vector."""


def check_speed(speed: float) -> float:
    """Reject a speed (m/s) that is not a positive finite number."""
    if not isinstance(speed, (int, float, np.floating)) or not math.isfinite(speed) or speed <= 0:
        raise ValueError(f"speed must be a positive number of m/s, got {speed!r}")
    return float(speed)


@dataclass(frozen=True)
class HopfPoint(generic_hopf.HopfPoint):
    """A Hopf point of the wheelset: the generic one plus its speed."""

    @property
    def speed(self) -> float:
        """Bifurcation speed, m/s."""
        return self.parameter

    @property
    def speed_kmh(self) -> float:
        """Bifurcation speed, km/h."""
        return ms_to_kmh(self.parameter)


class WheelsetModel:
    """Eq.(3) (``lateral_force=False``) or eq.(26) (``lateral_force=True``)."""

    def __init__(self, parameters: Parameters | None = None, conicity=None,
                 lateral_force: bool = False, delta1: float = DELTA1, delta2: float = DELTA2):
        self.parameters = Parameters.paper() if parameters is None else parameters
        self.conicity = type_b() if conicity is None else conicity
        if not hasattr(self.conicity, "expression"):
            raise TypeError("conicity must be a GaussianSum or ExpressionConicity (it needs a formula "
                            f"for exact derivatives), got {type(self.conicity).__name__}")
        self.lateral_force = bool(lateral_force)
        self.delta1 = float(delta1) if lateral_force else 0.0
        self.delta2 = float(delta2) if lateral_force else 0.0
        self.field = self._build_field()

    def _build_field(self):
        P = self.parameters
        x1, x2, x3, x4 = sp.symbols("x1:5", real=True)
        v, f11 = sp.symbols("v f11", positive=True)
        lam = self.conicity.expression(x1)
        a1, a2, a3, a5, a6 = (sp.Float(a) for a in (P.a1, P.a2, P.a3, P.a5, P.a6))
        # a4 and a7 are proportional to f11 (eq.4), which §5.2 varies.
        a4 = 2 * f11 * sp.Float(P.b / (P.r0 * P.J))
        a7 = 2 * f11 * sp.Float(P.b ** 2 / P.J)
        lateral = (sp.Float(self.delta1) * x1 ** 3 + sp.Float(self.delta2) * x1 ** 5) / sp.Float(P.m)
        rhs = [
            x2,
            -a1 * x1 - a2 * lam * x1 - a3 * x2 / v + a3 * x3 - lateral,
            x4,
            -a4 * lam * x1 - a5 * x3 + a6 * lam * x3 - a7 * x4 / v,
        ]
        return SymbolicVectorField(rhs, (x1, x2, x3, x4), (v, f11))

    @cached_property
    def compiled_flow(self):
        """The numba-compiled flow with variational equations (for shooting; compiled on first use)."""
        from .compiled import CompiledFlow
        return CompiledFlow(self.field)

    # --- evaluation at a speed (m/s) ------------------------------------------
    def parameter_vector(self, speed: float, f11: float | None = None) -> np.ndarray:
        """The field's parameter vector ``(v, f11)``."""
        f11 = self.parameters.f11 if f11 is None else float(f11)
        if not math.isfinite(f11) or f11 <= 0:
            raise ValueError(f"the creep coefficient f11 must be a positive number of N, got {f11!r}")
        return np.array([check_speed(speed), f11])

    def rhs(self, x, speed: float) -> np.ndarray:
        return self.field.rhs(x, self.parameter_vector(speed))

    def jacobian(self, x, speed: float) -> np.ndarray:
        return self.field.jacobian(x, self.parameter_vector(speed))

    def linearisation(self, speed: float) -> np.ndarray:
        """A0 of eq.(4): the Jacobian at the trivial equilibrium O."""
        return self.jacobian(np.zeros(4), speed)

    def eigenvalues(self, speed: float) -> np.ndarray:
        """Eigenvalues of A0 at ``speed`` (m/s), sorted by real part."""
        mu = np.linalg.eigvals(self.linearisation(speed))
        return mu[np.argsort(mu.real)]

    # --- §3: the Hopf bifurcation of O ----------------------------------------
    @property
    def lambda0(self) -> float:
        """λ(0), the only property of the conicity that the linearisation sees."""
        return float(self.conicity(0.0))

    def bifurcation_speed(self) -> float:
        """v_b of eq.(8), m/s (closed form; ``hopf()`` finds it from the eigenvalues)."""
        return linear.bifurcation_speed(self.parameters.coefficients, self.lambda0)

    def hopf(self, bracket_kmh=(5.0, 1000.0), f11: float | None = None) -> HopfPoint:
        """The Hopf point of O, located from the eigenvalues of A0 (no closed form used).

        ``f11`` (N) overrides the longitudinal creep coefficient of the parameters.
        """
        lo, hi = (kmh_to_ms(b) for b in bracket_kmh)
        point = generic_hopf.locate_hopf(self.field, np.zeros(4), self.parameter_vector(lo, f11), SPEED, (lo, hi))
        return HopfPoint(point.state, point.parameters, point.parameter_index,
                         point.normal_form, point.transversality)

    # --- time simulation --------------------------------------------------------
    def ramp(self, speeds_kmh, x0, settle: float = 60.0, tail: float = 5.0) -> np.ndarray:
        """A quasi-static speed ramp: the attractor's max |y| (m) at each speed (km/h) in turn.

        Each run lasts ``settle`` seconds and starts where the previous one
        ended, as on a test rig whose speed is stepped; the amplitude is taken
        over the last ``tail`` seconds.  Stepping up and then down exposes
        hysteresis where two stable cycles coexist.
        """
        x = np.asarray(x0, dtype=float)
        amplitudes = []
        for speed_kmh in speeds_kmh:
            run = self.simulate(x, kmh_to_ms(speed_kmh), settle, samples=int(200 * settle) + 1)
            amplitudes.append(float(np.abs(run.y[0, run.t >= settle - tail]).max()))
            x = run.y[:, -1]
        return np.array(amplitudes)

    def simulate(self, x0, speed: float, t_end: float, samples: int = 2000, rtol: float = 1e-9, atol: float = 1e-12,
                 f11: float | None = None):
        """Integrate from ``x0`` for ``t_end`` seconds at ``speed`` (m/s).

        Returns scipy's solution object; ``.t`` and ``.y`` sample ``samples`` times.
        """
        p = self.parameter_vector(speed, f11)
        field = self.field
        result = solve_ivp(lambda t, x: field.rhs(x, p), (0.0, float(t_end)), np.asarray(x0, dtype=float),
                           method="LSODA", jac=lambda t, x: field.jacobian(x, p),
                           t_eval=np.linspace(0.0, float(t_end), samples), rtol=rtol, atol=atol)
        if not result.success:
            raise RuntimeError(f"time integration failed at speed {speed:g} m/s: {result.message}")
        return result
