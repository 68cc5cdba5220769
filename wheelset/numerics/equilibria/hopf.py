"""Locating Hopf points of an equilibrium along one parameter (generic).

The equilibrium is given at one end of a parameter interval and followed
through it by Newton's method (the wheelset's trivial solution ``x = 0``
stays put, §3; a Rössler equilibrium moves).  The Hopf point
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

from ..core.checks import interval, whole
from ..core.errors import ConvergenceError, NoCrossingError, NotSimpleHopfError
from ..fields.field import VectorField
from ..fields.tensors import contract
from .normal_form import HopfNormalForm, first_lyapunov_coefficient


__all__ = ["HopfPoint", "follow_equilibrium", "hopf_point_at", "leading_real_part", "locate_hopf", "with_parameter"]


@dataclass(frozen=True, repr=False)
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
        """The varied parameter's value at the point."""
        return float(self.parameters[self.parameter_index])

    @property
    def omega(self) -> float:
        """ω: the eigenvalues on the axis are ±iω."""
        return self.normal_form.omega

    @property
    def c1(self) -> complex:
        """The first Lyapunov coefficient c1 (complex) of the normal form, ⟨q, q⟩ = 1."""
        return self.normal_form.c1

    @property
    def lyapunov(self) -> float:
        """``Re c1``, MATCONT's convention (see ``normal_form``)."""
        return self.normal_form.lyapunov

    @property
    def lyapunov_kuznetsov(self) -> float:
        """``Re c1 / ω``, Kuznetsov's textbook convention."""
        return self.normal_form.lyapunov_kuznetsov

    def where(self) -> str:
        """Where the point lies, for summaries (the edge says it in its units)."""
        return f"parameter {self.parameter:.8g}"

    def __repr__(self) -> str:
        kind = "supercritical" if self.supercritical else "subcritical"
        return f"HopfPoint({self.where()}, ω = {self.omega:.6g}, Re c1 = {self.lyapunov:.6g}, {kind})"

    @property
    def supercritical(self) -> bool:
        """Re c1 < 0: the cycles born here are stable and exist past the point."""
        return self.lyapunov < 0


def with_parameter(parameters, index: int, value: float) -> np.ndarray:
    """A copy of the parameter vector with entry ``index`` set to ``value``."""
    p = np.array(parameters, dtype=float)
    p[index] = value
    return p


def leading_real_part(field: VectorField, state, parameters) -> float:
    """The largest real part of the eigenvalues of ``f_x`` at ``state``."""
    return float(np.max(np.linalg.eigvals(field.jacobian(state, parameters)).real))


def hopf_point_at(field: VectorField, state, parameters, index, rtol: float = 1e-6) -> HopfPoint:
    """Normal form and transversality of a point already known to be Hopf, parameter ``index`` (a name or an
    index) free."""
    index = field.parameter_index(index)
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
    dx = -np.linalg.solve(A, field.parameter_jacobian(state, parameters, [index])[:, 0])
    dA = field.jacobian_parameter_derivative(state, parameters, [index])[:, :, 0] + np.einsum("ijk,k->ij", D2, dx)
    d1 = float(np.vdot(normal_form.p, dA @ normal_form.q).real)
    return HopfPoint(state, parameters, index, normal_form, d1)


def follow_equilibrium(field: VectorField, state, parameters, tolerance: float = 1e-13,
                       max_iterations: int = 20) -> np.ndarray:
    """The equilibrium ``f(x, parameters) = 0`` nearest ``state``, by Newton's method.

    Raises ``ConvergenceError`` if Newton does not converge (a fold of equilibria, or a step too long).
    """
    x = np.array(state, dtype=float)
    for _ in range(max_iterations):
        f = field.rhs(x, parameters)
        if not np.any(f):
            return x
        try:
            dx = np.linalg.solve(field.jacobian(x, parameters), -f)
        except np.linalg.LinAlgError:
            # A zero eigenvalue (a real crossing, a fold of equilibria): the least-squares step.
            dx = np.linalg.lstsq(field.jacobian(x, parameters), -f, rcond=None)[0]
        x += dx
        if np.linalg.norm(dx) <= tolerance * max(1.0, np.linalg.norm(x)):
            return x
    raise ConvergenceError(f"Newton's method found no equilibrium near {np.asarray(state)} at parameters "
                           f"{np.asarray(parameters)} in {max_iterations} iterations")


def locate_hopf(field: VectorField, state, parameters, index, bracket,
                samples: int = 400, xtol: float = 1e-12) -> HopfPoint:
    """The first Hopf point of the equilibrium ``state`` as ``parameters[index]`` runs over ``bracket``.

    ``state`` must be an equilibrium at the bracket's lower end; it is followed through the bracket by Newton's
    method (``follow_equilibrium``), so it may move with the parameter.  The bracket is scanned on ``samples``
    points for the first sign change of the leading real part, which Brent's method then refines.  Raises
    ``ValueError`` if ``state`` is not an equilibrium there, ``NoCrossingError`` (a ``ValueError``) if the
    spectrum does not cross the imaginary axis in the bracket, and ``NotSimpleHopfError`` if the crossing is not
    a simple Hopf point (e.g. a real eigenvalue crossing).
    """
    index = field.parameter_index(index)
    state = np.asarray(state, dtype=float)
    lo, hi = interval(bracket, "bracket")
    whole(samples, "samples", minimum=2)
    residual = np.linalg.norm(field.rhs(state, with_parameter(parameters, index, lo)))
    if residual > 1e-10 * max(1.0, np.linalg.norm(state)):
        raise ValueError(f"the state is not an equilibrium at parameter {lo:g}, the bracket's lower end "
                         f"(|f| = {residual:.3g})")
    grid = np.linspace(lo, hi, samples)
    states = [follow_equilibrium(field, state, with_parameter(parameters, index, lo))]
    for value in grid[1:]:
        states.append(follow_equilibrium(field, states[-1], with_parameter(parameters, index, value)))

    def g(value, near):
        p = with_parameter(parameters, index, value)
        return leading_real_part(field, follow_equilibrium(field, near, p), p)

    values = np.array([leading_real_part(field, x, with_parameter(parameters, index, v)) for x, v in zip(states, grid)])
    crossings = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    if len(crossings) == 0:
        raise NoCrossingError(
            f"no eigenvalue crosses the imaginary axis for parameter in [{lo:g}, {hi:g}] "
            f"(leading real part from {values[0]:.4g} to {values[-1]:.4g}); widen the bracket",
            (values[0], values[-1]))
    k = crossings[0]
    ends = grid[k], grid[k + 1]
    at_ends = [g(value, states[k]) for value in ends]
    if at_ends[0] * at_ends[1] < 0:
        root = brentq(g, *ends, args=(states[k],), xtol=xtol * max(1.0, abs(grid[k])), rtol=4 * np.finfo(float).eps)
    else:  # the crossing sits on a grid point, where rounding decides the sign
        root = ends[int(np.argmin(np.abs(at_ends)))]
    point = with_parameter(parameters, index, root)
    try:
        return hopf_point_at(field, follow_equilibrium(field, states[k], point), point, index)
    except NotSimpleHopfError as err:
        raise NotSimpleHopfError(f"at parameter {root:.10g}: {err}") from err
