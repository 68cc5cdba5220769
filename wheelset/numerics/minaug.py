"""Curves of folds, flips and tori of cycles in two parameters: minimally augmented shooting systems.

The unknowns are ``u = (X, T, p_a, p_b)`` (and ``κ = cos θ`` for a torus
curve); the equations are the shooting equations of ``shooting`` with their
phase condition, plus the singularity of a bordered matrix:

* **fold (LPC)**: ``A`` is the *full* square shooting Jacobian ∂(residual,
  phase)/∂(X, T), with its period column and phase row.  ``M − I`` alone is
  singular all along a branch of cycles (the trivial multiplier), and at a
  fold the multiplier 1 becomes a Jordan block; ``A`` is singular exactly at
  the fold.
* **flip (PD)**: ``A`` is the cyclic operator with the wrap-around ``+I``
  (``M + I`` for one segment): singular when a multiplier is −1.
* **torus (NS)**: ``A = M² − 2κM + I`` with ``M`` the monodromy: singular when
  ``e^{±iθ}`` (κ = cos θ) are multipliers; its kernel is two-dimensional, so
  it is bordered twice and two entries of the 2×2 ``Σ`` are set to zero.

With bordering vectors ``b, c`` (updated to the current null vectors after
each accepted point),

    [A  b] [v]   [0]          [Aᵀ c] [w]   [0]
    [cᵀ 0] [σ] = [1],         [bᵀ 0] [σ] = [1],

and σ = 0 is the defining equation, ``σ_u = −wᵀ A_u v``.  ``A_u v`` needs the
second derivatives of the flow, ``∂(M_i v_i)/∂(x_i, T, p)``; they come
exactly from the variational equations of the tangent field
``(x, z)' = (f, f_x z)`` started at ``(x_i, v_i)``, integrated once per segment
and Newton iteration (``field.tangent_field``).  The direction ``v_i`` is the
previous iterate's null vector, so the derivative is exact to first order in
the Newton step and the iteration stays superlinear.

These are the models of BifurcationKit.jl (``MinAugFold``, ``MinAugPD``,
``MinAugNS`` on shooting) and MATCONT's LPC/PD/NS curves, written for
shooting; the loop is ``palc``'s, unchanged.

Codimension-2 points and their test functions (events below):

* on a fold curve: the cusp of cycles CPC (the LPC coefficient b through 0;
  its coefficient c of ``dξ/dt = cξ³``, see ``periodic_normal_form``), the
  fold–flip LPPD (``det(M + I)``), the 1:1 resonance R1 (``⟨w, v⟩``: the
  zero of A becomes defective, multiplier 1 of algebraic multiplicity 3)
  and the fold–Neimark–Sacker LPNS (a complex pair of multipliers on the
  unit circle);
* on a flip curve: LPPD (the full shooting Jacobian singular: a multiplier
  +1 besides the trivial one), the generalised flip GPD (the PD coefficient
  through 0), the 1:2 resonance R2 (``⟨w, v⟩`` of the flip system) and PDNS;
* on a torus curve: R1 (κ → 1), R2 (κ → −1), LPNS and PDNS;
* on every curve: turning points (TP) in each free parameter.

The coefficients reported are those of ``periodic_normal_form``: b and c are
invariant (the period fixes the scale of ξ), the PD coefficient is given with
``∫₀¹|v|²dτ = 1``; MATCONT prints b and c the same way (its ``nf_CPC`` as
published pairs B with a stale vector, so a CPC value printed by it may
differ), but multiplies its PD value by a factor that depends on the
coordinates (see ``periodic_normal_form``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from . import events as ev
from .cycles import arclength_weights
from .flow import Flow, IntegrationError
from .palc import ContinuationSettings, CorrectorFailure, continuation, correct, weighted_norm
from .periodic_normal_form import NormalFormError, cusp_coefficient, flip_coefficients, fold_coefficient
from .problem import ContinuationProblem, Evaluation
from .results import Branch, CurvePoint, SpecialCurvePoint
from .shooting import PeriodicOrbit, Shooting, sorted_multipliers

KINDS = ("LPC", "PD", "NS")


class CurveError(RuntimeError):
    """A curve of bifurcations could not start: says where, and what was tried."""


def bordered_solve(A: np.ndarray, b: np.ndarray, c: np.ndarray):
    """``(v, σ, w)`` of the bordered systems above; ``b, c`` may be matrices (several borders)."""
    b2, c2 = np.atleast_2d(b.T).T, np.atleast_2d(c.T).T
    k = b2.shape[1]
    size = A.shape[0]
    bordered = np.zeros((size + k, size + k))
    bordered[:size, :size] = A
    bordered[:size, size:] = b2
    bordered[size:, :size] = c2.T
    rhs = np.zeros((size + k, k))
    rhs[size:] = np.eye(k)
    right = np.linalg.solve(bordered, rhs)
    left = np.linalg.solve(bordered.T, rhs)
    if k == 1:
        return right[:size, 0], float(right[size, 0]), left[:size, 0]
    return right[:size], right[size:], left[:size]


def null_vectors(A: np.ndarray, count: int = 1):
    """Right and left singular vectors of the ``count`` smallest singular values (initial borders)."""
    U, _, Vh = np.linalg.svd(A)
    return Vh[-count:].T.squeeze(), U[:, -count:].squeeze()


@dataclass
class SegmentData:
    """What the tangent-field integration of one segment gives."""

    x: np.ndarray
    """φ_i = φ(T/m; x_i), the segment's end."""
    f: np.ndarray
    """f(φ_i)."""
    monodromy: np.ndarray
    """M_i = ∂φ_i/∂x_i."""
    sensitivity: np.ndarray
    """∂φ_i/∂(p_a, p_b)."""
    direction: np.ndarray
    """The direction d_i the tangent field started with."""
    image: np.ndarray
    """M_i d_i."""
    image_x: np.ndarray
    """∂(M_i d_i)/∂x_i."""
    image_p: np.ndarray
    """∂(M_i d_i)/∂(p_a, p_b)."""
    jacobian_end: np.ndarray
    """f_x(φ_i)."""
    parameter_jacobian_end: np.ndarray
    """f_p(φ_i) for (p_a, p_b)."""
    peak: float
    peak_time: float


@dataclass
class CurveData:
    """One evaluation of a curve problem."""

    points: np.ndarray
    period: float
    parameters: np.ndarray
    segments: list
    operator: np.ndarray
    v: np.ndarray
    w: np.ndarray
    sigma: object
    extra: float | None = None
    shooting_jacobian: np.ndarray = field(default=None, repr=False)

    @cached_property
    def orbit(self) -> PeriodicOrbit:
        M = np.eye(len(self.points[0]))
        for segment in self.segments:
            M = segment.monodromy @ M
        return PeriodicOrbit(np.array(self.points), self.period, np.array(self.parameters), M, sorted_multipliers(M),
                             tuple(s.monodromy for s in self.segments))


CRITICAL_MULTIPLIERS = {"LPC": (1.0, 1.0), "PD": (1.0, -1.0)}
"""The multipliers a fold or a flip curve pins, the trivial 1 included."""
CRITICAL = {**{kind: len(pinned) for kind, pinned in CRITICAL_MULTIPLIERS.items()}, "NS": 3}
"""How many multipliers lie on the unit circle along each curve (a torus curve: 1 and the pair e^{±iθ})."""


class CurveProblem(ContinuationProblem):
    """A curve of one kind of bifurcation of cycles (``kind`` in ``KINDS``) in the parameters ``free``."""

    def __init__(self, kind: str, shooting: Shooting, parameters, free: tuple[int, int], *, state_scale,
                 period_scale: float, parameter_scales, amplitude_component: int = 0, label=None):
        if kind not in KINDS:
            raise ValueError(f"kind must be one of {KINDS}, got {kind!r}")
        self.kind, self.shooting, self.flow = kind, shooting, shooting.flow
        self.tangent_flow = Flow(self.flow.field.tangent_field())
        self.base = np.array(parameters, dtype=float)
        self.indices = tuple(int(i) for i in free)
        n, m = shooting.dim, shooting.segments
        self.n, self.m = n, m
        weights = arclength_weights(n, m, state_scale, period_scale, 1.0)[:-1]
        scales = np.asarray(parameter_scales, dtype=float)
        self.weights = np.concatenate([weights, 1 / scales ** 2] + ([[1.0]] if kind == "NS" else []))
        self.free = (n * m + 1, n * m + 2)
        self.state_scale = np.sqrt(1 / weights[:n])
        self.amplitude_component = int(amplitude_component)
        self.label = label
        self.reference = None
        self.directions = None
        self.borders = None
        self.pair = ((0, 0), (1, 1))

    # --- unknowns -------------------------------------------------------------------------
    def pack(self, orbit: PeriodicOrbit, extra: float | None = None) -> np.ndarray:
        u = [orbit.points.ravel(), [orbit.period], orbit.parameters[list(self.indices)]]
        return np.concatenate(u + ([[extra]] if self.kind == "NS" else []))

    def unpack(self, u):
        n, m = self.n, self.m
        p = self.base.copy()
        p[list(self.indices)] = u[n * m + 1:n * m + 3]
        extra = float(u[n * m + 3]) if self.kind == "NS" else None
        return u[:n * m].reshape(m, n), float(u[n * m]), p, extra

    # --- the pieces of one evaluation ----------------------------------------------------------
    def _segments(self, points, period, p, directions) -> list[SegmentData]:
        n, m = self.n, self.m
        out = []
        for x, d in zip(points, directions):
            run = self.tangent_flow.run(np.concatenate([x, d]), period / m, p, monodromy=True,
                                        sensitivities=self.indices, track=self.amplitude_component,
                                        rtol=self.shooting.rtol, atol=self.shooting.atol)
            end = run.x[:n]
            out.append(SegmentData(end, run.f[:n], run.monodromy[:n, :n], run.sensitivity[:n], d, run.x[n:],
                                   run.monodromy[n:, :n], run.sensitivity[n:], self.flow.jacobian(end, p),
                                   self.flow.compiled.parameter_jacobian(end, p, self.indices), run.peak,
                                   run.peak_time))
        return out

    def _gradient(self, segments, w_blocks, v_blocks, period_weight: float = 0.0):
        """Gradient w.r.t. (X, T, p_a, p_b) of Σ_i w_iᵀ M_i v_i + (period_weight/m) Σ_i w_iᵀ f(φ_i).

        The segments were integrated along directions ``d_i`` (the previous
        iterate's null vector, see the module docstring); ``v`` is the current
        one, and its projection ``v ≈ α d`` carries the scale (the bordered
        solve normalises v by ⟨c, v⟩ = 1, not by |v|).
        """
        n, m = self.n, self.m
        d = np.array([s.direction for s in segments]).ravel()
        alpha = float(d @ np.ravel(v_blocks) / (d @ d))
        g = np.zeros(n * m + 3)
        for i, (s, w) in enumerate(zip(segments, w_blocks)):
            g[i * n:(i + 1) * n] = alpha * (w @ s.image_x) + (period_weight / m) * (w @ s.jacobian_end @ s.monodromy)
            g[n * m] += (alpha * (w @ s.jacobian_end @ s.image)
                         + (period_weight / m) * (w @ s.jacobian_end @ s.f)) / m
            g[n * m + 1:] += alpha * (w @ s.image_p) + (period_weight / m) * (w @ (s.jacobian_end @ s.sensitivity
                                                                                 + s.parameter_jacobian_end))
        return g

    @staticmethod
    def full_operator(jacobian_shooting: np.ndarray) -> np.ndarray:
        """The square fold operator: the shooting Jacobian w.r.t. (X, T) (its first nm + 1 columns)."""
        return jacobian_shooting[:, :jacobian_shooting.shape[0]]

    # --- the interface of palc ----------------------------------------------------------------
    def evaluate(self, u) -> Evaluation:
        points, period, p, extra = self.unpack(u)
        if not np.isfinite(period) or period <= 0:
            raise CorrectorFailure(f"the period went to {period:g}")
        if self.reference is None:
            self.reference = points[0].copy()
        try:
            segments = self._segments(points, period, p, self.directions)
        except IntegrationError as err:
            raise CorrectorFailure(f"the flow could not be integrated there: {err}") from err
        residual, jacobian = self.shooting.assemble(points, p, segments, 2, self.reference)
        n, m = self.n, self.m
        if self.kind == "LPC":
            A = self.full_operator(jacobian)
            v, sigma, w = bordered_solve(A, *self.borders)
            # A v picks the segments' M_i v_i and the period column f(φ_i)/m; the phase row is fixed.
            rows = [-self._gradient(segments, w[:n * m].reshape(m, n), v[:n * m], period_weight=v[n * m])]
            values = [sigma]
        elif self.kind == "PD":
            A = self.shooting.cyclic_operator(segments, -1)
            v, sigma, w = bordered_solve(A, *self.borders)
            grad = -self._gradient(segments, w.reshape(m, n), v)
            rows, values = [grad], [sigma]
        else:
            rows, values, A, v, sigma, w = self._torus_rows(points, period, p, segments, extra)
        full_residual = np.concatenate([residual, values])
        full_jacobian = np.vstack([np.hstack([jacobian, np.zeros((jacobian.shape[0], len(u) - jacobian.shape[1]))])]
                                  + [np.atleast_2d(r) for r in rows])
        data = CurveData(points, period, p, segments, A, v, w, sigma, extra, jacobian)
        return Evaluation(np.array(u, dtype=float), full_residual, full_jacobian, data)

    def deflation(self, p) -> np.ndarray:
        """ĉ with ĉᵀf(x_ref) = 1: M̂ = M − f(φ_end) ĉᵀ moves the trivial multiplier 1 to 0 and keeps the others
        (Wielandt deflation), so that at κ = 1 (R1) only the critical pair makes M̂² − 2κM̂ + I singular."""
        normal = self.flow.rhs(self.reference, p)
        return normal / (normal @ normal)

    def _torus_rows(self, points, period, p, segments, kappa):
        """Rows (σ_{ij}, its gradient) of the NS system ``M̂² − 2κM̂ + I``, doubly bordered."""
        n, m = self.n, self.m
        M = np.eye(n)
        for s in segments:
            M = s.monodromy @ M
        c = self.deflation(p)
        M = M - np.outer(segments[-1].f, c)
        A = M @ M - 2 * kappa * M + np.eye(n)
        V, S, W = bordered_solve(A, *self.borders)
        # d(A y) = dM̂[M̂ y] + M̂ dM̂[y] − 2κ dM̂[y], each dM̂[·] by the tangent field from that direction.
        rows, values = [], []
        for (i, j) in self.pair:
            wi, vj = W[:, i], V[:, j]
            grad = np.zeros(n * m + 4)
            for y, weight in ((M @ vj, wi), (vj, M.T @ wi - 2 * kappa * wi)):
                grad[:n * m + 3] += self._product_gradient(points, period, p, segments, y, weight, c)
            grad[-1] = -2 * wi @ M @ vj
            rows.append(-grad)
            values.append(S[i, j])
        return rows, values, A, V, S, W

    def _product_gradient(self, points, period, p, segments, y, w, c):
        """Gradient w.r.t. (X, T, p_a, p_b) of wᵀ M̂(u) y, M̂ = M_{m−1}⋯M_0 − f(φ_end)ĉᵀ, from the tangent field
        along y's images (and, for the deflation, the end point's own variation)."""
        n, m = self.n, self.m
        g = np.zeros(n * m + 3)
        last = segments[-1]
        # −(ĉᵀy) wᵀ d f(φ_end), with dφ_end = M_{m−1} dx_{m−1} + f_end dT/m + s_{m−1} dp.
        row = -(c @ y) * (w @ last.jacobian_end)
        g[(m - 1) * n:m * n] += row @ last.monodromy
        g[n * m] += row @ last.f / m
        g[n * m + 1:] += row @ last.sensitivity
        images = [y]
        for s in segments[:-1]:
            images.append(s.monodromy @ images[-1])
        lefts = [w]
        for s in reversed(segments[1:]):
            lefts.append(s.monodromy.T @ lefts[-1])
        lefts = lefts[::-1]
        for i, (s, d, left) in enumerate(zip(segments, images, lefts)):
            run = self.tangent_flow.run(np.concatenate([points[i], d]), period / m, p, monodromy=True,
                                        sensitivities=self.indices, rtol=self.shooting.rtol, atol=self.shooting.atol)
            g[i * n:(i + 1) * n] = left @ run.monodromy[n:, :n]
            g[n * m] += left @ s.jacobian_end @ run.x[n:] / m
            g[n * m + 1:] += left @ run.sensitivity[n:]
        return g

    def residual_norm(self, residual) -> float:
        n, m = self.n, self.m
        scaled = residual[:n * m] / np.tile(self.state_scale, m)
        return float(np.linalg.norm(np.concatenate([scaled, residual[n * m:]])))

    def accept(self, u, evaluation) -> None:
        self.reference = self.unpack(u)[0][0].copy()
        self.set_borders(evaluation.data)

    def set_borders(self, data: CurveData) -> None:
        """Borders and integration directions from the current null vectors (normalised)."""
        n, m = self.n, self.m
        v, w = np.asarray(data.v), np.asarray(data.w)
        v = v / np.linalg.norm(v, axis=0)
        w = w / np.linalg.norm(w, axis=0)
        self.borders = (v, w)
        if self.kind == "NS":
            self.directions = np.zeros((m, n))
        else:
            self.directions = v[:n * m].reshape(m, n).copy()

    def start(self, orbit: PeriodicOrbit, extra: float | None = None) -> Evaluation:
        """Initial borders from the singular vectors of the operator at ``orbit``; the evaluation there."""
        n, m = self.n, self.m
        self.reference = orbit.state.copy()
        shooting = self.shooting
        runs = shooting.runs(orbit.points, orbit.period, orbit.parameters)
        if self.kind == "LPC":
            _, jacobian, _ = shooting.system(orbit.points, orbit.period, orbit.parameters, (), self.reference)
            A = jacobian
            count = 1
        elif self.kind == "PD":
            A = shooting.cyclic_operator(runs, -1)
            count = 1
        else:
            M = orbit.monodromy
            M = M - np.outer(self.flow.rhs(orbit.state, orbit.parameters), self.deflation(orbit.parameters))
            A = M @ M - 2 * extra * M + np.eye(n)
            count = 2
        right, left = null_vectors(A, count)
        self.borders = (right, left)
        self.directions = (right[:n * m].reshape(m, n).copy() if self.kind != "NS" else np.zeros((m, n)))
        u = self.pack(orbit, extra)
        if self.kind == "NS":
            self.pair = self._best_pair(u)
        return self.evaluate(u)

    def _best_pair(self, u):
        """The two entries of Σ whose gradients are the best conditioned pair (MATCONT's choice)."""
        best, chosen = -1.0, ((0, 0), (1, 1))
        candidates = [(0, 0), (0, 1), (1, 0), (1, 1)]
        for a in range(4):
            for b in range(a + 1, 4):
                self.pair = (candidates[a], candidates[b])
                rows = np.array(self.evaluate(u).jacobian[-2:])
                s = np.linalg.svd(rows, compute_uv=False)
                if s[-1] / s[0] > best:
                    best, chosen = s[-1] / s[0], self.pair
        return chosen

    def orbit(self, evaluation) -> PeriodicOrbit:
        return evaluation.data.orbit

    def _point(self, evaluation, u) -> dict:
        points, period, p, extra = self.unpack(u)
        computed = evaluation.data.orbit
        orbit = PeriodicOrbit(points.copy(), period, p, computed.monodromy, computed.multipliers,
                              computed.segment_monodromies)
        amplitude = self.shooting.amplitude(points, period, p, evaluation.data.segments, self.amplitude_component)
        return dict(free=p[list(self.indices)].copy(), period=period, amplitude=amplitude,
                    multipliers=orbit.multipliers, orbit=orbit, extra=extra, critical=CRITICAL[self.kind])

    def point(self, evaluation, u) -> CurvePoint:
        return CurvePoint(**self._point(evaluation, u))

    def special_point(self, kind, located, coefficient, invariant, message) -> SpecialCurvePoint:
        return SpecialCurvePoint(**self._point(located.state.evaluation, located.state.u), kind=kind,
                                 coefficient=coefficient, coefficient_invariant=invariant,
                                 converged=located.converged, bracket=tuple(located.bracket), message=message)

    def describe(self, u) -> str:
        if self.label is not None:
            return self.label(u)
        return ", ".join(f"{x:.6g}" for x in self.free_values(u))


# --- events of codimension 2 --------------------------------------------------------------------

class TurningPoint(ev.Event):
    """TP: the curve turns in one of its free parameters (its tangent component changes sign)."""

    kind = "TP"

    def __init__(self, which: int):
        self.which = which

    def value(self, problem, state) -> float:
        return float(state.tangent[problem.free[self.which]])

    def special_point(self, problem, located):
        point = super().special_point(problem, located)
        return SpecialCurvePoint(**{**point.__dict__, "turning": self.which})


class Cusp(ev.Event):
    """CPC on a fold curve: the LPC coefficient b changes sign."""

    kind = "CPC"

    def value(self, problem, state) -> float:
        try:
            return fold_coefficient(problem.flow, problem.orbit(state.evaluation))
        except (NormalFormError, np.linalg.LinAlgError, RuntimeError):
            return np.nan

    def describe(self, problem, state):
        c = cusp_coefficient(problem.flow, problem.orbit(state.evaluation))
        return c, c


class FoldFlipOnFold(ev.Event):
    """LPPD on a fold curve: a multiplier −1 (det(M + I) = 0)."""

    kind = "LPPD"

    def value(self, problem, state) -> float:
        M = problem.orbit(state.evaluation).monodromy
        return ev.normalised_determinant(M + np.eye(M.shape[0]))


class FoldFlipOnFlip(ev.Event):
    """LPPD on a flip curve: the full shooting Jacobian is singular (a multiplier +1 besides the trivial one)."""

    kind = "LPPD"

    def value(self, problem, state) -> float:
        return ev.normalised_determinant(CurveProblem.full_operator(state.evaluation.data.shooting_jacobian))


class Resonance(ev.Event):
    """R1 on a fold curve, R2 on a flip curve: ⟨w, v⟩ = 0, the critical multiplier becomes defective."""

    def __init__(self, kind: str):
        self.kind = kind

    def value(self, problem, state) -> float:
        data = state.evaluation.data
        v, w = np.asarray(data.v), np.asarray(data.w)
        return float(w @ v / (np.linalg.norm(w) * np.linalg.norm(v)))


class TorusResonance(ev.Event):
    """R1 (κ → 1) or R2 (κ → −1) on a torus curve."""

    def __init__(self, kind: str, target: float):
        self.kind, self.target = kind, target

    def value(self, problem, state) -> float:
        return float(state.u[-1] - self.target)


class TorusMeets(ev.Event):
    """LPNS or PDNS: a complex pair of multipliers reaches the unit circle on a fold or flip curve,
    or, on a torus curve, a fold (multiplier +1 besides the trivial one) or a flip (−1)."""

    def __init__(self, kind: str, on: str):
        self.kind, self.on = kind, on
        self.torus = ev.NeimarkSacker(CRITICAL_MULTIPLIERS.get(on, (1.0,)))

    def value(self, problem, state) -> float:
        orbit = problem.orbit(state.evaluation)
        if self.on == "NS":
            if self.kind == "LPNS":
                return ev.normalised_determinant(CurveProblem.full_operator(state.evaluation.data.shooting_jacobian))
            M = orbit.monodromy
            return ev.normalised_determinant(M + np.eye(M.shape[0]))
        return self.torus.value(problem, state)

    def crossed(self, before, after, old_state, new_state) -> bool:
        if self.on == "NS":
            # At R1 (κ = 1) the pair is 1, 1 and the fold test vanishes too: that is R1, not LPNS.
            resonant = self.kind == "LPNS" and np.sign(old_state.u[-1] - 1) != np.sign(new_state.u[-1] - 1)
            return super().crossed(before, after, old_state, new_state) and not resonant
        return self.torus.crossed(before, after, old_state, new_state)


class GeneralisedFlip(ev.Event):
    """GPD on a flip curve: the PD coefficient changes sign.

    It also changes sign, through a pole, where the flip curve meets a fold
    (LPPD: the h2 of the flip normal form solves a system with a multiplier
    1 in it); a sign change in a step where the fold-flip test changes sign
    too is that pole, not a GPD.  The GPD's own coefficient, the quintic one of the flip normal form, is
    not computed (it needs fifth derivatives along the cycle): ``coefficient`` is None.
    """

    kind = "GPD"
    fold = FoldFlipOnFlip()

    def value(self, problem, state) -> float:
        try:
            return flip_coefficients(problem.flow, problem.orbit(state.evaluation), extrapolate=False).rescaled
        except (NormalFormError, np.linalg.LinAlgError, RuntimeError):
            return np.nan

    def crossed(self, before, after, old_state, new_state) -> bool:
        if not super().crossed(before, after, old_state, new_state):
            return False
        return np.sign(self.fold.value(None, old_state)) == np.sign(self.fold.value(None, new_state))


def curve_events(kind: str) -> tuple:
    turning = (TurningPoint(0), TurningPoint(1))
    if kind == "LPC":
        return (Cusp(), FoldFlipOnFold(), Resonance("R1"), TorusMeets("LPNS", "LPC")) + turning
    if kind == "PD":
        return (FoldFlipOnFlip(), GeneralisedFlip(), Resonance("R2"), TorusMeets("PDNS", "PD")) + turning
    return (TorusResonance("R1", 1.0), TorusResonance("R2", -1.0), TorusMeets("LPNS", "NS"),
            TorusMeets("PDNS", "NS")) + turning


def merge_turning_points(special, tolerance: float = 1e-4) -> list:
    """Drop a TP that coincides with another codimension-2 point (at a cusp both parameters turn at once)."""
    others = [s for s in special if s.kind != "TP"]
    return [s for s in special if s.kind != "TP" or not any(
        np.all(np.abs(np.asarray(s.free) - o.free) <= tolerance * np.maximum(np.abs(o.free), 1e-12)) for o in others)]


def track(flow: Flow, kind: str, orbit: PeriodicOrbit, free: tuple[int, int], box, *, segments: int = 1,
          state_scale=None, parameter_scales=None, amplitude_component: int = 0, extra: float | None = None,
          settings: ContinuationSettings | None = None, callback=None, progress=None, label=None,
          events=None, shrink: float = 1e-3) -> Branch:
    """The curve of ``kind`` bifurcations through ``orbit`` in the parameters ``free``, both directions.

    ``box`` is ``((lo_a, hi_a), (lo_b, hi_b))``; each end of the curve stops
    when it leaves the box, when the curve closes, when its cycles shrink to
    an equilibrium (below ``shrink`` times the starting amplitude, or to a
    minimum below a tenth of it: past the equilibrium the cycles of
    "negative" amplitude retrace the curve), or when it fails (said in the result's ``status`` and
    ``message``).  ``extra`` is κ = cos θ of the critical pair for a torus
    curve.  The points run from one end to the other; the special points of
    both halves are merged.
    """
    settings = ContinuationSettings(step=0.01, max_step=0.1) if settings is None else settings
    shooting = Shooting(flow, segments)
    if state_scale is None:
        # Each component by its size on the cycle, but none below 1 % of the largest (a component that is
        # zero on the cycle, e.g. a transverse direction, would otherwise weigh without bound).
        size = np.abs(orbit.points).max(axis=0)
        state_scale = np.maximum(size, 0.01 * size.max())
    if parameter_scales is None:
        size = np.abs(orbit.parameters[list(free)])
        parameter_scales = np.maximum(size, 0.01 * size.max()) if size.max() > 0 else np.ones(2)
    if kind == "NS" and extra is None:
        pairs = ev.complex_pairs(orbit.nontrivial_multipliers)
        if pairs.size == 0:
            raise CurveError("a torus curve needs a cycle with a complex pair of multipliers")
        extra = float(pairs[np.argmin(np.abs(np.abs(pairs) - 1))].real)
    (lo_a, hi_a), (lo_b, hi_b) = box
    halves = []
    first_u = None
    for direction in (1.0, -1.0):
        problem = CurveProblem(kind, shooting, orbit.parameters, free, state_scale=state_scale,
                               period_scale=orbit.period, parameter_scales=parameter_scales,
                               amplitude_component=amplitude_component, label=label)
        try:
            start = problem.start(orbit, extra)
            u0, start = _onto_curve(problem, start, settings)
        except (CorrectorFailure, np.linalg.LinAlgError, IntegrationError) as err:
            raise CurveError(f"could not start the {kind} curve at {problem.describe(problem.pack(orbit, extra))}: "
                             f"{err}") from err
        if first_u is None:
            first_u = u0
        t = _null_direction(start.jacobian) * direction
        t = t / weighted_norm(t, problem.weights)
        try:
            u1, second, _ = correct(problem, u0 + settings.step * t, t, settings.newton_tolerance,
                                    settings.newton_iterations)
        except CorrectorFailure as err:
            halves.append(Branch([problem.point(start, u0)], [], -1, f"the first step failed: {err}"))
            continue

        def inside(u, a=problem.free[0], b=problem.free[1]):
            return lo_a <= u[a] <= hi_a and lo_b <= u[b] <= hi_b

        farthest = [0.0]

        def closes(u, first=first_u, W=problem.weights):
            # Closed once the curve, having gone well away from its first point, comes back to it.
            distance = weighted_norm(u - first, W)
            farthest[0] = max(farthest[0], distance)
            return farthest[0] > 3 * settings.max_step and distance < settings.max_step

        first_amplitude = problem.point(start, u0).amplitude
        amplitudes = []

        def shrinks(point, problem=problem):
            # Past an equilibrium the cycles of "negative" amplitude retrace the curve; stop at its minimum.
            amplitudes.append(point.amplitude)
            small = point.amplitude < shrink * first_amplitude
            turned = (len(amplitudes) >= 3 and amplitudes[-2] < 0.1 * first_amplitude
                      and amplitudes[-3] > amplitudes[-2] < amplitudes[-1])
            if small or turned:
                return (f"the cycles shrink to an equilibrium near {problem.describe(problem.pack(point.orbit))} "
                        f"(amplitude down to {min(amplitudes):.3g}): the curve ends at a Hopf point")
            return None

        halves.append(continuation(problem, start, second, settings, curve_events(kind) if events is None else events,
                                   inside=inside, stop=shrinks, closes=closes, callback=callback,
                                   progress=progress(problem) if progress is not None else None))
        if halves[-1].status == 3:  # closed: the other direction would retrace it
            break
    if len(halves) == 1:
        only = halves[0]
        return Branch(only.points, merge_turning_points(only.special), only.status, only.message)
    back, ahead = halves[1], halves[0]
    points = list(reversed(back.points[1:])) + ahead.points
    special = merge_turning_points(list(reversed(back.special)) + ahead.special)
    status = min(back.status, ahead.status) if min(back.status, ahead.status) < 0 else ahead.status
    return Branch(points, special, status, f"one end: {back.message}; the other: {ahead.message}")


def _onto_curve(problem: CurveProblem, start: Evaluation, settings):
    """Newton at the starting point (a located special point is on the curve up to its location tolerance)."""
    t = _null_direction(start.jacobian)
    u, evaluation, _ = correct(problem, start.u, t, settings.newton_tolerance * 1e-2, 3 * settings.newton_iterations,
                               anticipate=False)
    problem.accept(u, evaluation)
    evaluation = problem.evaluate(u)
    return u, evaluation


def _null_direction(jacobian: np.ndarray) -> np.ndarray:
    """The unit null vector of the N×(N+1) Jacobian of a curve."""
    _, _, vh = np.linalg.svd(jacobian)
    return vh[-1]
