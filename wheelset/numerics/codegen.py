"""Compiled code for a symbolic vector field: numba functions generated once per field, kept in the disk cache.

For a ``SymbolicVectorField`` this module writes a Python module with numba
functions for ``f``, ``f_x``, selected columns of ``f_p``, ``D_p f_x``, the
directional second derivative ``D²f[u, w]`` and the derivative tensors
``D²f``, ``D³f``, and appends the integrator of ``integrator`` (from its
marker on), which calls them directly.  Parameters stay run-time
arguments, so one compilation serves every parameter set of a model.

The module is keyed by a hash of the expressions, of the generator and the
integrator's source, and of numba's, numpy's and Python's versions; it is
compiled with ``cache=True``, so a second process that builds the same field
pays neither the symbolic work nor the compilation (``cache``).
"""
from __future__ import annotations

import hashlib
import platform
import warnings
from importlib import resources

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from . import cache
from .tensors import derivative_keys, scatter_indices, unique_derivatives

GENERATOR_VERSION = "5"
"""Bumped whenever the generated source changes shape; part of every cache key."""

COMPILED_ORDERS = (2, 3)
"""Derivative tensors evaluated by compiled code; higher orders are lambdified on demand (``field``)."""

MARKER = "# --- the integrator: codegen copies this module from here on ---"


def integrator_source() -> str:
    """The integrator's code, from ``integrator.py``'s marker on, with the imports it needs."""
    text = resources.files("wheelset.numerics").joinpath("integrator.py").read_text(encoding="utf-8")
    head, marker, body = text.partition(MARKER)
    if not marker:
        raise RuntimeError(f"integrator.py lost its marker line {MARKER!r}")
    imports = [line for line in head.splitlines() if line.startswith(("import ", "from "))]
    return "\n".join(imports) + "\n\n" + body


def expressions_key(field) -> str:
    """SHA-256 of what defines the field itself: its expressions, state and parameters (not how it is compiled)."""
    parts = [sp.srepr(field.expressions), repr([str(s) for s in field.state]), repr([str(s) for s in field.parameters])]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


def field_key(field) -> str:
    """SHA-256 of everything the generated code depends on: the field, the generator, the integrator and the
    versions of the tools that compile it."""
    import numba

    parts = [GENERATOR_VERSION, integrator_source(), numba.__version__, np.__version__, platform.python_version(),
             platform.machine(), expressions_key(field)]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


class _Printer(PythonCodePrinter):
    """Python code for numba: negative integer powers as divisions (``x**(-2)`` would call ``pow``)."""

    def _print_Pow(self, expr, rational=False):
        base, exponent = expr.as_base_exp()
        if exponent.is_Integer and exponent < 0:
            positive = sp.Pow(base, -exponent, evaluate=False) if exponent != -1 else base
            return f"(1.0/({self._print(positive)}))"
        return super()._print_Pow(expr, rational=rational)

    def _print_Float(self, expr):
        return repr(float(expr))


def pycode(expr) -> str:
    """Python source of a sympy expression, as numba compiles it."""
    return _Printer({"fully_qualified_modules": True}).doprint(expr)


def _function(name: str, args: str, n: int, npar: int, outputs) -> str:
    """Source of an njit function writing the flat list ``outputs`` into ``out``."""
    replacements, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("_c"))
    lines = ["", "@numba.njit(cache=True)", f"def {name}({args}, out):"]
    lines += _unpack(args, n, npar)
    lines += [f"    {sym} = {pycode(expr)}" for sym, expr in replacements]
    lines += [f"    out[{k}] = {pycode(expr) if expr != 0 else '0.0'}" for k, expr in enumerate(reduced)]
    return "\n".join(lines)


def _unpack(args: str, n: int, npar: int) -> list[str]:
    names = [a.strip() for a in args.split(",")]
    lines = []
    if "x" in names:
        lines += [f"    x_{i} = x[{i}]" for i in range(n)]
    if "p" in names:
        lines += [f"    p_{i} = p[{i}]" for i in range(npar)]
    for vector in ("u", "w"):
        if vector in names:
            lines += [f"    {vector}_{i} = {vector}[{i}]" for i in range(n)]
    return lines


def _parameter_columns(F, xs, ps, n: int) -> str:
    """``fp(x, p, ks, out)``: column ``ks[j]`` of f_p into ``out[i * len(ks) + j]``, one branch per parameter."""
    lines = ["", "@numba.njit(cache=True)", "def fp(x, p, ks, out):"]
    lines += _unpack("x, p", n, len(ps))
    lines += ["    nk = ks.shape[0]", "    for i in range(out.shape[0]):", "        out[i] = 0.0",
              "    for j in range(nk):", "        k = ks[j]"]
    keyword = "if"
    for k, symbol in enumerate(ps):
        column = [sp.diff(F[i], symbol) for i in range(n)]
        if all(c == 0 for c in column):
            continue
        replacements, reduced = sp.cse(column, symbols=sp.numbered_symbols(f"_c{k}_"))
        lines.append(f"        {keyword} k == {k}:")
        lines += [f"            {sym} = {pycode(expr)}" for sym, expr in replacements]
        lines += [f"            out[{i} * nk + j] = {pycode(expr)}" for i, expr in enumerate(reduced) if expr != 0]
        keyword = "elif"
    return "\n".join(lines)


def generate_source(field, key: str) -> str:
    """The module source for ``field``: symbolic derivatives, common subexpressions, and the integrator."""
    n, npar = field.dim, len(field.parameters)
    xs = sp.symbols(f"x_0:{n}")
    ps = sp.symbols(f"p_0:{npar}") if npar else ()
    us = sp.symbols(f"u_0:{n}")
    ws = sp.symbols(f"w_0:{n}")
    subs = dict(zip(field.state, xs)) | dict(zip(field.parameters, ps))
    F = field.expressions.subs(subs, simultaneous=True)
    J = F.jacobian(xs)
    D2 = [sum(sp.diff(J[i, j], xs[k]) * us[j] * ws[k] for j in range(n) for k in range(n)) for i in range(n)]
    parts = [f'"""Generated by wheelset.numerics.codegen (version {GENERATOR_VERSION}); key {key}. Do not edit."""',
             "import math", "", "import numba", "import numpy as np", "", f"N = {n}", f"NPAR = {npar}"]
    parts.append(_function("f", "x, p", n, npar, list(F)))
    parts.append(_function("jac", "x, p", n, npar, list(J)))
    parts.append(_function("fj", "x, p", n, npar, list(F) + list(J)))
    parts.append(_parameter_columns(F, xs, ps, n))
    jp = [sp.diff(J[i, j], q) for i in range(n) for j in range(n) for q in ps]
    parts.append(_function("jp", "x, p", n, npar, jp if jp else [sp.Integer(0)]))
    parts.append(_function("d2", "x, p, u, w", n, npar, D2))
    for order in COMPILED_ORDERS:
        _, derivatives = unique_derivatives(F, xs, order)
        parts.append(_function(f"tensor{order}", "x, p", n, npar, [d for row in derivatives for d in row]))
    parts.append(integrator_source())
    return "\n".join(parts) + "\n"


_LOADED: dict[str, "CompiledField"] = {}


def compile_field(field) -> "CompiledField":
    """The compiled module of ``field``: from this process, from the disk cache, or generated now."""
    key = field_key(field)
    if key in _LOADED:
        return _LOADED[key]
    path = cache.entry(key)
    with cache.locked(path):
        if not cache.is_valid(path, key):
            cache.store(path, key, generate_source(field, key), generator=GENERATOR_VERSION)
        module = cache.import_entry(path, key)
    compiled = CompiledField(module, field.dim, len(field.parameters), path, key)
    _LOADED[key] = compiled
    return compiled


class CompiledField:
    """Evaluations of one field by its generated module (array in, array out)."""

    def __init__(self, module, dim: int, npar: int, directory, key: str):
        self.module, self.dim, self.npar = module, dim, npar
        self._directory, self._key = directory, key
        self.all_parameters = np.arange(npar, dtype=np.int64)
        self._scatter = {}
        for order in COMPILED_ORDERS:
            keys = derivative_keys(dim, order)
            positions = np.array([k for _, k in scatter_indices(dim, order, keys)], dtype=np.int64)
            self._scatter[order] = (len(keys), positions)

    def _call(self, name: str, *args):
        """A compiled function called with ``args`` (see ``_call_method``)."""
        return self._call_method(name, "__call__", *args)

    def _call_method(self, name: str, method: str, *args):
        """Call a compiled function; numba's own cache files (loaded at the first call) are checked here.

        Numba pickles its compiled code into ``__pycache__`` beside the
        source, which the SHA-256 of ``field.py`` does not cover; a damaged
        file there surfaces as an error raised inside numba's cache loader.
        Then numba's part of the entry is deleted and the module compiled
        afresh, once.
        """
        try:
            return getattr(getattr(self.module, name), method)(*args)
        except Exception as error:
            if not cache.raised_by_numba_cache(error):
                raise
            damage = error
        warnings.warn(f"numba's cache beside {self._directory / 'field.py'} was damaged ({damage!r}): "
                      f"compiling afresh", RuntimeWarning, stacklevel=3)
        with cache.locked(self._directory):
            cache.clear_compiled(self._directory)
            self.module = cache.import_entry(self._directory, self._key)
        return getattr(getattr(self.module, name), method)(*args)

    @staticmethod
    def _vector(x, size: int, what: str) -> np.ndarray:
        array = np.asarray(x, dtype=float)
        if array.shape != (size,):
            raise ValueError(f"{what} must have shape ({size},), got {array.shape}")
        return array

    def evaluators(self, p):
        """``(rhs(x), jacobian(x))`` at fixed ``p``, calling the compiled functions with no checks per call."""
        import numba

        p = np.ascontiguousarray(self._vector(p, self.npar, "p"))
        vector = numba.types.float64[::1]
        for name in ("f", "jac"):              # load (or repair) numba's cache once, without evaluating anything
            self._call_method(name, "compile", (vector, vector, vector))
        f, jac, n = self.module.f, self.module.jac, self.dim

        def rhs(x):
            out = np.empty(n)
            f(x, p, out)
            return out

        def jacobian(x):
            out = np.empty(n * n)
            jac(x, p, out)
            return out.reshape(n, n)
        return rhs, jacobian

    def rhs(self, x, p) -> np.ndarray:
        """f(x, p)."""
        out = np.empty(self.dim)
        self._call("f", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out

    def jacobian(self, x, p) -> np.ndarray:
        """f_x(x, p), shape (n, n)."""
        out = np.empty(self.dim * self.dim)
        self._call("jac", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out.reshape(self.dim, self.dim)

    def parameter_jacobian(self, x, p, indices=None) -> np.ndarray:
        """f_p(x, p) for the parameters ``indices`` (default all), shape (n, len(indices))."""
        ks = self.all_parameters if indices is None else np.asarray(indices, dtype=np.int64)
        out = np.empty(self.dim * max(len(ks), 1))
        self._call("fp", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), ks, out)
        return out[:self.dim * len(ks)].reshape(self.dim, len(ks))

    def jacobian_parameter_derivative(self, x, p) -> np.ndarray:
        """∂f_x/∂p(x, p), shape (n, n, npar)."""
        out = np.empty(max(self.dim * self.dim * self.npar, 1))
        self._call("jp", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out[:self.dim * self.dim * self.npar].reshape(self.dim, self.dim, self.npar)

    def second_form(self, x, p, u, w) -> np.ndarray:
        """``D²f(x, p)[u, w]`` for real vectors."""
        out = np.empty(self.dim)
        self._call("d2", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"),
                       self._vector(u, self.dim, "u"), self._vector(w, self.dim, "w"), out)
        return out

    def derivative(self, x, p, order: int) -> np.ndarray:
        """The compiled k-th derivative tensor, its symmetric entries scattered back, shape (n,) + (n,)·k."""
        count, positions = self._scatter[order]
        out = np.empty(count * self.dim)
        self._call(f"tensor{order}", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        values = out.reshape(count, self.dim)
        return values[positions].T.reshape((self.dim,) + (self.dim,) * order)

    def integrate(self, y0, duration, p, ks, monodromy, direction, track, rtol, atol, max_steps):
        """The compiled DOP853 integration of the augmented system (``integrator.integrate``)."""
        return self._call("integrate", y0, duration, p, ks, monodromy, direction, track, rtol, atol, max_steps)
