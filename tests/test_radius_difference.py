"""A rolling-radius difference Δr₀ (asymmetric wear, mismatched radii): the offset equilibrium against its
closed form, the symmetry it breaks, bad input, and the first Lyapunov coefficient with B ≠ 0 against shooting."""
import numpy as np
import pytest

from wheelset import WheelsetModel, conicity, linear
from wheelset.continuation import continue_cycles
from wheelset.numerics import ContinuationSettings
from wheelset.numerics.dynamics import simulation
from wheelset.units import mm_to_m


@pytest.fixture(scope="module")
def extended():
    return WheelsetModel(conicity=conicity.type_b_extended(), lateral_force=True)


def test_at_zero_it_is_the_papers_model(extended):
    zero = extended.parameter_vector(speed_kmh=120.0, radius_difference_mm=0.0)
    assert np.array_equal(zero, extended.parameter_vector(speed_kmh=120.0))
    assert np.array_equal(extended.equilibrium(speed_kmh=120.0), np.zeros(4))
    with pytest.raises(ValueError, match="radius_difference_mm = 0.5 mm"):
        extended.linearisation(speed_kmh=120.0, radius_difference_mm=0.5)


def test_offset_of_a_constant_conicity_is_the_closed_form():
    model = WheelsetModel(conicity=conicity.ExpressionConicity("0.2"))
    x = model.equilibrium(speed_kmh=100.0, radius_difference_mm=0.8)
    y, psi = linear.offset_equilibrium(model.parameters.coefficients, 0.2, mm_to_m(0.8))
    assert x[0] == pytest.approx(y, rel=1e-12) and x[2] == pytest.approx(psi, rel=1e-12)
    assert abs(x[1]) < 1e-18 and abs(x[3]) < 1e-18


@pytest.mark.parametrize("factory", [conicity.type_b_extended, lambda: conicity.type_b(0.35)])
def test_offset_of_a_nonlinear_conicity_starts_with_the_closed_form_slope(factory):
    model = WheelsetModel(conicity=factory(), lateral_force=True)
    small = 1e-5
    x = model.equilibrium(speed_kmh=100.0, radius_difference_mm=small)
    y, psi = linear.offset_equilibrium(model.parameters.coefficients, model.lambda0, mm_to_m(small))
    assert x[0] == pytest.approx(y, rel=1e-4) and x[2] == pytest.approx(psi, rel=1e-4)


def test_the_offset_does_not_depend_on_the_speed(extended):
    states = np.array([extended.equilibrium(speed_kmh=v, radius_difference_mm=0.5) for v in (50.0, 150.0, 300.0)])
    assert np.abs(np.diff(states, axis=0)).max() < 1e-12 * np.abs(states).max()
    assert np.linalg.norm(extended.rhs(states[0], speed_kmh=80.0, radius_difference_mm=0.5)) < 1e-12


def test_a_radius_difference_breaks_the_symmetry():
    model = WheelsetModel(conicity=conicity.type_b(0.35))
    assert model.symmetry is not None
    assert model.symmetry_at(model.parameter_vector(speed_kmh=100.0)) is not None
    assert model.symmetry_at(model.parameter_vector(speed_kmh=100.0, radius_difference_mm=0.1)) is None
    hopf = model.hopf(radius_difference_mm=0.1)
    with pytest.raises(ValueError, match="radius difference"):
        continue_cycles(model, hopf, speed_kmh=(90.0, 130.0), symmetric=True, progress=False)


@pytest.mark.parametrize("value, message", [(10.0, "radius_difference_mm = 10.0 mm is outside"),
                                            (float("nan"), "radius_difference_mm must be a finite number \\(mm\\)"),
                                            ("0.3", "radius_difference_mm must be a finite number")])
def test_bad_radius_difference_is_named_with_its_unit(extended, value, message):
    with pytest.raises(ValueError, match=message):
        extended.parameter_vector(speed_kmh=100.0, radius_difference_mm=value)


def test_both_units_at_once_are_refused(extended):
    with pytest.raises(TypeError, match="radius_difference_mm= \\(mm\\) or radius_difference= \\(m\\)"):
        extended.parameter_vector(speed_kmh=100.0, radius_difference_mm=0.1, radius_difference=1e-4)


@pytest.mark.parametrize("offset_mm", [0.0, 0.5])
def test_first_lyapunov_coefficient_predicts_the_shooting_cycles(extended, offset_mm):
    """Near the Hopf point the cycle's half peak-to-peak in y is 2|q_y|·√(−d Δv / Re c1) (d = dRe μ/dv) to
    first order: the ratio of the shooting cycles' to it, extrapolated to zero amplitude in A², is 1.  At
    Δr₀ = 0.5 mm the quadratic form B ≠ 0 enters c1 (at 0 it is eq.(25)'s λ'(0) alone)."""
    hopf = extended.hopf(radius_difference_mm=offset_mm, speed_kmh=(20.0, 400.0))
    branch = continue_cycles(extended, hopf, speed_kmh=(hopf.speed_kmh - 1, hopf.speed_kmh + 1), progress=False,
                             coefficients=False, settings=ContinuationSettings(max_points=30))
    q_y = abs(hopf.normal_form.q[0])
    amplitudes, ratios = [], []
    for point in branch.points:
        orbit = point.orbit
        run = simulation.simulate(extended.field, orbit.state, orbit.parameters, orbit.period, samples=801)
        half = np.ptp(run.y[0]) / 2
        if 5e-5 < half < 2.5e-4:
            amplitudes.append(half)
            ratios.append(half / (2 * q_y * np.sqrt(-hopf.transversality * (point.speed - hopf.speed) / hopf.lyapunov)))
    assert len(ratios) >= 2
    slope, intercept = np.polyfit(np.square(amplitudes), ratios, 1)
    assert intercept == pytest.approx(1.0, abs=2e-3)
