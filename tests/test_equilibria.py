"""Branches of equilibria through the one loop (``numerics.equilibria.branch``), at the default settings and through
public names, against closed forms and against AUTO-07p.

The classic: AUTO-07p's demo ``ab``, the first-order exothermic reaction A → B in a stirred tank (Uppal, Ray &
Poore 1974; Doedel's AUTO manual):

    u₁' = −u₁ + D (1 − u₁) e^{u₂},    u₂' = −u₂ + D B (1 − u₁) e^{u₂} − β u₂,    B = 14, β = 2, D free.

Its equilibria are explicit in u₁: u₂ = B u₁/(1 + β), D = u₁ e^{−u₂}/(1 − u₁); on them f_x has the trace
T = −2 − β − E + B u₁ and the determinant Δ = (1 + E)(1 + β − B u₁) + B E u₁ with E = u₁/(1 − u₁).  Its folds
are the zeros of Δ, its Hopf points the zeros of T where Δ > 0: found here by bracketing in u₁, independently of
the continuation.
"""

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from wheelset.numerics import (ContinuationSettings, Kind, Status, SymbolicVectorField, branch_from, curve_from,
                               from_equilibrium, simulate)
from wheelset.numerics.fields.examples import planar_lyapunov

import auto07p

B, BETA = 14.0, 2.0
BOUNDS = (0.0, 0.2)
LOCATION = 1e-8
"""Relative agreement of a located point with the closed form: ten times the loop's location tolerance."""


def reactor():
    u1, u2, D, b, beta = sp.symbols("u1 u2 D B beta")
    rhs = [-u1 + D * (1 - u1) * sp.exp(u2), -u2 + D * b * (1 - u1) * sp.exp(u2) - beta * u2]
    return SymbolicVectorField(rhs, [u1, u2], [D, b, beta])


def closed_form(b=B, beta=BETA, bounds=BOUNDS):
    """(folds, Hopf points, neutral saddles): D at the zeros of Δ, and at the zeros of T with Δ > 0 and with
    Δ < 0, along u₁."""
    E = lambda u: u / (1 - u)  # noqa: E731
    trace = lambda u: -2 - beta - E(u) + b * u  # noqa: E731
    det = lambda u: (1 + E(u)) * (1 + beta - b * u) + b * E(u) * u  # noqa: E731
    D = lambda u: u * np.exp(-b * u / (1 + beta)) / (1 - u)  # noqa: E731
    grid = np.linspace(1e-6, 0.99, 20001)

    def roots(g):
        values = g(grid)
        return [brentq(g, grid[k], grid[k + 1], xtol=1e-15) for k in np.nonzero(np.diff(np.sign(values)))[0]]

    inside = lambda values: [D(u) for u in values if bounds[0] < D(u) < bounds[1]]  # noqa: E731
    zeros = roots(trace)
    return (inside(roots(det)), inside(u for u in zeros if det(u) > 0), inside(u for u in zeros if det(u) < 0))


@pytest.fixture(scope="module")
def branch():
    return from_equilibrium(reactor(), [0.0, 0.0], [0.0, B, BETA], "D",
                            ContinuationSettings(bounds=(BOUNDS,)))


def test_the_reactor_branch_finds_every_fold_and_hopf_point_of_the_closed_form(branch):
    folds, hopfs, saddles = closed_form()
    assert len(folds) == 2 and len(hopfs) == 1 and len(saddles) == 1  # the saddle 3e-5 in D from a fold
    assert [s.kind for s in branch.special] == [Kind.LP, Kind.LP, Kind.H]
    assert all(s.converged for s in branch.special)
    np.testing.assert_allclose(sorted(s.parameter for s in branch.of_kind(Kind.LP)), sorted(folds), rtol=LOCATION)
    np.testing.assert_allclose(sorted(s.parameter for s in branch.of_kind(Kind.H)), sorted(hopfs), rtol=LOCATION)
    assert "edge" in branch.message and branch.points[-1].parameter <= BOUNDS[1]


def test_the_folds_coefficient_matches_a_second_difference(branch):
    field = reactor()
    for fold in branch.of_kind(Kind.LP):
        A = field.jacobian(fold.state, fold.parameters)
        q = np.linalg.svd(A)[2][-1]
        p = np.linalg.svd(A.T)[2][-1]
        p = p / (p @ q)
        h = 1e-4
        second = (field.rhs(fold.state + h * q, fold.parameters) + field.rhs(fold.state - h * q, fold.parameters)
                  - 2 * field.rhs(fold.state, fold.parameters)) / h ** 2
        assert fold.coefficient_invariant == pytest.approx(abs(0.5 * p @ second), rel=1e-5)


def test_a_neutral_saddle_is_not_a_hopf_point_and_the_normal_form_is_the_textbooks():
    """ẋ = y, ẏ = β₁ + β₂x + x² + xy: at β₂ = −1 a Hopf point at β₁ = 0 with Re c₁ = ¼ (Guckenheimer & Holmes's
    a = 1/8) and a fold at β₁ = ¼; at β₂ = +1 a neutral saddle at β₁ = 0 (trace 0, determinant −1)."""
    x, y, b1, b2 = sp.symbols("x y beta1 beta2")
    field = SymbolicVectorField([y, b1 + b2 * x + x ** 2 + x * y], [x, y], [b1, b2])
    settings = ContinuationSettings(bounds=((-1.0, 1.0),))
    hopf = from_equilibrium(field, [-0.5, 0.0], [-0.5 - 0.25, -1.0], "beta1", settings)
    located = hopf.of_kind(Kind.H)
    assert len(located) == 1 and located[0].parameter == pytest.approx(0.0, abs=1e-10)
    assert located[0].coefficient == pytest.approx(0.25, rel=1e-8)
    assert [s.parameter for s in hopf.of_kind(Kind.LP)] == pytest.approx([0.25], rel=1e-8)
    saddle = from_equilibrium(field, [0.3, 0.0], [-0.3 - 0.09, 1.0], "beta1", settings)
    assert [s.kind for s in saddle.special] == [Kind.LP] and saddle.special[0].parameter == pytest.approx(0.25)
    assert min(abs(p.parameter) for p in saddle.points) < 0.1, "the branch passes the neutral saddle"


def test_a_branch_reports_every_hopf_point_it_passes():
    """At β = 3 the reactor has no fold and two Hopf points (Δ > 0 at both zeros of T)."""
    folds, hopfs, saddles = closed_form(beta=3.0, bounds=(0.0, 0.4))
    assert folds == [] and len(hopfs) == 2 and saddles == []
    branch = from_equilibrium(reactor(), [0.0, 0.0], [0.0, B, 3.0], "D", ContinuationSettings(bounds=((0.0, 0.4),)))
    assert [s.kind for s in branch.special] == [Kind.H, Kind.H] and all(s.converged for s in branch.special)
    np.testing.assert_allclose([s.parameter for s in branch.special], hopfs, rtol=LOCATION)


def reactor_for_auto(u, par):
    e = np.exp(u[1])
    return [-u[0] + par[0] * (1 - u[0]) * e, -u[1] + par[0] * par[1] * (1 - u[0]) * e - par[2] * u[1]]


@pytest.mark.usefixtures("auto07p_required")
@pytest.mark.parametrize("beta, upper", [(BETA, BOUNDS[1]), (3.0, 0.4)])
def test_auto07p_finds_the_same_folds_and_hopf_points(beta, upper):
    ours = from_equilibrium(reactor(), [0.0, 0.0], [0.0, B, beta], "D",
                            ContinuationSettings(bounds=((0.0, upper),))).special
    theirs = auto07p.equilibria(reactor_for_auto, [0.0, B, beta], 1, [0.0, 0.0], (0.0, upper)).special
    assert [k for k, _ in theirs] == [s.kind.name for s in ours] and len(ours) >= 2
    np.testing.assert_allclose([v for _, v in theirs], [s.parameter for s in ours], rtol=1e-6)


# --- the reactor in two parameters (D, β) --------------------------------------------------------------------

TWO_PARAMETER_BOX = ((0.0, 0.2), (0.0, 5.0))
AUTO_NAMES = {"BOGDANOV_TAKENS": Kind.BT, "CUSP": Kind.CP, "GENERALIZED_HOPF": Kind.GH, "ZERO_HOPF": Kind.ZH}
"""AUTO-07p's point types on loci of equilibria by our kinds (AUTO's FOLD of a fold locus is its turning point)."""


def on_fold_curve(u):
    """(D, β) of the fold at u₁ = ``u`` (Δ = 0 solved for β; module docstring)."""
    beta = B * u * (1 - u) - 1
    return u * np.exp(-B * u / (1 + beta)) / (1 - u), beta


def on_hopf_curve(u):
    """(D, β) of the Hopf point (or neutral saddle) at u₁ = ``u`` (T = 0 solved for β)."""
    beta = B * u - 2 - u / (1 - u)
    return u * np.exp(-B * u / (1 + beta)) / (1 - u), beta


def planar_first_lyapunov(u):
    """Guckenheimer & Holmes's a of the planar reactor at the Hopf point with u₁ = ``u`` (``examples.planar_lyapunov``,
    a formula independent of the library's normal form)."""
    D, beta = on_hopf_curve(u)
    return planar_lyapunov(reactor(), [u, B * u / (1 + beta)], [D, B, beta])


@pytest.fixture(scope="module")
def reactor_curves(branch):
    first_fold, _, hopf = branch.special
    return (curve_from(branch, first_fold, ("D", "beta"), TWO_PARAMETER_BOX),
            curve_from(branch, hopf, ("D", "beta"), TWO_PARAMETER_BOX))


def test_the_reactors_fold_and_hopf_curves_are_the_closed_forms(reactor_curves):
    fold_curve, hopf_curve = reactor_curves
    widths = np.diff(TWO_PARAMETER_BOX).ravel()
    for curve, closed in ((fold_curve, on_fold_curve), (hopf_curve, on_hopf_curve)):
        expected = np.array([closed(u) for u in curve.column("state")[:, 0]])
        # on the curve to the corrector's tolerance: 1e-9 of the box in the curve's metric
        assert np.all(np.abs(curve.column("free") - expected) <= 1e-8 * widths)
    # BT where both hold, B u²(1 − u) = 1; the cusp where the fold curve's β(u₁) turns, u₁ = ½
    bt = [brentq(lambda u: B * u ** 2 * (1 - u) - 1, *bracket) for bracket in ((0.1, 0.6), (0.6, 0.99))]
    expected = {Kind.BT: sorted(on_fold_curve(u) for u in bt), Kind.CP: [(np.exp(-2.0), B / 4 - 1)]}
    assert sorted(s.kind.label for s in fold_curve.special) == ["BT", "BT", "CP"]
    for kind, points in expected.items():
        np.testing.assert_allclose(sorted(tuple(s.free) for s in fold_curve.of_kind(kind)), points, rtol=LOCATION)
    [hopf_bt] = hopf_curve.of_kind(Kind.BT)
    np.testing.assert_allclose(hopf_bt.free, expected[Kind.BT][0], rtol=LOCATION)


def test_the_reactors_generalised_hopf_point_is_where_the_planar_formula_vanishes(reactor_curves):
    _, hopf_curve = reactor_curves
    [gh] = hopf_curve.of_kind(Kind.GH)
    u = brentq(planar_first_lyapunov, gh.state[0] - 1e-3, gh.state[0] + 1e-3, xtol=1e-14)
    np.testing.assert_allclose(gh.free, on_hopf_curve(u), rtol=LOCATION)
    assert gh.converged and gh.coefficient > 0


@pytest.mark.usefixtures("auto07p_required")
def test_auto07p_finds_the_same_codimension_two_points(branch, reactor_curves):
    """AUTO-07p's loci (ISW = 2 from its own LP and H) label the same points; its GH lies 6e-6 (relative) from
    where the planar formula puts it, ours within 1e-8 (the test above), so the GH is compared at 1e-5."""
    start = auto07p.equilibria(reactor_for_auto, [0.0, B, BETA], 1, [0.0, 0.0], BOUNDS)
    for curve, kind in zip(reactor_curves, ("LP", "H")):
        locus = auto07p.equilibrium_locus(start, kind, (1, 3), TWO_PARAMETER_BOX)
        theirs = sorted(((AUTO_NAMES[name], where) for name, where in locus.special if name in AUTO_NAMES),
                        key=lambda row: row[1])
        ours = sorted(((s.kind, tuple(s.free)) for s in curve.special), key=lambda row: row[1])
        assert [k for k, _ in theirs] == [k for k, _ in ours]
        for (kind_, a), (_, b) in zip(theirs, ours):
            np.testing.assert_allclose(a, b, rtol=1e-5 if kind_ is Kind.GH else 1e-6)


def test_a_branch_of_equilibria_restarts_cycles_only_at_a_hopf_point(branch):
    with pytest.raises(ValueError, match=r"starts at a Hopf point \(H\), not at .*LP.*; curve_from follows"):
        branch_from(branch, branch.of_kind(Kind.LP)[0])


@pytest.fixture(scope="module")
def cooled():
    """β = 3: no fold of equilibria, two Hopf points joined by one family of cycles with one fold (AUTO-07p's demo
    ``ab``)."""
    return from_equilibrium(reactor(), [0.0, 0.0], [0.0, B, 3.0], "D", ContinuationSettings(bounds=((0.0, 0.4),)))


def test_the_cycles_between_the_two_hopf_points_fold_once(cooled):
    """From each Hopf point, at the defaults: the same fold of cycles, confirmed by a second multiplier at +1.

    A limitation this test keeps in view: neither branch reaches the other Hopf point, as AUTO-07p's does.  The
    lower one ends in a corrector failure; on the upper one the continuation turns back on itself on a steep,
    strongly unstable stretch (the tangent's parameter component changes sign with the nontrivial multiplier
    near 45, where a fold of a planar system's cycles needs it at +1), and the branch ends saying so instead of
    reporting a fold there and following itself back.  Once that is mended, the end asserted here changes."""
    lower, upper = (branch_from(cooled, hopf) for hopf in cooled.of_kind(Kind.H))
    folds = [branch.of_kind(Kind.LPC) for branch in (lower, upper)]
    assert [len(f) for f in folds] == [1, 1] and all(f[0].converged for f in folds)
    assert folds[0][0].parameter == pytest.approx(folds[1][0].parameter, rel=1e-8)
    assert upper.status is Status.FAILED and "turned back on itself" in upper.message, upper.message


@pytest.mark.usefixtures("auto07p_required")
def test_auto07p_finds_the_same_fold_of_cycles(cooled):
    """AUTO-07p's branch of cycles, started from one of ours near the lower Hopf point, folds where ours does."""
    hopfs = cooled.of_kind(Kind.H)
    lower = branch_from(cooled, hopfs[0])
    [ours] = lower.of_kind(Kind.LPC)
    start = lower.points[5]
    run = simulate(reactor(), start.orbit.state, start.parameters, start.period, samples=801, rtol=1e-12, atol=1e-14)
    theirs = auto07p.periodic_orbits(reactor_for_auto, start.parameters, 1, run.t, run.y.T, (0.1, 0.4), ds=0.001,
                                     nmx=400)
    # AUTO labels the two Hopf ends of the family LP too (the cycles shrink to the equilibrium there)
    fold = next(value for kind, value, _ in theirs.special
                if kind == "LPC" and all(abs(value - h.parameter) > 1e-3 for h in hopfs))
    assert ours.parameter == pytest.approx(fold, rel=1e-6)
