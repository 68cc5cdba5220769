"""The flow of a vector field with its variational equations: the hot loop of shooting.

``Flow(field).run(x0, T, p, ...)`` integrates ``x' = f(x, p)`` over ``[0, T]``
together with whichever variational blocks are asked for (the monodromy
matrix, sensitivities to any chosen parameters, the first and second
variation along one direction), by the compiled DOP853 integrator that
``codegen`` generates for the field.  Derivatives of the flow therefore come
from variational equations, never from finite differences.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np


class IntegrationError(RuntimeError):
    """The compiled integrator gave up (too many steps, or the step size underflowed)."""


@dataclass(frozen=True)
class FlowResult:
    """What one integration over ``[0, duration]`` returns."""

    x: np.ndarray
    """The state at the end, φ(T; x0)."""
    f: np.ndarray
    """The vector field at the end point."""
    monodromy: np.ndarray | None
    """∂φ/∂x0 (n × n), if asked for."""
    sensitivity: np.ndarray | None
    """∂φ/∂p_k (n × len(sensitivities)), if asked for."""
    z1: np.ndarray | None
    """First variation along ``direction``: φ_x v."""
    z2: np.ndarray | None
    """Second variation along ``direction``: φ_xx[v, v]."""
    energy: float | None
    """∫₀ᵀ |φ_x v|² dt."""
    steps: int
    peak: float | None
    """Largest |x_c| along the way for the tracked component (cubic Hermite estimate)."""
    peak_time: float | None


class Flow:
    """The compiled flow of a ``SymbolicVectorField``."""

    def __init__(self, field):
        self.field = field
        self.compiled = field.compiled
        self.dim = field.dim
        self.npar = len(field.parameters)

    def rhs(self, x, p) -> np.ndarray:
        return self.compiled.rhs(x, p)

    def jacobian(self, x, p) -> np.ndarray:
        return self.compiled.jacobian(x, p)

    def second_form(self, x, p, u, w) -> np.ndarray:
        return self.compiled.second_form(x, p, u, w)

    def run(self, x0, duration: float, p, *, monodromy: bool = False, sensitivities=(), direction=None,
            track: int | None = None, rtol: float = 1e-11, atol: float = 1e-14,
            max_steps: int = 100_000) -> FlowResult:
        """Integrate from ``x0`` over a time ``duration`` ≥ 0 at parameters ``p``.

        ``monodromy`` adds ∂φ/∂x0; ``sensitivities`` (parameter indices) adds
        ∂φ/∂p_k for each; ``direction`` (a vector v) adds φ_x v, φ_xx[v, v]
        and ∫|φ_x v|²; ``track`` (a component index) records the largest
        |x_track| along the way.  Raises ``IntegrationError`` if the
        integrator gives up.
        """
        n = self.dim
        duration = float(duration)
        if not np.isfinite(duration) or duration < 0:
            raise ValueError(f"the integration time must be a finite number ≥ 0, got {duration!r}")
        ks = np.asarray(sensitivities, dtype=np.int64).reshape(-1)
        if ks.size and (ks.min() < 0 or ks.max() >= self.npar):
            raise ValueError(f"sensitivity indices {ks.tolist()} outside 0..{self.npar - 1}")
        x0 = np.asarray(x0, dtype=float)
        if x0.shape != (n,):
            raise ValueError(f"x0 must have shape ({n},), got {x0.shape}")
        nk = ks.size
        with_direction = direction is not None
        size = n + (n * n if monodromy else 0) + n * nk + ((2 * n + 1) if with_direction else 0)
        y = np.zeros(size)
        y[:n] = x0
        offset = n
        if monodromy:
            y[offset:offset + n * n] = np.eye(n).ravel()
            offset += n * n
        offset += n * nk
        if with_direction:
            y[offset:offset + n] = np.asarray(direction, dtype=float)
        component = -1 if track is None else int(track)
        out, steps, ok, peak, peak_time = self.compiled.integrate(
            y, duration, np.asarray(p, dtype=float), ks, bool(monodromy), with_direction, component,
            float(rtol), float(atol), int(max_steps))
        if not ok:
            raise IntegrationError(f"integration over a time {duration:g} from {x0} failed after {steps} "
                                   f"steps (step limit {max_steps} or step-size underflow): the flow is too stiff "
                                   "or blows up there")
        x = out[:n].copy()
        offset = n
        M = None
        if monodromy:
            M = out[offset:offset + n * n].reshape(n, n).copy()
            offset += n * n
        S = out[offset:offset + n * nk].reshape(nk, n).T.copy() if nk else None
        offset += n * nk
        z1 = z2 = energy = None
        if with_direction:
            z1, z2 = out[offset:offset + n].copy(), out[offset + n:offset + 2 * n].copy()
            energy = float(out[offset + 2 * n])
        return FlowResult(x, self.rhs(x, p), M, S, z1, z2, energy, int(steps),
                          float(peak) if track is not None else None,
                          float(peak_time) if track is not None else None)
