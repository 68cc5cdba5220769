"""Locating Hopf points of an equilibrium along one parameter (generic).

The equilibrium is given and must stay an equilibrium as the parameter moves
(as the trivial solution ``x = 0`` of the wheelset does, §3).  The Hopf point
is the root of the leading real part of the spectrum of ``f_x`` (Proposition 1
of the paper: case 2), found by bracketing and Brent's method, so it does not
rely on any closed form.  Its normal form comes from ``normal_form`` and the
transversality coefficient ``d1 = d Re μ / dp`` (eq.22) from first-order
eigenvalue perturbation, ``dμ/dp = ⟨p, (dA/dp) q⟩``, where ``dA/dp`` includes
the motion of the equilibrium with the parameter.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from .field import VectorField, contract
from .normal_form import HopfNormalForm, NotSimpleHopfError, first_lyapunov_coefficient


class NoCrossingError(ValueError):
    """No eigenvalue crosses the imaginary axis in the bracket; ``values`` are the leading real parts at its ends."""

    def __init__(self, message: str, values):
        super().__init__(message)
        self.values = values


@dataclass(frozen=True)
class HopfPoint:
    """A Hopf point of an equilibrium, with its normal form.

    ``parameters`` is the full parameter vector at the point and
    ``parameter_index`` the one that was varied.
    """

    state: np.ndarray
    parameters: np.ndarray
    parameter_index: int
    normal_form: HopfNormalForm
    transversality: float

    @property
    def parameter(self) -> float:
        return float(self.parameters[self.parameter_index])

    @property
    def omega(self) -> float:
        return self.normal_form.omega

    @property
    def c1(self) -> complex:
        return self.normal_form.c1

    @property
    def lyapunov(self) -> float:
        """``Re c1``, MATCONT's convention (see ``normal_form``)."""
        return self.normal_form.lyapunov

    @property
    def lyapunov_kuznetsov(self) -> float:
        """``Re c1 / ω``, Kuznetsov's textbook convention."""
        return self.normal_form.lyapunov_kuznetsov

    @property
    def supercritical(self) -> bool:
        return self.lyapunov < 0


def with_parameter(parameters, index: int, value: float) -> np.ndarray:
    """A copy of the parameter vector with entry ``index`` set to ``value``."""
    p = np.array(parameters, dtype=float)
    p[index] = value
    return p


def leading_real_part(field: VectorField, state, parameters) -> float:
    """The largest real part of the eigenvalues of ``f_x`` at ``state``."""
    return float(np.max(np.linalg.eigvals(field.jacobian(state, parameters)).real))


def hopf_point_at(field: VectorField, state, parameters, index: int, rtol: float = 1e-6) -> HopfPoint:
    """Normal form and transversality of a point already known to be Hopf."""
    state = np.asarray(state, dtype=float)
    parameters = np.asarray(parameters, dtype=float)
    A = field.jacobian(state, parameters)
    D2 = field.derivative(state, parameters, 2)
    D3 = field.derivative(state, parameters, 3)
    normal_form = first_lyapunov_coefficient(
        A,
        lambda u, v: contract(D2, u, v),
        lambda u, v, w: contract(D3, u, v, w),
        rtol=rtol)
    # The equilibrium may move with the parameter: dx/dp = −A⁻¹ f_p, and the
    # Jacobian's total derivative picks up D²f[·, dx/dp].
    dx = -np.linalg.solve(A, field.parameter_jacobian(state, parameters)[:, index])
    dA = field.jacobian_parameter_derivative(state, parameters)[:, :, index] + np.einsum("ijk,k->ij", D2, dx)
    d1 = float(np.vdot(normal_form.p, dA @ normal_form.q).real)
    return HopfPoint(state, parameters, index, normal_form, d1)


def locate_hopf(field: VectorField, state, parameters, index: int, bracket,
                samples: int = 400, xtol: float = 1e-12) -> HopfPoint:
    """The first Hopf point of ``state`` as ``parameters[index]`` runs over ``bracket``.

    The bracket is scanned on ``samples`` points for the first sign change of
    the leading real part, which Brent's method then refines.  Raises
    ``ValueError`` if ``state`` is not an equilibrium, if the spectrum does not
    cross the imaginary axis in the bracket, and ``NotSimpleHopfError`` if
    the crossing is not a simple Hopf point (e.g. a real eigenvalue crossing).
    """
    state = np.asarray(state, dtype=float)
    lo, hi = (float(b) for b in bracket)
    if not lo < hi:
        raise ValueError(f"bracket must be increasing, got {bracket}")
    for value in (lo, hi):
        residual = np.linalg.norm(field.rhs(state, with_parameter(parameters, index, value)))
        if residual > 1e-10 * max(1.0, np.linalg.norm(state)):
            raise ValueError(f"the state is not an equilibrium at parameter {value:g} (|f| = {residual:.3g})")

    def g(value):
        return leading_real_part(field, state, with_parameter(parameters, index, value))

    grid = np.linspace(lo, hi, samples)
    values = np.array([g(s) for s in grid])
    crossings = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if len(crossings) == 0:
        raise NoCrossingError(
            f"no eigenvalue crosses the imaginary axis for parameter in [{lo:g}, {hi:g}] "
            f"(leading real part from {values[0]:.4g} to {values[-1]:.4g}); widen the bracket",
            (values[0], values[-1]))
    k = crossings[0]
    root = brentq(g, grid[k], grid[k + 1], xtol=xtol * max(1.0, abs(grid[k])), rtol=4 * np.finfo(float).eps)
    point = with_parameter(parameters, index, root)
    try:
        return hopf_point_at(field, state, point, index)
    except NotSimpleHopfError as err:
        raise NotSimpleHopfError(f"at parameter {root:.10g}: {err}") from err
