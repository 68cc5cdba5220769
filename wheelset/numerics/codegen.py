"""Compiled code for a symbolic vector field, generated once and kept in a disk cache.

For a ``SymbolicVectorField`` this module writes a real Python module file
with numba functions for ``f``, ``f_x``, selected columns of ``f_p``,
``D_p f_x``, the directional second derivative ``D²f[u, w]``, the derivative
tensors ``D²f`` and ``D³f``, and one adaptive Dormand–Prince 8(5,3)
integrator (``DOP853``, the coefficients of ``scipy.integrate``) of the
augmented system

    x'  = f(x, p)                           the orbit
    M'  = f_x M,           M(0) = I         the monodromy (first variation)
    s_k' = f_x s_k + f_pk, s_k(0) = 0       sensitivities to the chosen parameters p_k
    z1' = f_x z1,          z1(0) = v        a directional first variation
    z2' = f_x z2 + D²f[z1, z1], z2(0) = 0   its second variation, D²φ[v, v]
    e'  = |z1|²,           e(0) = 0         for L²-normalising eigenfunctions

each block switched on at run time.  The integrator also tracks the largest
``|x_c|`` of one component along the way (cubic Hermite interpolation on each
step), so that the amplitude of a cycle costs no extra integration.

The file is keyed by a hash of the expressions and of the generator's,
numba's, numpy's and Python's versions, and compiled with ``cache=True``:
a second process that builds the same field pays neither the symbolic work
nor the compilation.  Parameters stay run-time arguments, so one compilation
serves every parameter set of a model.

Cache location: ``$WHEELSET_CACHE_DIR`` if set, else
``$XDG_CACHE_HOME/wheelset`` or ``~/.cache/wheelset``.  The cache holds code
that gets imported, so it must belong to the user and be writable by no one
else (``UnsafeCacheError`` otherwise).  Entries are written atomically under
a lock, carry the SHA-256 of their source, and are regenerated when stale or
corrupt, never imported.
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import json
import os
import platform
import shutil
import stat
import sys
import tempfile
import warnings
from pathlib import Path

import numpy as np
import sympy as sp
from sympy.printing.pycode import PythonCodePrinter

from .field import COMPILED_ORDERS, derivative_keys, scatter_indices, unique_derivatives

GENERATOR_VERSION = "4"
"""Bumped whenever the generated source changes shape; part of every cache key."""

CACHE_ENVIRONMENT_VARIABLE = "WHEELSET_CACHE_DIR"


class UnsafeCacheError(RuntimeError):
    """The cache directory could be written by someone else, so its code must not be imported."""


def cache_directory() -> Path:
    """The directory of compiled fields (created, private), checked to be writable by this user only."""
    configured = os.environ.get(CACHE_ENVIRONMENT_VARIABLE)
    if configured:
        root = Path(configured).expanduser()
    else:
        base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
        root = Path(base) / "wheelset"
    root.mkdir(parents=True, exist_ok=True, mode=0o700)
    check_private(root)
    return root


def check_private(directory: Path) -> None:
    """Raise ``UnsafeCacheError`` unless ``directory`` is owned by this user and not group/world-writable."""
    info = os.stat(directory)
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        raise UnsafeCacheError(f"the cache directory {directory} belongs to user id {info.st_uid}, not to you "
                               f"({os.getuid()}); set {CACHE_ENVIRONMENT_VARIABLE} to a directory of your own")
    if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise UnsafeCacheError(f"the cache directory {directory} can be written by others (mode "
                               f"{stat.filemode(info.st_mode)}); compiled code there could be replaced. Run "
                               f"`chmod go-w {directory}` or set {CACHE_ENVIRONMENT_VARIABLE} to a private directory")


def field_key(field) -> str:
    """SHA-256 of everything the generated code depends on."""
    import numba

    parts = [GENERATOR_VERSION, numba.__version__, np.__version__, platform.python_version(), platform.machine(),
             sp.srepr(field.expressions), repr([str(s) for s in field.state]),
             repr([str(s) for s in field.parameters])]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


# ---------------------------------------------------------------------------------------------
# source generation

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


_INTEGRATOR = '''

_STAGES = 12
_A = np.ascontiguousarray(_dop853.A[:_STAGES, :_STAGES])
_B = np.ascontiguousarray(_dop853.B)
_E3 = np.ascontiguousarray(_dop853.E3)
_E5 = np.ascontiguousarray(_dop853.E5)


@numba.njit(cache=True)
def augmented(y, p, ks, mono, direc, out, FJ, Fp, d2v):
    nk = ks.shape[0]
    if not (mono or nk > 0 or direc):
        f(y, p, FJ)
        for i in range(N):
            out[i] = FJ[i]
        return
    fj(y, p, FJ)
    for i in range(N):
        out[i] = FJ[i]
    o = N
    if mono:
        for i in range(N):
            for j in range(N):
                acc = 0.0
                for m in range(N):
                    acc += FJ[N + i * N + m] * y[o + m * N + j]
                out[o + i * N + j] = acc
        o += N * N
    if nk > 0:
        fp(y, p, ks, Fp)
        for c in range(nk):
            for i in range(N):
                acc = Fp[i * nk + c]
                for m in range(N):
                    acc += FJ[N + i * N + m] * y[o + c * N + m]
                out[o + c * N + i] = acc
        o += nk * N
    if direc:
        z1 = o
        z2 = o + N
        d2(y, p, y[z1:z1 + N], y[z1:z1 + N], d2v)
        energy = 0.0
        for i in range(N):
            a1 = 0.0
            a2 = d2v[i]
            for m in range(N):
                a1 += FJ[N + i * N + m] * y[z1 + m]
                a2 += FJ[N + i * N + m] * y[z2 + m]
            out[z1 + i] = a1
            out[z2 + i] = a2
            energy += y[z1 + i] * y[z1 + i]
        out[z2 + N] = energy


@numba.njit(cache=True)
def hermite_extremum(y0, y1, f0, f1, h):
    """Largest |p(s)| of the cubic Hermite interpolant on one step, and where (fraction of h)."""
    best = abs(y1)
    where = 1.0
    if f0 * f1 > 0.0:
        return best, where
    a = 6.0 * y0 + 3.0 * h * f0 - 6.0 * y1 + 3.0 * h * f1
    b = -6.0 * y0 - 4.0 * h * f0 + 6.0 * y1 - 2.0 * h * f1
    c = h * f0
    roots = np.empty(2)
    count = 0
    if abs(a) < 1e-300:
        if abs(b) > 1e-300:
            roots[0] = -c / b
            count = 1
    else:
        disc = b * b - 4.0 * a * c
        if disc >= 0.0:
            sq = np.sqrt(disc)
            roots[0] = (-b + sq) / (2.0 * a)
            roots[1] = (-b - sq) / (2.0 * a)
            count = 2
    for r in range(count):
        s = roots[r]
        if 0.0 < s < 1.0:
            value = ((2 * s ** 3 - 3 * s ** 2 + 1) * y0 + (s ** 3 - 2 * s ** 2 + s) * h * f0
                     + (-2 * s ** 3 + 3 * s ** 2) * y1 + (s ** 3 - s ** 2) * h * f1)
            if abs(value) > best:
                best = abs(value)
                where = s
    return best, where


@numba.njit(cache=True)
def integrate(y0, T, p, ks, mono, direc, track, rtol, atol, max_steps):
    """DOP853 over [0, T] (T >= 0). Returns (y(T), accepted steps, ok, max |x_track|, its time)."""
    size = y0.shape[0]
    y = y0.copy()
    K = np.zeros((_STAGES + 1, size))
    tmp = np.empty(size)
    ynew = np.empty(size)
    FJ = np.empty(N + N * N)
    nk = ks.shape[0]
    Fp = np.empty(N * max(nk, 1))
    d2v = np.empty(N)
    amplitude = -1.0
    t_amplitude = 0.0
    if track >= 0:
        amplitude = abs(y[track])
    if T == 0.0:
        return y, 0, True, amplitude, t_amplitude
    augmented(y, p, ks, mono, direc, K[0], FJ, Fp, d2v)
    t = 0.0
    h = T / 50.0
    steps = 0
    rejected = 0
    just_rejected = False
    while t < T:
        last = t + h >= T
        if last:
            h = T - t
        for s in range(1, _STAGES):
            for i in range(size):
                acc = 0.0
                for j in range(s):
                    acc += _A[s, j] * K[j, i]
                tmp[i] = y[i] + h * acc
            augmented(tmp, p, ks, mono, direc, K[s], FJ, Fp, d2v)
        for i in range(size):
            acc = 0.0
            for j in range(_STAGES):
                acc += _B[j] * K[j, i]
            ynew[i] = y[i] + h * acc
        augmented(ynew, p, ks, mono, direc, K[_STAGES], FJ, Fp, d2v)
        err5 = 0.0
        err3 = 0.0
        for i in range(size):
            scale = atol + rtol * max(abs(y[i]), abs(ynew[i]))
            a5 = 0.0
            a3 = 0.0
            for j in range(_STAGES + 1):
                a5 += _E5[j] * K[j, i]
                a3 += _E3[j] * K[j, i]
            err5 += (a5 / scale) ** 2
            err3 += (a3 / scale) ** 2
        if err5 == 0.0 and err3 == 0.0:
            err = 0.0
        else:
            err = h * err5 / np.sqrt((err5 + 0.01 * err3) * size)
        if err <= 1.0:
            if track >= 0:
                value, where = hermite_extremum(y[track], ynew[track], K[0, track], K[_STAGES, track], h)
                if value > amplitude:
                    amplitude = value
                    t_amplitude = t + where * h
            t = T if last else t + h
            for i in range(size):
                y[i] = ynew[i]
                K[0, i] = K[_STAGES, i]
            steps += 1
            factor = 10.0 if err == 0.0 else min(10.0, max(0.2, 0.9 * err ** -0.125))
            if just_rejected:
                factor = min(1.0, factor)
            just_rejected = False
        else:
            # Also NaN: a trial stage that overflowed must count as a rejection and
            # shrink h, or the loop would never end.
            rejected += 1
            just_rejected = True
            factor = max(0.2, 0.9 * err ** -0.125) if err == err else 0.2
        h *= factor
        if h < 1e-14 * T or steps + rejected > max_steps:
            return y, steps, False, amplitude, t_amplitude
    return y, steps, True, amplitude, t_amplitude
'''


def generate_source(field, key: str) -> str:
    """The module source for ``field``: symbolic derivatives, CSE, and the integrator template."""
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
             "import math", "", "import numba", "import numpy as np",
             "from scipy.integrate._ivp import dop853_coefficients as _dop853", "",
             f"N = {n}", f"NPAR = {npar}", f"ORDERS = {COMPILED_ORDERS!r}"]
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
    parts.append(_INTEGRATOR)
    return "\n".join(parts) + "\n"


# ---------------------------------------------------------------------------------------------
# the cache

_LOADED: dict[str, "CompiledField"] = {}


@contextlib.contextmanager
def _locked(directory: Path):
    """An exclusive lock on ``directory`` (so that parallel processes generate an entry once)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: atomic replacement alone keeps entries whole
        yield
        return
    with open(directory / ".lock", "a+") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def _write_atomically(path: Path, text: str) -> None:
    fd, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def entry_is_valid(directory: Path, key: str) -> bool:
    """True if the entry's metadata names ``key`` and its source has the recorded SHA-256."""
    try:
        meta = json.loads((directory / "field.json").read_text(encoding="utf-8"))
        source = (directory / "field.py").read_bytes()
    except (OSError, ValueError):
        return False
    return meta.get("key") == key and meta.get("sha256") == hashlib.sha256(source).hexdigest()


def _raised_by_numba_cache(error: BaseException) -> bool:
    """True if ``error`` was raised while numba loaded its cache (a damaged index or data file)."""
    tb = error.__traceback__
    while tb is not None:
        if Path(tb.tb_frame.f_code.co_filename).match("numba/core/caching.py"):
            return True
        tb = tb.tb_next
    return False


def _import(path: Path, key: str):
    name = f"wheelset_field_{key[:24]}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(name, None)
        raise
    return module


def compile_field(field) -> "CompiledField":
    """The compiled module of ``field``: from this process, from the disk cache, or generated now."""
    key = field_key(field)
    if key in _LOADED:
        return _LOADED[key]
    directory = cache_directory() / "fields" / key[:24]
    directory.mkdir(parents=True, exist_ok=True, mode=0o700)
    check_private(directory)
    with _locked(directory):
        if not entry_is_valid(directory, key):
            source = generate_source(field, key)
            _write_atomically(directory / "field.py", source)
            meta = {"key": key, "sha256": hashlib.sha256(source.encode("utf-8")).hexdigest(),
                    "generator": GENERATOR_VERSION}
            _write_atomically(directory / "field.json", json.dumps(meta, indent=1))
        module = _import(directory / "field.py", key)
    compiled = CompiledField(module, field.dim, len(field.parameters), directory, key)
    _LOADED[key] = compiled
    return compiled


class CompiledField:
    """Evaluations of one field by its generated module (array in, array out)."""

    def __init__(self, module, dim: int, npar: int, directory: Path, key: str):
        self.module, self.dim, self.npar = module, dim, npar
        self._directory, self._key = directory, key
        self.all_parameters = np.arange(npar, dtype=np.int64)
        self._scatter = {}
        for order in COMPILED_ORDERS:
            keys = derivative_keys(dim, order)
            positions = np.array([k for _, k in scatter_indices(dim, order, keys)], dtype=np.int64)
            self._scatter[order] = (len(keys), positions)

    def _call(self, name: str, *args):
        """Call a compiled function; numba's own cache files (loaded at the first call) are checked here.

        Numba pickles its compiled code into ``__pycache__`` beside the
        source, which the SHA-256 of ``field.py`` does not cover; a damaged
        file there surfaces as an error raised inside numba's cache loader.
        Then numba's part of the entry is deleted and the module compiled
        afresh, once.
        """
        try:
            return getattr(self.module, name)(*args)
        except Exception as error:
            if not _raised_by_numba_cache(error):
                raise
            damage = error
        warnings.warn(f"numba's cache beside {self._directory / 'field.py'} was damaged ({damage!r}): "
                      f"compiling afresh", RuntimeWarning, stacklevel=3)
        with _locked(self._directory):
            shutil.rmtree(self._directory / "__pycache__", ignore_errors=True)
            self.module = _import(self._directory / "field.py", self._key)
        return getattr(self.module, name)(*args)

    @staticmethod
    def _vector(x, size: int, what: str) -> np.ndarray:
        array = np.asarray(x, dtype=float)
        if array.shape != (size,):
            raise ValueError(f"{what} must have shape ({size},), got {array.shape}")
        return array

    def rhs(self, x, p) -> np.ndarray:
        out = np.empty(self.dim)
        self._call("f", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out

    def jacobian(self, x, p) -> np.ndarray:
        out = np.empty(self.dim * self.dim)
        self._call("jac", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out.reshape(self.dim, self.dim)

    def parameter_jacobian(self, x, p, indices=None) -> np.ndarray:
        ks = self.all_parameters if indices is None else np.asarray(indices, dtype=np.int64)
        out = np.empty(self.dim * max(len(ks), 1))
        self._call("fp", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), ks, out)
        return out[:self.dim * len(ks)].reshape(self.dim, len(ks))

    def jacobian_parameter_derivative(self, x, p) -> np.ndarray:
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
        count, positions = self._scatter[order]
        out = np.empty(count * self.dim)
        self._call(f"tensor{order}", self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        values = out.reshape(count, self.dim)
        return values[positions].T.reshape((self.dim,) + (self.dim,) * order)

    def integrate(self, y0, duration, p, ks, monodromy, direction, track, rtol, atol, max_steps):
        return self._call("integrate", y0, duration, p, ks, monodromy, direction, track, rtol, atol, max_steps)
