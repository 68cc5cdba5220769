"""A model that is not the wheelset, driven end to end through the generic layer's public names only.

Rössler's system (O. E. Rössler, Phys. Lett. A 57, 397, 1976), ẋ = −y − z, ẏ = x + a y, ż = b + z (x − c),
at b = 2, c = 4: its inner equilibrium has a Hopf point in a (checked against the Routh–Hurwitz condition of
its characteristic polynomial), the cycles born there double their period further on, and the flip curve
runs in (a, c).  AUTO-07p, an independent code (orthogonal collocation), follows the same cycles from one of
ours and the same flip curve, and must agree to 1e-7.
"""

import numpy as np
import pytest
import sympy as sp
from scipy.optimize import brentq

from wheelset import numerics
from wheelset.numerics import (ContinuationSettings, Flow, Kind, ParameterValue, PeriodicOrbitProblem, Shooting,
                               Status, SymbolicVectorField, curve_from, follow_equilibrium, from_hopf, locate_hopf,
                               simulate)

import auto07p

USED = ["ContinuationSettings", "Flow", "Kind", "ParameterValue", "PeriodicOrbitProblem", "Shooting", "Status",
        "SymbolicVectorField", "curve_from", "follow_equilibrium", "from_hopf", "locate_hopf", "simulate"]
x, y, z, a, b, c = sp.symbols("x y z a b c")
B, C = 2.0, 4.0
CROSSINGS = (3.5, 5.0)
"""Values of c where the flip curve is compared with AUTO-07p's (its UZR points)."""


def test_only_public_names_are_used():
    assert set(USED) <= set(numerics.__all__)


def inner_equilibrium(A):
    zz = (C - np.sqrt(C * C - 4 * A * B)) / (2 * A)
    return np.array([A * zz, -zz, zz])


def routh_hurwitz_hopf() -> float:
    """The a where p1 p2 = p3 for the characteristic polynomial λ³ + p1 λ² + p2 λ + p3 of the inner equilibrium."""
    lam = sp.Symbol("lam")
    X, Z = sp.symbols("X Z")
    J = sp.Matrix([[0, -1, -1], [1, a, 0], [Z, 0, X - c]])
    p = sp.Poly((lam * sp.eye(3) - J).det(), lam).all_coeffs()
    condition = sp.lambdify((a, X, Z), (p[1] * p[2] - p[3]).subs(c, C))
    return brentq(lambda A: condition(A, *inner_equilibrium(A)[[0, 2]]), 0.05, 0.2, xtol=1e-15)


@pytest.fixture(scope="module")
def route():
    field = SymbolicVectorField([-y - z, x + a * y, b + z * (x - c)], (x, y, z), (a, b, c))
    flow = Flow(field)
    start = follow_equilibrium(field, inner_equilibrium(0.05) + 1e-3, [0.05, B, C])
    hopf = locate_hopf(field, start, [0.05, B, C], "a", (0.05, 0.2))
    problem = PeriodicOrbitProblem.for_hopf(Shooting(flow, 2), hopf)
    branch = from_hopf(problem, hopf, ContinuationSettings(bounds=((0.05, 0.45),)))
    (pd,) = branch.of_kind(Kind.PD)
    events = tuple(ParameterValue("c", value) for value in CROSSINGS)
    curve = curve_from(branch, pd, ("a", "c"), ((0.05, 0.6), (3.0, 6.0)), events=events)
    return field, flow, hopf, branch, pd, curve


def test_hopf_point_of_the_moving_equilibrium(route):
    field, _, hopf, _, _, _ = route
    assert hopf.parameter == pytest.approx(routh_hurwitz_hopf(), rel=1e-10)
    assert hopf.state == pytest.approx(inner_equilibrium(hopf.parameter), rel=1e-10)
    assert hopf.supercritical and hopf.transversality > 0


def test_cycles_to_the_flip_and_the_flip_curve(route):
    _, flow, hopf, branch, pd, curve = route
    assert [s.kind for s in branch.special] == [Kind.PD] and branch.status is Status.LEFT_DOMAIN
    assert pd.converged and min(abs(pd.multipliers + 1)) < 1e-6 and pd.coefficient < 0
    assert all(p.stable for p in branch.points[1:pd.index]) and not branch.points[pd.index].stable
    # Just past the flip the attractor is the period-2 cycle: two distinct maxima of x in turn.
    past = pd.orbit.parameters.copy()
    past[0] += 0.01
    run = simulate(flow.field, pd.orbit.state, past, 400.0, samples=40001, rtol=1e-10, atol=1e-12)
    xs = run.y[0, run.t > 300]
    peaks = xs[1:-1][(xs[1:-1] > xs[:-2]) & (xs[1:-1] > xs[2:])]
    assert np.ptp(peaks) > 0.05 and np.ptp(peaks[::2]) < 1e-3
    assert curve.status is Status.LEFT_DOMAIN and [s.kind for s in curve.special] == [Kind.UZ, Kind.UZ]
    # Each point's monodromy integrated afresh from its orbit has a multiplier −1 (the reported multipliers are
    # the corrector's last evaluation's, accurate to about 1e3 tolerances: not what this checks).
    for point in curve.points[::5]:
        fresh = flow.run(point.orbit.state, point.period, point.orbit.parameters, monodromy=True).monodromy
        assert np.min(np.abs(np.linalg.eigvals(fresh) + 1)) < 1e-6


@pytest.mark.usefixtures("auto07p_required")
def test_auto07p_finds_the_same_flip_and_flip_curve(route):
    field, _, _, branch, pd, curve = route
    start = branch.points[5]
    run = simulate(field, start.orbit.state, start.parameters, start.period, samples=801, rtol=1e-12, atol=1e-14)

    def func(u, par):
        return [-u[1] - u[2], u[0] + par[0] * u[1], par[1] + u[2] * (u[0] - par[2])]

    theirs = auto07p.periodic_orbits(func, start.parameters, 1, run.t, run.y.T, (0.05, 0.45))
    ((kind, a_pd, period),) = [s for s in theirs.special if s[0] == "PD"]
    assert a_pd == pytest.approx(pd.parameter, rel=1e-7) and period == pytest.approx(pd.period, rel=1e-7)
    locus = auto07p.locus(theirs, "PD", (1, 3), ((0.05, 0.6), (3.0, 6.0)), uzr={3: list(CROSSINGS)})
    at = {round(cv, 6): av for name, (av, cv) in locus.special if name == "USER_SPECIFIED_VALUE"}
    for point in curve.of_kind(Kind.UZ):
        a_ours, c_ours = point.free
        assert at[round(c_ours, 6)] == pytest.approx(a_ours, rel=1e-7), c_ours
