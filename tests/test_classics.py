"""Classic systems the library was not written for, at the default settings, through public names only, their
parameters given by name: Lorenz's (a subcritical Hopf point whose cycles end at a homoclinic orbit) and the
Brusselator (a supercritical one, its branch ending on the edge of its box)."""
import numpy as np
import pytest
import sympy as sp

from wheelset import numerics
from wheelset.numerics import (ContinuationSettings, Flow, PeriodicOrbitProblem, Shooting, Status,
                               SymbolicVectorField, follow_equilibrium, from_hopf, locate_hopf, simulate)

USED = ["ContinuationSettings", "Flow", "PeriodicOrbitProblem", "Shooting", "Status", "SymbolicVectorField",
        "follow_equilibrium", "from_hopf", "locate_hopf", "simulate"]

SIGMA, B_LORENZ = 10.0, 8.0 / 3.0
SPARROW_HOMOCLINIC_R = 13.9266
"""Sparrow (*The Lorenz Equations*, 1982): the homoclinic orbit of the origin at r ≈ 13.926."""


def test_only_public_names_are_used():
    assert set(USED) <= set(numerics.__all__)


@pytest.fixture(scope="module")
def lorenz():
    x, y, z, s, r, b = sp.symbols("x y z sigma r b")
    field = SymbolicVectorField([s * (y - x), r * x - y - x * z, x * y - b * z], (x, y, z), (s, r, b))
    p = [SIGMA, 20.0, B_LORENZ]
    e = np.sqrt(B_LORENZ * (20.0 - 1))
    hopf = locate_hopf(field, follow_equilibrium(field, [e, e, 19.0], p), p, "r", (20.0, 30.0))
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(field), 4), hopf)
    return hopf, from_hopf(problem, hopf, ContinuationSettings(bounds=((10.0, 30.0),)))


def test_lorenz_hopf_point_is_exact_and_subcritical(lorenz):
    hopf, _ = lorenz
    r_hopf = SIGMA * (SIGMA + B_LORENZ + 3) / (SIGMA - B_LORENZ - 1)  # 470/19
    assert hopf.parameter == pytest.approx(r_hopf, rel=1e-12)
    assert hopf.omega == pytest.approx(np.sqrt(B_LORENZ * (SIGMA + r_hopf)), rel=1e-12)
    assert not hopf.supercritical


def test_lorenz_cycles_end_at_the_homoclinic_orbit(lorenz):
    _, branch = lorenz
    assert branch.status is Status.STOPPED and "homoclinic" in branch.message
    assert abs(branch.points[-1].parameter - SPARROW_HOMOCLINIC_R) < 0.1
    assert not any(p.stable for p in branch.points)  # the cycles of a subcritical Hopf point are saddles
    periods = [p.period for p in branch.points]
    assert periods[-1] > 4 * periods[0]


@pytest.fixture(scope="module")
def brusselator():
    x, y, a, b = sp.symbols("x y A B")
    field = SymbolicVectorField([a - (b + 1) * x + x ** 2 * y, b * x - x ** 2 * y], (x, y), (a, b))
    p = [1.0, 1.5]
    hopf = locate_hopf(field, follow_equilibrium(field, [1.0, 1.5], p), p, "B", (1.5, 3.0))
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(field)), hopf)
    return field, hopf, from_hopf(problem, hopf, ContinuationSettings(bounds=((1.5, 3.0),)))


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
