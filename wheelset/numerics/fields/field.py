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

from functools import cached_property
from typing import TYPE_CHECKING

import numpy as np
import sympy as sp

from . import codegen
from .llvm_ir import check_compilable
from .tensors import contract, derivative_keys

if TYPE_CHECKING:
    from .compiled_field import CompiledField

__all__ = ["NON_SMOOTH", "SymbolicVectorField", "VectorField", "check_smooth"]


class VectorField:
    """What every algorithm of the package asks of a field ``f(x, p)``: a subclass provides

    1. ``dim``, the length of the state ``x``, and ``parameter_names``, the names of the entries of the
       parameter vector ``p``, in order (a parameter is addressed by its position, ``parameter_index``);
    2. ``rhs(x, p)``, the field, shape ``(n,)``;
    3. ``jacobian(x, p)``, ``D_x f``, shape ``(n, n)``;
    4. ``parameter_jacobian(x, p, indices=None)``, ``D_p f`` for the parameters ``indices`` (all by default), shape
       ``(n, len(indices))``;
    5. ``jacobian_parameter_derivative(x, p, indices=None)``, ``D_p D_x f`` likewise, shape ``(n, n, len(indices))``;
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

    def parameter_jacobian(self, x, p, indices=None):
        """``D_p f(x, p)`` for the parameters ``indices`` (all by default), shape ``(n, len(indices))`` (rule 4)."""
        raise NotImplementedError

    def jacobian_parameter_derivative(self, x, p, indices=None):
        """``D_p D_x f(x, p)`` for the parameters ``indices``, shape ``(n, n, len(indices))`` (rule 5)."""
        raise NotImplementedError

    def derivative(self, x, p, order: int):
        """The symmetric tensor ``D_x^order f(x, p)`` (rule 6)."""
        raise NotImplementedError

    def evaluators(self, p):
        """``(rhs, jacobian)``, functions of ``x`` alone at the fixed parameters ``p``, for an integrator's inner
        loop (a subclass may make them faster than ``rhs(x, p)``; by default they are those)."""
        return (lambda x: self.rhs(x, p)), (lambda x: self.jacobian(x, p))

    def parameter_index(self, parameter) -> int:
        """Position in the parameter vector of ``parameter``, given by its name or by that position: the one index
        space of every function that takes a parameter (``locate_hopf``, the problems, ``ParameterValue``)."""
        names = list(self.parameter_names)
        if isinstance(parameter, str):
            if parameter not in names:
                raise ValueError(f"no parameter {parameter!r}; the parameters are {names}")
            return names.index(parameter)
        if isinstance(parameter, (bool, np.bool_)) or not isinstance(parameter, (int, np.integer)):
            raise TypeError(f"a parameter is given by its name or its index, got {parameter!r}")
        if not 0 <= parameter < len(names):
            raise ValueError(f"parameter index {parameter} out of range: the parameters are {names} "
                             f"(indices 0 to {len(names) - 1})")
        return int(parameter)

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
        check_compilable(self.expressions, "vector field component")
        self.parameter_names = tuple(str(s) for s in self.parameters)
        self._compiled = None
        self._derivative_tables: dict[int, dict] = {}

    @property
    def compiled(self) -> CompiledField:
        """The generated module that evaluates this field (generated, or loaded from the cache, at first use)."""
        if self._compiled is None:
            self._compiled = codegen.compile_field(self)
        return self._compiled

    @property
    def expressions_key(self) -> str:
        """A hash of the field's expressions, symbols and parameters: what its compiled code is keyed by, and what
        a stored result computed from the field may be keyed by."""
        return codegen.expressions_key(self)

    @cached_property
    def jacobian_expressions(self) -> sp.Matrix:
        """The symbolic Jacobian ``D_x f`` (differentiated once, for every part of the code that needs it)."""
        return self.expressions.jacobian(self.state)

    def derivative_expressions(self, order: int) -> dict[tuple[int, ...], list]:
        """The distinct partial derivatives of order ``order`` ≥ 1, by sorted index tuple (``tensors.derivative_keys``):
        ``{(j1, …, jk): [∂ᵏf_i/∂x_j1…∂x_jk for each i]}``, each differentiated once from the one of order k − 1
        (kept: the tensors and the directional forms share them)."""
        if order < 1:
            raise ValueError(f"derivative order must be at least 1, got {order}")
        if order not in self._derivative_tables:
            if order == 1:
                J = self.jacobian_expressions
                table = {(j,): list(J[:, j]) for j in range(self.dim)}
            else:
                lower = self.derivative_expressions(order - 1)
                table = {key: [sp.diff(e, self.state[key[-1]]) for e in lower[key[:-1]]]
                         for key in derivative_keys(self.dim, order)}
            self._derivative_tables[order] = table
        return self._derivative_tables[order]

    def tangent_field(self) -> "SymbolicVectorField":
        """The field ``(x, z)' = (f(x, p), f_x(x, p) z)`` on ℝ²ⁿ: the flow with its first variation.

        Its own variational equations give second derivatives of the flow of
        ``f`` (``∂(φ_x z)/∂x``, ``∂(φ_x z)/∂p``), which the bordered defining
        systems of codimension-2 curves differentiate exactly.
        """
        z = sp.symbols(f"_z0:{self.dim}")
        J = self.jacobian_expressions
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

    def parameter_jacobian(self, x, p, indices=None):
        """f_p(x, p) for the parameters ``indices`` (all by default), shape (n, len(indices)); each column is
        derived and compiled when first asked for."""
        return self.compiled.parameter_jacobian(x, p, indices)

    def jacobian_parameter_derivative(self, x, p, indices=None):
        """∂f_x/∂p(x, p) for the parameters ``indices`` (all by default), shape (n, n, len(indices))."""
        return self.compiled.jacobian_parameter_derivative(x, p, indices)

    def derivative(self, x, p, order: int):
        """The k-th derivative tensor Dᵏf(x, p), shape (n,) + (n,)·k, compiled when first asked for."""
        if order < 1:
            raise ValueError(f"derivative order must be at least 1, got {order}")
        if order == 1:
            return self.jacobian(x, p)
        return self.compiled.derivative(x, p, order)
