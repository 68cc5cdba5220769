"""Lyapunov exponents of a trajectory by Benettin's method (Benettin, Galgani, Giorgilli & Strelcyn 1980).

The exponents λ1 ≥ … ≥ λn are the growth rates of volumes spanned by tangent vectors along the trajectory:
λ1 + … + λk = lim (1/t) log vol_k(Φ(t) Q0), with Φ the state-transition matrix of the variational equation
Φ' = f_x Φ.  Integrating it over intervals of length τ (the compiled flow's ``monodromy``), re-orthonormalising
by QR, Φ_j Q_j = Q_{j+1} R_j, and summing the logarithms of the diagonal of R gives them without overflow:

    λ_i ≈ (1 / (N τ)) Σ_j log |(R_j)_ii|.

The sum of all n exponents is then (1/t) log |det Φ(t)| = (1/t) ∫ tr f_x dt, which a field with constant
divergence (Lorenz's) fixes exactly: an independent check of the method.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .checks import non_negative, positive, vector, whole

__all__ = ["LyapunovSpectrum", "lyapunov_exponents"]


@dataclass(frozen=True)
class LyapunovSpectrum:
    """The exponents of one trajectory, with how they settled."""

    exponents: np.ndarray
    """λ1 ≥ … ≥ λn (1/time unit of the field)."""
    times: np.ndarray
    """The times (after the transient) of the running estimates."""
    estimates: np.ndarray
    """The running estimates at ``times`` (one row each)."""
    interval: float
    """τ, the time between re-orthonormalisations."""
    transient: float
    """The time integrated before the exponents were accumulated."""

    @property
    def time(self) -> float:
        """The time over which the exponents were averaged."""
        return float(self.times[-1])

    @property
    def drift(self) -> np.ndarray:
        """How far each running estimate moved over the second half of the run (max − min): a convergence
        measure, to be compared with the margin a verdict needs."""
        late = self.estimates[self.times >= self.times[-1] / 2]
        return late.max(axis=0) - late.min(axis=0)

    def __repr__(self) -> str:
        shown = ", ".join(f"{e:+.4f}" for e in self.exponents)
        return f"LyapunovSpectrum([{shown}] over t = {self.time:g}, drift {self.drift.max():.1e})"


def lyapunov_exponents(flow, x0, parameters, *, time: float, interval: float = 1.0, transient: float = 0.0,
                       estimates: int = 40, rtol: float = 1e-10, atol: float = 1e-12) -> LyapunovSpectrum:
    """All Lyapunov exponents of the trajectory of ``flow`` (a ``Flow``) from ``x0`` at ``parameters``.

    The trajectory first runs for ``transient``; the exponents are then averaged over ``time``, with a QR
    re-orthonormalisation every ``interval`` (short enough that Φ stays well conditioned over it), and
    ``estimates`` running estimates are kept for ``LyapunovSpectrum.drift``.
    """
    time = positive(time, "time", "time units of the field")
    interval = positive(interval, "interval", "time units of the field")
    transient = non_negative(transient, "transient")
    estimates = whole(estimates, "estimates", minimum=2)
    x = vector(x0, flow.dim, "x0")
    p = np.asarray(parameters, dtype=float)
    if transient:
        x = flow.run(x, transient, p, rtol=rtol, atol=atol, max_steps=10_000_000).x
    steps = max(int(np.ceil(time / interval)), estimates)
    keep = set(np.linspace(1, steps, estimates).round().astype(int))
    Q, sums = np.eye(flow.dim), np.zeros(flow.dim)
    times, history = [], []
    for j in range(1, steps + 1):
        run = flow.run(x, interval, p, monodromy=True, rtol=rtol, atol=atol)
        Q, R = np.linalg.qr(run.monodromy @ Q)
        sums += np.log(np.abs(np.diag(R)))
        x = run.x
        if j in keep:
            times.append(j * interval)
            history.append(sums / (j * interval))
    return LyapunovSpectrum(np.sort(history[-1])[::-1], np.array(times), np.array(history), interval, transient)
