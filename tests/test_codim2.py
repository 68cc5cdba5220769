"""Curves of bifurcations of cycles in two parameters, on systems whose codimension-2 points are known exactly."""
import numpy as np
import pytest
import sympy as sp

from wheelset.numerics import (ContinuationSettings, FlipCurveProblem, Flow, FoldCurveProblem, Kind,
                               PeriodicOrbitProblem, Scales, Shooting, SymbolicVectorField, TorusCurveProblem,
                               from_orbits, track)
from wheelset.numerics.fields import examples
from wheelset.numerics.equilibria.normal_form import first_lyapunov_coefficient, second_lyapunov_coefficient
from wheelset.numerics.fields.tensors import contract

x, y, u, w, a, b = sp.symbols("x y u w a b")
SETTINGS = ContinuationSettings(step=0.01, max_step=0.2, max_points=300)


def radial(g, k, rho0):
    """ẋ = xg − yω, ẏ = yg + xω with ω = 1 + k(ρ − ρ0), ρ = x² + y²: cycles at the zeros of g(ρ)."""
    rho = x ** 2 + y ** 2
    omega = 1 + k * (rho - rho0)
    return [x * g - y * omega, y * g + x * omega], omega


def first_special(kind, flow, parameter_index, first, second):
    """The first special point of ``kind`` on the branch through two orbits."""
    problem = PeriodicOrbitProblem(Shooting(flow), first.parameters, parameter_index, Scales(1.0, 2 * np.pi, 0.1))
    branch = from_orbits(problem, first, second, ContinuationSettings(bounds=((-5, 5),), stop_after=1))
    (point,) = branch.special
    assert point.kind is kind
    return point


def test_cusp_of_cycles_and_its_coefficient():
    """ṙ = r·g(ρ), g = β1 + β2ρ + κρ² − ρ³, θ̇ = 1 + k(ρ − ½), κ = 3/2.

    The fold curve is g = g_ρ = 0, i.e. (β1, β2) = (κρ² − 2ρ³, 3ρ² − 2κρ); its cusp is where also g_ρρ = 0,
    ρ0 = κ/3 = ½: (β1, β2) = (1/8, −3/4), r² = ½, period 2π.
    The CPC coefficient, derived: with η = ρ − ρ0, g = −η³ exactly, so η̇ = 2ρg = −2(ρ0 + η)η³, and
    θ̇/ω0 = 1 + (k/ω0)η with ω0 = 1.  The normal form dτ/dt = 1 − ξ + aξ², dξ/dt = cξ³ then has
    ξ = −(k/ω0)η, a = 0, and dξ/dt = −(k/ω0)η̇ = −2ρ0(ω0/k)²ξ³ + O(ξ⁴): c = −2ρ0ω0²/k² = −1/k².
    """
    k = 0.5
    flow = Flow(examples.exact_cusp(k))
    shooting = Shooting(flow)
    rho = 0.8  # a fold at ρ = 0.8: β2 = 3ρ² − 3ρ, β1 = 1.5ρ² − 2ρ³
    beta2, beta1 = 3 * rho ** 2 - 3 * rho, 1.5 * rho ** 2 - 2 * rho ** 3
    omega = 1 + k * (rho - 0.5)
    first, second = (shooting.correct([np.sqrt(rho + 0.05), 0.0], 2 * np.pi / omega, [beta1 + d, beta2])
                     for d in (3e-3, 2.9e-3))
    lpc = first_special(Kind.LPC, flow, 0, first, second)
    assert lpc.parameter == pytest.approx(beta1, abs=1e-10)
    curve = track(FoldCurveProblem, flow, lpc.orbit, (0, 1), ((-1, 1), (-2, 2)), settings=SETTINGS)
    (cpc,) = curve.of_kind(Kind.CPC)
    assert cpc.converged
    assert cpc.free == pytest.approx([0.125, -0.75], abs=1e-8)
    assert cpc.amplitude ** 2 == pytest.approx(0.5, abs=1e-8)
    assert cpc.period == pytest.approx(2 * np.pi, rel=1e-9)
    assert cpc.coefficient == pytest.approx(-1 / k ** 2, rel=1e-6)
    # Both parameters turn at the cusp, which is reported once, as the CPC (no TP beside it).
    assert all(np.abs(s.free - cpc.free).max() > 1e-3 for s in curve.of_kind(Kind.TP))
    # Towards (0, 0) the folds end where their cycles shrink to the equilibrium (a Bautin point).
    assert "shrink to an equilibrium" in curve.message
    # Every point of the curve is a fold: g = g_ρ = 0 on its cycle.
    for point in curve.points[::10]:
        r2 = point.amplitude ** 2
        b1, b2 = point.free
        assert b1 + b2 * r2 + 1.5 * r2 ** 2 - r2 ** 3 == pytest.approx(0.0, abs=1e-8)
        assert b2 + 3 * r2 - 3 * r2 ** 2 == pytest.approx(0.0, abs=1e-7)


def half_twist(rate, theta_rate, cubic=sp.Rational(7, 10)):
    """A plane (u, w) that turns by half a revolution per revolution of θ, with a' = rate·a + cubic·a³,
    b' = −b in its turning frame (a, b): the multipliers −e^{rate·T} and −e^{−T}."""
    rho = x ** 2 + y ** 2
    C, S = x / sp.sqrt(rho), y / sp.sqrt(rho)
    cos2, sin2, sincos = (1 + C) / 2, (1 - C) / 2, S / 2
    a_cos, a_sin = u * cos2 + w * sincos, u * sincos + w * sin2
    b_sin, b_cos = -u * sin2 + w * sincos, -u * sincos + w * cos2
    a2 = u ** 2 * cos2 + 2 * u * w * sincos + w ** 2 * sin2
    growth = rate + cubic * a2
    return [growth * a_cos + b_sin - theta_rate / 2 * w, growth * a_sin - b_cos + theta_rate / 2 * u]


@pytest.fixture(scope="module")
def fold_flip_system():
    """The exact fold of cycles (g = μ + 2ρ − ρ², fold at μ = −1) with a half-twisting plane growing at β:
    the fold curve is μ = −1, the flip curve β = 0; they cross at the fold-flip (μ, β) = (−1, 0)."""
    rho = x ** 2 + y ** 2
    planar, omega = radial(a + 2 * rho - rho ** 2, sp.Rational(1, 2), 1)
    return Flow(SymbolicVectorField(planar + half_twist(b, omega), (x, y, u, w), (a, b)))


def test_fold_flip_on_the_flip_curve_and_on_the_fold_curve(fold_flip_system):
    flow = fold_flip_system
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.2, 0, 0, 0], 2 * np.pi, [-0.9, beta]) for beta in (-0.05, -0.04))
    pd = first_special(Kind.PD, flow, 1, first, second)
    assert pd.parameter == pytest.approx(0.0, abs=1e-10) and pd.coefficient == pytest.approx(0.7, rel=1e-6)
    flip_curve = track(FlipCurveProblem, flow, pd.orbit, (0, 1), ((-2, 0.5), (-1, 1)), settings=SETTINGS)
    (lppd,) = flip_curve.of_kind(Kind.LPPD)
    assert lppd.converged and lppd.free == pytest.approx([-1.0, 0.0], abs=1e-8)
    assert all(abs(p.free[1]) < 1e-9 for p in flip_curve.points), "the flip curve is β = 0"

    first, second = (shooting.correct([1.2, 0, 0, 0], 2 * np.pi, [mu, -0.3]) for mu in (-0.95, -0.951))
    lpc = first_special(Kind.LPC, flow, 0, first, second)
    fold_curve = track(FoldCurveProblem, flow, lpc.orbit, (0, 1), ((-2, 0.5), (-1, 1)), settings=SETTINGS)
    (lppd,) = fold_curve.of_kind(Kind.LPPD)
    assert lppd.converged and lppd.free == pytest.approx([-1.0, 0.0], abs=1e-8)
    assert all(abs(p.free[0] + 1) < 1e-9 for p in fold_curve.points), "the fold curve is μ = −1"
    # Off its two critical multipliers a fold cycle has −e^{βT} and −e^{−T}: stable exactly where β < 0.
    assert all(p.stable == (p.free[1] < 0) for p in fold_curve.points if abs(p.free[1]) > 1e-3)
    assert {p.stable for p in fold_curve.points} == {True, False}
    assert np.array_equal(fold_curve.points[5].free, fold_curve.points[5].parameters[[0, 1]])


def test_flip_curve_with_a_known_turning_point():
    """A half-twisting plane growing at μ1 + μ2² − 1/4 around the unit circle: the flip curve is the parabola
    μ1 = 1/4 − μ2², which turns in μ1 at (1/4, 0)."""
    rho = x ** 2 + y ** 2
    planar = [x * (1 - rho) - y, y * (1 - rho) + x]
    flow = Flow(SymbolicVectorField(planar + half_twist(a + b ** 2 - sp.Rational(1, 4), 1), (x, y, u, w), (a, b)))
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.0, 0, 0, 0], 2 * np.pi, [mu, 0.3]) for mu in (0.1, 0.11))
    pd = first_special(Kind.PD, flow, 0, first, second)
    assert pd.parameter == pytest.approx(0.16, abs=1e-10)
    curve = track(FlipCurveProblem, flow, pd.orbit, (0, 1), ((-1, 1), (-1, 1)), settings=SETTINGS)
    turns = curve.of_kind(Kind.TP)
    (tp,) = [s for s in turns if s.turning == 0]
    assert tp.converged and tp.free == pytest.approx([0.25, 0.0], abs=1e-8)
    for point in curve.points[::10]:
        assert point.free[0] == pytest.approx(0.25 - point.free[1] ** 2, abs=1e-9)
        assert point.period == pytest.approx(2 * np.pi, rel=1e-9)


def test_generalised_flip_where_the_cubic_coefficient_changes_sign():
    """The half-twisting plane around the unit circle with a' = μ1·a + μ2·a³ in its turning frame: the flip
    curve is μ1 = 0, along which the PD coefficient is μ2 itself, so the generalised flip is at (0, 0)."""
    rho = x ** 2 + y ** 2
    planar = [x * (1 - rho) - y, y * (1 - rho) + x]
    flow = Flow(SymbolicVectorField(planar + half_twist(a, 1, cubic=b), (x, y, u, w), (a, b)))
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.0, 0, 0, 0], 2 * np.pi, [mu, 0.5]) for mu in (-0.05, -0.04))
    pd = first_special(Kind.PD, flow, 0, first, second)
    assert pd.parameter == pytest.approx(0.0, abs=1e-10) and pd.coefficient == pytest.approx(0.5, rel=1e-6)
    curve = track(FlipCurveProblem, flow, pd.orbit, (0, 1), ((-1, 1), (-1, 1)), settings=SETTINGS)
    (gpd,) = curve.of_kind(Kind.GPD)
    assert gpd.converged and gpd.free == pytest.approx([0.0, 0.0], abs=1e-8)
    assert gpd.coefficient is None, "the quintic coefficient of a GPD is not computed (codim2_events.GeneralisedFlip)"
    assert all(abs(p.free[0]) < 1e-9 for p in curve.points), "the flip curve is μ1 = 0"


def test_torus_curve_and_its_one_to_one_resonance():
    """Around the unit circle a transverse plane with u̇ = L u, L = [[r + ε, −Ω], [Ω, r − ε]], r = μ1 − μ2², Ω = μ2
    (plus a cubic damping): multipliers e^{2π(r ± i√(Ω² − ε²))}.  The NS curve is μ1 = μ2² with
    cos θ = cos 2π√(μ2² − ε²); at μ2 = ε the pair meets at +1 with a Jordan block (R1), and below it the
    curve goes on as a neutral saddle, cos θ = cosh 2π√(ε² − μ2²) > 1."""
    eps = sp.Rational(1, 10)
    rho = x ** 2 + y ** 2
    rate = a - b ** 2
    field = SymbolicVectorField([x * (1 - rho) - y, y * (1 - rho) + x,
                                 (rate + eps) * u - b * w - u * (u ** 2 + w ** 2),
                                 (rate - eps) * w + b * u - w * (u ** 2 + w ** 2)], (x, y, u, w), (a, b))
    flow = Flow(field)
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.0, 0, 0, 0], 2 * np.pi, [mu, 0.2]) for mu in (0.0, 0.005))
    ns = first_special(Kind.NS, flow, 0, first, second)
    assert ns.parameter == pytest.approx(0.04, abs=1e-9)
    curve = track(TorusCurveProblem, flow, ns.orbit, (0, 1), ((-1, 1), (0.05, 0.3)), settings=SETTINGS)
    for point in curve.points[::5]:
        assert point.free[0] == pytest.approx(point.free[1] ** 2, abs=1e-8)
        root = np.sqrt(complex(point.free[1] ** 2 - 0.01))
        assert point.extra == pytest.approx(np.cos(2 * np.pi * root).real, abs=1e-7)
    assert [s.kind for s in curve.special] == [Kind.R1]
    (r1,) = curve.special
    # κ = 1 fixes μ2 sharply.  μ1 less so: at R1 the multiplier 1 is triple, so the shooting equations
    # themselves are singular there (the torus curve meets a fold curve) and the location stops at
    # the noise floor of that nearly singular system.
    assert r1.converged and r1.free[1] == pytest.approx(0.1, abs=1e-8) and r1.free[0] == pytest.approx(0.01, abs=1e-5)


def test_second_lyapunov_coefficient_of_a_bautin_point():
    """ẇ = iνw + iβ|w|²w + d|w|⁴w (w = x + iy): Re c1 = 0, and in MATCONT's normalisation (⟨q,q⟩ = 1, so
    w = √2 z) c2 = 4d, l2 = Re c2 = 4d.  A near-identity change of coordinates adds quadratic to quintic
    terms that the formula must compensate exactly; l2 needs derivatives up to order 5 only, so the
    changed field is replaced by its Taylor polynomial of degree 5 (same l2, cheap to differentiate)."""
    r, t = sp.symbols("r t")
    nu, beta, d = sp.Rational(17, 10), sp.Rational(2, 5), sp.Rational(-3, 10)
    rho = x ** 2 + y ** 2
    fx = r * x - nu * y - beta * rho * y + d * rho ** 2 * x
    fy = r * y + nu * x + beta * rho * x + d * rho ** 2 * y
    psi = sp.Matrix([u + sp.Rational(4, 5) * u ** 2 - sp.Rational(1, 2) * u * w,
                     w + sp.Rational(3, 5) * w ** 2 + sp.Rational(11, 10) * u ** 2])
    changed = psi.jacobian([u, w]).inv() * sp.Matrix([fx, fy]).subs({x: psi[0], y: psi[1]}, simultaneous=True)
    taylor = [sp.expand(sp.series(c.subs({u: t * u, w: t * w}), t, 0, 6).removeO().subs(t, 1)) for c in changed]
    for field in (SymbolicVectorField([fx, fy], (x, y), (r,)), SymbolicVectorField(taylor, (u, w), (r,))):
        z0, p = np.zeros(2), np.array([0.0])
        tensors = {k: field.derivative(z0, p, k) for k in (2, 3, 4, 5)}
        forms = [lambda *v, k=k: contract(tensors[k], *v) for k in (2, 3, 4, 5)]
        A = field.jacobian(z0, p)
        assert first_lyapunov_coefficient(A, forms[0], forms[1]).lyapunov == pytest.approx(0.0, abs=1e-12)
        assert second_lyapunov_coefficient(A, *forms) == pytest.approx(4 * float(d), rel=1e-10)


def test_crossings_of_a_curve_interpolate_between_long_steps():
    """A circle sampled every 15°: where it crosses a line, to the accuracy of cubics through four points."""
    from types import SimpleNamespace

    from wheelset.codim2 import crossings

    angles = np.deg2rad(np.arange(0, 181, 15))
    curve = SimpleNamespace(points=[SimpleNamespace(speed_kmh=150 + 50 * np.cos(t), f11_mn=1 + 0.5 * np.sin(t))
                                    for t in angles])
    found = sorted(v for v, _ in crossings(curve, f11_mn=1.3))
    exact = 150 + 50 * np.sqrt(1 - 0.6 ** 2) * np.array([-1, 1])
    assert np.allclose(found, exact, atol=0.05)
    ((v, f),) = crossings(curve, speed_kmh=150.0)
    assert v == 150.0 and f == pytest.approx(1.5, abs=1e-3)
    with pytest.raises(ValueError, match="exactly one"):
        crossings(curve, f11_mn=1.3, speed_kmh=150.0)
