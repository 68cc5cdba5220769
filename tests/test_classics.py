"""Classic systems the library was not written for, at the default settings, through public names only, their
parameters given by name, against their published values and against AUTO-07p (its cycles started from one of
ours, since bifpy cannot switch at a Hopf point): Lorenz's (the pitchfork of its origin, a subcritical Hopf point
whose cycles end at a homoclinic orbit), the Brusselator (a supercritical one, its branch ending on the edge of its box) and a torus
bifurcation of cycles known exactly (``examples.exact_torus``).  The reactor of AUTO-07p's demo ``ab`` (folds and
Hopf points of equilibria, their curves) is in ``test_equilibria.py``, Rössler's flip and flip curve in
``test_user_model.py``."""
import re

import numpy as np
import pytest
import sympy as sp

from wheelset import numerics
from wheelset.numerics import (ContinuationSettings, Flow, Kind, PeriodicOrbitProblem, PeriodValue, Scales,
                               Shooting, Status, SymbolicVectorField, follow_equilibrium, from_equilibrium, from_hopf,
                               from_orbits, locate_hopf, simulate)
from wheelset.numerics.fields.examples import exact_torus

import auto07p

USED = ["ContinuationSettings", "Flow", "Kind", "PeriodicOrbitProblem", "PeriodValue", "Scales", "Shooting", "Status",
        "SymbolicVectorField", "follow_equilibrium", "from_equilibrium", "from_hopf", "from_orbits", "locate_hopf", "simulate"]
LORENZ_PERIODS = (1.0, 2.0)
"""Periods at which Lorenz's branch is compared with AUTO-07p's (the parameter alone names no point near the
homoclinic end, where the period grows without bound)."""
BRUSSELATOR_PERIODS = (6.5, 7.0)
needs_auto = pytest.mark.usefixtures("auto07p_required")


def auto_from(field, point, free: int, bounds, periods, func, ds):
    """AUTO-07p's branch of cycles from our cycle ``point``, in PAR(``free``), with user points at ``periods``:
    their (parameter, period)."""
    run = simulate(field, point.orbit.state, point.parameters, point.period, samples=801, rtol=1e-12, atol=1e-14)
    theirs = auto07p.periodic_orbits(func, point.parameters, free, run.t, run.y.T, bounds, uzr={11: list(periods)},
                                     kinds={"USER_SPECIFIED_VALUE": "UZ", "TORUS": "NS"}, ds=ds)
    return theirs.special

SIGMA, B_LORENZ = 10.0, 8.0 / 3.0
SPARROW_HOMOCLINIC_R = 13.9266
"""Sparrow (*The Lorenz Equations*, 1982): the homoclinic orbit of the origin at r ≈ 13.926."""


def test_only_public_names_are_used():
    assert set(USED) <= set(numerics.__all__)


def lorenz_field():
    x, y, z, s, r, b = sp.symbols("x y z sigma r b")
    return SymbolicVectorField([s * (y - x), r * x - y - x * z, x * y - b * z], (x, y, z), (s, r, b))


@pytest.fixture(scope="module")
def lorenz():
    field = lorenz_field()
    p = [SIGMA, 20.0, B_LORENZ]
    e = np.sqrt(B_LORENZ * (20.0 - 1))
    hopf = locate_hopf(field, follow_equilibrium(field, [e, e, 19.0], p), p, "r", (20.0, 30.0))
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(field), 4), hopf)
    events = [PeriodValue(T) for T in LORENZ_PERIODS]
    return hopf, from_hopf(problem, hopf, ContinuationSettings(bounds=((10.0, 30.0),)), events=events)


R_HOPF = SIGMA * (SIGMA + B_LORENZ + 3) / (SIGMA - B_LORENZ - 1)
"""470/19: where the equilibria C± = (±√(b(r−1)), ±√(b(r−1)), r − 1) have the pair ±iω."""


@pytest.fixture(scope="module")
def lorenz_equilibria():
    """The origin's branch in r from r = 0.5 and the branch of C+ from r = 1.5, at the default settings."""
    settings = ContinuationSettings(bounds=((0.0, 30.0),))
    origin = from_equilibrium(lorenz_field(), [0.0, 0.0, 0.0], [SIGMA, 0.5, B_LORENZ], "r", settings)
    e = np.sqrt(B_LORENZ * 0.5)
    c_plus = from_equilibrium(lorenz_field(), [e, e, 0.5], [SIGMA, 1.5, B_LORENZ], "r", settings)
    return origin, c_plus


def test_lorenz_origin_has_its_pitchfork_at_r_1_and_c_plus_its_hopf_point(lorenz_equilibria):
    """det f_x(0) = bσ(r − 1): a branch point at r = 1, found although it lies in the branch's first step (from
    r = 0.5 the default step reaches r = 1.1); C+ has one Hopf point, at 470/19, and no branch point."""
    origin, c_plus = lorenz_equilibria
    assert [s.kind for s in origin.special] == [Kind.BP] and origin.special[0].converged
    assert origin.special[0].index == 1, "in the first step"
    assert origin.special[0].parameter == pytest.approx(1.0, rel=1e-8)
    assert origin.points[0].stable and origin.points[-1].unstable_dimension == 1
    assert [s.kind for s in c_plus.special] == [Kind.H] and c_plus.special[0].converged
    assert c_plus.special[0].parameter == pytest.approx(R_HOPF, rel=1e-8)


def lorenz_for_auto(u, par):
    return [par[0] * (u[1] - u[0]), par[1] * u[0] - u[1] - u[0] * u[2], u[0] * u[1] - par[2] * u[2]]


@needs_auto
def test_auto07p_finds_the_same_pitchfork_and_hopf_points(lorenz_equilibria):
    """AUTO-07p labels the origin's BP at r = 1, switches there onto C+ and C− by itself and labels a Hopf point
    on each: at our BP and our Hopf point of C+, to 1e-6 relative."""
    origin, c_plus = lorenz_equilibria
    theirs = auto07p.equilibria(lorenz_for_auto, [SIGMA, 0.5, B_LORENZ], 2, [0.0, 0.0, 0.0], (0.0, 30.0)).special
    assert [kind for kind, _ in theirs] == ["BP", "H", "H"]
    np.testing.assert_allclose([where for _, where in theirs],
                               [origin.special[0].parameter] + 2 * [c_plus.special[0].parameter], rtol=1e-6)


def test_lorenz_hopf_point_is_exact_and_subcritical(lorenz):
    hopf, _ = lorenz
    assert hopf.parameter == pytest.approx(R_HOPF, rel=1e-12)
    assert hopf.omega == pytest.approx(np.sqrt(B_LORENZ * (SIGMA + R_HOPF)), rel=1e-12)
    assert not hopf.supercritical


def test_lorenz_cycles_end_at_the_homoclinic_orbit(lorenz):
    _, branch = lorenz
    assert branch.status is Status.STOPPED and "homoclinic" in branch.message
    assert abs(branch.points[-1].parameter - SPARROW_HOMOCLINIC_R) < 0.1
    assert not any(p.stable for p in branch.points)  # the cycles of a subcritical Hopf point are saddles
    periods = [p.period for p in branch.points]
    assert periods[-1] > 4 * periods[0]


def test_lorenz_with_one_segment_stalls_and_advises_the_segments_that_reach_the_homoclinic_orbit(lorenz):
    hopf, _ = lorenz
    settings = ContinuationSettings(bounds=((10.0, 30.0),))
    stalled = from_hopf(PeriodicOrbitProblem.for_hopf(Shooting(Flow(lorenz_field())), hopf), hopf, settings)
    assert stalled.status is Status.MAX_POINTS
    advised = re.search(r"more segments, Shooting\(flow, (\d+)\)", stalled.message)
    assert advised, stalled.message
    segments = int(advised.group(1))
    assert segments > 1
    branch = from_hopf(PeriodicOrbitProblem.for_hopf(Shooting(Flow(lorenz_field()), segments), hopf), hopf, settings)
    assert branch.status is Status.STOPPED and "homoclinic" in branch.message
    assert abs(branch.points[-1].parameter - SPARROW_HOMOCLINIC_R) < 0.1


@pytest.fixture(scope="module")
def brusselator():
    x, y, a, b = sp.symbols("x y A B")
    field = SymbolicVectorField([a - (b + 1) * x + x ** 2 * y, b * x - x ** 2 * y], (x, y), (a, b))
    p = [1.0, 1.5]
    hopf = locate_hopf(field, follow_equilibrium(field, [1.0, 1.5], p), p, "B", (1.5, 3.0))
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(field)), hopf)
    events = [PeriodValue(T) for T in BRUSSELATOR_PERIODS]
    return field, hopf, from_hopf(problem, hopf, ContinuationSettings(bounds=((1.5, 3.0),)), events=events)


def test_brusselator_cycles_start_at_the_defaults_and_end_on_the_box(brusselator):
    field, hopf, branch = brusselator
    assert hopf.parameter == pytest.approx(2.0, rel=1e-12) and hopf.omega == pytest.approx(1.0, rel=1e-12)
    assert hopf.supercritical
    assert branch.status is Status.LEFT_DOMAIN and "edge" in branch.message
    assert branch.points[-1].parameter == 3.0
    assert all(p.stable for p in branch.points[1:])
    last = branch.points[-1]
    run = simulate(field, last.orbit.state, last.orbit.parameters, last.period, samples=2, rtol=1e-12, atol=1e-14)
    assert run.y[:, -1] == pytest.approx(last.orbit.state, abs=1e-7)


def compare_user_points(ours, theirs):
    """Our UZ points (parameter, period) against AUTO-07p's, in the order of the period, to 1e-6 relative."""
    ours = sorted((s.period, s.parameter) for s in ours)
    theirs = sorted((period, value) for kind, value, period in theirs if kind == "UZ")
    assert len(ours) == len(theirs) >= 2
    np.testing.assert_allclose(theirs, ours, rtol=1e-6)


@needs_auto
def test_auto07p_has_lorenz_cycles_at_the_same_parameters_for_the_same_periods(lorenz):
    _, branch = lorenz
    assert [s.kind for s in branch.of_kind(Kind.UZ)] == [Kind.UZ, Kind.UZ]

    def func(u, par):
        return [par[0] * (u[1] - u[0]), par[1] * u[0] - u[1] - u[0] * u[2], u[0] * u[1] - par[2] * u[2]]

    start = branch.points[2]
    theirs = auto_from(lorenz_field(), start, 2, (10.0, 30.0), LORENZ_PERIODS, func, ds=-0.01)
    compare_user_points(branch.of_kind(Kind.UZ), theirs)


@needs_auto
def test_auto07p_has_brusselator_cycles_at_the_same_parameters_for_the_same_periods(brusselator):
    field, _, branch = brusselator

    def func(u, par):
        return [par[0] - (par[1] + 1) * u[0] + u[0] ** 2 * u[1], par[1] * u[0] - u[0] ** 2 * u[1]]

    theirs = auto_from(field, branch.points[2], 2, (1.5, 3.0), BRUSSELATOR_PERIODS, func, ds=0.01)
    compare_user_points(branch.of_kind(Kind.UZ), theirs)


@pytest.fixture(scope="module")
def torus():
    """``examples.exact_torus``: the cycle ρ = 1, Z = 0 of period 2π for every μ, its transverse multipliers
    e^{2π(μ ± iν)}: a torus bifurcation exactly at μ = 0, with rotation number ν."""
    field = exact_torus(-1.0, 0.3)
    flow = Flow(field)
    shooting = Shooting(flow, 2)
    first, second = (shooting.correct(np.array([1.0, 0.0, 0.0]), 2 * np.pi, [mu]) for mu in (-0.3, -0.29))
    problem = PeriodicOrbitProblem(shooting, first.parameters, "mu", Scales(1.0, 2 * np.pi, 0.1))
    return field, from_orbits(problem, first, second, ContinuationSettings(bounds=((-0.3, 0.3),)))


def test_the_torus_bifurcation_is_where_it_is_exactly(torus):
    _, branch = torus
    [ns] = branch.of_kind(Kind.NS)
    assert ns.converged and ns.parameter == pytest.approx(0.0, abs=1e-9)
    assert ns.period == pytest.approx(2 * np.pi, rel=1e-9)
    pair = ns.multipliers[np.argmax(ns.multipliers.imag)]
    assert abs(pair) == pytest.approx(1.0, abs=1e-6) and np.angle(pair) == pytest.approx(2 * np.pi * 0.3, rel=1e-6)


@needs_auto
def test_auto07p_finds_the_same_torus_bifurcation(torus):
    field, branch = torus

    def func(u, par):
        rho = np.sqrt(u[0] ** 2 + u[1] ** 2)
        c, s, a, b = u[0] / rho, u[1] / rho, rho - 1, u[2]
        growth = par[0] - (a ** 2 + b ** 2)
        adot, bdot = growth * a - 0.3 * b, growth * b + 0.3 * a
        return [adot * c - (1 + a) * s, adot * s + (1 + a) * c, bdot]

    theirs = auto_from(field, branch.points[2], 1, (-0.3, 0.3), (), func, ds=0.01)
    [(kind, mu, period)] = [row for row in theirs if row[0] == "NS"]
    [ns] = branch.of_kind(Kind.NS)
    assert mu == pytest.approx(ns.parameter, abs=1e-6) and period == pytest.approx(ns.period, rel=1e-6)
