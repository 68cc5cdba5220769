import numpy as np
import pytest
import sympy as sp

from wheelset import conicity

from wheelset.conicity import (TYPE_A_WIDTHS, TYPE_B_AMPLITUDES, ExpressionConicity, GaussianSum, is_symmetric,
                               nominal_conicity, nonlinearity_parameter, type_a, type_b, type_b_extended)

CONICITIES = [type_a(), type_b(), type_b_extended()]


@pytest.mark.parametrize("conicity", CONICITIES, ids=lambda c: c.name)
@pytest.mark.parametrize("order", [1, 2, 3, 5])
def test_hermite_derivatives_match_sympy(conicity, order):
    y = sp.Symbol("y")
    exact = sp.lambdify(y, sp.diff(conicity.expression(y), y, order))
    points = (0.0, 0.0013, -0.0041, 0.008)
    # Terms of size ~1e13 cancel at y = 0: the float reference carries their rounding.
    scale = max(abs(float(exact(point))) for point in points)
    for point in points:
        assert conicity.derivative(point, order) == pytest.approx(float(exact(point)), rel=1e-9, abs=1e-12 * scale)


def test_vectorised_evaluation():
    y = np.linspace(-0.008, 0.008, 7)
    assert np.allclose(type_b()(y), [type_b()(float(v)) for v in y])


def test_table2_families():
    assert [type_a(w).name for w in TYPE_A_WIDTHS] == ["λ_A1", "λ_A2", "λ_A3", "λ_A4"]
    assert [type_b(A).name for A in TYPE_B_AMPLITUDES] == ["λ_B1", "λ_B2", "λ_B3", "λ_B4"]
    assert type_b(0.1982)(0.0) == pytest.approx(0.5135, abs=1e-15)


def test_proposition3_signs_and_indicators():
    """Type A: λ''(0) > 0 and NP > 0; Type B: λ''(0) < 0 and NP < 0 (§4.2, §1)."""
    for w in TYPE_A_WIDTHS:
        assert type_a(w).derivative(0.0, 2) > 0 and nonlinearity_parameter(type_a(w)) > 0
    for A in TYPE_B_AMPLITUDES:
        assert type_b(A).derivative(0.0, 2) < 0 and nonlinearity_parameter(type_b(A)) < 0
    assert is_symmetric(type_a()) and is_symmetric(type_b()) and not is_symmetric(type_b_extended())
    assert 0.28 < nominal_conicity(type_b()) < 0.34


def test_bad_conicity_input():
    with pytest.raises(ValueError, match="width must be positive"):
        GaussianSum(((0.3, 0.0, 0.0),))
    with pytest.raises(ValueError, match="at least one term"):
        GaussianSum(())
    with pytest.raises(ValueError, match="non-finite"):
        GaussianSum(((np.nan, 0.0, 1.0),))
    with pytest.raises(ValueError, match="not smooth"):
        ExpressionConicity("0.2 + 40*Abs(y)")
    with pytest.raises(ValueError, match="depend on y only"):
        ExpressionConicity("0.2 + k*y**2")
    with pytest.raises(ValueError, match="order must be"):
        type_a().derivative(0.0, -1)
    with pytest.raises(ValueError, match="Type A width"):
        type_a("wide")
    with pytest.raises(ValueError, match="Type B amplitude"):
        type_b(-0.1)
    with pytest.raises(ValueError, match="three numbers"):
        GaussianSum((("big", 0.0, 1.0),))


def test_expression_conicity():
    lam = ExpressionConicity("0.2 + 30*y**2")
    assert lam(0.01) == pytest.approx(0.203)
    assert lam.derivative(0.0, 2) == pytest.approx(60.0)


def test_symmetry_blend_joins_the_even_part_to_the_sum():
    from wheelset import WheelsetModel
    base = conicity.type_b_extended()
    y = np.linspace(-0.008, 0.008, 33)
    whole, even = conicity.SymmetryBlend(base), conicity.SymmetryBlend(base, epsilon=0.0)
    for order in range(4):
        assert np.allclose(whole.derivative(y, order), base.derivative(y, order), rtol=1e-13, atol=0)
        assert np.allclose(even.derivative(-y, order), (-1) ** order * even.derivative(y, order), rtol=1e-13, atol=0)
    # λ_{−ε}(y) = λ_ε(−y): the family is symmetric about ε = 0
    assert np.allclose(conicity.SymmetryBlend(base, -0.4)(y), conicity.SymmetryBlend(base, 0.4)(-y), rtol=1e-13)
    assert conicity.is_even(even) and not conicity.is_even(whole)
    model = WheelsetModel(conicity=whole, lateral_force=True)
    assert model.symmetry is None
    assert model.symmetry_at(model.parameter_vector(speed_kmh=100.0, epsilon=0.0)) is not None
    assert model.symmetry_at(model.parameter_vector(speed_kmh=100.0, epsilon=0.5)) is None
    assert model.lambda0 == pytest.approx(base(0.0), rel=1e-15)
