"""The contract of ``numerics.continuation.problem`` is enough: a problem and two events written here, to the documented
extension points only, run through the one loop.

The problem: equilibria of ẋ = y, ẏ = β1 + β2 x + x² + x y (the Bogdanov–Takens normal form) in β1 at fixed β2.
Its equilibria are (x, 0) with β1 = −β2 x − x²; the Jacobian [[0, 1], [β2 + 2x, x]] has trace x and
determinant −(β2 + 2x).  At β2 = −1: a Hopf point at x = 0 (β1 = 0; determinant 1, so ω = 1) and a fold at
x = ½ (β1 = ¼).  At β2 = +1 the trace vanishes at x = 0 where the determinant is −1: a neutral saddle, not a
Hopf point.  Guckenheimer & Holmes's formula gives a = 1/8 at the Hopf point, so Re c1 = 2a = ¼ (subcritical).
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pytest
import sympy as sp

from wheelset.numerics import (ContinuationProblem, ContinuationSettings, ContractError, Evaluation, Event, Kind,
                               Predictor, Status, SymbolicVectorField, UserKind, continuation, hopf_point_at)


@dataclass(frozen=True)
class Equilibrium:
    x: float
    beta1: float
    eigenvalues: np.ndarray = field(repr=False)


@dataclass(frozen=True)
class SpecialEquilibrium(Equilibrium):
    kind: Kind = Kind.LP
    converged: bool = True
    message: str = ""
    coefficient: float | None = None
    index: int = -1


class BogdanovTakensEquilibria(ContinuationProblem):
    """u = (x, y, β1); F = (y, β1 + β2 x + x² + x y).  ``data`` of an evaluation: the 2×2 Jacobian f_x."""

    weights = np.ones(3)
    free = (2,)

    def __init__(self, beta2: float):
        self.beta2 = beta2
        self.accepted = 0

    def evaluate(self, u):
        x, y, beta1 = u
        residual = np.array([y, beta1 + self.beta2 * x + x ** 2 + x * y])
        fx = np.array([[0.0, 1.0], [self.beta2 + 2 * x + y, x]])
        return Evaluation(np.array(u, dtype=float), residual, np.hstack([fx, [[0.0], [1.0]]]), fx)

    def point(self, evaluation, u):
        return Equilibrium(float(u[0]), float(u[2]), np.linalg.eigvals(evaluation.data))

    def special_point(self, located, kind, coefficients, message):
        u = located.state.u
        return SpecialEquilibrium(float(u[0]), float(u[2]), np.linalg.eigvals(located.state.evaluation.data),
                                  kind, located.converged, message, coefficients[0])

    def events(self):
        return (FoldOfEquilibria(), HopfOfEquilibria())

    def accept(self, u, evaluation):
        self.accepted += 1

    def stop(self, point, points):
        return f"x passed 1.2 at β1 = {point.beta1:.4f}" if point.x > 1.2 else None

    def at(self, x: float) -> Evaluation:
        """The evaluation at the equilibrium (x, 0)."""
        return self.evaluate(np.array([x, 0.0, -self.beta2 * x - x ** 2]))


class FoldOfEquilibria(Event):
    kind = Kind.LP

    def value(self, problem, state):
        return float(state.tangent[problem.free[0]])


class HopfOfEquilibria(Event):
    """trace f_x through 0 with det f_x > 0 at both ends (the problem's data); Re c1 by the library."""

    kind = Kind.H
    x, y, b1 = sp.symbols("x y b1")
    field = None

    def value(self, problem, state):
        return float(np.trace(state.evaluation.data))

    def crossed(self, problem, before, after, old_state, new_state):
        focus = all(np.linalg.det(s.evaluation.data) > 0 for s in (old_state, new_state))
        return focus and super().crossed(problem, before, after, old_state, new_state)

    def coefficients(self, problem, state):
        x, y, b1 = self.x, self.y, self.b1
        if self.field is None:
            type(self).field = SymbolicVectorField([y, b1 + problem.beta2 * x + x ** 2 + x * y], (x, y), (b1,))
        hopf = hopf_point_at(self.field, state.u[:2], state.u[2:], 0)
        return hopf.lyapunov, hopf.lyapunov

    def confirm(self, problem, located):
        largest = np.abs(np.linalg.eigvals(located.state.evaluation.data).real).max()
        return located if largest < 1e-8 else type(located)(**{**vars(located), "converged": False,
                                                               "message": f"Re μ = {largest:.2g} at the point"})


def settings(**changes):
    return ContinuationSettings(step=0.05, max_step=0.1, bounds=((-1.0, 0.3),)).replace(**changes)


def test_a_problem_written_to_the_contract_finds_its_hopf_point_and_fold():
    problem = BogdanovTakensEquilibria(-1.0)
    branch = continuation(problem, problem.at(-0.5), problem.at(-0.49), settings())
    assert [s.kind for s in branch.special] == [Kind.H, Kind.LP]
    hopf, fold = branch.special
    assert hopf.converged and hopf.x == pytest.approx(0.0, abs=1e-10) and hopf.beta1 == pytest.approx(0.0, abs=1e-10)
    assert np.abs(hopf.eigenvalues.imag).max() == pytest.approx(1.0, rel=1e-9)
    assert hopf.coefficient == pytest.approx(0.25, rel=1e-9), "Re c1 = 2a, a = 1/8 (Guckenheimer & Holmes)"
    assert fold.converged and fold.x == pytest.approx(0.5, abs=1e-8) and fold.beta1 == pytest.approx(0.25, abs=1e-12)
    for s in branch.special:  # each lies between the accepted points index − 1 and index
        lo, hi = sorted((branch.points[s.index - 1].x, branch.points[s.index].x))
        assert lo <= s.x <= hi
    assert branch.status is Status.STOPPED and branch.message.startswith("x passed 1.2")
    assert problem.accepted == len(branch.points) and branch.counts.evaluations > len(branch.points)
    assert branch.settings.bounds == ((-1.0, 0.3),) and "BogdanovTakensEquilibria" in branch.problem


def test_the_first_step_is_watched_unless_the_curve_starts_at_a_special_point():
    """The Hopf point x = 0 between the two given points is found; started on it (up to rounding, so that its test
    function there is tiny, of either sign), the curve finds it again unless told ``start_is_special``."""
    problem = BogdanovTakensEquilibria(-1.0)
    across = continuation(problem, problem.at(-0.01), problem.at(0.01), settings(stop_after=1))
    assert [s.kind for s in across.special] == [Kind.H] and across.special[0].index == 1
    assert across.status is Status.STOPPED and len(across.points) == 2, "stop_after counts it at once"
    assert across.special[0].x == pytest.approx(0.0, abs=1e-10)
    near_it = continuation(problem, problem.at(-1e-13), problem.at(0.01), settings())
    assert [s.kind for s in near_it.special] == [Kind.H, Kind.LP]
    on_it = continuation(problem, problem.at(-1e-13), problem.at(0.01), settings(), start_is_special=True)
    assert [s.kind for s in on_it.special] == [Kind.LP]


def test_an_events_crossed_rule_rejects_a_neutral_saddle():
    problem = BogdanovTakensEquilibria(1.0)  # β1 = −x − x²: trace x vanishes at x = 0, a saddle there
    branch = continuation(problem, problem.at(-0.3), problem.at(-0.29), settings(bounds=((-1.0, 1.0),)))
    assert [s.kind for s in branch.special] == [], "a neutral saddle is no Hopf point"
    assert any(p.x < 0 for p in branch.points) and any(p.x > 0 for p in branch.points)


def test_both_sides_and_the_box_are_the_loops():
    problem = BogdanovTakensEquilibria(-1.0)
    branch = continuation(problem, problem.at(-0.2), problem.at(-0.19), settings(both_sides=True))
    behind, ahead = branch.ends
    assert behind.status is Status.LEFT_DOMAIN and ahead.status is Status.STOPPED
    assert branch.points[0].x < -0.6 and branch.points[-1].x > 1.2  # β1 = −1 at x = (1 − √5)/2 behind
    assert np.all(np.diff([p.x for p in branch.points]) > 0), "one curve, from one end to the other"
    assert [s.kind for s in branch.special] == [Kind.H, Kind.LP]
    for s in branch.special:
        lo, hi = sorted((branch.points[s.index - 1].x, branch.points[s.index].x))
        assert lo <= s.x <= hi


def test_the_natural_predictor_fails_at_the_fold():
    """Stepping β1 alone cannot pass β1 = ¼, where the branch turns: the method pseudo-arclength improves on."""
    problem = BogdanovTakensEquilibria(-1.0)
    branch = continuation(problem, problem.at(-0.5), problem.at(-0.49),
                          settings(predictor=Predictor.NATURAL, min_step=1e-4))
    assert branch.status is Status.FAILED and "corrector failed" in branch.message
    # It gives up where the branch's slope dx/dβ1 = 1/(1 − 2x) reaches NATURAL_SLOPE_LIMIT = 10, at x = 0.45.
    assert 0.24 < branch.points[-1].beta1 < 0.25 and 0.44 < branch.points[-1].x < 0.46
    assert [s.kind for s in branch.special] == [Kind.H]


class XCrossesZero(Event):
    """A user's own kind of point: x = 0."""

    kind = UserKind("X0", "x crosses zero")

    def value(self, problem, state):
        return float(state.u[0])


def test_a_users_event_brings_its_own_kind():
    problem = BogdanovTakensEquilibria(-1.0)
    branch = continuation(problem, problem.at(-0.5), problem.at(-0.49), settings(), events=(XCrossesZero(),))
    kinds = [s.kind for s in branch.special]
    assert kinds.count(UserKind("X0")) == 1 and Kind.H in kinds and Kind.LP in kinds  # added, not instead
    assert str(XCrossesZero.kind) == "X0"
    with pytest.raises(ValueError, match="Kind.LP"):
        UserKind("LP")


class WrongJacobian(BogdanovTakensEquilibria):
    def evaluate(self, u):
        evaluation = super().evaluate(u)
        return Evaluation(evaluation.u, evaluation.residual, evaluation.jacobian[:, :2], evaluation.data)


class WrongResidual(BogdanovTakensEquilibria):
    def evaluate(self, u):
        evaluation = super().evaluate(u)
        return Evaluation(evaluation.u, evaluation.residual[:1], evaluation.jacobian, evaluation.data)


class NoWeights(BogdanovTakensEquilibria):
    weights = None


class NoSpecialPoint(ContinuationProblem):
    weights, free = np.ones(3), (2,)
    evaluate, point, at = BogdanovTakensEquilibria.evaluate, BogdanovTakensEquilibria.point, BogdanovTakensEquilibria.at
    beta2 = -1.0


class SpecialBuiltBy(BogdanovTakensEquilibria):
    """Its special point is ``build(x, kind)``: a record that breaks rule 5 in one way."""

    def __init__(self, beta2: float, build):
        super().__init__(beta2)
        self.build = build

    def special_point(self, located, kind, coefficients, message):
        return self.build(float(located.state.u[0]), kind)


@dataclass(frozen=True)
class Unindexed:
    x: float
    kind: object


@dataclass(frozen=True)
class Unkinded:
    index: int
    x: float


class KindAsString(Event):
    kind = "LP"

    def value(self, problem, state):
        return 0.0


@pytest.mark.parametrize("problem, rule, text", [
    (WrongJacobian(-1.0), 3, r"the Jacobian has shape \(2, 2\); it must be \(2, 3\)"),
    (WrongResidual(-1.0), 3, r"the residual has shape \(1,\); with 3 unknowns it must have 2 equations"),
    (NoWeights(-1.0), 1, "no weights"),
    (NoSpecialPoint(), 5, r"no method special_point\(\)"),
    (SpecialBuiltBy(-1.0, lambda x, kind: {"x": x, "kind": kind}), 5, "returned a dict, not a dataclass"),
    (SpecialBuiltBy(-1.0, Unindexed), 5, "has no field index"),
    (SpecialBuiltBy(-1.0, lambda x, kind: Unkinded(0, x)), 5, "has no field kind"),
])
def test_a_broken_rule_is_named(problem, rule, text):
    with pytest.raises(ContractError, match=f"breaks rule {rule} of its contract: .*{text}"):
        continuation(problem, problem.at(-0.5), problem.at(-0.49), settings())


def test_an_event_without_a_kind_and_a_box_of_the_wrong_size_are_named():
    problem = BogdanovTakensEquilibria(-1.0)
    with pytest.raises(ContractError, match="event KindAsString breaks rule 1 .* a Kind or a UserKind, got 'LP'"):
        continuation(problem, problem.at(-0.5), problem.at(-0.49), settings(), events=(KindAsString(),))
    with pytest.raises(ContractError, match="bounds give 2 pairs for the 1 free parameters"):
        continuation(problem, problem.at(-0.5), problem.at(-0.49), settings(bounds=((-1, 1), (0, 1))))
