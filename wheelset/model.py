"""The simplified, smoothed wheelset: eq.(3), and eq.(26) with the lateral force F_T.

State ``x = (y, ẏ, ψ, ψ̇)`` (m, m/s, rad, rad/s); speed ``v`` in m/s.

    ẋ1 = x2
    ẋ2 = −a1 x1 − a2 (λ(x1) x1 + Δr₀/2) − a3 x2 / v + a3 x3 − F_T(x1)/m
    ẋ3 = x4
    ẋ4 = −a4 (λ(x1) x1 + Δr₀/2) − a5 x3 + a6 λ(x1) x3 − a7 x4 / v

with a1..a7 of eq.(4) and, for eq.(26), ``F_T = δ1 x1³ + δ2 x1⁵``.  Δr₀ (m, default 0: the paper's model)
is a rolling-radius difference at the centred position, for asymmetric wear or mismatched wheel radii: the
rolling-radius difference of the displaced wheelset is Δr(y) = 2λ(y)y + Δr₀ (Polach 2010; Knothe & Stichel
2017).  It enters wherever the model's λ(x1)x1 stands for Δr/2: in the longitudinal creepages (the a4 term,
2 f11 b·Δr/(2 r0)) and in the axle's roll angle Δr/(2b), which tilts the load W (the a2 term, a2 = W/(m b)).
The a6 term, the yaw moment W b λ ψ of the contact geometry, depends on the yawed contact angles, not on the
radii, and is unchanged.  The field
is built symbolically (sympy), so that its Jacobian and the forms B, C, ...
are exact.  Every number in it is a run-time parameter of the field: the
speed, the longitudinal creep coefficient f11 (a4 = 2 f11 b/(r0 J) and
a7 = 2 f11 b²/J, which §5.2 varies), a1, a2, a3, a5, a6, δ1/m, δ2/m and the
parameters of the conicity (the A, c, w of a Gaussian sum, and any shape
parameter such as an asymmetry, by its name).  One compilation (cached on
disk, see ``numerics.fields.codegen``) therefore serves every parameter set.  The
generic numerics see only ``model.field``; this module is the edge where m/s
and N meet km/h and MN: every method takes the speed as ``speed_kmh=`` (or
``speed=`` in m/s) and f11 as ``f11_mn=`` (or ``f11=`` in N).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp

from . import linear
from .conicity import is_even, type_b
from .numerics.equilibria import hopf as generic_hopf
from .numerics.equilibria.hopf import follow_equilibrium
from .numerics.dynamics import simulation
from .numerics.core.checks import positive
from .numerics.core.errors import NoCrossingError
from .numerics.fields.field import SymbolicVectorField
from .numerics.fields.flow import Flow
from .parameters import Parameters
from .units import (f11_from, keywords_only, kmh_to_ms, m_to_mm, ms_to_kmh, n_to_mn, radius_difference_from,
                    speed_from, speed_range)

SPEED = 0
F11 = 1
RADIUS_DIFFERENCE = 11
"""Indices of the speed, of f11 and of Δr₀ in the field's parameter vector."""

STATE_NAMES = ("y (m)", "ẏ (m/s)", "ψ (rad)", "ψ̇ (rad/s)")


def check_state(x0) -> np.ndarray:
    """A state ``(y, ẏ, ψ, ψ̇)`` of four finite numbers, or a ``ValueError`` that says so."""
    try:
        x = np.asarray(x0, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"a state is four numbers (y m, ẏ m/s, ψ rad, ψ̇ rad/s), got {x0!r}") from None
    if x.shape != (4,) or not np.all(np.isfinite(x)):
        raise ValueError(f"a state is four finite numbers (y m, ẏ m/s, ψ rad, ψ̇ rad/s), got {x0!r}")
    return x


class SpeedAndCreep:
    """The wheelset's units for a result whose full parameter vector is ``self.parameters``."""

    @property
    def speed(self) -> float:
        """Speed, m/s."""
        return float(self.parameters[SPEED])

    @property
    def speed_kmh(self) -> float:
        """Speed, km/h."""
        return ms_to_kmh(self.speed)

    @property
    def f11(self) -> float:
        """The longitudinal creep coefficient, N."""
        return float(self.parameters[F11])

    @property
    def f11_mn(self) -> float:
        """The longitudinal creep coefficient, MN."""
        return n_to_mn(self.f11)

    @property
    def radius_difference_mm(self) -> float:
        """The rolling-radius difference Δr₀ at the centred position, mm."""
        return m_to_mm(float(self.parameters[RADIUS_DIFFERENCE]))

    def where(self) -> str:
        offset = self.radius_difference_mm
        return f"v = {self.speed_kmh:.6f} km/h, f11 = {self.f11_mn:.6g} MN" + (f", Δr0 = {offset:.4g} mm" if offset
                                                                             else "")


@dataclass(frozen=True, repr=False)
class HopfPoint(SpeedAndCreep, generic_hopf.HopfPoint):
    """A Hopf point of the wheelset: the generic one, with its speed and f11 in the paper's units."""

    def __repr__(self) -> str:
        kind = "supercritical" if self.supercritical else "subcritical"
        return f"HopfPoint({self.where()}, ω = {self.omega:.6g} rad/s, Re c1 = {self.lyapunov:.6g}, {kind})"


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
        v, f11, a1, a2, a3, a5, a6, g4, g7, d1, d2, dr0 = sp.symbols("v f11 a1 a2 a3 a5 a6 g4 g7 d1 d2 dr0", real=True)
        lam, lam_symbols, lam_values = self.conicity.parametrised(x1)
        a4, a7 = 2 * f11 * g4, 2 * f11 * g7
        rhs = [
            x2,
            -a1 * x1 - a2 * (lam * x1 + dr0 / 2) - a3 * x2 / v + a3 * x3 - (d1 * x1 ** 3 + d2 * x1 ** 5),
            x4,
            -a4 * (lam * x1 + dr0 / 2) - a5 * x3 + a6 * lam * x3 - a7 * x4 / v,
        ]
        parameters = (v, f11, a1, a2, a3, a5, a6, g4, g7, d1, d2, dr0) + lam_symbols
        return SymbolicVectorField(rhs, (x1, x2, x3, x4), parameters), np.asarray(lam_values, dtype=float)

    @cached_property
    def flow(self) -> Flow:
        """The compiled flow with variational equations (for shooting)."""
        return Flow(self.field)

    @cached_property
    def symmetry(self) -> np.ndarray | None:
        """S = −I if the equations are odd (an even conicity; F_T is odd), so that symmetric cycles
        x(t + T/2) = −x(t) exist and are continued over half a period; None otherwise (eq.(27) is not even)."""
        return -np.eye(4) if is_even(self.conicity) else None

    def symmetry_at(self, parameters) -> np.ndarray | None:
        """S = −I where the parameters keep the equations odd, else None: a radius difference Δr₀ ≠ 0 breaks the
        symmetry, and a conicity with a shape parameter says at which values it is even (``even_at``, e.g. the
        ε = 0 of ``conicity.SymmetryBlend``)."""
        if parameters[RADIUS_DIFFERENCE] != 0:
            return None
        even_at = getattr(self.conicity, "even_at", None)
        if even_at is None:
            return self.symmetry
        return -np.eye(4) if even_at(**{n: parameters[i] for n, i in self.shape_parameters.items()}) else None

    @property
    def shape_parameters(self) -> dict[str, int]:
        """The conicity's named shape parameters (e.g. an asymmetry), by their position in the parameter vector."""
        names = getattr(self.conicity, "shape_names", ())
        return {name: self.field.parameter_index(name) for name in names}

    # --- the parameter vector --------------------------------------------------------------------------------------
    @keywords_only("speed_kmh", "speed", "f11_mn", "f11", "radius_difference_mm", "radius_difference")
    def parameter_vector(self, *, speed_kmh=None, speed=None, f11_mn=None, f11=None, radius_difference_mm=None,
                         radius_difference=None, **shape) -> np.ndarray:
        """The field's parameters at a speed (``speed_kmh=`` km/h or ``speed=`` m/s), f11 (``f11_mn=`` MN or
        ``f11=`` N; default Table 1's), the rolling-radius difference Δr₀ (``radius_difference_mm=`` mm or
        ``radius_difference=`` m; default 0) and the conicity's shape parameters by name (their defaults
        otherwise)."""
        P = self.parameters
        f11_n = f11_from(f11_mn, f11)
        offset = radius_difference_from(radius_difference_mm, radius_difference)
        g4, g7 = P.b / (P.r0 * P.J), P.b ** 2 / P.J
        physical = [speed_from(speed_kmh, speed), P.f11 if f11_n is None else f11_n, P.a1, P.a2, P.a3, P.a5, P.a6,
                    g4, g7, self.delta1 / P.m, self.delta2 / P.m, 0.0 if offset is None else offset]
        vector = np.concatenate([physical, self._conicity_values])
        for name, value in shape.items():
            if name not in self.shape_parameters:
                raise TypeError(f"unknown keyword {name}=: the conicity's shape parameters are "
                                f"{sorted(self.shape_parameters) or 'none'}")
            vector[self.shape_parameters[name]] = float(value)
        return vector

    @keywords_only("speed_kmh", "speed", keep=1)
    def rhs(self, x, **at) -> np.ndarray:
        """The field at state ``x`` (keywords as ``parameter_vector``)."""
        return self.field.rhs(check_state(x), self.parameter_vector(**at))

    @keywords_only("speed_kmh", "speed", keep=1)
    def jacobian(self, x, **at) -> np.ndarray:
        """The Jacobian at state ``x`` (keywords as ``parameter_vector``)."""
        return self.field.jacobian(check_state(x), self.parameter_vector(**at))

    @keywords_only("speed_kmh", "speed", "f11_mn", "radius_difference_mm")
    def equilibrium(self, **at) -> np.ndarray:
        """The equilibrium near O: O = 0 itself at Δr₀ = 0, otherwise offset (y, 0, ψ, 0), followed by Newton's
        method from O as Δr₀ grows from 0 in ten steps (keywords as ``parameter_vector``).

        The speed enters the field only through x2/v and x4/v, which vanish at an equilibrium: the offset does
        not depend on the speed.
        """
        target = self.parameter_vector(**at)
        state = np.zeros(4)
        for fraction in np.linspace(0.1, 1.0, 10) if target[RADIUS_DIFFERENCE] else ():
            p = target.copy()
            p[RADIUS_DIFFERENCE] *= fraction
            state = follow_equilibrium(self.field, state, p)
        return state

    @keywords_only("speed_kmh", "speed", "f11_mn")
    def linearisation(self, **at) -> np.ndarray:
        """A0 of eq.(4): the Jacobian at the trivial equilibrium O (keywords as ``parameter_vector``).

        O is an equilibrium only without a radius difference: for Δr₀ ≠ 0 take ``jacobian(equilibrium(...))``."""
        p = self.parameter_vector(**at)
        if p[RADIUS_DIFFERENCE]:
            raise ValueError(f"A0 is the Jacobian at O, which is no equilibrium at radius_difference_mm = "
                             f"{m_to_mm(p[RADIUS_DIFFERENCE]):g} mm: use jacobian(equilibrium(...), ...)")
        return self.field.jacobian(np.zeros(4), p)

    @keywords_only("speed_kmh", "speed", "f11_mn")
    def eigenvalues(self, **at) -> np.ndarray:
        """Eigenvalues of A0, sorted by real part (keywords as ``parameter_vector``)."""
        mu = np.linalg.eigvals(self.linearisation(**at))
        return mu[np.argsort(mu.real)]

    # --- §3: the Hopf bifurcation of O -----------------------------------------------------------------------------
    @property
    def lambda0(self) -> float:
        """λ(0), the only property of the conicity that the linearisation sees."""
        return float(self.conicity(0.0))

    def bifurcation_speed(self) -> float:
        """v_b of eq.(8), m/s (closed form; ``hopf()`` finds it from the eigenvalues)."""
        return linear.bifurcation_speed(self.parameters.coefficients, self.lambda0)

    def bifurcation_speed_kmh(self) -> float:
        """v_b of eq.(8), km/h."""
        return ms_to_kmh(self.bifurcation_speed())

    @keywords_only("speed_kmh", "f11_mn")
    def hopf(self, *, speed_kmh=(5.0, 1000.0), f11_mn=None, **shape) -> HopfPoint:
        """The Hopf point of the equilibrium near O (O itself, or its offset at a radius difference, see
        ``equilibrium``) in the speed range ``speed_kmh`` (km/h), located from the eigenvalues of its Jacobian
        (no closed form used); ``f11_mn`` (MN) overrides Table 1's longitudinal creep coefficient, and
        ``radius_difference_mm=`` and the conicity's shape parameters are passed on to ``parameter_vector``."""
        lo, hi = speed_range(speed_kmh)
        start = self.parameter_vector(speed=lo, f11_mn=f11_mn, **shape)
        try:
            point = generic_hopf.locate_hopf(self.field, self.equilibrium(speed=lo, f11_mn=f11_mn, **shape), start,
                                             SPEED, (lo, hi))
        except NoCrossingError as err:
            raise NoCrossingError(
                f"no eigenvalue of the Jacobian at the equilibrium crosses the imaginary axis for speed_kmh in [{ms_to_kmh(lo):g}, "
                f"{ms_to_kmh(hi):g}] km/h (leading real part from {err.values[0]:.4g} to {err.values[1]:.4g} 1/s); "
                "widen speed_kmh", err.values) from None
        return HopfPoint(point.state, point.parameters, point.parameter_index, point.normal_form, point.transversality)

    # --- time simulation -------------------------------------------------------------------------------------------
    @keywords_only("speed_kmh", "f11_mn", "x0", "settle", "tail")
    def ramp(self, *, speed_kmh, x0, f11_mn=None, settle: float = 60.0, tail: float = 5.0):
        """A quasi-static ramp: the attractor's max ``|y|`` (m) at each value in turn, of the speed (``speed_kmh`` a
        sequence, km/h) or of f11 (``f11_mn`` a sequence, MN, at the one speed ``speed_kmh``).

        Each run lasts ``settle`` seconds and starts where the previous one ended, as on a test rig whose speed
        is stepped (``numerics.dynamics.simulation.stepped_ramp``); the amplitude is taken over the last ``tail``
        seconds.  Stepping up and then down exposes hysteresis where two stable cycles coexist.
        """
        p, index, values = self._ramped(speed_kmh, f11_mn)
        return simulation.stepped_ramp(self.field, check_state(x0), p, index, values, settle=settle,
                                       tail=tail).amplitudes

    @keywords_only("speed_kmh", "f11_mn", "x0", "settle", "crossings")
    def orbit_diagram(self, *, speed_kmh, x0, f11_mn=None, settle: float = 30.0, crossings: int = 8):
        """An orbit diagram swept as ``ramp`` steps (the same keywords): at each value, after ``settle`` seconds
        from where the previous value ended, the lateral displacement y (m) at the next ``crossings`` maxima of y
        (the Poincaré section ẏ = 0, going down).  Returns an array with one row per value (NaN where the motion
        has died out and fewer maxima happen within another ``settle`` seconds); ``x0`` owes nothing to a
        continuation, so the diagram is an independent check of one."""
        p, index, values = self._ramped(speed_kmh, f11_mn)
        return simulation.stepped_ramp(self.field, check_state(x0), p, index, values, settle=settle, tail=settle,
                                       crossings=crossings, section_component=1, upward=False).sections

    def _ramped(self, speed_kmh, f11_mn):
        """(parameters at the first value, the index of the stepped one, the values in SI) of a ramp."""
        if np.ndim(f11_mn) == 1:
            if len(f11_mn) == 0:
                raise ValueError(f"f11_mn must be a non-empty sequence of creep coefficients in MN, got {f11_mn!r}")
            if np.ndim(speed_kmh) != 0:
                raise TypeError("ramp one quantity: speed_kmh a sequence, or f11_mn a sequence at one speed_kmh")
            return (self.parameter_vector(speed_kmh=speed_kmh, f11_mn=f11_mn[0]), F11,
                    [f11_from(f) for f in f11_mn])
        if np.ndim(speed_kmh) != 1 or len(speed_kmh) == 0:
            raise ValueError(f"speed_kmh must be a non-empty sequence of speeds in km/h to step through (or f11_mn "
                             f"a sequence of creep coefficients in MN at one speed_kmh), got {speed_kmh!r}")
        values = [kmh_to_ms(v) for v in speed_kmh]
        return self.parameter_vector(speed=values[0], f11_mn=f11_mn), SPEED, values

    @keywords_only("speed_kmh", "speed", "t_end", keep=1)
    def simulate(self, x0, *, t_end: float, samples: int = 2000, rtol: float = 1e-9, atol: float = 1e-12,
                 max_displacement: float | None = None, **at):
        """Integrate from ``x0`` for ``t_end`` > 0 seconds with ODEPACK's LSODA (keywords as ``parameter_vector``).

        A different integrator from the shooting's own (an independent check).  Returns a result with scipy's
        names (``numerics.dynamics.simulation.simulate``); ``.t`` and ``.y`` sample ``samples`` times.  With ``max_displacement`` (m) the run stops where
        ``|y|`` first reaches it: ``.status`` is then 1 and ``.t_events[0]`` holds the time.
        """
        bound = None if max_displacement is None else (0, positive(max_displacement, "max_displacement", "m"))
        return simulation.simulate(self.field, check_state(x0), self.parameter_vector(**at), t_end, samples=samples,
                                   rtol=rtol, atol=atol, bound=bound)
