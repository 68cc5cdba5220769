"""A field's compiled functions, called from Python and handed to the integrator: ``CompiledField``.

Each part of the field's code (``codegen``) is compiled when first used: the core at construction, a column of
f_p when a sensitivity to that parameter is first asked for, D²f[u, w] with the first second variation, the
tensors with the first normal form.  Python calls the functions through the integrator's small compiled
trampolines (``integrator.evaluate``), with no checks per call inside ``evaluators``; the integrator receives
their addresses (``addresses``).
"""
from __future__ import annotations

import numpy as np

from . import codegen
from .tensors import derivative_keys, scatter_indices


class CompiledField:
    """Evaluations of one field by its compiled code (array in, array out), each part compiled at first use."""

    def __init__(self, field, directory, key: str, integrator):
        self.field, self.dim, self.npar = field, field.dim, len(field.parameters)
        self._directory, self._key = directory, key
        self._integrator = integrator
        self._parts: dict[str, dict[str, int]] = {}
        self._addresses: dict[tuple, np.ndarray] = {}
        self._scatter: dict[int, tuple[int, np.ndarray]] = {}
        core = self.part("core")
        self._f, self._jac, self._fj = core["f"], core["jac"], core["fj"]

    def part(self, name: str) -> dict[str, int]:
        """The addresses of one part's functions (``codegen``), compiling it at its first use."""
        if name not in self._parts:
            self._parts[name] = codegen.load_part(self.field, self._directory, self._key, name)
        return self._parts[name]

    def _only(self, name: str) -> int:
        (address,) = self.part(name).values()
        return address

    def addresses(self, sensitivities, direction: bool) -> np.ndarray:
        """The address vector the integrator takes (``integrator.SLOT_F``, ``SLOT_FJ``, ``SLOT_D2``, then a column of f_p for
        each parameter of ``sensitivities``)."""
        request = (tuple(int(k) for k in sensitivities), bool(direction))
        if request not in self._addresses:
            d2 = self._only("d2") if direction else 0
            columns = [self._only(f"fp{k}") for k in request[0]]
            self._addresses[request] = np.array([self._f, self._fj, d2, *columns], dtype=np.int64)
        return self._addresses[request]

    @staticmethod
    def _vector(x, size: int, what: str) -> np.ndarray:
        array = np.ascontiguousarray(x, dtype=float)
        if array.shape != (size,):
            raise ValueError(f"{what} must have shape ({size},), got {array.shape}")
        return array

    def _call(self, address: int, x, p, size: int) -> np.ndarray:
        out = np.empty(size)
        self._integrator.evaluate(address, self._vector(x, self.dim, "x"), self._vector(p, self.npar, "p"), out)
        return out

    def evaluators(self, p):
        """``(rhs(x), jacobian(x))`` at fixed ``p``, calling the compiled functions with no checks per call."""
        p = self._vector(p, self.npar, "p")
        evaluate, f, jac, n = self._integrator.evaluate, self._f, self._jac, self.dim

        def rhs(x):
            out = np.empty(n)
            evaluate(f, x, p, out)
            return out

        def jacobian(x):
            out = np.empty(n * n)
            evaluate(jac, x, p, out)
            return out.reshape(n, n)
        return rhs, jacobian

    def rhs(self, x, p) -> np.ndarray:
        """f(x, p)."""
        return self._call(self._f, x, p, self.dim)

    def jacobian(self, x, p) -> np.ndarray:
        """f_x(x, p), shape (n, n)."""
        return self._call(self._jac, x, p, self.dim * self.dim).reshape(self.dim, self.dim)

    def _indices(self, indices) -> list[int]:
        ks = range(self.npar) if indices is None else [int(k) for k in np.atleast_1d(indices)]
        for k in ks:
            if not 0 <= k < self.npar:
                raise ValueError(f"parameter index {k} outside 0..{self.npar - 1}")
        return list(ks)

    def parameter_jacobian(self, x, p, indices=None) -> np.ndarray:
        """f_p(x, p) for the parameters ``indices`` (default all), shape (n, len(indices))."""
        columns = [self._call(self._only(f"fp{k}"), x, p, self.dim) for k in self._indices(indices)]
        return np.stack(columns, axis=1) if columns else np.empty((self.dim, 0))

    def jacobian_parameter_derivative(self, x, p, indices=None) -> np.ndarray:
        """∂f_x/∂p(x, p) for the parameters ``indices`` (default all), shape (n, n, len(indices))."""
        n = self.dim
        columns = [self._call(self._only(f"jp{k}"), x, p, n * n).reshape(n, n) for k in self._indices(indices)]
        return np.stack(columns, axis=2) if columns else np.empty((n, n, 0))

    def second_form(self, x, p, u, w) -> np.ndarray:
        """``D²f(x, p)[u, w]`` for real vectors."""
        out = np.empty(self.dim)
        self._integrator.evaluate_form(self._only("d2"), self._vector(x, self.dim, "x"),
                                       self._vector(p, self.npar, "p"), self._vector(u, self.dim, "u"),
                                       self._vector(w, self.dim, "w"), out)
        return out

    def derivative(self, x, p, order: int) -> np.ndarray:
        """The k-th derivative tensor, its symmetric entries scattered back, shape (n,) + (n,)·k."""
        if order not in self._scatter:
            keys = derivative_keys(self.dim, order)
            positions = np.array([k for _, k in scatter_indices(self.dim, order, keys)], dtype=np.int64)
            self._scatter[order] = (len(keys), positions)
        count, positions = self._scatter[order]
        values = self._call(self._only(f"tensor{order}"), x, p, count * self.dim).reshape(count, self.dim)
        return values[positions].T.reshape((self.dim,) + (self.dim,) * order)

    def integrate(self, y0, duration, p, sensitivities, monodromy, direction, track, rtol, atol, max_steps):
        """The compiled DOP853 integration of the augmented system (``integrator.integrate``)."""
        return self._integrator.integrate(self.addresses(sensitivities, direction), self.dim, y0, duration, p,
                                          monodromy, direction, track, rtol, atol, max_steps)

    def sample(self, x0, duration, p, count, rtol, atol, max_steps):
        """The states at ``count`` equal intervals of ``duration`` from ``x0``, each interval integrated on its own:
        (states, ok).  (A loop here: compiled into the integrator it would add seconds to its compilation.)"""
        integrate, fields, step = self._integrator.integrate, self.addresses((), False), duration / count
        states = np.empty((count, self.dim))
        x = x0
        for k in range(count):
            states[k] = x
            if k < count - 1:
                x, _, ok, _, _ = integrate(fields, self.dim, x, step, p, False, False, -1, rtol, atol, max_steps)
                if not ok:
                    return states[:k + 1], False
        return states, True
