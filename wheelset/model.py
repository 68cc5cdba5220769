"""The simplified, smoothed wheelset: eq.(3), and eq.(26) with the lateral force F_T.

State ``x = (y, ẏ, ψ, ψ̇)`` (m, m/s, rad, rad/s); speed ``v`` in m/s.

    ẋ1 = x2
    ẋ2 = −a1 x1 − a2 λ(x1) x1 − a3 x2 / v + a3 x3 − F_T(x1)/m
    ẋ3 = x4
    ẋ4 = −a4 λ(x1) x1 − a5 x3 + a6 λ(x1) x3 − a7 x4 / v

with a1..a7 of eq.(4) and, for eq.(26), ``F_T = δ1 x1³ + δ2 x1⁵``.  The field
is built symbolically (sympy), so that its Jacobian and the forms B, C, ...
are exact.  Every number in it is a run-time parameter of the field: the
speed, the longitudinal creep coefficient f11 (a4 = 2 f11 b/(r0 J) and
a7 = 2 f11 b²/J, which §5.2 varies), a1, a2, a3, a5, a6, δ1/m, δ2/m and the
A, c, w of a Gaussian-sum conicity.  One compilation (cached on disk, see
``numerics.codegen``) therefore serves every parameter set and every
Gaussian sum with the same number of terms.  The generic numerics see only
``model.field``; this module is the edge where m/s and N meet km/h and MN.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from scipy.integrate import solve_ivp

from . import linear
from .conicity import is_even, type_b
from .numerics import hopf as generic_hopf
from .numerics.field import SymbolicVectorField
from .numerics.flow import Flow
from .parameters import DELTA1, DELTA2, Parameters, check_creep_coefficient  # noqa: F401 (DELTA1/2 re-exported)
from .units import check_range, kmh_to_ms, ms_to_kmh

SPEED = 0
F11 = 1
"""Indices of the speed and of f11 in the field's parameter vector."""

STATE_NAMES = ("y (m)", "ẏ (m/s)", "ψ (rad)", "ψ̇ (rad/s)")


def check_speed(speed) -> float:
    """Reject a speed (m/s) that is not a positive finite number."""
    if isinstance(speed, bool) or not isinstance(speed, (int, float, np.integer, np.floating)) \
            or not math.isfinite(speed) or speed <= 0:
        raise ValueError(f"speed must be a positive number of m/s, got {speed!r}")
    return float(speed)


def check_state(x0) -> np.ndarray:
    """A state ``(y, ẏ, ψ, ψ̇)`` of four finite numbers, or a ``ValueError`` that says so."""
    try:
        x = np.asarray(x0, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"a state is four numbers (y m, ẏ m/s, ψ rad, ψ̇ rad/s), got {x0!r}") from None
    if x.shape != (4,) or not np.all(np.isfinite(x)):
        raise ValueError(f"a state is four finite numbers (y m, ẏ m/s, ψ rad, ψ̇ rad/s), got {x0!r}")
    return x


@dataclass(frozen=True)
class HopfPoint(generic_hopf.HopfPoint):
    """A Hopf point of the wheelset: the generic one plus its speed and f11 in the paper's units."""

    @property
    def speed(self) -> float:
        """Bifurcation speed, m/s."""
        return self.parameter

    @property
    def speed_kmh(self) -> float:
        """Bifurcation speed, km/h."""
        return ms_to_kmh(self.parameter)

    @property
    def f11_mn(self) -> float:
        """The longitudinal creep coefficient at the point, MN."""
        return float(self.parameters[F11]) / 1e6


class WheelsetModel:
    """Eq.(3) (``lateral_force=False``) or eq.(26) (``lateral_force=True``) for a parameter set and a conicity.

    With the lateral force, F_T's coefficients are the parameter set's ``delta1`` and ``delta2``
    unless given here (N/m³, N/m⁵).
    """

    def __init__(self, parameters: Parameters | None = None, conicity=None,
                 lateral_force: bool = False, delta1: float | None = None, delta2: float | None = None):
        if parameters is not None and not isinstance(parameters, Parameters):
            raise TypeError(f"parameters must be a Parameters object (e.g. Parameters.paper()), "
                            f"got {type(parameters).__name__} {parameters!r}")
        self.parameters = Parameters.paper() if parameters is None else parameters
        self.conicity = type_b() if conicity is None else conicity
        if not hasattr(self.conicity, "parametrised"):
            raise TypeError("conicity must be a GaussianSum or ExpressionConicity (it needs a formula "
                            f"for exact derivatives), got {type(self.conicity).__name__}")
        self.lateral_force = bool(lateral_force)
        P = self.parameters
        self.delta1 = float(P.delta1 if delta1 is None else delta1) if lateral_force else 0.0
        self.delta2 = float(P.delta2 if delta2 is None else delta2) if lateral_force else 0.0
        self.field, self._conicity_values = self._build_field()

    def _build_field(self):
        x1, x2, x3, x4 = sp.symbols("x1:5", real=True)
        v, f11, a1, a2, a3, a5, a6, g4, g7, d1, d2 = sp.symbols("v f11 a1 a2 a3 a5 a6 g4 g7 d1 d2", real=True)
        lam, lam_symbols, lam_values = self.conicity.parametrised(x1)
        a4, a7 = 2 * f11 * g4, 2 * f11 * g7
        rhs = [
            x2,
            -a1 * x1 - a2 * lam * x1 - a3 * x2 / v + a3 * x3 - (d1 * x1 ** 3 + d2 * x1 ** 5),
            x4,
            -a4 * lam * x1 - a5 * x3 + a6 * lam * x3 - a7 * x4 / v,
        ]
        parameters = (v, f11, a1, a2, a3, a5, a6, g4, g7, d1, d2) + lam_symbols
        return SymbolicVectorField(rhs, (x1, x2, x3, x4), parameters), np.asarray(lam_values, dtype=float)

    @cached_property
    def symmetry(self) -> np.ndarray | None:
        """S = −I if the equations are odd (an even conicity; F_T is odd), so that symmetric cycles
        x(t + T/2) = −x(t) exist and are continued over half a period; None otherwise (eq.(27) is not even)."""
        return -np.eye(4) if is_even(self.conicity) else None

    @cached_property
    def flow(self) -> Flow:
        """The compiled flow with variational equations (for shooting)."""
        return Flow(self.field)

    # --- evaluation at a speed (m/s) ------------------------------------------
    def parameter_vector(self, speed: float, f11_n: float | None = None) -> np.ndarray:
        """The field's parameter vector at ``speed`` (m/s) and ``f11_n`` (N, default Table 1's)."""
        P = self.parameters
        f11 = P.f11 if f11_n is None else check_creep_coefficient(f11_n, "f11_n")
        g4, g7 = P.b / (P.r0 * P.J), P.b ** 2 / P.J
        physical = [check_speed(speed), f11, P.a1, P.a2, P.a3, P.a5, P.a6, g4, g7,
                    self.delta1 / P.m, self.delta2 / P.m]
        return np.concatenate([physical, self._conicity_values])

    def rhs(self, x, speed: float) -> np.ndarray:
        return self.field.rhs(check_state(x), self.parameter_vector(speed))

    def jacobian(self, x, speed: float) -> np.ndarray:
        return self.field.jacobian(check_state(x), self.parameter_vector(speed))

    def linearisation(self, speed: float, f11_mn: float | None = None) -> np.ndarray:
        """A0 of eq.(4): the Jacobian at the trivial equilibrium O at ``speed`` (m/s), ``f11_mn`` (MN)."""
        f11 = None if f11_mn is None else check_creep_coefficient(f11_mn, "f11_mn", "MN")
        return self.field.jacobian(np.zeros(4), self.parameter_vector(speed, f11))

    def eigenvalues(self, speed: float, f11_mn: float | None = None) -> np.ndarray:
        """Eigenvalues of A0 at ``speed`` (m/s), sorted by real part."""
        mu = np.linalg.eigvals(self.linearisation(speed, f11_mn))
        return mu[np.argsort(mu.real)]

    # --- §3: the Hopf bifurcation of O ----------------------------------------
    @property
    def lambda0(self) -> float:
        """λ(0), the only property of the conicity that the linearisation sees."""
        return float(self.conicity(0.0))

    def bifurcation_speed(self) -> float:
        """v_b of eq.(8), m/s (closed form; ``hopf()`` finds it from the eigenvalues)."""
        return linear.bifurcation_speed(self.parameters.coefficients, self.lambda0)

    def hopf(self, bracket_kmh=(5.0, 1000.0), f11_mn: float | None = None) -> HopfPoint:
        """The Hopf point of O, located from the eigenvalues of A0 (no closed form used).

        ``bracket_kmh`` is the speed range searched (km/h); ``f11_mn`` (MN)
        overrides Table 1's longitudinal creep coefficient.
        """
        lo, hi = check_speed_range(bracket_kmh, "bracket_kmh")
        f11 = None if f11_mn is None else check_creep_coefficient(f11_mn, "f11_mn", "MN")
        try:
            point = generic_hopf.locate_hopf(self.field, np.zeros(4), self.parameter_vector(kmh_to_ms(lo), f11),
                                             SPEED, (kmh_to_ms(lo), kmh_to_ms(hi)))
        except generic_hopf.NoCrossingError as err:
            raise generic_hopf.NoCrossingError(
                f"no eigenvalue of A0 crosses the imaginary axis for speeds in [{lo:g}, {hi:g}] km/h "
                f"(leading real part from {err.values[0]:.4g} to {err.values[1]:.4g} 1/s); widen bracket_kmh",
                err.values) from None
        return HopfPoint(point.state, point.parameters, point.parameter_index, point.normal_form,
                         point.transversality)

    # --- time simulation --------------------------------------------------------
    def ramp(self, speeds_kmh, x0, settle: float = 60.0, tail: float = 5.0) -> np.ndarray:
        """A quasi-static speed ramp: the attractor's max |y| (m) at each speed (km/h) in turn.

        Each run lasts ``settle`` seconds and starts where the previous one
        ended, as on a test rig whose speed is stepped; the amplitude is taken
        over the last ``tail`` seconds.  Stepping up and then down exposes
        hysteresis where two stable cycles coexist.
        """
        x = check_state(x0)
        amplitudes = []
        for speed_kmh in speeds_kmh:
            run = self.simulate(x, kmh_to_ms(speed_kmh), settle, samples=int(200 * settle) + 1)
            amplitudes.append(float(np.abs(run.y[0, run.t >= settle - tail]).max()))
            x = run.y[:, -1]
        return np.array(amplitudes)

    def simulate(self, x0, speed: float, t_end: float, samples: int = 2000, rtol: float = 1e-9, atol: float = 1e-12,
                 f11_mn: float | None = None, max_displacement: float | None = None):
        """Integrate from ``x0`` for ``t_end`` > 0 seconds at ``speed`` (m/s), with scipy's LSODA.

        A different integrator from the shooting's own (an independent check).
        Returns scipy's solution object; ``.t`` and ``.y`` sample ``samples`` times.  With
        ``max_displacement`` (m) the run stops where |y| first reaches it (e.g. the range over which the
        conicity is fitted): ``.status`` is then 1 and ``.t_events[0]`` holds the time.
        """
        f11 = None if f11_mn is None else check_creep_coefficient(f11_mn, "f11_mn", "MN")
        p = self.parameter_vector(speed, f11)
        x0 = check_state(x0)
        if isinstance(t_end, bool) or not isinstance(t_end, (int, float, np.integer, np.floating)) \
                or not math.isfinite(t_end) or t_end <= 0:
            raise ValueError(f"t_end must be a positive number of seconds (the simulation runs forward), "
                             f"got {t_end!r}")
        if int(samples) != samples or samples < 2:
            raise ValueError(f"samples must be a whole number ≥ 2, got {samples!r}")
        events = None
        if max_displacement is not None:
            if not isinstance(max_displacement, (int, float)) or not 0 < max_displacement < math.inf:
                raise ValueError(f"max_displacement must be a positive number of metres, got {max_displacement!r}")

            def events(t, x):
                return abs(x[0]) - max_displacement
            events.terminal = True
        field = self.field
        result = solve_ivp(lambda t, x: field.rhs(x, p), (0.0, float(t_end)), x0,
                           method="LSODA", jac=lambda t, x: field.jacobian(x, p), events=events,
                           t_eval=np.linspace(0.0, float(t_end), int(samples)), rtol=rtol, atol=atol)
        if result.status < 0:
            raise RuntimeError(f"time integration failed at speed {ms_to_kmh(speed):g} km/h: {result.message}")
        return result


def check_speed_range(speed_kmh, name: str = "speed_kmh") -> tuple[float, float]:
    """A speed range ``(low, high)`` in km/h: two positive finite numbers, low < high."""
    return check_range(speed_kmh, name, "km/h", "(100, 160)")
