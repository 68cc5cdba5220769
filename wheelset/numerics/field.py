"""Smooth autonomous vector fields ``x' = f(x, p)`` and their exact derivatives.

This is the interface every generic algorithm of the package works with
(normal forms, Hopf location, shooting, continuation, codimension-2 curves).
It knows nothing about railways: the wheelset of eqs.(3)/(26) is one client,
the test systems of ``examples`` (Stuart–Landau, Brusselator, ...) are others.

``SymbolicVectorField`` takes sympy expressions and differentiates them
exactly (no finite differences); its derivatives are evaluated by compiled
code that ``codegen`` writes once per field into a disk cache (``cache``).
"""
from __future__ import annotations

import sympy as sp

from . import codegen
from .tensors import contract, symmetric_tensor_function

__all__ = ["NON_SMOOTH", "SymbolicVectorField", "VectorField", "check_smooth"]


class VectorField:
    """What every algorithm of the package asks of a field ``f(x, p)``: a subclass provides

    1. ``dim``, the length of the state ``x``, and ``parameter_names``, the names of the entries of the
       parameter vector ``p``, in order (a parameter is addressed by its position, ``parameter_index``);
    2. ``rhs(x, p)``, the field, shape ``(n,)``;
    3. ``jacobian(x, p)``, ``D_x f``, shape ``(n, n)``;
    4. ``parameter_jacobian(x, p)``, ``D_p f``, shape ``(n, len(p))``;
    5. ``jacobian_parameter_derivative(x, p)``, ``D_p D_x f``, shape ``(n, n, len(p))``;
    6. ``derivative(x, p, order)``, the symmetric tensor ``D_x^order f``, shape ``(n,) + (n,)*order``, for every
       order the algorithms use (2 and 3 for Hopf points and cycles, up to 5 for the second Lyapunov coefficient).

    All arguments are real float vectors; the results are real.  The forms ``B`` and ``C`` of the paper's
    eqs.(11)–(12) are built on rule 6 and accept complex vectors.  Shooting and continuation also need a compiled
    flow (``flow.Flow``), which only ``SymbolicVectorField`` provides.
    """

    dim: int
    parameter_names: tuple[str, ...]

    def rhs(self, x, p):
        """``f(x, p)``, shape ``(n,)`` (rule 2)."""
        raise NotImplementedError

    def jacobian(self, x, p):
        """``D_x f(x, p)``, shape ``(n, n)`` (rule 3)."""
        raise NotImplementedError

    def parameter_jacobian(self, x, p):
        """``D_p f(x, p)``, shape ``(n, len(p))`` (rule 4)."""
        raise NotImplementedError

    def jacobian_parameter_derivative(self, x, p):
        """``D_p D_x f(x, p)``, shape ``(n, n, len(p))`` (rule 5)."""
        raise NotImplementedError

    def derivative(self, x, p, order: int):
        """The symmetric tensor ``D_x^order f(x, p)`` (rule 6)."""
        raise NotImplementedError

    def evaluators(self, p):
        """``(rhs, jacobian)``, functions of ``x`` alone at the fixed parameters ``p``, for an integrator's inner
        loop (a subclass may make them faster than ``rhs(x, p)``; by default they are those)."""
        return (lambda x: self.rhs(x, p)), (lambda x: self.jacobian(x, p))

    def parameter_index(self, name: str) -> int:
        """Position of the parameter called ``name`` in the parameter vector."""
        try:
            return self.parameter_names.index(name)
        except ValueError:
            raise ValueError(f"no parameter {name!r}; the parameters are {list(self.parameter_names)}") from None

    def B(self, x, p, u, v):
        """Second-order form, eq.(11) of the paper: ``D²f(x, p)[u, v]``."""
        return contract(self.derivative(x, p, 2), u, v)

    def C(self, x, p, u, v, w):
        """Third-order form, eq.(12) of the paper: ``D³f(x, p)[u, v, w]``."""
        return contract(self.derivative(x, p, 3), u, v, w)


NON_SMOOTH = (sp.Abs, sp.Piecewise, sp.Heaviside, sp.sign, sp.Min, sp.Max,
              sp.floor, sp.ceiling, sp.frac, sp.DiracDelta)
"""Functions that make an expression non-smooth somewhere: a field built from them would silently give wrong
derivatives at the kinks."""


def check_smooth(expressions, what: str = "expression") -> None:
    """Raise ``ValueError`` if an expression contains a non-smooth function."""
    for expr in expressions:
        for kind in NON_SMOOTH:
            if sp.sympify(expr).has(kind):
                raise ValueError(
                    f"the {what} {expr} contains {kind.__name__}, which is not smooth; "
                    "normal forms and Newton's method need derivatives of every order "
                    "(use a smooth fit, e.g. a sum of Gaussians)")


class SymbolicVectorField(VectorField):
    """A vector field given by sympy expressions, differentiated exactly.

    Parameters
    ----------
    expressions : sequence of sympy expressions, the components of ``f``.
    state : sequence of sympy symbols, the state variables.
    parameters : sequence of sympy symbols, the parameters, in order.

    Every evaluation goes through ``compiled``, the module that ``codegen``
    generates for these expressions (written to a disk cache and compiled
    by numba once; later processes load it).
    """

    def __init__(self, expressions, state, parameters):
        self.expressions = sp.Matrix(list(expressions))
        self.state = tuple(state)
        self.parameters = tuple(parameters)
        self.dim = len(self.state)
        if self.expressions.shape[0] != self.dim:
            raise ValueError(f"{self.expressions.shape[0]} expressions for {self.dim} state variables")
        free = set().union(*(e.free_symbols for e in self.expressions))
        unknown = free - set(self.state) - set(self.parameters)
        if unknown:
            raise ValueError(f"expressions contain undeclared symbols {sorted(map(str, unknown))}")
        check_smooth(self.expressions, "vector field component")
        self.parameter_names = tuple(str(s) for s in self.parameters)
        self._higher: dict[int, object] = {}
        self._compiled = None

    @property
    def compiled(self) -> "codegen.CompiledField":
        """The generated module that evaluates this field (generated, or loaded from the cache, at first use)."""
        if self._compiled is None:
            self._compiled = codegen.compile_field(self)
        return self._compiled

    def tangent_field(self) -> "SymbolicVectorField":
        """The field ``(x, z)' = (f(x, p), f_x(x, p) z)`` on ℝ²ⁿ: the flow with its first variation.

        Its own variational equations give second derivatives of the flow of
        ``f`` (``∂(φ_x z)/∂x``, ``∂(φ_x z)/∂p``), which the bordered defining
        systems of codimension-2 curves differentiate exactly.
        """
        z = sp.symbols(f"_z0:{self.dim}")
        J = self.expressions.jacobian(self.state)
        return SymbolicVectorField(list(self.expressions) + list(J * sp.Matrix(z)), self.state + z, self.parameters)

    def rhs(self, x, p):
        """f(x, p), compiled."""
        return self.compiled.rhs(x, p)

    def evaluators(self, p):
        """``(rhs, jacobian)`` at the fixed parameters ``p``: the compiled functions called directly, with no
        checks per call (``p`` is checked once here), for the inner loops of LSODA and the other integrators."""
        return self.compiled.evaluators(p)

    def jacobian(self, x, p):
        """f_x(x, p), shape (n, n)."""
        return self.compiled.jacobian(x, p)

    def parameter_jacobian(self, x, p):
        """f_p(x, p), shape (n, number of parameters)."""
        return self.compiled.parameter_jacobian(x, p)

    def jacobian_parameter_derivative(self, x, p):
        """∂f_x/∂p(x, p), shape (n, n, number of parameters)."""
        return self.compiled.jacobian_parameter_derivative(x, p)

    def derivative(self, x, p, order: int):
        """The k-th derivative tensor Dᵏf(x, p), shape (n,) + (n,)·k: compiled for low orders, from sympy above."""
        if order < 1:
            raise ValueError(f"derivative order must be at least 1, got {order}")
        if order == 1:
            return self.jacobian(x, p)
        if order in codegen.COMPILED_ORDERS:
            return self.compiled.derivative(x, p, order)
        if order not in self._higher:  # only the second Lyapunov coefficient needs these: lambdified once
            self._higher[order] = symmetric_tensor_function(self.expressions, self.state, self.parameters, order)
        return self._higher[order](x, p)
