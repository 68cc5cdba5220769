"""Compiled flows with variational equations: the hot loop of shooting (generic).

From a ``SymbolicVectorField`` this module generates numba code for ``f``,
``f_x``, ``f_p`` and the second-order form ``D²f[u, w]``, and one adaptive
Dormand–Prince 5(4) integrator of the augmented system

    x'  = f(x, p)                          the orbit
    M'  = f_x M,          M(0) = I         the monodromy (first variation)
    s'  = f_x s + f_pk,   s(0) = 0         sensitivity to parameter k
    z1' = f_x z1,         z1(0) = v        a directional first variation
    z2' = f_x z2 + D²f[z1, z1], z2(0) = 0  its second variation, D²φ[v, v]
    e'  = |z1|²,          e(0) = 0         for L²-normalising eigenfunctions

all integrated together, so the monodromy matrix and the second derivative
of the flow come from the variational equations, not from finite differences.
"""
from __future__ import annotations

import itertools

import numba
import numpy as np
import sympy as sp
from sympy.printing.pycode import pycode

from .vector_field import SymbolicVectorField

# Dormand–Prince 5(4).  The systems are autonomous, so the nodes c_i are not needed,
# and the fifth-order weights are the last row of A (first same as last).
_DP_A = np.array([
    [0, 0, 0, 0, 0, 0],
    [1 / 5, 0, 0, 0, 0, 0],
    [3 / 40, 9 / 40, 0, 0, 0, 0],
    [44 / 45, -56 / 15, 32 / 9, 0, 0, 0],
    [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729, 0, 0],
    [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656, 0],
    [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
])
_DP_E = np.array([71 / 57600, 0, -71 / 16695, 71 / 1920, -17253 / 339200, 22 / 525, -1 / 40])


class IntegrationError(RuntimeError):
    """The compiled integrator gave up (too many steps, or the step size underflowed)."""


def _function_source(name, args, outputs) -> str:
    """Python source of ``name(args..., out)`` writing ``outputs`` (flat list) into ``out``."""
    replacements, reduced = sp.cse(outputs, symbols=sp.numbered_symbols("_c"))
    lines = [f"def {name}({', '.join(args)}, out):"]
    lines += [f"    {sym} = {pycode(expr)}" for sym, expr in replacements]
    lines += [f"    out[{k}] = {pycode(expr)}" for k, expr in enumerate(reduced)]
    return "\n".join(lines)


class CompiledFlow:
    """Numba-compiled ``f`` and its variational equations for one ``SymbolicVectorField``."""

    def __init__(self, field: SymbolicVectorField):
        self.field = field
        n, npar = field.dim, len(field.parameters)
        xs = sp.symbols(f"x_0:{n}")
        ps = sp.symbols(f"p_0:{npar}")
        us = sp.symbols(f"u_0:{n}")
        ws = sp.symbols(f"w_0:{n}")
        subs = dict(zip(field.state, xs)) | dict(zip(field.parameters, ps))
        F = field.expressions.subs(subs, simultaneous=True)
        J = F.jacobian(xs)
        Fp = F.jacobian(ps)
        D2 = [sum(sp.diff(F[i], xs[j], xs[k]) * us[j] * ws[k] for j, k in itertools.product(range(n), repeat=2))
              for i in range(n)]
        unpack = "".join(f"    {s} = x[{i}]\n" for i, s in enumerate(xs)) + \
            "".join(f"    {s} = p[{i}]\n" for i, s in enumerate(ps))
        unpack_uw = "".join(f"    {s} = u[{i}]\n    {t} = w[{i}]\n" for i, (s, t) in enumerate(zip(us, ws)))
        sources = {
            "f": ("x, p", list(F), unpack),
            "jac": ("x, p", list(J), unpack),
            "fp": ("x, p", list(Fp), unpack),
            "d2": ("x, p, u, w", D2, unpack + unpack_uw),
        }
        namespace = {"math": __import__("math")}
        self.functions = {}
        for name, (args, outputs, header) in sources.items():
            source = _function_source(name, args.split(", "), outputs)
            first, rest = source.split("\n", 1)
            exec(first + "\n" + header + rest, namespace)
            self.functions[name] = numba.njit(cache=False, fastmath=False)(namespace[name])
        self.dim, self.npar = n, npar
        self._integrate = _make_integrator(self.functions, n, npar)

    def flow(self, x0, period: float, p, parameter_index: int = 0, direction=None,
             rtol: float = 1e-11, atol: float = 1e-14, max_steps: int = 50_000):
        """Integrate the augmented system over ``[0, period]``.

        Returns a dict with ``x`` (x(T)), ``monodromy``, ``sensitivity`` (∂x(T)/∂p_k),
        ``z1``, ``z2`` (first and second variation along ``direction``), ``energy``
        (∫|z1|² dt), ``f`` (f at x(T)) and ``steps``.
        """
        n = self.dim
        v = np.zeros(n) if direction is None else np.asarray(direction, dtype=float)
        y = np.zeros(n + n * n + 3 * n + 1)
        y[:n] = x0
        y[n:n + n * n] = np.eye(n).ravel()
        y[n + n * n + n:n + n * n + 2 * n] = v
        out, steps, ok = self._integrate(y, float(period), np.asarray(p, dtype=float), int(parameter_index),
                                         float(rtol), float(atol), int(max_steps))
        if not ok:
            raise IntegrationError(f"integration over a time {period:g} from {np.asarray(x0)} failed after {steps} "
                                   f"steps (step limit {max_steps} or step-size underflow): the flow is too stiff "
                                   "or blows up there")
        f_end = np.empty(n)
        self.functions["f"](out[:n], np.asarray(p, dtype=float), f_end)
        k = n + n * n
        return {"x": out[:n], "monodromy": out[n:k].reshape(n, n), "sensitivity": out[k:k + n],
                "z1": out[k + n:k + 2 * n], "z2": out[k + 2 * n:k + 3 * n], "energy": out[-1],
                "f": f_end, "steps": steps}

    def rhs(self, x, p) -> np.ndarray:
        out = np.empty(self.dim)
        self.functions["f"](np.asarray(x, dtype=float), np.asarray(p, dtype=float), out)
        return out

    def jacobian(self, x, p) -> np.ndarray:
        out = np.empty(self.dim * self.dim)
        self.functions["jac"](np.asarray(x, dtype=float), np.asarray(p, dtype=float), out)
        return out.reshape(self.dim, self.dim)

    def second_form(self, x, p, u, w) -> np.ndarray:
        out = np.empty(self.dim)
        self.functions["d2"](np.asarray(x, dtype=float), np.asarray(p, dtype=float),
                             np.asarray(u, dtype=float), np.asarray(w, dtype=float), out)
        return out


def _make_integrator(functions, n, npar):
    f, jac, fp, d2 = functions["f"], functions["jac"], functions["fp"], functions["d2"]
    A, E = _DP_A, _DP_E
    size = n + n * n + 3 * n + 1

    @numba.njit(cache=False)
    def augmented(y, p, k, out, fx, J, Fp, d2v):
        x = y[:n]
        f(x, p, fx)
        jac(x, p, J)
        fp(x, p, Fp)
        out[:n] = fx
        base = n
        for i in range(n):
            for j in range(n):
                acc = 0.0
                for m in range(n):
                    acc += J[i * n + m] * y[base + m * n + j]
                out[base + i * n + j] = acc
        s = base + n * n
        z1 = s + n
        z2 = z1 + n
        d2(x, p, y[z1:z1 + n], y[z1:z1 + n], d2v)
        energy = 0.0
        for i in range(n):
            a_s = Fp[i * npar + k]
            a_1 = 0.0
            a_2 = d2v[i]
            for m in range(n):
                a_s += J[i * n + m] * y[s + m]
                a_1 += J[i * n + m] * y[z1 + m]
                a_2 += J[i * n + m] * y[z2 + m]
            out[s + i] = a_s
            out[z1 + i] = a_1
            out[z2 + i] = a_2
            energy += y[z1 + i] * y[z1 + i]
        out[size - 1] = energy

    @numba.njit(cache=False)
    def integrate(y0, T, p, k, rtol, atol, max_steps):
        y = y0.copy()
        K = np.zeros((7, size))
        tmp = np.empty(size)
        fx = np.empty(n)
        J = np.empty(n * n)
        Fp = np.empty(n * npar)
        d2v = np.empty(n)
        t = 0.0
        h = T / 200.0
        steps = 0
        rejected = 0
        augmented(y, p, k, K[0], fx, J, Fp, d2v)
        while t < T:
            if t + h > T:
                h = T - t
            for stage in range(1, 7):
                for i in range(size):
                    acc = y[i]
                    for j in range(stage):
                        acc += h * A[stage, j] * K[j, i]
                    tmp[i] = acc
                augmented(tmp, p, k, K[stage], fx, J, Fp, d2v)
            err = 0.0
            for i in range(size):
                scale = atol + rtol * max(abs(y[i]), abs(tmp[i]))
                e = 0.0
                for j in range(7):
                    e += h * E[j] * K[j, i]
                err += (e / scale) ** 2
            err = np.sqrt(err / size)
            if err <= 1.0:
                t += h
                y[:] = tmp  # stage 7 of Dormand–Prince is the new solution (FSAL)
                K[0, :] = K[6, :]
                steps += 1
            else:
                # Also NaN: a trial stage that overflowed must count as a
                # rejection and shrink h, or the loop would never end.
                rejected += 1
            factor = 0.9 * err ** -0.2 if err > 0 else (5.0 if err == 0 else 0.2)  # NaN: shrink
            h *= min(5.0, max(0.2, factor))
            if h < 1e-14 * T or steps + rejected > max_steps:
                return y, steps, False
        return y, steps, True

    return integrate
