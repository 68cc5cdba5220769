"""The flow of a vector field with its variational equations: the hot loop of shooting.

``Flow(field).run(x0, T, p, ...)`` integrates ``x' = f(x, p)`` over ``[0, T]``
together with whichever variational blocks are asked for (the monodromy
matrix, sensitivities to any chosen parameters, the first and second
variation along one direction), by the compiled integrator that ``codegen``
generates for the field (``integrator``: Dormand–Prince 8(5,3)).
Derivatives of the flow therefore come from variational equations, never
from finite differences.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..core.checks import non_negative, vector
from ..core.errors import IntegrationError

__all__ = ["Flow", "FlowResult"]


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
    """``∫₀ᵀ |φ_x v|² dt``."""
    steps: int
    """Accepted steps of the integrator."""
    peak: float | None
    """Largest ``|x_c|`` along the way for the tracked component (cubic Hermite estimate)."""
    peak_time: float | None
    """When the peak was reached."""


class _Layout:
    """Where each block of the augmented state starts, for n states, k sensitivities and the chosen blocks.

    Made once per combination (``_layout``): the flow's hot loop reuses it, with its identity block.
    """

    def __init__(self, n: int, monodromy: bool, sensitivities: int, direction: bool):
        self.n, self.monodromy, self.sensitivities, self.direction = n, monodromy, sensitivities, direction
        self.size = n * (1 + n * monodromy + sensitivities) + (2 * n + 1) * direction
        self.template = np.zeros(self.size)
        if monodromy:
            self.template[n:n + n * n] = np.eye(n).ravel()

    def initial(self, x0, direction) -> np.ndarray:
        """The augmented state at t = 0: x0, the identity for the monodromy, zero sensitivities, the direction."""
        n, y = self.n, self.template.copy()
        y[:n] = x0
        if self.direction:
            offset = n + n * n * self.monodromy + n * self.sensitivities
            y[offset:offset + n] = direction
        return y

    def split(self, y):
        """(x, monodromy, sensitivity, z1, z2, energy) of an augmented state."""
        n, offset = self.n, self.n
        M = S = z1 = z2 = energy = None
        if self.monodromy:
            M = y[offset:offset + n * n].reshape(n, n).copy()
            offset += n * n
        if self.sensitivities:
            S = y[offset:offset + n * self.sensitivities].reshape(self.sensitivities, n).T.copy()
            offset += n * self.sensitivities
        if self.direction:
            z1, z2 = y[offset:offset + n].copy(), y[offset + n:offset + 2 * n].copy()
            energy = float(y[offset + 2 * n])
        return y[:n].copy(), M, S, z1, z2, energy


@lru_cache(maxsize=None)
def _layout(n: int, monodromy: bool, sensitivities: int, direction: bool) -> _Layout:
    return _Layout(n, monodromy, sensitivities, direction)


class Flow:
    """The compiled flow of a ``SymbolicVectorField``.

    ``integrations`` and ``steps`` count what it has done (for the counters of a continuation).
    """

    def __init__(self, field):
        self.field = field
        self.compiled = field.compiled
        self.dim = field.dim
        self.npar = len(field.parameters)
        self.integrations = 0
        self.steps = 0

    def rhs(self, x, p) -> np.ndarray:
        """``f(x, p)``."""
        return self.compiled.rhs(x, p)

    def jacobian(self, x, p) -> np.ndarray:
        """``f_x(x, p)``."""
        return self.compiled.jacobian(x, p)

    def second_form(self, x, p, u, w) -> np.ndarray:
        """``D²f(x, p)[u, w]`` for real vectors."""
        return self.compiled.second_form(x, p, u, w)

    def run(self, x0, duration: float, p, *, monodromy: bool = False, sensitivities=(), direction=None,
            track: int | None = None, rtol: float = 1e-11, atol: float = 1e-14,
            max_steps: int = 100_000) -> FlowResult:
        """Integrate from ``x0`` over a time ``duration`` ≥ 0 at parameters ``p``.

        ``monodromy`` adds ∂φ/∂x0; ``sensitivities`` (parameter indices) adds
        ∂φ/∂p_k for each; ``direction`` (a vector v) adds φ_x v, φ_xx[v, v]
        and ∫|φ_x v|²; ``track`` (a component index) records the largest
        ``|x_track|`` along the way.  Raises ``IntegrationError`` if the
        integrator gives up.
        """
        duration = non_negative(duration, "the integration time (duration)")
        ks = np.asarray(sensitivities, dtype=np.int64).reshape(-1)
        if ks.size and (ks.min() < 0 or ks.max() >= self.npar):
            raise ValueError(f"sensitivity indices {ks.tolist()} outside 0..{self.npar - 1}")
        x0 = vector(x0, self.dim, "x0")
        layout = _layout(self.dim, bool(monodromy), int(ks.size), direction is not None)
        start = layout.initial(x0, None if direction is None else np.asarray(direction, dtype=float))
        out, steps, ok, peak, peak_time = self.compiled.integrate(
            start, duration, np.asarray(p, dtype=float), ks, layout.monodromy, layout.direction,
            -1 if track is None else int(track), float(rtol), float(atol), int(max_steps))
        self.integrations += 1
        self.steps += int(steps)
        if not ok:
            raise IntegrationError(f"integration over a time {duration:g} from {x0} failed after {steps} "
                                   f"steps (step limit {max_steps} or step-size underflow): the flow is too stiff "
                                   "or blows up there")
        x, M, S, z1, z2, energy = layout.split(out)
        tracked = track is not None
        return FlowResult(x, self.rhs(x, p), M, S, z1, z2, energy, int(steps),
                          float(peak) if tracked else None, float(peak_time) if tracked else None)

    def sample(self, x0, duration: float, p, count: int, *, rtol: float = 1e-11, atol: float = 1e-14,
               max_steps: int = 100_000) -> np.ndarray:
        """The states at times ``k · duration / count``, k = 0 … count − 1, of the orbit from ``x0``, shape
        ``(count, n)``: each interval integrated as ``run`` integrates it, in one compiled call.  Raises
        ``IntegrationError`` if the integrator gives up."""
        duration = non_negative(duration, "the integration time (duration)")
        if int(count) < 1:
            raise ValueError(f"count (the number of samples) must be at least 1, got {count}")
        x0 = vector(x0, self.dim, "x0")
        states, ok = self.compiled.sample(x0, duration, np.asarray(p, dtype=float), int(count), float(rtol),
                                          float(atol), int(max_steps))
        self.integrations += int(count) - 1
        if not ok:
            raise IntegrationError(f"sampling the orbit from {x0} over a time {duration:g} failed at sample "
                                   f"{len(states)} (step limit {max_steps} or step-size underflow)")
        return states
