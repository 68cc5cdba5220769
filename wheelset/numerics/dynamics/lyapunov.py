"""Lyapunov exponents of a trajectory by Benettin's method (Benettin, Galgani, Giorgilli & Strelcyn 1980).

The exponents λ1 ≥ … ≥ λn are the growth rates of volumes spanned by tangent vectors along the trajectory:
λ1 + … + λk = lim (1/t) log vol_k(Φ(t) Q0), with Φ the state-transition matrix of the variational equation
Φ' = f_x Φ.  Integrating it over intervals of length τ (the compiled flow's ``monodromy``), re-orthonormalising
by QR, Φ_j Q_j = Q_{j+1} R_j, and summing the logarithms of the diagonal of R gives them without overflow:

    λ_i ≈ (1 / (N τ)) Σ_j log ``|(R_j)_ii|``.

The sum of all n exponents is then (1/t) log ``|det Φ(t)|`` = (1/t) ∫ tr f_x dt (Liouville's formula), which a
field with constant divergence (Lorenz's) fixes exactly: a check of the integration.

``separation_exponent`` estimates the largest exponent a second way that shares no code with the first (Benettin,
Galgani & Strelcyn 1976): two trajectories a distance d0 apart, integrated side by side by ODEPACK's LSODA
(``scipy.integrate.odeint``) on the field alone, with no variational equations, the second set back to the
distance d0 along their separation after every interval τ:

    λ1 ≈ (1 / (N τ)) Σ_j log (d_j / d0).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import odeint

from ..core.checks import index, non_negative, positive, vector, whole
from ..core.errors import IntegrationError
from .simulation import simulate

__all__ = ["LyapunovSpectrum", "lyapunov_exponents", "separation_exponent"]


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
    peak: float | None = None
    """The largest ``|x_track|`` along the averaged run, where a component was tracked (else None)."""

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

    @property
    def standard_error(self) -> np.ndarray:
        """The standard error of each exponent by batch means: the run cut at the running estimates' times into
        batches (contiguous, so nearly independent when they are much longer than the motion's correlation time),
        whose means scatter by √(number of batches) times it.  Two runs from different starts estimate the same
        exponent to within a few of their combined standard errors; the drift (about one standard error of the
        whole run) is too small a yardstick for that, which two runs would miss about one time in ten."""
        totals = self.estimates * self.times[:, None]
        # between successive estimates (the first one, one interval in, only starts the count)
        batches = np.diff(totals, axis=0) / np.diff(self.times)[:, None]
        return batches.std(axis=0, ddof=1) / np.sqrt(len(batches))

    def __repr__(self) -> str:
        shown = ", ".join(f"{e:+.4f}" for e in self.exponents)
        return f"LyapunovSpectrum([{shown}] over t = {self.time:g}, drift {self.drift.max():.1e})"


def _schedule(time: float, interval: float, transient: float, estimates: int) -> tuple[int, set]:
    """The number of intervals and which of them record a running estimate (arguments checked)."""
    positive(time, "time", "time units of the field")
    positive(interval, "interval", "time units of the field")
    non_negative(transient, "transient", "time units of the field")
    estimates = whole(estimates, "estimates", minimum=2)
    steps = max(int(np.ceil(time / interval)), estimates)
    return steps, set(np.linspace(1, steps, estimates).round().astype(int))


def lyapunov_exponents(flow, x0, parameters, *, time: float, interval: float = 1.0, transient: float = 0.0,
                       estimates: int = 40, track: int | None = None, rtol: float = 1e-10,
                       atol: float = 1e-12) -> LyapunovSpectrum:
    """All Lyapunov exponents of the trajectory of ``flow`` (a ``Flow``) from ``x0`` at ``parameters``.

    The trajectory first runs for ``transient``; the exponents are then averaged over ``time``, with a QR
    re-orthonormalisation every ``interval`` (short enough that Φ stays well conditioned over it), and
    ``estimates`` running estimates are kept for ``LyapunovSpectrum.drift``.  With ``track`` (a component),
    ``LyapunovSpectrum.peak`` is the largest ``|x_track|`` along the averaged run: whether it stayed bounded.
    """
    steps, keep = _schedule(time, interval, transient, estimates)
    x = vector(x0, flow.dim, "x0")
    if track is not None:
        track = index(track, flow.dim, "track")
    p = np.asarray(parameters, dtype=float)
    if transient:
        x = flow.run(x, transient, p, rtol=rtol, atol=atol, max_steps=10_000_000).x
    Q, sums, peak = np.eye(flow.dim), np.zeros(flow.dim), 0.0
    times, history = [], []
    for j in range(1, steps + 1):
        run = flow.run(x, interval, p, monodromy=True, track=track, rtol=rtol, atol=atol)
        Q, R = np.linalg.qr(run.monodromy @ Q)
        sums += np.log(np.abs(np.diag(R)))
        x = run.x
        if track is not None:
            peak = max(peak, run.peak)
        if j in keep:
            times.append(j * interval)
            history.append(sums / (j * interval))
    return LyapunovSpectrum(np.sort(history[-1])[::-1], np.array(times), np.array(history), interval, transient,
                            None if track is None else peak)


def separation_exponent(field, x0, parameters, *, time: float, interval: float = 0.5, separation: float = 1e-9,
                        transient: float = 0.0, estimates: int = 40, rtol: float = 1e-10,
                        atol: float = 1e-14) -> LyapunovSpectrum:
    """The largest Lyapunov exponent of the trajectory of ``field`` from ``x0``, from the separation of two nearby
    trajectories (module docstring), as a ``LyapunovSpectrum`` of one exponent.

    The second trajectory starts ``separation`` (in the state's units, small enough that the two stay in the
    linear regime over one ``interval``, large enough to stand above the integration error) from the first,
    after ``transient``.  Both are integrated as one system, so that they take the same steps.
    """
    steps, keep = _schedule(time, interval, transient, estimates)
    separation = positive(separation, "separation", "the state's units")
    x = vector(x0, field.dim, "x0")
    p = np.asarray(parameters, dtype=float)
    n = field.dim
    rhs, jacobian = field.evaluators(p)

    def pair(state, t):
        return np.concatenate([rhs(np.ascontiguousarray(state[:n])), rhs(np.ascontiguousarray(state[n:]))])

    def pair_jacobian(state, t):
        both = np.zeros((2 * n, 2 * n))
        both[:n, :n], both[n:, n:] = jacobian(np.ascontiguousarray(state[:n])), jacobian(np.ascontiguousarray(state[n:]))
        return both

    def advance(state, duration):
        y, info = odeint(pair, state, [0.0, duration], Dfun=pair_jacobian, rtol=rtol, atol=atol,
                         full_output=True, mxstep=10_000_000)
        if info["message"] != "Integration successful.":
            raise IntegrationError(f"the separation run failed at parameters {p}: {info['message']}")
        return y[-1]

    if transient:
        x = simulate(field, x, p, transient, samples=2, rtol=rtol, atol=atol).y[:, -1]
    offset = np.zeros(n)
    offset[0] = separation
    state, total, times, history = np.concatenate([x, x + offset]), 0.0, [], []
    for j in range(1, steps + 1):
        state = advance(state, interval)
        apart = state[n:] - state[:n]
        distance = np.linalg.norm(apart)
        total += np.log(distance / separation)
        state[n:] = state[:n] + apart * (separation / distance)
        if j in keep:
            times.append(j * interval)
            history.append([total / (j * interval)])
    return LyapunovSpectrum(np.array(history[-1]), np.array(times), np.array(history), interval, transient)
