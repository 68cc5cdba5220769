"""Shooting and continuation of cycles on systems with exact answers, and on the wheelset."""
import numpy as np
import pytest
import sympy as sp

from wheelset.compiled import CompiledFlow, IntegrationError
from wheelset.continuation import continue_cycles, continue_from, continue_orbits, cycle_at
from wheelset.hopf import locate_hopf
from wheelset.shooting import Shooting, ShootingError
from wheelset.vector_field import SymbolicVectorField

x, y, z, mu = sp.symbols("x y z mu")


@pytest.fixture(scope="module")
def fold_system():
    """ẋ = xg − yw, ẏ = yg + xw, g = μ + 2ρ − ρ², w = 1 + k(ρ − 1): fold of cycles at μ = −1, T = 2π, b = 2/k."""
    k = 0.5
    rho = x ** 2 + y ** 2
    g, w = mu + 2 * rho - rho ** 2, 1 + k * (rho - 1)
    field = SymbolicVectorField([x * g - y * w, y * g + x * w], (x, y), (mu,))
    return field, CompiledFlow(field), k


def half_twist_field(rate, c):
    """A half-twisting plane around the unit circle: u̇ = rate·u + cu³, ẇ = −w, θ̇ = 1 (multiplier −e^{2π rate})."""
    X, Y, Z = sp.symbols("X Y Z")
    rho = sp.sqrt(X ** 2 + Y ** 2)
    C, S = X / rho, Y / rho
    a, b = rho - 1, Z
    cos2, sin2, sincos = (1 + C) / 2, (1 - C) / 2, S / 2
    u_cos, u_sin = a * cos2 + b * sincos, a * sincos + b * sin2
    w_sin, w_cos = -a * sin2 + b * sincos, -a * sincos + b * cos2
    u2 = a ** 2 * cos2 + 2 * a * b * sincos + b ** 2 * sin2
    adot = (rate + c * u2) * u_cos + w_sin - b / 2
    bdot = (rate + c * u2) * u_sin - w_cos + a / 2
    return SymbolicVectorField([adot * C - (1 + a) * S, adot * S + (1 + a) * C, bdot], (X, Y, Z), (mu,))


@pytest.fixture(scope="module")
def flip_system():
    """rate = μ: a flip at μ = 0."""
    c = 0.7
    return CompiledFlow(half_twist_field(mu, c)), c


def test_exact_fold_of_cycles(fold_system):
    field, flow, k = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    branch = continue_orbits(flow, hopf, (-1.5, 0.3), initial_amplitude=1e-2, state_scale=1.0)
    (lpc,) = [s for s in branch.special if s.kind == "LPC"]
    assert lpc.parameter == pytest.approx(-1.0, abs=1e-10)
    assert lpc.period == pytest.approx(2 * np.pi, rel=1e-9)
    assert lpc.amplitude == pytest.approx(1.0, rel=1e-6)
    assert lpc.coefficient == pytest.approx(2 / k, rel=1e-8)
    stable = [p.stable for p in branch.points]
    assert not stable[1] and stable[-1], "unstable (subcritical) before the fold, stable after"
    # At a fold, 1 is a double multiplier with a Jordan block: rounding splits it by its square root.
    assert np.sort(np.abs(lpc.multipliers - 1))[1] < 1e-6


def test_stop_after_a_fold_then_correct_at_a_given_parameter(fold_system):
    """The outer cycles are ρ = 1 + √(1 + μ), with period 2π / (1 + k(ρ − 1))."""
    field, flow, k = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    branch = continue_orbits(flow, hopf, (-1.5, 0.3), initial_amplitude=1e-2, state_scale=1.0, stop_after=1)
    assert [s.kind for s in branch.special] == ["LPC"] and branch.stop_reason.startswith("stopped after 1")
    cycle = cycle_at(flow, branch.points[-1], -0.99)
    assert cycle.parameter == -0.99 and cycle.stable
    assert cycle.amplitude == pytest.approx(np.sqrt(1.1), rel=1e-6)
    assert cycle.period == pytest.approx(2 * np.pi / (1 + 0.1 * k), rel=1e-9)


def test_integrator_rejects_a_step_that_produced_nan():
    """ẋ = −2√x reaches 0 at t = 1; trial stages beyond it give NaN, which must shrink the step, not loop."""
    r = sp.Symbol("r")
    flow = CompiledFlow(SymbolicVectorField([-r * sp.sqrt(x), -y], (x, y), (r,)))
    with pytest.raises(IntegrationError, match="failed after"):
        flow.flow([1.0, 0.0], 2.0, [2.0])


def test_exact_period_doubling(flip_system):
    flow, c = flip_system
    shooting = Shooting(flow, segments=2)
    first = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.05])
    second = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.04])
    assert sorted(first.multipliers.real) == pytest.approx(sorted([1, -np.exp(-0.1 * np.pi), -np.exp(-2 * np.pi)]), rel=1e-8)
    branch = continue_from(flow, first, second, 0, (-0.1, 0.1), state_scale=0.1, period_scale=2 * np.pi,
                           parameter_scale=0.1, segments=2)
    (pd,) = [s for s in branch.special if s.kind == "PD"]
    assert pd.parameter == pytest.approx(0.0, abs=1e-10)
    assert pd.period == pytest.approx(2 * np.pi, rel=1e-10)
    assert pd.coefficient == pytest.approx(c, rel=1e-7)
    assert pd.coefficient_invariant == pytest.approx(-2 * np.pi * c, rel=1e-7)


def test_a_pair_of_close_flips_is_not_stepped_over(monkeypatch):
    """rate = 0.05 − 125μ²: the multiplier −e^{2π rate} is below −1 only for |μ| < 0.02, flips at μ = ±0.02."""
    import wheelset.continuation as continuation

    flow = CompiledFlow(half_twist_field(sp.Rational(1, 20) - 125 * mu ** 2, 0.7))
    shooting = Shooting(flow, segments=2)
    first, second = (shooting.correct([1.0, 0, 0], 2 * np.pi, [p]) for p in (-0.3, -0.29))

    def flips():
        branch = continue_from(flow, first, second, 0, (-0.3, 0.3), state_scale=0.1, period_scale=2 * np.pi,
                               parameter_scale=1.0, segments=2, coefficients=False)
        return [s.parameter for s in branch.special if s.kind == "PD"]

    assert flips() == pytest.approx([-0.02, 0.02], abs=1e-8)
    # Without the limit on how far multipliers may move per step, both flips fall inside one step.
    monkeypatch.setattr(continuation, "MAX_MULTIPLIER_JUMP", np.inf)
    assert flips() == []


def test_stuart_landau_cycle_is_exact():
    r = sp.Symbol("r")
    c3, nu, m = 1.5, 2.0, 0.4
    rho = x ** 2 + y ** 2
    flow = CompiledFlow(SymbolicVectorField([r * x - nu * y - rho * (c3 * x - m * y),
                                             r * y + nu * x - rho * (c3 * y + m * x)], (x, y), (r,)))
    orbit = Shooting(flow).correct([0.5, 0.1], 3.0, [0.3])
    radius = np.sqrt(0.3 / c3)
    assert np.hypot(*orbit.state) == pytest.approx(radius, rel=1e-9)
    assert orbit.period == pytest.approx(2 * np.pi / (nu - m * radius ** 2), rel=1e-9)
    assert orbit.trivial_multiplier_error < 1e-9
    assert orbit.nontrivial_multipliers[0] == pytest.approx(np.exp(-2 * 0.3 * orbit.period), rel=1e-7)
    assert orbit.stable


def test_shooting_reports_failure(fold_system):
    _, flow, _ = fold_system
    with pytest.raises(ShootingError, match="equilibrium"):
        Shooting(flow).correct([1e-9, 0], 2 * np.pi, [0.5])
    with pytest.raises(ShootingError, match="Newton"):
        Shooting(flow).correct([0.9, 0.3], 2 * np.pi, [0.5], max_iterations=1)
    with pytest.raises(ValueError, match="segments"):
        Shooting(flow, segments=0)


def test_continuation_reports_bad_starts(fold_system):
    field, flow, _ = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    with pytest.raises(ValueError, match="outside the range"):
        continue_orbits(flow, hopf, (0.5, 1.0))


def test_integrator_gives_up_clearly_on_a_blow_up():
    """x' = x² from x = 1 blows up at t = 1: integrating to t = 2 must raise, not hang."""
    r = sp.Symbol("r")
    flow = CompiledFlow(SymbolicVectorField([r * x ** 2, -y], (x, y), (r,)))
    with pytest.raises(IntegrationError, match="failed after"):
        flow.flow([1.0, 0.0], 2.0, [1.0])


@pytest.fixture(scope="module")
def wheelset_branch(model_extended):
    hopf = model_extended.hopf()
    return model_extended, hopf, continue_cycles(model_extended, hopf, speed_kmh=(100.0, 200.0))


def test_wheelset_branch_is_confirmed_by_direct_simulation(wheelset_branch):
    """A stable cycle of the branch is the attractor reached by integrating forward from a nearby state."""
    model, hopf, branch = wheelset_branch
    point = min((p for p in branch.points if p.stable), key=lambda p: abs(p.speed_kmh - 130.0))
    run = model.simulate(1.3 * point.orbit.state, point.parameter, 40.0, samples=40001)
    simulated = np.abs(run.y[0, -5000:]).max()
    assert simulated == pytest.approx(point.amplitude, rel=1e-4)


def test_wheelset_branch_starts_at_the_hopf_point_and_folds(wheelset_branch):
    model, hopf, branch = wheelset_branch
    # The first cycle (amplitude 1e-5 m) sits where the normal form puts it: Δv = −Re c1 |z|² / d1.
    z = 1e-5 / (2 * abs(hopf.normal_form.q[0]))
    assert branch.points[0].parameter - hopf.speed == pytest.approx(-hopf.lyapunov * z ** 2 / hopf.transversality, rel=1e-2)
    assert branch.points[0].period == pytest.approx(2 * np.pi / hopf.omega, rel=1e-3)
    assert all(p.orbit.trivial_multiplier_error < 1e-6 for p in branch.points)
    kinds = [s.kind for s in branch.special]
    assert kinds[0] == "LPC"
    lpc = branch.special[0]
    assert lpc.multipliers[np.argsort(np.abs(lpc.multipliers - 1))[1]] == pytest.approx(1.0, abs=1e-4)
    assert branch.points[1].stable and not branch.points[-1].stable


def test_branch_switching_onto_the_period_two_cycles(flip_system):
    """Past the flip the doubled orbit is exact: u ≡ √(−μ/c), period 4π (two turns of the half twist)."""
    from wheelset.continuation import switch_at_period_doubling

    flow, c = flip_system
    shooting = Shooting(flow, segments=2)
    first = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.05])
    second = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.04])
    branch = continue_from(flow, first, second, 0, (-0.1, 0.1), state_scale=0.1, period_scale=2 * np.pi,
                           parameter_scale=0.1, segments=2)
    (pd,) = [s for s in branch.special if s.kind == "PD"]
    doubled = switch_at_period_doubling(flow, pd, 0, (-0.05, 0.01), state_scale=0.1, parameter_scale=0.1,
                                        amplitude=0.02, segments=2, amplitude_component=2, max_points=30,
                                        coefficients=False)
    periodic = [p for p in doubled.points[1:] if p.parameter < -1e-3]
    assert len(periodic) >= 5
    for point in periodic:
        assert point.period == pytest.approx(4 * np.pi, rel=1e-8)
        assert point.amplitude == pytest.approx(np.sqrt(-point.parameter / c), rel=1e-6)
