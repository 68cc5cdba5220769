"""Periodic orbits by (multiple) shooting, for any smooth autonomous ODE.

A cycle of period T is found as ``m`` points ``X = (x_0, ..., x_{m-1})`` with

    φ(T/m; x_i) − x_{i+1} = 0   (i = 0..m−1, x_m = x_0),
    ⟨f(x_ref), x_0 − x_ref⟩ = 0  (phase condition: x_0 on the hyperplane through x_ref ⟂ the flow).

``Shooting`` evaluates these equations and their Jacobian with respect to
``(X, T)`` and any chosen parameters, from the variational equations of
``flow``.  The linearisation of the boundary condition is general: with the
wrap-around block ``−I`` it is the operator whose kernel is a multiplier +1,
with ``+I`` a multiplier −1 (``cyclic_operator``); the bordered systems of
codimension-2 curves are built on it.  ``m = 1`` is single shooting (the
operator is ``M ∓ I``); more segments keep the Jacobian well conditioned
when the flow expands strongly.  The monodromy is the product of the
segment matrices; its eigenvalues are the Floquet multipliers, one of which
is exactly 1.

**Symmetric cycles.**  If the field is equivariant under a linear involution
``S`` (``f(Sx) = S f(x)``, e.g. ``S = −I`` for an odd field), a cycle with
``x(t + T/2) = S x(t)`` is found from half a period: the last boundary
condition is ``S φ(T/(2m); x_{m−1}) − x_0 = 0``.  Its linearisation is the
half-period map ``H = S Φ(T/2)`` (Φ the state-transition matrix over half a
period), the monodromy is ``M = H²``, and ``H`` itself always has the trivial
eigenvalue +1 (``H f(x_0) = f(x_0)``).  A second +1 of ``H`` is a fold of
symmetric cycles, a −1 a symmetry-breaking pitchfork: both give ``M`` a
second multiplier +1, but only the half-period problem tells them apart
(and it cannot step onto the asymmetric branch that crosses at a pitchfork,
whose cycles are not symmetric).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.errors import ShootingError
from ..fields.flow import Flow, FlowResult

__all__ = ["PeriodicOrbit", "Shooting", "check_symmetry", "monodromy_product", "sorted_multipliers"]


def sorted_multipliers(M: np.ndarray) -> np.ndarray:
    """The eigenvalues of ``M``, largest modulus first."""
    mu = np.linalg.eigvals(M)
    return mu[np.argsort(-np.abs(mu))]


def monodromy_product(segment_monodromies) -> np.ndarray:
    """M_{m−1} ⋯ M_1 M_0: the state-transition matrix over consecutive segments."""
    product = np.eye(len(segment_monodromies[0]))
    for M in segment_monodromies:
        product = M @ product
    return product


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit: its points at the segment starts, period, parameters and multipliers."""

    points: np.ndarray
    period: float
    parameters: np.ndarray
    monodromy: np.ndarray
    multipliers: np.ndarray = field(repr=False)
    segment_monodromies: tuple = field(default=(), repr=False)
    half_map: np.ndarray | None = field(default=None, repr=False)
    """For a symmetric cycle (``Shooting(symmetry=S)``), H = S Φ(T/2), with ``monodromy`` = H²; else None.
    The points then cover half a period."""
    symmetry: np.ndarray | None = field(default=None, repr=False)
    """S, for a symmetric cycle."""

    @property
    def half_multipliers(self) -> np.ndarray | None:
        """The eigenvalues of the half-period map H (one of them the trivial +1), or None."""
        return None if self.half_map is None else sorted_multipliers(self.half_map)

    @property
    def state(self) -> np.ndarray:
        """The point on the phase-condition hyperplane."""
        return self.points[0]

    @property
    def trivial_multiplier_error(self) -> float:
        """``|μ − 1|`` for the multiplier closest to 1 (a check of the computation)."""
        return float(np.min(np.abs(self.multipliers - 1.0)))

    @property
    def nontrivial_multipliers(self) -> np.ndarray:
        """The multipliers without the trivial 1 (the one nearest 1 is set aside)."""
        k = int(np.argmin(np.abs(self.multipliers - 1.0)))
        return np.delete(self.multipliers, k)

    @property
    def stable(self) -> bool:
        """Every nontrivial multiplier strictly inside the unit circle."""
        return bool(np.all(np.abs(self.nontrivial_multipliers) < 1.0))


def check_symmetry(flow: Flow, symmetry, parameters, samples: int = 5, seed: int = 0) -> np.ndarray:
    """The matrix ``S`` of a linear involution under which ``flow``'s field is equivariant at ``parameters``.

    Checked numerically at a few random states (``S² = I``, ``f(Sx) = S f(x)``);
    a ``ValueError`` says which fails.
    """
    S = np.asarray(symmetry, dtype=float)
    n = flow.dim
    if S.shape != (n, n):
        raise ValueError(f"symmetry must be an {n}×{n} matrix, got shape {S.shape}")
    if not np.allclose(S @ S, np.eye(n), atol=1e-12):
        raise ValueError("symmetry must be an involution (S² = I)")
    rng = np.random.default_rng(seed)
    for _ in range(samples):
        x = rng.standard_normal(n) * 1e-3
        f, g = flow.rhs(S @ x, parameters), S @ flow.rhs(x, parameters)
        if np.linalg.norm(f - g) > 1e-9 * max(np.linalg.norm(g), 1e-300):
            raise ValueError(f"the field is not equivariant under the symmetry at these parameters: "
                             f"|f(Sx) − S f(x)| = {np.linalg.norm(f - g):.3g} at x = {x}")
    return S


SEGMENT_GROWTH = 1e5
"""The growth (monodromy's norm) of one segment above which ``Shooting.advice`` suggests more segments."""


class Shooting:
    """The shooting equations of ``flow`` with ``segments`` intervals, integrated to ``rtol``/``atol``.

    With ``symmetry = S`` the segments cover half a period and the last one closes with ``S`` (symmetric cycles,
    module docstring); the caller checks equivariance (``check_symmetry``).
    """

    def __init__(self, flow: Flow, segments: int = 1, rtol: float = 1e-11, atol: float = 1e-14, symmetry=None):
        if int(segments) != segments or segments < 1:
            raise ValueError(f"segments must be a whole number ≥ 1, got {segments!r}")
        self.flow, self.segments, self.rtol, self.atol = flow, int(segments), rtol, atol
        self.symmetry = None if symmetry is None else np.asarray(symmetry, dtype=float)
        # The segments span the whole period, or half of it for a symmetric cycle.
        self.fraction = 1.0 if self.symmetry is None else 0.5

    def span(self, period: float) -> float:
        """The time one segment covers."""
        return period * self.fraction / self.segments

    def _close(self, vector: np.ndarray) -> np.ndarray:
        """The wrap-around map applied to an end point's vector (identity, or S for a symmetric cycle)."""
        return vector if self.symmetry is None else self.symmetry @ vector

    @property
    def dim(self) -> int:
        """The dimension of the state."""
        return self.flow.dim

    def runs(self, points, period: float, p, sensitivities=(), track: int | None = None) -> list[FlowResult]:
        """One variational integration per segment (monodromy and the given parameter sensitivities)."""
        return [self.flow.run(x, self.span(period), p, monodromy=True, sensitivities=sensitivities,
                              track=track, rtol=self.rtol, atol=self.atol) for x in points]

    def system(self, points, period: float, p, free=(), reference=None, track: int | None = None):
        """Residual and Jacobian with respect to ``(X, T, p_free)`` of the shooting equations.

        ``reference`` is the anchor x_ref of the phase condition (default the
        first point itself).  Returns ``(residual, jacobian, runs)``.
        """
        reference = points[0] if reference is None else reference
        runs = self.runs(points, period, p, tuple(free), track)
        residual, jacobian = self.assemble(points, p, runs, len(tuple(free)), reference)
        return residual, jacobian, runs

    def assemble(self, points, p, runs, free: int, reference):
        """The shooting residual and its Jacobian from the segments' integrations.

        Each run needs ``x`` (the segment's end), ``monodromy``, ``f`` (f at the
        end) and, with ``free`` > 0 parameters, ``sensitivity`` (n × free).
        """
        n, m = self.dim, self.segments
        size = n * m + 1
        residual = np.zeros(size)
        jacobian = np.zeros((size, size + free))
        for i, run in enumerate(runs):
            j = (i + 1) % m
            close = self._close if j == 0 else (lambda vector: vector)
            rows = slice(i * n, (i + 1) * n)
            residual[rows] = close(run.x) - points[j]
            jacobian[rows, i * n:(i + 1) * n] += close(run.monodromy)
            jacobian[rows, j * n:(j + 1) * n] -= np.eye(n)
            jacobian[rows, n * m] = close(run.f) * self.fraction / m
            if free:
                jacobian[rows, n * m + 1:] = close(run.sensitivity)
        f_ref = self.flow.rhs(reference, p)
        residual[-1] = f_ref @ (points[0] - reference)
        jacobian[-1, :n] = f_ref
        return residual, jacobian

    def cyclic_operator(self, runs, sign: int = 1) -> np.ndarray:
        """The nm×nm linearisation of the boundary condition: M_i on the diagonal, −I after it.

        ``sign = +1`` closes the cycle with −I (kernel: multiplier +1, for m = 1
        ``M − I``); ``sign = −1`` with +I (kernel: multiplier −1, ``M + I``).  For a symmetric cycle the last
        block is ``S M_{m−1}``: the kernels are those of ``H ∓ I``.
        """
        n, m = self.dim, self.segments
        A = np.zeros((n * m, n * m))
        for i, run in enumerate(runs):
            j = (i + 1) % m
            A[i * n:(i + 1) * n, i * n:(i + 1) * n] += self._close(run.monodromy) if j == 0 else run.monodromy
            wrap = -sign if j == 0 else -1
            A[i * n:(i + 1) * n, j * n:(j + 1) * n] += wrap * np.eye(n)
        return A

    def orbit(self, points, period: float, p, runs=None) -> PeriodicOrbit:
        """The orbit through ``points`` with its monodromy (and half-period map), from ``runs`` or integrated now."""
        runs = self.runs(points, period, p) if runs is None else runs
        segments = tuple(run.monodromy for run in runs)
        product = self._close(monodromy_product(segments))
        H = None if self.symmetry is None else product
        M = product if H is None else H @ H
        return PeriodicOrbit(np.array(points, dtype=float), float(period), np.array(p, dtype=float), M,
                             sorted_multipliers(M), segments, H, self.symmetry)

    def advice(self, orbit: PeriodicOrbit) -> str | None:
        """More segments, if one segment of ``orbit`` amplifies perturbations by more than ``SEGMENT_GROWTH``.

        The multipliers are the eigenvalues of a product of the segments' monodromies; when one factor is
        strongly non-normal and large, they lose accuracy, and a step control that watches them shrinks the
        step.  The advice is the number of segments that, were the growth spread evenly over the period, would
        bring each one's below the square root of ``SEGMENT_GROWTH``.
        """
        growth = max((np.linalg.norm(M, 2) for M in orbit.segment_monodromies), default=0.0)
        if growth <= SEGMENT_GROWTH:
            return None
        segments = self.segments * int(np.ceil(2 * np.log(growth) / np.log(SEGMENT_GROWTH)))
        return (f"one shooting segment of the last cycle amplifies perturbations by {growth:.2g} (its monodromy's "
                f"norm), which makes the multipliers inaccurate and the steps short; more segments, "
                f"Shooting(flow, {segments}), keep each one's growth small")

    def initial_points(self, x0, period: float, p) -> np.ndarray:
        """Points at the segment starts, by integrating from ``x0``."""
        points = [np.asarray(x0, dtype=float)]
        for _ in range(self.segments - 1):
            points.append(self.flow.run(points[-1], self.span(period), p, rtol=self.rtol, atol=self.atol).x)
        return np.array(points)

    def amplitude(self, points, period: float, p, runs, component: int) -> float:
        """max ``|x_component|`` along the orbit, from the peaks the integrator tracked in ``runs``.

        The tracked peak is a cubic Hermite estimate; it is refined by
        integrating to its time and taking one Newton step on
        ``d x_c/dt = f_c = 0`` (the maximum of the local quadratic).
        """
        if self.symmetry is not None and not np.allclose(np.abs(self.symmetry[component]), np.eye(self.dim)[component]):
            raise ValueError(f"the symmetry mixes component {component} with others: the amplitude over the other half "
                             "period is not that over the computed half")
        k = int(np.argmax([run.peak for run in runs]))
        run = runs[k]
        x = self.flow.run(points[k], run.peak_time, p, rtol=self.rtol, atol=self.atol).x
        f = self.flow.rhs(x, p)
        acceleration = (self.flow.jacobian(x, p) @ f)[component]
        if acceleration == 0.0 or abs(f[component]) > abs(acceleration) * period:
            return float(max(run.peak, abs(x[component])))
        return float(abs(x[component] - 0.5 * f[component] ** 2 / acceleration))

    def correct(self, x0, period: float, p, tol: float = 1e-10, max_iterations: int = 20) -> PeriodicOrbit:
        """Newton on ``(X, T)`` at fixed parameters, from a guess ``x0`` and ``period``."""
        p = np.asarray(p, dtype=float)
        points = self.initial_points(x0, period, p)
        reference = points[0].copy()
        scale = max(np.abs(points).max(), 1e-300)
        history, steps = [], []
        for _ in range(max_iterations):
            residual, jacobian, runs = self.system(points, period, p, (), reference)
            history.append(float(np.linalg.norm(residual)))
            step = np.linalg.lstsq(jacobian, -residual, rcond=None)[0]
            points = points + step[:-1].reshape(points.shape)
            period = period + step[-1]
            steps.append(float(np.linalg.norm(step[:-1])))
            if not np.isfinite(period) or period <= 0:
                raise ShootingError(f"Newton drove the period to {period:g}; residual norms "
                                    f"{['%.2e' % r for r in history]}")
            if np.linalg.norm(step[:-1]) <= tol * scale and abs(step[-1]) <= tol * period:
                if np.linalg.norm(self.flow.rhs(points[0], p)) <= 1e-10 * max(1.0, np.linalg.norm(points[0])):
                    raise ShootingError(f"Newton converged to an equilibrium at {points[0]}, not to a cycle; "
                                        "start from a larger or better-placed guess")
                return self.orbit(points, period, p)
        if min(history) <= 1e-12 * scale:
            raise ShootingError(
                f"Newton's steps did not shrink below {tol:g} of the state's size ({scale:.3g}) in {max_iterations} "
                f"iterations at parameters {p}, while the residual reached rounding level (smallest "
                f"{min(history):.2e}; last steps {['%.2e' % d for d in steps[-3:]]}): the equations are nearly "
                "singular, not unsolved. At a fixed parameter a cycle is ill-determined near a Hopf point or a "
                "fold of cycles: start farther from it (a larger amplitude) or continue with the parameter free")
        raise ShootingError(f"no convergence in {max_iterations} Newton steps at parameters {p}; "
                            f"residual norms {['%.2e' % r for r in history]}")
