"""Smooth autonomous vector fields ``x' = f(x, p)`` and their exact derivatives.

This is the interface every generic algorithm of the package works with
(normal forms, Hopf location, shooting, continuation, codimension-2 curves).
It knows nothing about railways: the wheelset of eqs.(3)/(26) is one client,
the test systems (Stuart–Landau, Brusselator, ...) are others.

``SymbolicVectorField`` takes sympy expressions and differentiates them
exactly (no finite differences).  Its derivatives are evaluated by compiled
code that ``codegen`` writes once per field into a disk cache.  Derivative
tensors ``D^k f(x)`` have shape ``(n,) + (n,)*k``; the multilinear forms of
the paper's eqs.(11)–(12) are their contractions,
``B(u, v) = D²f(x)[u, v]`` and ``C(u, v, w) = D³f(x)[u, v, w]``.
"""
from __future__ import annotations

import itertools
import string
from functools import cached_property

import numpy as np
import sympy as sp


def contract(tensor: np.ndarray, *vectors: np.ndarray) -> np.ndarray:
    """Evaluate the multilinear form ``tensor[i, j, k, ...] u_j v_k ...``.

    Works for real and complex vectors (the normal-form formulas need both).
    """
    order = tensor.ndim - 1
    if len(vectors) != order:
        raise ValueError(f"a tensor of order {order} needs {order} vectors, got {len(vectors)}")
    letters = string.ascii_lowercase[1:order + 1]
    spec = "a" + letters + "," + ",".join(letters) + "->a"
    return np.einsum(spec, tensor, *vectors)


class VectorField:
    """Base class: ``rhs``, ``jacobian`` and higher derivatives of ``f(x, p)``.

    ``x`` is the state (length ``dim``), ``p`` the vector of parameters, in the
    order of ``parameter_names``.  Subclasses implement ``rhs``, ``jacobian``,
    ``parameter_jacobian``, ``jacobian_parameter_derivative`` and
    ``derivative``; the forms ``B`` and ``C`` are built on ``derivative``.
    """

    dim: int
    parameter_names: tuple[str, ...]

    def rhs(self, x, p) -> np.ndarray:
        raise NotImplementedError

    def jacobian(self, x, p) -> np.ndarray:
        """``D_x f(x, p)``, shape ``(n, n)``."""
        raise NotImplementedError

    def parameter_jacobian(self, x, p) -> np.ndarray:
        """``D_p f(x, p)``, shape ``(n, len(p))``."""
        raise NotImplementedError

    def jacobian_parameter_derivative(self, x, p) -> np.ndarray:
        """``D_p D_x f(x, p)``, shape ``(n, n, len(p))``."""
        raise NotImplementedError

    def derivative(self, x, p, order: int) -> np.ndarray:
        """The symmetric tensor ``D_x^order f(x, p)``."""
        raise NotImplementedError

    def parameter_index(self, name: str) -> int:
        """Position of the parameter called ``name`` in the parameter vector."""
        try:
            return self.parameter_names.index(name)
        except ValueError:
            raise ValueError(f"no parameter {name!r}; the parameters are {list(self.parameter_names)}") from None

    def B(self, x, p, u, v) -> np.ndarray:
        """Second-order form, eq.(11) of the paper."""
        return contract(self.derivative(x, p, 2), u, v)

    def C(self, x, p, u, v, w) -> np.ndarray:
        """Third-order form, eq.(12) of the paper."""
        return contract(self.derivative(x, p, 3), u, v, w)


# Functions that make an expression non-smooth somewhere; a vector field built
# from them would silently give wrong derivatives at the kinks.
NON_SMOOTH = (sp.Abs, sp.Piecewise, sp.Heaviside, sp.sign, sp.Min, sp.Max,
              sp.floor, sp.ceiling, sp.frac, sp.DiracDelta)


def check_smooth(expressions, what: str = "expression") -> None:
    """Raise ``ValueError`` if an expression contains a non-smooth function."""
    for expr in expressions:
        for kind in NON_SMOOTH:
            if sp.sympify(expr).has(kind):
                raise ValueError(
                    f"the {what} {expr} contains {kind.__name__}, which is not smooth; "
                    "normal forms and Newton's method need derivatives of every order "
                    "(use a smooth fit, e.g. a sum of Gaussians)")


COMPILED_ORDERS = (2, 3)
"""Derivative tensors evaluated by compiled code; higher orders are lambdified on demand."""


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

    @cached_property
    def compiled(self):
        """The generated module (``codegen.CompiledField``) that evaluates this field."""
        from .codegen import compile_field

        return compile_field(self)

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
        return self.compiled.rhs(x, p)

    def jacobian(self, x, p):
        return self.compiled.jacobian(x, p)

    def parameter_jacobian(self, x, p):
        return self.compiled.parameter_jacobian(x, p)

    def jacobian_parameter_derivative(self, x, p):
        return self.compiled.jacobian_parameter_derivative(x, p)

    def derivative(self, x, p, order: int):
        if order < 1:
            raise ValueError(f"derivative order must be at least 1, got {order}")
        if order == 1:
            return self.jacobian(x, p)
        if order in COMPILED_ORDERS:
            return self.compiled.derivative(x, p, order)
        return self._higher_derivative(x, p, order)

    def _higher_derivative(self, x, p, order: int) -> np.ndarray:
        """Orders above ``COMPILED_ORDERS`` (needed only by the second Lyapunov coefficient)."""
        if order not in self._higher:
            self._higher[order] = symmetric_tensor_function(self.expressions, self.state, self.parameters, order)
        return self._higher[order](x, p)


def derivative_keys(n: int, order: int) -> list[tuple[int, ...]]:
    """The sorted index tuples of the distinct entries of a symmetric tensor of that order on ℝⁿ."""
    return list(itertools.combinations_with_replacement(range(n), order))


def unique_derivatives(expressions, state, order: int):
    """The distinct ``order``-th partial derivatives: (sorted index tuples, their n components each)."""
    n = len(state)
    keys = derivative_keys(n, order)
    return keys, [[sp.diff(expressions[i], *[state[j] for j in idx]) for i in range(n)] for idx in keys]


def scatter_indices(n: int, order: int, keys) -> list[tuple[tuple[int, ...], int]]:
    """For every index tuple of a symmetric tensor, the position of its sorted tuple in ``keys``."""
    position = {key: k for k, key in enumerate(keys)}
    return [(idx, position[tuple(sorted(idx))]) for idx in itertools.product(range(n), repeat=order)]


def symmetric_tensor_function(expressions, state, parameters, order: int):
    """``(x, p) ↦ D^order f(x, p)`` by lambdify (each symmetric entry differentiated once)."""
    n = len(state)
    keys, derivatives = unique_derivatives(expressions, state, order)
    compiled = sp.lambdify((state, parameters), derivatives, modules="numpy", cse=True)
    scatter = scatter_indices(n, order, keys)

    def evaluate(x, p):
        values = np.asarray(compiled(x, p), dtype=float)
        tensor = np.empty((n,) * (order + 1))
        for idx, k in scatter:
            tensor[(slice(None),) + idx] = values[k]
        return tensor

    return evaluate
