"""Curves of folds and flips of cycles in two parameters: minimally augmented shooting systems.

The unknowns are ``u = (X, T, p_a, p_b)`` (and ``κ = cos θ`` for the torus
curves of ``torus``); the equations are the shooting equations of
``shooting`` with their phase condition, plus the singularity of a matrix
``A`` written as one bordered scalar equation σ = 0 (``bordered``):

* **fold (LPC)** (``FoldCurveProblem``): ``A`` is the *full* square shooting
  Jacobian ∂(residual, phase)/∂(X, T), with its period column and phase
  row.  ``M − I`` alone is singular all along a branch of cycles (the
  trivial multiplier), and at a fold the multiplier 1 becomes a Jordan
  block; ``A`` is singular exactly at the fold;
* **flip (PD)** (``FlipCurveProblem``): ``A`` is the cyclic operator with the
  wrap-around ``+I`` (``M + I`` for one segment): singular when a
  multiplier is −1.

``σ_u = −wᵀ A_u v`` needs the second derivatives of the flow,
``∂(M_i v_i)/∂(x_i, T, p)``; they come exactly from the variational
equations of the tangent field ``(x, z)' = (f, f_x z)`` started at
``(x_i, v_i)``, integrated once per segment and Newton iteration
(``field.tangent_field``).  The direction ``v_i`` is the last accepted
point's null vector, so the derivative is exact to first order in the
step and Newton stays superlinear.

These are BifurcationKit.jl's ``MinAugFold`` and ``MinAugPD`` on shooting
and MATCONT's LPC and PD curves; the loop is ``palc``'s, unchanged.  Each
curve brings its codimension-2 events (``codim2_events``).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from ..continuation.problem import ContinuationProblem, Evaluation, free_position
from ..core.errors import CorrectorFailure, IntegrationError
from ..core.kinds import Kind
from ..fields.flow import Flow
from ..periodic.cycle_points import CurvePoint, SpecialCurvePoint
from ..periodic.shooting import PeriodicOrbit, Shooting, monodromy_product, sorted_multipliers
from .bordered import bordered_solve, null_vectors
from .codim2_events import flip_curve_events, fold_curve_events

__all__ = ["CurveData", "CurveProblem", "CurveScales", "FlipCurveProblem", "FoldCurveProblem", "SegmentData"]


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
    """One evaluation of a curve problem (the ``data`` its codimension-2 events use)."""

    points: np.ndarray
    period: float
    parameters: np.ndarray
    segments: list
    operator: np.ndarray
    """The matrix whose singularity the curve follows (A above)."""
    v: np.ndarray
    """Its approximate right null vector(s), from the bordered system."""
    w: np.ndarray
    """Its approximate left null vector(s)."""
    sigma: object
    extra: float | None = None
    shooting_jacobian: np.ndarray = field(default=None, repr=False)
    """∂(residual, phase)/∂(X, T, p_a, p_b) of the shooting equations."""

    @cached_property
    def orbit(self) -> PeriodicOrbit:
        """The orbit with its monodromy and multipliers."""
        M = monodromy_product([segment.monodromy for segment in self.segments])
        return PeriodicOrbit(np.array(self.points), self.period, np.array(self.parameters), M, sorted_multipliers(M),
                             tuple(s.monodromy for s in self.segments))


@dataclass(frozen=True)
class CurveScales:
    """The typical sizes of the unknowns of a curve (the arclength's metric)."""

    state: object
    """One size per state component (or one for all)."""
    period: float
    parameters: tuple[float, float]

    @classmethod
    def of(cls, orbit: PeriodicOrbit, free, bounds=None) -> "CurveScales":
        """Sizes read off a cycle: each state component by its size on the cycle, but none below 1 % of the
        largest (a component that is zero on the cycle would otherwise weigh without bound); likewise the two
        free parameters, except that one which is zero at the cycle has no size of its own and is given a tenth
        of its range in ``bounds`` (a radius difference starting from 0 is not measured against a speed); the
        period itself."""
        size = np.abs(orbit.points).max(axis=0)
        parameters = np.abs(orbit.parameters[list(free)])
        scales = np.maximum(parameters, 0.01 * parameters.max()) if parameters.max() > 0 else np.ones(2)
        if bounds is not None:
            widths = np.array([0.1 * (hi - lo) for lo, hi in bounds])
            scales = np.where(parameters > 0, scales, widths)
        return cls(np.maximum(size, 0.01 * size.max()), float(orbit.period), tuple(float(s) for s in scales))


class CurveProblem(ContinuationProblem):
    """A curve of one kind of bifurcation of cycles in the two parameters ``free``: what every curve shares.

    A curve kind (a subclass) provides

    1. ``kind``: the ``Kind`` of the bifurcation followed; ``critical``: how many multipliers lie on the unit
       circle along it, the trivial one included; ``pinned``: those the condition fixes (for a torus, only 1);
    2. ``extra``: how many unknowns it adds after the two parameters (0, or 1 for κ of a torus);
    3. ``condition(points, period, p, segments, jacobian, extra)``: the values of its singularity equations
       and their gradient rows, and ``(A, v, σ, w)`` for ``CurveData``;
    4. ``operator_at(orbit, extra)``: the matrix whose null vectors give the first borders, and their number;
    5. ``events()``: its codimension-2 events;

    and may set ``integrates_along_null_vector`` False (the torus curve integrates its own directions).
    """

    kind: Kind
    critical: int
    pinned: tuple = (1.0,)
    extra = 0
    integrates_along_null_vector = True

    def __init__(self, shooting: Shooting, parameters, free: tuple[int, int], scales: CurveScales, *,
                 amplitude_component: int = 0, label=None, shrink: float = 1e-3):
        self.shooting, self.flow = shooting, shooting.flow
        self.tangent_flow = Flow(self.flow.field.tangent_field())
        self.base = np.array(parameters, dtype=float)
        self.indices = tuple(shooting.flow.field.parameter_index(i) for i in free)
        n, m = shooting.dim, shooting.segments
        self.n, self.m = n, m
        state = np.broadcast_to(np.asarray(scales.state, dtype=float), (n,))
        self.weights = np.concatenate([np.tile(1 / state ** 2, m), [1 / scales.period ** 2],
                                       1 / np.asarray(scales.parameters, dtype=float) ** 2, np.ones(self.extra)])
        self.free = (n * m + 1, n * m + 2)
        self.state_scale = state
        self.amplitude_component = int(amplitude_component)
        self.label = label
        self.shrink = shrink
        self.reference = None
        self.directions = None
        self.borders = None

    def pack(self, orbit: PeriodicOrbit, extra: float | None = None) -> np.ndarray:
        """The unknowns ``u`` of an orbit on the curve (with its extra unknown)."""
        u = [orbit.points.ravel(), [orbit.period], orbit.parameters[list(self.indices)]]
        return np.concatenate(u + ([[extra]] if self.extra else []))

    def unpack(self, u):
        """``(points, period, parameters, extra)`` of the unknowns ``u``."""
        n, m = self.n, self.m
        p = self.base.copy()
        p[list(self.indices)] = u[n * m + 1:n * m + 3]
        extra = float(u[n * m + 3]) if self.extra else None
        return u[:n * m].reshape(m, n), float(u[n * m]), p, extra

    def segment_runs(self, points, period, p, directions) -> list[SegmentData]:
        """Each segment integrated with the tangent field from ``(x_i, d_i)``."""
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

    def gradient(self, segments, w_blocks, v_blocks, period_weight: float = 0.0):
        """Gradient w.r.t. (X, T, p_a, p_b) of Σ_i w_iᵀ M_i v_i + (period_weight/m) Σ_i w_iᵀ f(φ_i).

        The segments were integrated along directions ``d_i`` (the last accepted
        point's null vector, see the module docstring); ``v`` is the current
        one, and its projection ``v ≈ α d`` carries the scale (the bordered
        solve normalises v by ⟨c, v⟩ = 1, not by ``|v|``).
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

    def condition(self, points, period, p, segments, jacobian, extra):
        """The singularity equations: ``(rows, values, A, v, sigma, w)`` (rule 3)."""
        raise NotImplementedError

    def operator_at(self, orbit: PeriodicOrbit, extra):
        """``(A, count)`` at a starting orbit (rule 4)."""
        raise NotImplementedError

    def evaluate(self, u) -> Evaluation:
        """The shooting equations with the curve's singularity conditions appended, and their Jacobian (rule 3)."""
        points, period, p, extra = self.unpack(u)
        if not np.isfinite(period) or period <= 0:
            raise CorrectorFailure(f"the period went to {period:g}")
        try:
            segments = self.segment_runs(points, period, p, self.directions)
        except IntegrationError as err:
            raise CorrectorFailure(f"the flow could not be integrated there: {err}") from err
        residual, jacobian = self.shooting.assemble(points, p, segments, 2, self.reference)
        rows, values, A, v, sigma, w = self.condition(points, period, p, segments, jacobian, extra)
        full_residual = np.concatenate([residual, values])
        padding = np.zeros((jacobian.shape[0], len(u) - jacobian.shape[1]))
        full_jacobian = np.vstack([np.hstack([jacobian, padding])] + [np.atleast_2d(r) for r in rows])
        data = CurveData(points, period, p, segments, A, v, w, sigma, extra, jacobian)
        return Evaluation(np.array(u, dtype=float), full_residual, full_jacobian, data)

    def residual_norm(self, residual) -> float:
        """The residual with the state rows divided by the state's scales (rule 8)."""
        n, m = self.n, self.m
        scaled = residual[:n * m] / np.tile(self.state_scale, m)
        return float(np.linalg.norm(np.concatenate([scaled, residual[n * m:]])))

    def accept(self, u, evaluation) -> None:
        """The phase anchor moves to the accepted cycle; the borders and directions to its null vectors."""
        self.reference = self.unpack(u)[0][0].copy()
        self.set_borders(evaluation.data)

    def set_borders(self, data: CurveData) -> None:
        """Borders and integration directions from the current null vectors (normalised)."""
        v, w = np.asarray(data.v), np.asarray(data.w)
        v = v / np.linalg.norm(v, axis=0)
        w = w / np.linalg.norm(w, axis=0)
        self.borders = (v, w)
        self.directions = self._directions(v)

    def _directions(self, v) -> np.ndarray:
        if not self.integrates_along_null_vector:
            return np.zeros((self.m, self.n))
        return v[:self.n * self.m].reshape(self.m, self.n).copy()

    def initial_extra(self, orbit: PeriodicOrbit) -> float | None:
        """The extra unknown's value at ``orbit``, for a curve that has one (``extra``); None here."""
        return None

    def start(self, orbit: PeriodicOrbit, extra: float | None = None) -> Evaluation:
        """Initial anchor and borders (from the singular vectors of ``operator_at``) at ``orbit``; the evaluation."""
        self.reference = orbit.state.copy()
        A, count = self.operator_at(orbit, extra)
        right, left = null_vectors(A, count)
        self.borders = (right, left)
        self.directions = self._directions(right)
        return self.evaluate(self.pack(orbit, extra))

    def orbit(self, evaluation) -> PeriodicOrbit:
        """The orbit an evaluation computed."""
        return evaluation.data.orbit

    def _point(self, evaluation, u) -> dict:
        points, period, p, extra = self.unpack(u)
        computed = evaluation.data.orbit
        orbit = PeriodicOrbit(points.copy(), period, p, computed.monodromy, computed.multipliers,
                              computed.segment_monodromies)
        amplitude = self.shooting.amplitude(points, period, p, evaluation.data.segments, self.amplitude_component)
        return dict(free=p[list(self.indices)].copy(), period=period, amplitude=amplitude,
                    multipliers=orbit.multipliers, orbit=orbit, extra=extra, critical=self.critical)

    def point(self, evaluation, u) -> CurvePoint:
        """The ``results.CurvePoint`` of an accepted ``u`` (rule 4)."""
        return CurvePoint(**self._point(evaluation, u))

    def special_point(self, located, kind: Kind, coefficients, message) -> SpecialCurvePoint:
        """The ``results.SpecialCurvePoint`` of a located codimension-2 event (rule 5)."""
        coefficient, invariant = coefficients
        return SpecialCurvePoint(**self._point(located.state.evaluation, located.state.u), kind=kind,
                                 coefficient=coefficient, coefficient_invariant=invariant,
                                 converged=located.converged, bracket=tuple(located.bracket), message=message,
                                 bracket_values=located.bracket_values)

    def stop(self, point, points) -> str | None:
        """A curve ends where its cycles shrink to an equilibrium (a Hopf point): below ``shrink`` times the first
        amplitude, or at a minimum below a tenth of it (past the equilibrium the cycles of "negative" amplitude
        retrace the curve)."""
        amplitudes = [p.amplitude for p in points]
        first = amplitudes[0]
        turned = (len(amplitudes) >= 3 and amplitudes[-2] < 0.1 * first
                  and amplitudes[-3] > amplitudes[-2] < amplitudes[-1])
        if point.amplitude < self.shrink * first or turned:
            return (f"the cycles shrink to an equilibrium near {self.describe(self.pack(point.orbit, point.extra))} "
                    f"(amplitude down to {min(amplitudes):.3g}): the curve ends at a Hopf point")
        return None

    def describe(self, u) -> str:
        """The free parameters' values, or the caller's ``label`` (rule 11)."""
        if self.label is not None:
            return self.label(u)
        return ", ".join(f"{x:.6g}" for x in self.free_values(u))

    def work(self) -> tuple[int, int]:
        """The flow's integrations and steps so far (rule 14)."""
        return self.flow.integrations, self.flow.steps

    def free_position(self, parameter) -> int:
        """Where the free parameter ``parameter`` (name or index) sits in ``u`` (rule 13)."""
        return free_position(self.flow.field, self.indices, self.free, parameter)

    def describe_problem(self) -> str:
        """What curve, in which parameters, by which method (rule 12)."""
        names = ", ".join(self.flow.field.parameter_names[i] for i in self.indices)
        return (f"a curve of {self.kind.description} in ({names}), by {self.m}-segment shooting with a "
                f"minimally augmented condition")


class FoldCurveProblem(CurveProblem):
    """A curve of folds of cycles (LPC): the full square shooting Jacobian singular."""

    kind = Kind.LPC
    critical = 2
    pinned = (1.0, 1.0)
    """The multipliers the curve pins, the trivial 1 included."""

    def condition(self, points, period, p, segments, jacobian, extra):
        """σ of the bordered full shooting Jacobian (zero where a second multiplier is +1), and its gradient."""
        n, m = self.n, self.m
        A = self.full_operator(jacobian)
        v, sigma, w = bordered_solve(A, *self.borders)
        # A v picks the segments' M_i v_i and the period column f(φ_i)/m; the phase row is fixed.
        row = -self.gradient(segments, w[:n * m].reshape(m, n), v[:n * m], period_weight=v[n * m])
        return [row], [sigma], A, v, sigma, w

    def operator_at(self, orbit, extra):
        """The square shooting Jacobian at ``orbit``, with one null vector."""
        _, jacobian, _ = self.shooting.system(orbit.points, orbit.period, orbit.parameters, (), self.reference)
        return jacobian, 1

    def events(self) -> tuple:
        """CPC, LPPD, R1, LPNS and the turning points (``codim2_events.fold_curve_events``)."""
        return fold_curve_events()


class FlipCurveProblem(CurveProblem):
    """A curve of flips of cycles (PD): the cyclic operator closed with +I (``M + I``) singular."""

    kind = Kind.PD
    critical = 2
    pinned = (1.0, -1.0)
    """The multipliers the curve pins, the trivial 1 included."""

    def condition(self, points, period, p, segments, jacobian, extra):
        """σ of the bordered cyclic operator closed with +I (zero where a multiplier is −1), and its gradient."""
        n, m = self.n, self.m
        A = self.shooting.cyclic_operator(segments, -1)
        v, sigma, w = bordered_solve(A, *self.borders)
        return [-self.gradient(segments, w.reshape(m, n), v)], [sigma], A, v, sigma, w

    def operator_at(self, orbit, extra):
        """The cyclic operator closed with +I at ``orbit``, with one null vector."""
        return self.shooting.cyclic_operator(self.shooting.runs(orbit.points, orbit.period, orbit.parameters), -1), 1

    def events(self) -> tuple:
        """LPPD, GPD, R2, PDNS and the turning points (``codim2_events.flip_curve_events``)."""
        return flip_curve_events()
