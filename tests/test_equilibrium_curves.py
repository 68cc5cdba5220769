"""Curves of folds and of Hopf points of equilibria in two parameters (``numerics.codim2.equilibrium_curves``), at
the default settings and through public names, on normal forms whose curves and codimension-2 points are known in
closed form (Kuznetsov, *Elements of Applied Bifurcation Theory*, ch. 8)."""
import numpy as np
import pytest
import sympy as sp

from wheelset.numerics import (ContinuationSettings, Kind, SymbolicVectorField, equilibrium_curve,
                               from_equilibrium)

BOX = ((-1.0, 1.0), (-1.0, 1.0))
LOCATION = 1e-8


def located(field, start, parameters, parameter, kind, direction=1.0):
    """The first point of ``kind`` on the branch of equilibria through ``start``."""
    branch = from_equilibrium(field, start, parameters, parameter, ContinuationSettings(bounds=((-1.0, 1.0),)),
                              direction=direction)
    return branch.of_kind(kind)[0]


@pytest.fixture(scope="module")
def bogdanov_takens():
    """ẋ = y, ẏ = β₁ + β₂x + x² + xy: folds on β₁ = β₂²/4 (x = −β₂/2), Hopf points on β₁ = 0, β₂ < 0 (x = 0,
    ω² = −β₂), neutral saddles on β₁ = 0, β₂ > 0; BT at the origin."""
    x, y, b1, b2 = sp.symbols("x y beta1 beta2")
    return SymbolicVectorField([y, b1 + b2 * x + x ** 2 + x * y], [x, y], [b1, b2])


def test_the_fold_curve_of_the_bogdanov_takens_normal_form(bogdanov_takens):
    fold = located(bogdanov_takens, [-0.5, 0.0], [-0.75, -1.0], "beta1", Kind.LP)
    curve = equilibrium_curve(bogdanov_takens, fold, ("beta1", "beta2"), BOX)
    free = curve.column("free")
    np.testing.assert_allclose(free[:, 0], free[:, 1] ** 2 / 4, atol=1e-10)
    assert free[:, 1].min() < -0.9 and free[:, 1].max() > 0.9
    bt = curve.of_kind(Kind.BT)
    assert len(bt) == 1 and np.allclose(bt[0].free, 0.0, atol=LOCATION)
    assert {s.kind for s in curve.special} == {Kind.BT}


def test_a_codimension_two_point_in_the_curves_first_step_is_found(bogdanov_takens):
    """A fold at β₂ = −0.005 is within one default step of BT, on either side of the curve's start."""
    fold = located(bogdanov_takens, [0.32, 0.0], [-0.1, -0.005], "beta1", Kind.LP)
    curve = equilibrium_curve(bogdanov_takens, fold, ("beta1", "beta2"), BOX)
    (bt,) = curve.of_kind(Kind.BT)
    assert np.allclose(bt.free, 0.0, atol=LOCATION)
    start = int(np.argmin(np.abs(curve.column("free")[:, 1] + 0.005)))
    assert bt.index in (start, start + 1), "between the start and its neighbour"


def test_the_hopf_curve_goes_through_bogdanov_takens_into_neutral_saddles(bogdanov_takens):
    hopf = located(bogdanov_takens, [-0.5, 0.0], [-0.75, -1.0], "beta1", Kind.H)
    curve = equilibrium_curve(bogdanov_takens, hopf, ("beta1", "beta2"), BOX)
    free, kappa = curve.column("free"), curve.column("kappa")
    np.testing.assert_allclose(free[:, 0], 0.0, atol=1e-10)
    np.testing.assert_allclose(kappa, -free[:, 1], atol=1e-10)
    bt = curve.of_kind(Kind.BT)
    assert len(bt) == 1 and np.allclose(bt[0].free, 0.0, atol=LOCATION)
    assert free[:, 1].max() > 0.9, "past BT the curve goes on as neutral saddles"


def test_the_cusp_and_its_coefficient():
    """ẋ = β₁ + β₂x − x³, ẏ = −y: folds on (β₁, β₂) = (−2s³, 3s²) (x = s), the cusp at the origin with c = −1."""
    x, y, b1, b2 = sp.symbols("x y beta1 beta2")
    field = SymbolicVectorField([b1 + b2 * x - x ** 3, -y], [x, y], [b1, b2])
    s = np.sqrt(0.5 / 3)
    fold = located(field, [-1.0, 0.0], [-0.5, 0.5], "beta1", Kind.LP)
    assert fold.parameter == pytest.approx(2 * s ** 3, rel=LOCATION)
    curve = equilibrium_curve(field, fold, ("beta1", "beta2"), BOX)
    states = curve.column("state")[:, 0]
    np.testing.assert_allclose(curve.column("free"), np.column_stack([-2 * states ** 3, 3 * states ** 2]), atol=1e-10)
    [cusp] = curve.of_kind(Kind.CP)
    assert np.allclose(cusp.free, 0.0, atol=LOCATION) and cusp.coefficient == pytest.approx(-1.0, rel=1e-6)
    assert curve.of_kind(Kind.TP) == [], "the turning points at the cusp are the cusp"


def test_a_generalised_hopf_point_and_its_second_lyapunov_coefficient():
    """The Bautin normal form ż = (β₁ + i) z + β₂ z|z|² − z|z|⁴ in x + iy = z: Hopf points on β₁ = 0, GH at
    β₂ = 0.  With ⟨q, q⟩ = 1, z = √2 w: ẇ = (β₁ + i) w + 2β₂ w|w|² − 4 w|w|⁴, so Re c₁ = 2β₂ and l₂ = −4."""
    x, y, b1, b2 = sp.symbols("x y beta1 beta2")
    r2 = x ** 2 + y ** 2
    field = SymbolicVectorField([b1 * x - y + x * (b2 * r2 - r2 ** 2), x + b1 * y + y * (b2 * r2 - r2 ** 2)],
                                [x, y], [b1, b2])
    hopf = located(field, [0.0, 0.0], [-0.5, -0.5], "beta1", Kind.H)
    assert hopf.coefficient == pytest.approx(-1.0, rel=1e-8)
    curve = equilibrium_curve(field, hopf, ("beta1", "beta2"), BOX)
    np.testing.assert_allclose(curve.column("free")[:, 0], 0.0, atol=1e-10)
    [gh] = curve.of_kind(Kind.GH)
    assert np.allclose(gh.free, 0.0, atol=LOCATION)
    assert gh.coefficient == pytest.approx(-4.0, rel=1e-6) and gh.coefficient_invariant == pytest.approx(-4.0, rel=1e-6)


def test_fold_hopf_on_both_curves():
    """ẋ = β₁ − x², (ẏ, ż) rotated by [[β₂ + x, −1], [1, β₂ + x]] minus cubic damping: folds on β₁ = 0 (x = 0), Hopf
    points on β₁ = β₂² (x = −β₂); both meet at the fold–Hopf point (0, 0)."""
    x, y, z, b1, b2 = sp.symbols("x y z beta1 beta2")
    r2 = y ** 2 + z ** 2
    field = SymbolicVectorField([b1 - x ** 2, (b2 + x) * y - z - y * r2, y + (b2 + x) * z - z * r2], [x, y, z],
                                [b1, b2])
    box = ((-1.0, 1.0), (-0.8, 0.8))
    fold = located(field, [0.5, 0.0, 0.0], [0.25, -0.7], "beta1", Kind.LP, direction=-1.0)
    on_fold = equilibrium_curve(field, fold, ("beta1", "beta2"), box)
    np.testing.assert_allclose(on_fold.column("free")[:, 0], 0.0, atol=1e-10)
    [zh] = on_fold.of_kind(Kind.ZH)
    assert np.allclose(zh.free, 0.0, atol=LOCATION)
    hopf = located(field, [0.5, 0.0, 0.0], [0.25, -1.0], "beta2", Kind.H)
    on_hopf = equilibrium_curve(field, hopf, ("beta1", "beta2"), box)
    free = on_hopf.column("free")
    np.testing.assert_allclose(free[:, 0], free[:, 1] ** 2, atol=1e-10)
    [zh] = on_hopf.of_kind(Kind.ZH)
    assert np.allclose(zh.free, 0.0, atol=LOCATION)


def test_a_double_hopf_point():
    """Two damped rotations, at rates β₁ ± i and β₂ ± 2i: Hopf points on β₁ = 0 and on β₂ = 0, double Hopf at the
    origin."""
    x1, y1, x2, y2, b1, b2 = sp.symbols("x1 y1 x2 y2 beta1 beta2")
    r1, r2 = x1 ** 2 + y1 ** 2, x2 ** 2 + y2 ** 2
    field = SymbolicVectorField([b1 * x1 - y1 - x1 * r1, x1 + b1 * y1 - y1 * r1,
                                 b2 * x2 - 2 * y2 - x2 * r2, 2 * x2 + b2 * y2 - y2 * r2], [x1, y1, x2, y2], [b1, b2])
    hopf = located(field, np.zeros(4), [-0.5, -0.5], "beta1", Kind.H)
    curve = equilibrium_curve(field, hopf, ("beta1", "beta2"), BOX)
    np.testing.assert_allclose(curve.column("free")[:, 0], 0.0, atol=1e-10)
    np.testing.assert_allclose(curve.column("kappa"), 1.0, rtol=1e-10)
    [hh] = curve.of_kind(Kind.HH)
    assert np.allclose(hh.free, 0.0, atol=LOCATION)


@pytest.fixture(scope="module")
def wheelset_hopf_curve():
    """§5.2's wheelset: the Hopf curve of O in (v, f11) by the generic continuation, from the Hopf point on the
    branch of O in v at the calibrated f11, within §5.2's box (SI units: the generic layer knows no km/h)."""
    from wheelset.model import F11, SPEED
    from wheelset.reproduction import SECTION52_BOX, paper_model
    from wheelset.units import kmh_to_ms, mn_to_n

    model = paper_model("B27")
    speeds = tuple(kmh_to_ms(v) for v in SECTION52_BOX["speed_kmh"])
    f11s = tuple(mn_to_n(f) for f in SECTION52_BOX["f11_mn"])
    settings = ContinuationSettings(bounds=(speeds,))
    branch = from_equilibrium(model.field, np.zeros(4), model.parameter_vector(speed=speeds[0]), SPEED, settings)
    [hopf] = branch.of_kind(Kind.H)
    return model, equilibrium_curve(model.field, hopf, (SPEED, F11), (speeds, f11s))


def test_the_wheelset_hopf_curve_by_continuation_is_eq8(wheelset_hopf_curve):
    """Every point of the continued curve lies on eq.(8)'s closed form v_b(f11), to 1e-8 relative."""
    from wheelset import linear

    model, curve = wheelset_hopf_curve
    lam0 = float(model.conicity.derivative(0.0, 0))
    free = curve.column("free")
    closed = [linear.bifurcation_speed(model.parameters.replace(f11=f11).coefficients, lam0) for f11 in free[:, 1]]
    np.testing.assert_allclose(free[:, 0], closed, rtol=1e-8)
    assert curve.success and len(curve.points) > 20
    # along Fig. 6's whole range of f11: the curve leaves the box through both of its f11 edges
    from wheelset.reproduction import SECTION52_BOX
    from wheelset.units import mn_to_n
    box = [mn_to_n(f) for f in SECTION52_BOX["f11_mn"]]
    np.testing.assert_allclose([free[:, 1].min(), free[:, 1].max()], box, rtol=1e-6)


def test_the_wheelset_hopf_curve_has_no_generalised_hopf_point_in_the_box(wheelset_hopf_curve):
    """As chapter 5b finds along eq.(8): Re c₁ < 0 on the whole curve, so no GH in §5.2's box."""
    _, curve = wheelset_hopf_curve
    assert curve.of_kind(Kind.GH) == [] and not curve.special


def test_the_generalised_hopf_points_of_asymmetric_wear_by_continuation():
    """*Asymmetric wear*'s Hopf curve of the offset equilibrium in (v, Δr₀), continued from its Hopf point at
    Δr₀ = 0: its points are the Hopf points ``WheelsetModel.hopf`` locates by the eigenvalues at the same Δr₀, and
    its two GH points are those ``asymmetric_wear.hopf_scan`` finds by Brent's method in Δr₀ (to 1e-7 mm)."""
    from wheelset.model import RADIUS_DIFFERENCE, SPEED
    from wheelset.reproduction import asymmetric_wear as wear
    from wheelset.units import kmh_to_ms, m_to_mm, mm_to_m

    model = wear.model()
    speeds = tuple(kmh_to_ms(v) for v in wear.HOPF_SPEEDS_KMH)
    offsets = (mm_to_m(-1.2), mm_to_m(1.2))
    branch = from_equilibrium(model.field, np.zeros(4), model.parameter_vector(speed=speeds[0]), SPEED,
                              ContinuationSettings(bounds=(speeds,)))
    [hopf] = branch.of_kind(Kind.H)
    curve = equilibrium_curve(model.field, hopf, (SPEED, RADIUS_DIFFERENCE), (speeds, offsets))
    for point in curve.points[::5]:  # on the curve to the corrector's tolerance, 1e-9 of the box in its metric
        located = model.hopf(radius_difference_mm=m_to_mm(point.free[1]), speed_kmh=wear.HOPF_SPEEDS_KMH)
        assert point.free[0] == pytest.approx(located.speed, rel=1e-7)
    ours = sorted(curve.of_kind(Kind.GH), key=lambda s: s.free[1])
    theirs = wear.hopf_scan().generalised
    assert len(ours) == len(theirs) == 2 and all(s.converged for s in ours)
    for gh, scan in zip(ours, theirs):
        assert m_to_mm(gh.free[1]) == pytest.approx(scan.radius_difference_mm, abs=2e-7)
        assert gh.free[0] == pytest.approx(scan.speed, rel=1e-6)
