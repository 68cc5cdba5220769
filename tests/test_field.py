"""Exact symbolic derivatives against finite differences (an independent check)."""
import numpy as np
import pytest
import sympy as sp

from wheelset.numerics.fields.field import SymbolicVectorField
from wheelset.numerics.fields.tensors import contract


def finite_difference(f, x, h=1e-6):
    x = np.asarray(x, dtype=float)
    h = np.broadcast_to(np.asarray(h, dtype=float), x.shape)
    columns = []
    for j in range(len(x)):
        e = np.zeros_like(x)
        e[j] = h[j]
        columns.append((f(x + e) - f(x - e)) / (2 * h[j]))
    return np.stack(columns, axis=-1)


def test_wheelset_derivatives_match_finite_differences(model_extended, rng):
    field = model_extended.field
    p = model_extended.parameter_vector(speed=35.0)
    x = rng.normal(scale=[2e-3, 5e-2, 1e-3, 3e-2])
    J = field.jacobian(x, p)
    assert np.allclose(J, finite_difference(lambda z: field.rhs(z, p), x, 1e-7), rtol=1e-6, atol=1e-6 * np.abs(J).max())
    D2 = field.derivative(x, p, 2)
    assert np.allclose(D2, finite_difference(lambda z: field.jacobian(z, p), x, 1e-7), rtol=1e-5, atol=1e-6 * np.abs(D2).max())
    D3 = field.derivative(x, p, 3)
    assert np.allclose(D3, finite_difference(lambda z: field.derivative(z, p, 2), x, 1e-7), rtol=1e-4, atol=1e-5 * np.abs(D3).max())
    # Every parameter column, each with a step that is never zero (Δr0 is 0 here), compared as the change of f for
    # a relative change of the parameter (p_j ∂f/∂p_j, with |p_j| at least 1e-3): the Gaussians' shape parameters
    # have derivatives near underflow whose own relative error means nothing.
    dp = field.parameter_jacobian(x, p)
    size = np.maximum(np.abs(p), 1e-3)
    fd = finite_difference(lambda q: field.rhs(x, q), p, 1e-6 * size)
    allowed = 1e-8 * np.abs(field.rhs(x, p)).max() + 1e-6 * np.abs(dp) * size
    assert np.all(np.abs(dp - fd) * size <= allowed)


def test_tensors_are_symmetric(model_extended):
    D4 = model_extended.field.derivative(np.array([1e-3, 0, 2e-4, 0]), model_extended.parameter_vector(speed=30.0), 4)
    assert np.allclose(D4, np.transpose(D4, (0, 2, 1, 3, 4)))
    assert np.allclose(D4, np.transpose(D4, (0, 4, 3, 2, 1)))


def test_contract_matches_einsum(rng):
    T = rng.normal(size=(3, 3, 3, 3))
    u, v, w = (rng.normal(size=3) + 1j * rng.normal(size=3) for _ in range(3))
    assert np.allclose(contract(T, u, v, w), np.einsum("ijkl,j,k,l->i", T, u, v, w))
    with pytest.raises(ValueError, match="needs 3 vectors"):
        contract(T, u, v)


def test_rejects_bad_fields():
    x, y, r = sp.symbols("x y r")
    with pytest.raises(ValueError, match="not smooth"):
        SymbolicVectorField([sp.Abs(x), y], (x, y), (r,))
    with pytest.raises(ValueError, match="undeclared"):
        SymbolicVectorField([x * sp.Symbol("k"), y], (x, y), (r,))
    with pytest.raises(ValueError, match="expressions for"):
        SymbolicVectorField([x], (x, y), (r,))
