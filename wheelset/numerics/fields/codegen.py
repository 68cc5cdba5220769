"""Compiled code for a symbolic vector field: its derivatives, part by part, as machine code kept in the disk cache.

For a ``SymbolicVectorField`` this module differentiates the expressions (sympy) and writes each *part* of the
field's code as LLVM IR (``llvm_ir``) when the part is first asked for, which LLVM compiles in this process
(``native``):

    ``core``       f, f_x and the two together (what every integration and Newton step needs)
    ``d2``         the directional second derivative D²f[u, w] (the second variation of the flow)
    ``fp<k>``      column k of f_p (a sensitivity to parameter k)
    ``jp<k>``      column k of D_p f_x (n × n)
    ``tensor<k>``  the distinct entries of the symmetric tensor Dᵏf (normal forms)

so a continuation in one parameter differentiates f in that parameter alone, and a field whose normal forms are
never asked for is never differentiated three times.  Parameters stay run-time arguments: one compilation serves
every parameter set of a field.

The integrator (``integrator``: Dormand–Prince 8(5,3) with the variational equations) is numba code of its own
cache entry, compiled once per machine (``compile_integrator``), that calls a field's functions by their
addresses.  A field's entry is keyed by its expressions, the generator and the tool versions (``field_key``): a
second process that builds the same field reads the IR back and compiles it (tens of milliseconds) without the
symbolic work.  ``TIMINGS`` records, as the work is done, the seconds of sympy's work on each part, LLVM's
compilation of each part and numba's of the integrator: where a first run's time goes.
"""
from __future__ import annotations

import hashlib
import platform
import re
import sys
import time
import warnings
from collections import defaultdict
from contextlib import contextmanager
from importlib import resources

import sympy as sp

from . import cache
from .llvm_ir import function_ir, module_ir

GENERATOR_VERSION = "7"
"""Bumped whenever the generated code changes shape; part of every cache key."""

MARKER = "# --- the integrator: codegen copies this module from here on ---"
INTEGRATOR_MODULE = "wheelset_integrator"
"""The name under which the compiled integrator is imported."""
_INTEGRATOR_SOURCES = ("integrator.py", "dop853.py", "native.py")
"""The modules whose code the compiled integrator contains (its key hashes them all)."""

TIMINGS: dict[str, float] = defaultdict(float)
"""Seconds spent, by ``"sympy: <part>"``, ``"llvm: <part>"`` and ``"numba: integrator"``, since the process started
(or the dict was cleared)."""


@contextmanager
def timed(label: str):
    """Add the seconds of the body to ``TIMINGS[label]``."""
    start = time.perf_counter()
    try:
        yield
    finally:
        TIMINGS[label] += time.perf_counter() - start


def _source(name: str) -> str:
    return resources.files(__package__).joinpath(name).read_text(encoding="utf-8")


def integrator_source() -> str:
    """The integrator's code: ``integrator.py`` without its docstring (which the cached copy does not need)."""
    text = _source("integrator.py")
    head, marker, body = text.partition(MARKER)
    if not marker:
        raise RuntimeError(f"integrator.py lost its marker line {MARKER!r}")
    return head[head.index('"""', 3) + 3:] + body


def _versions() -> list[str]:
    import llvmlite
    import numba
    import numpy as np

    return [GENERATOR_VERSION, numba.__version__, llvmlite.__version__, np.__version__, platform.python_version(),
            platform.machine()]


def integrator_key() -> str:
    """SHA-256 of the integrator's code (with what it imports) and the versions of the tools that compile it."""
    return hashlib.sha256("\n".join(_versions() + [_source(name) for name in _INTEGRATOR_SOURCES]).encode()).hexdigest()


def expressions_key(field) -> str:
    """SHA-256 of what defines the field itself: its expressions, state and parameters (not how it is compiled)."""
    parts = [sp.srepr(field.expressions), repr([str(s) for s in field.state]), repr([str(s) for s in field.parameters])]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


def field_key(field) -> str:
    """SHA-256 of everything a field's generated code depends on: the field, the generator, the tool versions."""
    parts = _versions() + [_source("codegen.py"), _source("llvm_ir.py"), expressions_key(field)]
    return hashlib.sha256("\n".join(parts).encode()).hexdigest()


PART = re.compile(r"(core|d2)|(fp|jp|tensor)(\d+)")
"""The names of a field's parts (module docstring)."""


def _directions(n: int):
    """The symbols of the vectors ``u``, ``w`` of D²f[u, w] (dummies: they cannot clash with the field's own)."""
    return [sp.Dummy(f"u{i}") for i in range(n)], [sp.Dummy(f"w{i}") for i in range(n)]


def part_inputs(field, part: str):
    """The arguments of one part's functions beyond ``out``: ``(name, symbols)`` for ``x``, ``p`` (and ``u``, ``w``
    for ``d2``), as ``llvm_ir.function_ir`` takes them."""
    inputs = [("x", field.state), ("p", field.parameters)]
    if part == "d2":
        us, ws = _directions(field.dim)
        inputs += [("u", us), ("w", ws)]
    return inputs


def part_outputs(field, part: str, inputs) -> dict[str, list]:
    """The functions of one part of ``field``'s code, by name, each as its list of output expressions in the
    symbols of ``inputs`` (``part_inputs``)."""
    match = PART.fullmatch(part)
    if match is None:
        raise ValueError(f"unknown part {part!r}; the parts are core, d2, fp<k>, jp<k>, tensor<k>")
    F, ps, n = field.expressions, field.parameters, field.dim
    if part == "core":
        J = field.jacobian_expressions
        return {"f": list(F), "jac": list(J), "fj": list(F) + list(J)}
    if part == "d2":
        (_, us), (_, ws) = inputs[2], inputs[3]
        pairs = field.derivative_expressions(2)
        return {"d2": [sum(d[i] * (us[j] * ws[k] + us[k] * ws[j] if j < k else us[j] * ws[j])
                           for (j, k), d in pairs.items()) for i in range(n)]}
    kind, k = match.group(2), int(match.group(3))
    if kind == "tensor":
        if k < 1:
            raise ValueError(f"derivative order must be at least 1, got {k}")
        return {"tensor": [d for row in field.derivative_expressions(k).values() for d in row]}
    if not 0 <= k < len(ps):
        raise ValueError(f"part {part!r}: the field has parameters 0..{len(ps) - 1}")
    if kind == "fp":
        return {"fp": [sp.diff(F[i], ps[k]) for i in range(n)]}
    J = field.jacobian_expressions
    return {"jp": [sp.diff(J[i, j], ps[k]) for i in range(n) for j in range(n)]}


def symbol_name(key: str, part: str, function: str) -> str:
    """The name of a generated function in the process (unique across fields and parts)."""
    return f"wheelset_{key[:16]}_{part}_{function}"


def generate_ir(field, key: str, part: str) -> str:
    """The LLVM module of one part of ``field``'s code."""
    with timed(f"sympy: {part}"):
        inputs = part_inputs(field, part)
        outputs = part_outputs(field, part, inputs)
        functions = [function_ir(symbol_name(key, part, name), inputs, exprs) for name, exprs in outputs.items()]
        header = f"; Generated by wheelset.numerics.fields.codegen (version {GENERATOR_VERSION}), part {part}; key {key}.\n"
        return header + module_ir(functions)


def load_part(field, directory, key: str, part: str) -> dict[str, int]:
    """The addresses of one part's functions, by name: the part's IR read from the cache entry ``directory``
    (generated and written first if missing, stale or corrupt) and compiled."""
    from .native import compile_ir

    with cache.locked(directory):
        text = cache.read(directory, key, part, ".ll")
        if text is None:
            text = generate_ir(field, key, part)
            cache.store(directory, key, text, part, ".ll", generator=GENERATOR_VERSION)
    names = re.findall(r"^define void @(\S+)\(", text, flags=re.MULTILINE)
    prefix = symbol_name(key, part, "")
    with timed(f"llvm: {part}"):
        addresses = compile_ir(text, names)
    return {name[len(prefix):]: address for name, address in addresses.items()}


def compile_integrator():
    """The integrator's compiled module: from this process, or from its own cache entry (compiled there once per
    machine, by the versions of ``integrator_key``); numba's files there are rebuilt if found damaged."""
    if INTEGRATOR_MODULE in sys.modules:
        return sys.modules[INTEGRATOR_MODULE]
    key = integrator_key()
    path = cache.entry(key, "integrator")
    with timed("numba: integrator"), cache.locked(path):
        if cache.read(path, key, "integrator", ".py") is None:
            cache.store(path, key, integrator_source(), "integrator", ".py", generator=GENERATOR_VERSION)
        try:
            return cache.import_entry(path, "integrator", INTEGRATOR_MODULE)
        except Exception as error:
            if not cache.raised_by_numba_cache(error):
                raise
            warnings.warn(f"numba's cache beside {path / 'integrator.py'} was damaged ({error!r}): compiling afresh",
                          RuntimeWarning, stacklevel=2)
            cache.clear_compiled(path)
            return cache.import_entry(path, "integrator", INTEGRATOR_MODULE)


_LOADED: dict[str, object] = {}


def compile_field(field):
    """The compiled field (``compiled_field.CompiledField``): from this process, or from the disk cache, or
    generated now (its core part; the other parts when first asked for)."""
    from .compiled_field import CompiledField

    key = field_key(field)
    if key not in _LOADED:
        _LOADED[key] = CompiledField(field, cache.entry(key), key, compile_integrator())
    return _LOADED[key]
