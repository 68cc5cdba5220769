"""Curves of folds and of Hopf points of equilibria in two parameters, with their codimension-2 points.

Both are standard augmented systems (Kuznetsov, *Elements of Applied Bifurcation Theory*, §10.2), with exact
Jacobians from the field's derivatives (``D²f``, ``D_p f_x``); ``α`` are the two free parameters:

* the fold curve (``FoldCurveOfEquilibria``): ``u = (x, v, α)``, ``F = (f, f_x v, ⟨r, v⟩ − 1)``, ``v`` the null
  vector of ``f_x``;
* the Hopf curve (``HopfCurveOfEquilibria``): ``u = (x, v, κ, α)``, ``F = (f, (f_x² + κ I) v, ⟨r₁, v⟩ − 1,
  ⟨r₂, v⟩)``: ``v`` lies in the real invariant plane of the pair ``±i√κ`` (κ = ω²).  Through a Bogdanov–Takens
  point κ passes 0 and the curve goes on as a curve of neutral saddles ``±√−κ`` (κ < 0), as MATCONT's does.

``r``, ``r₁``, ``r₂`` are the last accepted point's ``v`` and ``f_x v`` (made orthogonal), updated in ``accept``
(rule 7 of ``continuation.problem``), so that ``v`` varies smoothly.  The box of the free parameters has unit size
in the curves' metric.  Their codimension-2 points (BT, CP and ZH on a fold curve; BT, GH, ZH and HH on a Hopf
curve) are the events of ``equilibrium_events``; both watch turning points (TP) in each free parameter too.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..continuation.corrector import correct
from ..continuation.palc import continuation
from ..continuation.problem import ContinuationProblem, Evaluation, free_position
from ..continuation.results import Branch, Special
from ..continuation.settings import ContinuationSettings
from ..core.errors import RECOVERABLE, StartError
from ..core.kinds import Kind
from .codim2_events import TurningPoint, merge_turning_points
from .equilibrium_events import (BogdanovTakensOnFold, BogdanovTakensOnHopf, CuspOfEquilibria, DoubleHopf,
                                 FoldHopfOnFold, FoldHopfOnHopf, GeneralisedHopf)

__all__ = ["EquilibriumCurvePoint", "FoldCurveOfEquilibria", "HopfCurveOfEquilibria", "SpecialEquilibriumCurvePoint",
           "equilibrium_curve"]


@dataclass(frozen=True)
class EquilibriumCurvePoint:
    """A point of a curve of folds or Hopf points of equilibria in two parameters."""

    free: np.ndarray
    """Values of the two free parameters."""
    state: np.ndarray = field(repr=False)
    eigenvalues: np.ndarray = field(repr=False)
    parameters: np.ndarray = field(repr=False)
    kappa: float | None = None
    """On a Hopf curve, κ = ω² of the pair ±i√κ (negative on a neutral saddle's part); None on a fold curve."""

    def where(self) -> str:
        """Where the point lies, for summaries."""
        return "(" + ", ".join(f"{v:.8g}" for v in self.free) + ")"

    def __repr__(self) -> str:
        return f"{type(self).__name__}{self.where()}"


@dataclass(frozen=True, repr=False)
class SpecialEquilibriumCurvePoint(Special, EquilibriumCurvePoint):
    """A codimension-2 point located on a curve of equilibria: BT, CP, ZH, GH, HH or TP."""

    turning: int | None = None
    """For a TP: which free parameter (0 or 1) the curve turns in."""


@dataclass
class CurveData:
    """What an evaluation of an equilibrium curve carries: ``f_x`` and ``v``."""

    jacobian: np.ndarray
    v: np.ndarray


class EquilibriumCurve(ContinuationProblem):
    """What the fold and Hopf curves share: ``u = (x, v, [κ,] α)`` with the two free parameters ``free`` (names or
    indices); the other entries of the parameter vector stay at ``parameters``."""

    kind: Kind
    extras: int
    """Unknowns between ``v`` and the parameters (κ on a Hopf curve)."""

    def __init__(self, field, parameters, free, state, v, bounds, kappa: float | None = None):
        self.field = field
        self.indices = tuple(field.parameter_index(i) for i in free)
        if len(self.indices) != 2 or self.indices[0] == self.indices[1]:
            raise ValueError(f"free must name two different parameters, got {free!r}")
        self.parameters = np.array(parameters, dtype=float)
        n = field.dim
        self.n = n
        self.free = (2 * n + self.extras, 2 * n + self.extras + 1)
        widths = [float(hi - lo) for lo, hi in bounds]
        if len(widths) != 2 or min(widths) <= 0:
            raise ValueError(f"bounds must be two intervals (lo, hi) with lo < hi, one per free parameter, got {bounds!r}")
        # The box of the free parameters has unit size in the metric (a parameter in newtons weighs as one in
        # m/s), and κ counts relative to its first value.
        extra = [1.0 / max(kappa, 1e-12) ** 2] if self.extras else []
        self.weights = np.concatenate([np.ones(n), np.full(n, 1e-2), extra, 1.0 / np.square(widths)])
        self.reference(np.asarray(state, dtype=float), np.asarray(v, dtype=float), self.parameters)

    def split(self, u):
        """``(x, v, extras, p)`` of ``u``: state, vector, extra unknowns and the full parameter vector."""
        n, k = self.n, self.extras
        p = self.parameters.copy()
        p[list(self.indices)] = u[2 * n + k:]
        return u[:n], u[n:2 * n], u[2 * n:2 * n + k], p

    def reference(self, x, v, p) -> None:
        """The bordering vectors: ``r₁ = v/|v|²`` and, on a Hopf curve, ``r₂`` along ``f_x v`` made orthogonal to
        ``v`` (module docstring)."""
        self.r1 = v / (v @ v)
        if not self.extras:
            self.left = self.oriented_left(self.field.jacobian(x, p))
        else:
            Av = self.field.jacobian(x, p) @ v
            w = Av - (Av @ v) / (v @ v) * v
            self.r2 = w / np.linalg.norm(w)

    def oriented_left(self, A: np.ndarray) -> np.ndarray:
        """The unit left null vector of ``A``, oriented like the last accepted point's (so that it varies
        smoothly along the curve, through a Bogdanov–Takens point too, where ``⟨p, v⟩`` vanishes)."""
        left = np.linalg.svd(A.T)[2][-1]
        previous = getattr(self, "left", None)
        return -left if previous is not None and left @ previous < 0 else left

    def accept(self, u, evaluation) -> None:
        """Re-border on the accepted point (rule 7)."""
        x, v, _, p = self.split(u)
        self.reference(x, v, p)

    def _derivatives(self, x, v, p, vectors):
        """``f``, ``f_x``, ``f_p`` (free), and ``D²f[w, ·]``, ``(D_p f_x) w`` for each ``w`` of ``vectors``."""
        A = self.field.jacobian(x, p)
        D2 = self.field.derivative(x, p, 2)
        Ap = self.field.jacobian_parameter_derivative(x, p, list(self.indices))
        fp = self.field.parameter_jacobian(x, p, list(self.indices))
        return (self.field.rhs(x, p), A, fp, [np.einsum("ijk,j->ik", D2, w) for w in vectors],
                [np.einsum("ijl,j->il", Ap, w) for w in vectors])

    def point_fields(self, evaluation: Evaluation, u) -> dict:
        x, v, extras, p = self.split(u)
        return dict(free=np.asarray(u[list(self.free)], dtype=float), state=np.array(x), parameters=p,
                    eigenvalues=np.linalg.eigvals(evaluation.data.jacobian),
                    kappa=float(extras[0]) if self.extras else None)

    def point(self, evaluation, u) -> EquilibriumCurvePoint:
        """The ``EquilibriumCurvePoint`` at an accepted ``u`` (rule 4)."""
        return EquilibriumCurvePoint(**self.point_fields(evaluation, u))

    def special_point(self, located, kind, coefficients, message) -> SpecialEquilibriumCurvePoint:
        """The ``SpecialEquilibriumCurvePoint`` of a located event (rule 5)."""
        return SpecialEquilibriumCurvePoint(**self.point_fields(located.state.evaluation, located.state.u), kind=kind,
                                            coefficient=coefficients[0], coefficient_invariant=coefficients[1],
                                            converged=located.converged, bracket=tuple(located.bracket),
                                            message=message, bracket_values=located.bracket_values)

    def describe(self, u) -> str:
        """The two free parameters by name (rule 11)."""
        names = [self.field.parameter_names[i] for i in self.indices]
        return ", ".join(f"{name} = {value:.8g}" for name, value in zip(names, u[list(self.free)]))

    def describe_problem(self) -> str:
        """Which curve, in which parameters (rule 12)."""
        names = [self.field.parameter_names[i] for i in self.indices]
        return (f"the curve of {self.kind.label} points ({self.kind.description}) of a {self.n}-dimensional field, "
                f"in {names[0]} and {names[1]}")

    def free_position(self, parameter) -> int:
        """Where a free parameter sits in ``u`` (rule 13)."""
        return free_position(self.field, self.indices, self.free, parameter)


class FoldCurveOfEquilibria(EquilibriumCurve):
    """The curve of folds (LP) of equilibria: ``F = (f, f_x v, ⟨r, v⟩ − 1)`` (module docstring)."""

    kind, extras = Kind.LP, 0

    def evaluate(self, u) -> Evaluation:
        """``F`` and its exact Jacobian (rule 3)."""
        x, v, _, p = self.split(u)
        f, A, fp, (D2v,), (Apv,) = self._derivatives(x, v, p, [v])
        n = self.n
        residual = np.concatenate([f, A @ v, [self.r1 @ v - 1.0]])
        J = np.zeros((2 * n + 1, 2 * n + 2))
        J[:n, :n], J[:n, 2 * n:] = A, fp
        J[n:2 * n, :n], J[n:2 * n, n:2 * n], J[n:2 * n, 2 * n:] = D2v, A, Apv
        J[2 * n, n:2 * n] = self.r1
        return Evaluation(np.array(u, dtype=float), residual, J, CurveData(A, v))

    def events(self) -> tuple:
        """BT, CP, ZH and the turning points (rule 6)."""
        return BogdanovTakensOnFold(), CuspOfEquilibria(), FoldHopfOnFold(), TurningPoint(0), TurningPoint(1)


class HopfCurveOfEquilibria(EquilibriumCurve):
    """The curve of Hopf points (H) of equilibria: ``F = (f, (f_x² + κI) v, ⟨r₁, v⟩ − 1, ⟨r₂, v⟩)``."""

    kind, extras = Kind.H, 1

    def evaluate(self, u) -> Evaluation:
        """``F`` and its exact Jacobian (rule 3)."""
        x, v, (kappa,), p = self.split(u)
        Av = self.field.jacobian(x, p) @ v
        f, A, fp, (D2v, D2Av), (Apv, ApAv) = self._derivatives(x, v, p, [v, Av])
        n = self.n
        residual = np.concatenate([f, A @ Av + kappa * v, [self.r1 @ v - 1.0, self.r2 @ v]])
        J = np.zeros((2 * n + 2, 2 * n + 3))
        J[:n, :n], J[:n, 2 * n + 1:] = A, fp
        J[n:2 * n, :n] = D2Av + A @ D2v
        J[n:2 * n, n:2 * n] = A @ A + kappa * np.eye(n)
        J[n:2 * n, 2 * n] = v
        J[n:2 * n, 2 * n + 1:] = ApAv + A @ Apv
        J[2 * n, n:2 * n], J[2 * n + 1, n:2 * n] = self.r1, self.r2
        return Evaluation(np.array(u, dtype=float), residual, J, CurveData(A, v))

    def events(self) -> tuple:
        """BT, GH, ZH, HH and the turning points (rule 6)."""
        return (BogdanovTakensOnHopf(), GeneralisedHopf(), FoldHopfOnHopf(), DoubleHopf(), TurningPoint(0),
                TurningPoint(1))


CURVES = {Kind.LP: FoldCurveOfEquilibria, Kind.H: HopfCurveOfEquilibria}
"""The curve through a located point of a branch of equilibria, by the point's kind."""


def _critical_vector(kind: Kind, A: np.ndarray) -> np.ndarray:
    """The null vector of ``f_x`` at a fold, or the real part of the Hopf eigenvector (both unit vectors)."""
    if kind is Kind.LP:
        return np.linalg.svd(A)[2][-1]
    values, vectors = np.linalg.eig(A)
    k = int(np.argmin(np.abs(values.real) + (np.abs(values.imag) == 0)))
    v = vectors[:, k].real if np.linalg.norm(vectors[:, k].real) > 1e-3 else vectors[:, k].imag
    return v / np.linalg.norm(v)


def equilibrium_curve(field, point, free, bounds, settings: ContinuationSettings | None = None, events=(),
                      **loop) -> Branch:
    """The curve of folds (``point.kind`` LP) or of Hopf points (H) of equilibria through ``point`` (a located
    point of ``equilibria.branch``, or anything with ``kind``, ``state`` and ``parameters``) in the parameters
    ``free`` (names or indices), both ways, within ``bounds = ((lo_a, hi_a), (lo_b, hi_b))``."""
    if point.kind not in CURVES:
        raise ValueError(f"a curve of equilibria starts at an LP or an H point, not at {point.kind}")
    settings = (settings or ContinuationSettings(step=0.01, max_step=0.1, max_points=600)).replace(
        bounds=tuple(bounds), both_sides=True)
    A = field.jacobian(point.state, point.parameters)
    v = _critical_vector(point.kind, A)
    extras = [float(np.max(np.abs(np.linalg.eigvals(A).imag))) ** 2] if point.kind is Kind.H else []
    problem = CURVES[point.kind](field, point.parameters, free, point.state, v, bounds, *extras)
    u = np.concatenate([point.state, v, extras, np.asarray(point.parameters, dtype=float)[list(problem.indices)]])
    try:
        start = problem.evaluate(u)
        direction = np.linalg.svd(start.jacobian)[2][-1]
        u, start, _ = correct(problem, u, direction, 1e-2 * settings.newton_tolerance,
                              3 * settings.newton_iterations, anticipate=False)
        problem.accept(u, start)
        start = problem.evaluate(u)
        t = np.linalg.svd(start.jacobian)[2][-1]
        t = t / np.sqrt(t @ (problem.weights * t))
        second = correct(problem, u + settings.step * t, t, settings.newton_tolerance,
                         settings.newton_iterations)[1]
    except RECOVERABLE as err:
        raise StartError(f"could not start the {point.kind} curve at {problem.describe(u)}: {err}") from err
    branch = continuation(problem, start, second, settings, events=events, **loop)
    branch.special = merge_turning_points(branch.special, 1e-6, [hi - lo for lo, hi in bounds])
    return branch
