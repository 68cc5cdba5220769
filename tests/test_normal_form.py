"""The first Lyapunov coefficient on systems with exact answers."""
import numpy as np
import pytest
import sympy as sp

from wheelset.numerics.equilibria.hopf import hopf_point_at, locate_hopf
from wheelset.numerics.equilibria.normal_form import NotSimpleHopfError, first_lyapunov_coefficient
from wheelset.numerics.fields.examples import stuart_landau
from wheelset.numerics.fields.field import SymbolicVectorField

x, y, z = sp.symbols("x y z")


@pytest.mark.parametrize("c3, mu, nu", [(1.0, 0.0, 1.0), (-0.7, 2.0, 3.5), (2.5, -1.0, 0.2)])
def test_stuart_landau_matcont_convention(c3, mu, nu):
    hopf = hopf_point_at(stuart_landau(c3, mu, nu), [0, 0], [0.0], 0)
    assert hopf.omega == pytest.approx(nu, rel=1e-12)
    assert hopf.c1 == pytest.approx(complex(-2 * c3, -2 * mu), rel=1e-12)
    assert hopf.lyapunov == pytest.approx(-2 * c3, rel=1e-12)
    assert hopf.lyapunov_kuznetsov == pytest.approx(-2 * c3 / nu, rel=1e-12)
    assert hopf.transversality == pytest.approx(1.0, rel=1e-12)


def test_stuart_landau_is_invariant_under_rotation():
    """An orthogonal change of coordinates keeps ⟨q,q⟩ = 1, hence Re c1."""
    theta = 0.83
    R = sp.Matrix([[sp.cos(theta), -sp.sin(theta)], [sp.sin(theta), sp.cos(theta)]])
    field = stuart_landau(1.3, 0.4, 2.0)
    u = R.T * sp.Matrix([x, y])
    rotated = R * field.expressions.subs({x: u[0], y: u[1]}, simultaneous=True)
    hopf = hopf_point_at(SymbolicVectorField(list(rotated), (x, y), field.parameters), [0, 0], [0.0], 0)
    assert hopf.lyapunov == pytest.approx(-2.6, rel=1e-12)


@pytest.mark.parametrize("A", [0.5, 1.0, 2.0, 3.0])
def test_brusselator(A):
    """x' = A − (B+1)x + x²y, y' = Bx − x²y: Hopf at B = 1 + A², ω = A."""
    a, b = sp.symbols("A B")
    field = SymbolicVectorField([a - (b + 1) * x + x ** 2 * y, b * x - x ** 2 * y], (x, y), (a, b))
    hopf = locate_hopf_moving_equilibrium(field, A)
    assert hopf.parameter == pytest.approx(1 + A ** 2, rel=1e-10)
    assert hopf.omega == pytest.approx(A, rel=1e-10)
    assert hopf.lyapunov == pytest.approx(-(A ** 2 + 2) / (2 * (2 * A ** 2 + 1)), rel=1e-9)
    # Re μ = (B − 1 − A²)/2, and the equilibrium (A, B/A) moves with B.
    assert hopf.transversality == pytest.approx(0.5, rel=1e-9)
    # Found from the eigenvalues alone, the equilibrium followed from B = 0.5 by Newton's method.
    located = locate_hopf(field, [A, 0.5 / A], [A, 0.5], 1, (0.5, 2.0 + A ** 2))
    assert located.parameter == pytest.approx(1 + A ** 2, rel=1e-11)
    assert located.state == pytest.approx([A, (1 + A ** 2) / A], rel=1e-11)
    assert located.lyapunov == pytest.approx(hopf.lyapunov, rel=1e-9)


def locate_hopf_moving_equilibrium(field, A):
    return hopf_point_at(field, [A, (1 + A ** 2) / A], [A, 1 + A ** 2], 1)


def test_quadratic_terms_cancel_under_near_identity_change():
    """x = u + Q(u) adds quadratic terms (B ≠ 0) but leaves Re c1 = −2 c3 unchanged.

    The linear part is the identity, so ⟨q, q⟩ = 1 is preserved; the B-terms of
    the formula must exactly compensate the new quadratic and cubic terms.
    """
    c3 = 0.9
    field = stuart_landau(c3, 0.3, 1.7)
    u, v = sp.symbols("u v")
    psi = sp.Matrix([u + 0.8 * u ** 2 - 0.5 * u * v, v + 0.6 * v ** 2 + 1.1 * u ** 2])
    f_at_psi = field.expressions.subs({x: psi[0], y: psi[1]}, simultaneous=True)
    transformed = psi.jacobian([u, v]).inv() * f_at_psi
    new = SymbolicVectorField(list(transformed), (u, v), field.parameters)
    assert np.abs(new.derivative([0, 0], [0.0], 2)).max() > 0.1
    assert hopf_point_at(new, [0, 0], [0.0], 0).lyapunov == pytest.approx(-2 * c3, rel=1e-10)


def test_rejects_non_hopf_linearisations():
    with pytest.raises(NotSimpleHopfError, match="no eigenvalue pair"):
        first_lyapunov_coefficient(np.diag([-1.0, -2.0]), None, None)
    double_pair = np.block([[np.array([[0, -1], [1, 0]]), np.zeros((2, 2))],
                            [np.zeros((2, 2)), np.array([[0, -2], [2, 0]])]]).astype(float)
    with pytest.raises(NotSimpleHopfError, match="not one simple pair"):
        first_lyapunov_coefficient(double_pair, None, None)
    zero_and_pair = np.zeros((3, 3))
    zero_and_pair[:2, :2] = [[0, -1], [1, 0]]
    with pytest.raises(NotSimpleHopfError, match="zero eigenvalue"):
        first_lyapunov_coefficient(zero_and_pair, None, None)


def test_locate_hopf_errors():
    field = stuart_landau(1.0, 0.0, 1.0)
    with pytest.raises(ValueError, match="no eigenvalue crosses"):
        locate_hopf(field, [0, 0], [0.0], 0, (0.5, 2.0))
    with pytest.raises(ValueError, match="not an equilibrium"):
        locate_hopf(field, [1.0, 0.0], [0.0], 0, (-1.0, 1.0))
    with pytest.raises(ValueError, match="increasing"):
        locate_hopf(field, [0, 0], [0.0], 0, (1.0, -1.0))
    real_crossing = SymbolicVectorField([sp.Symbol("r") * x, -y], (x, y), (sp.Symbol("r"),))
    with pytest.raises(NotSimpleHopfError):
        locate_hopf(real_crossing, [0, 0], [0.0], 0, (-1.0, 0.7))


@pytest.mark.parametrize("seed", [3, 4])
def test_planar_formula_of_guckenheimer_and_holmes(seed):
    """With quadratic terms (B ≠ 0) the general formula (½ on all three terms, Kuznetsov) gives Re c1 = 2a of
    Guckenheimer & Holmes's closed form; eq.(20) as printed (½ on the C-term only) does not."""
    from wheelset import printed
    from wheelset.numerics.fields import examples

    rng = np.random.default_rng(seed)
    field, a = examples.planar_hopf(1.7, rng.normal(size=7).round(2), rng.normal(size=7).round(2))
    hopf = hopf_point_at(field, [0.0, 0.0], [0.0], 0)
    assert hopf.lyapunov == pytest.approx(2 * a, rel=1e-10)
    x0, p = np.zeros(2), np.zeros(1)
    printed_c1 = printed.c1_eq20_as_printed(field.jacobian(x0, p), lambda u, v: field.B(x0, p, u, v),
                                            lambda u, v, w: field.C(x0, p, u, v, w))
    assert abs(printed_c1.real - 2 * a) > 1e-2 * abs(a)
