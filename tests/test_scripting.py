"""What a user scripts with: parameters by name or index (one index space, clear errors), a branch's values as
columns, user points watched besides the problem's own events, a branch that ends on its box."""
import numpy as np
import pytest
import sympy as sp

from wheelset.numerics import (ContinuationSettings, Flow, Kind, ParameterValue, PeriodicOrbitProblem, Shooting,
                               Status, SymbolicVectorField, branch_from, from_equilibrium, from_hopf, hopf_point_at)

x, y, mu, c = sp.symbols("x y mu c")
FIELD = SymbolicVectorField([mu * x - y - x * (x ** 2 + y ** 2) + c * x ** 5, x + mu * y - y * (x ** 2 + y ** 2)],
                            (x, y), (c, mu))
"""A supercritical Hopf point at μ = 0 (the second parameter); cycles of radius √μ when c = 0."""


@pytest.fixture(scope="module")
def branch():
    hopf = hopf_point_at(FIELD, [0.0, 0.0], [0.0, 0.0], "mu")
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(FIELD)), hopf)
    return from_hopf(problem, hopf, ContinuationSettings(bounds=((-0.1, 0.5),)),
                     events=(ParameterValue("mu", 0.25),))


def test_a_parameter_is_named_or_indexed_alike():
    assert FIELD.parameter_index("mu") == FIELD.parameter_index(1) == 1
    with pytest.raises(ValueError, match=r"no parameter 'r'; the parameters are \['c', 'mu'\]"):
        FIELD.parameter_index("r")
    with pytest.raises(ValueError, match="parameter index 2 out of range"):
        FIELD.parameter_index(2)
    with pytest.raises(TypeError, match="by its name or its index"):
        FIELD.parameter_index(1.0)


def test_user_points_are_watched_besides_the_problem_s_own(branch):
    (uz,) = branch.of_kind(Kind.UZ)
    assert uz.parameter == pytest.approx(0.25, abs=1e-12)
    assert uz.amplitude == pytest.approx(0.5, rel=1e-6)  # radius √μ
    assert [s.kind for s in branch.special] == [Kind.UZ]  # no fold or flip on this branch: nothing else to find


def test_a_user_point_on_a_parameter_that_is_not_free_is_refused(branch):
    hopf = hopf_point_at(FIELD, [0.0, 0.0], [0.0, 0.0], "mu")
    problem = PeriodicOrbitProblem.for_hopf(Shooting(Flow(FIELD)), hopf)
    with pytest.raises(ValueError, match=r"parameter 'c' is not free here; the free parameters are \['mu'\]"):
        from_hopf(problem, hopf, ContinuationSettings(bounds=((-0.1, 0.5),)), events=(ParameterValue("c", 0.1),))


def test_columns_and_the_box_s_edge(branch):
    mus, amplitudes = branch.column("parameter"), branch.column("amplitude")
    assert mus.shape == amplitudes.shape == (len(branch.points),)
    assert amplitudes[1:] == pytest.approx(np.sqrt(mus[1:]), rel=1e-6)
    assert branch.column("parameter", special=True) == pytest.approx([0.25])
    with pytest.raises(AttributeError, match="no column 'speed'"):
        branch.column("speed")
    assert branch.status is Status.LEFT_DOMAIN and mus[-1] == 0.5 and "edge" in branch.message


def test_a_branch_pickles_without_its_source(branch):
    import pickle
    assert branch.source is not None  # what branch_from and curve_from reuse, in this process
    copy = pickle.loads(pickle.dumps(branch))
    assert copy.source is None and len(copy.points) == len(branch.points)


def test_the_cycles_restart_from_a_hopf_point_of_a_branch_of_equilibria(branch):
    """``branch_from(equilibria, H)``: the cycles of the explicit chain (``hopf_point_at``, ``for_hopf``,
    ``from_hopf``), with nothing re-supplied but the user point; their radius √μ there."""
    equilibria = from_equilibrium(FIELD, [0.0, 0.0], [0.0, -0.1], "mu", ContinuationSettings(bounds=((-0.1, 0.5),)))
    [hopf] = equilibria.of_kind(Kind.H)
    cycles = branch_from(equilibria, hopf, events=(ParameterValue("mu", 0.25),))
    assert [s.kind for s in cycles.special] == [s.kind for s in branch.special] == [Kind.UZ]
    assert cycles.special[0].amplitude == pytest.approx(branch.special[0].amplitude, rel=1e-7)
    assert cycles.special[0].amplitude == pytest.approx(0.5, rel=1e-6)
    assert cycles.status is branch.status
