"""Shooting and continuation of cycles on systems with exact answers, and on the wheelset."""
import re

import numpy as np
import pytest
import sympy as sp

from wheelset.continuation import continue_cycles, cycle_at
from wheelset.numerics import (ContinuationSettings, CorrectorFailure, Flow, IntegrationError, Kind,
                               PeriodicOrbitProblem, Scales, Shooting, ShootingError, Status, SymbolicVectorField,
                               branch_from, continuation, from_hopf, from_orbits, locate_hopf, switch_at_flip)
from wheelset.numerics.fields import examples
from wheelset.numerics.periodic import cycles

x, y, z, mu = sp.symbols("x y z mu")


def hopf_branch(flow, hopf, bounds, amplitude=1e-2, **settings):
    """The cycles born at ``hopf``, states weighed alike (scale 1)."""
    problem = PeriodicOrbitProblem.for_hopf(Shooting(flow), hopf, initial_amplitude=amplitude,
                                            scales=Scales(1.0, 2 * np.pi / hopf.omega, abs(hopf.parameter) or 1.0))
    return from_hopf(problem, hopf, ContinuationSettings(bounds=(bounds,), **settings))


def orbit_branch(flow, first, second, bounds, scales, segments=1, coefficients=True):
    """The branch in parameter 0 through two nearby orbits."""
    problem = PeriodicOrbitProblem(Shooting(flow, segments), first.parameters, 0, scales, coefficients=coefficients)
    return from_orbits(problem, first, second, ContinuationSettings(bounds=(bounds,)))


@pytest.fixture(scope="module")
def fold_system():
    """ẋ = xg − yw, ẏ = yg + xw, g = μ + 2ρ − ρ², w = 1 + k(ρ − 1): fold of cycles at μ = −1, T = 2π, b = 2/k."""
    k = 0.5
    field = examples.exact_fold(k)
    return field, Flow(field), k


def half_twist_field(rate, c):
    """A half-twisting plane around the unit circle (``examples.half_twist``) with the parameter μ."""
    return examples.half_twist(rate, c, (mu,))


@pytest.fixture(scope="module")
def flip_system():
    """rate = μ: a flip at μ = 0."""
    c = 0.7
    return Flow(examples.exact_flip(c)), c


def test_exact_fold_of_cycles(fold_system):
    field, flow, k = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    branch = hopf_branch(flow, hopf, (-1.5, 0.3))
    (lpc,) = branch.special
    assert lpc.kind is Kind.LPC and lpc.converged and lpc.message == ""
    assert lpc.parameter == pytest.approx(-1.0, abs=1e-10)
    assert lpc.bracket[0] <= lpc.parameter + 1e-12 and lpc.parameter - 1e-12 <= lpc.bracket[1]
    assert lpc.period == pytest.approx(2 * np.pi, rel=1e-9)
    assert lpc.amplitude == pytest.approx(1.0, rel=1e-9)
    assert lpc.coefficient == pytest.approx(2 / k, rel=1e-8) and lpc.coefficient_invariant == lpc.coefficient
    stable = [p.stable for p in branch.points]
    assert not stable[1] and stable[-1], "unstable (subcritical) before the fold, stable after"
    # At a fold, 1 is a double multiplier with a Jordan block: rounding splits it by its square root.
    assert np.sort(np.abs(lpc.multipliers - 1))[1] < 1e-6
    assert branch.status is Status.LEFT_DOMAIN and branch.success and "reached the domain's edge at parameter 0.3" == branch.message
    assert branch.of_kind(Kind.LPC) == [lpc] and branch.of_kind(Kind.PD) == []
    # The fold sits between points index − 1 and index; the pieces on either side are the two branches.
    assert branch.points[lpc.index - 1].parameter > -1.0 and branch.points[lpc.index].parameter > -1.0
    below, above = branch.pieces(Kind.LPC)
    assert len(below) + len(above) == len(branch.points)
    assert all(not p.stable for p in below[1:]) and all(p.stable for p in above[1:])


def test_stop_after_a_fold_then_correct_at_a_given_parameter(fold_system):
    """The outer cycles are ρ = 1 + √(1 + μ), with period 2π / (1 + k(ρ − 1))."""
    field, flow, k = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    branch = hopf_branch(flow, hopf, (-1.5, 0.3), stop_after=1)
    assert [s.kind for s in branch.special] == [Kind.LPC] and branch.status is Status.STOPPED
    assert branch.message.startswith("stopped after 1")
    cycle = cycles.cycle_at(flow, branch.points[-1], -0.99, 0)
    assert cycle.parameter == -0.99 and cycle.stable
    assert cycle.amplitude == pytest.approx(np.sqrt(1.1), rel=1e-9)
    assert cycle.period == pytest.approx(2 * np.pi / (1 + 0.1 * k), rel=1e-9)


def test_amplitude_is_the_maximum_along_the_orbit(fold_system):
    """The tracked peak, refined by one Newton step on ẋ = 0, is the exact radius; a coarse sample is not."""
    _, flow, _ = fold_system
    shooting = Shooting(flow)
    orbit = shooting.correct([1.3, 0.4], 2 * np.pi, [-0.5])
    radius = np.sqrt(1 + np.sqrt(0.5))
    runs = shooting.runs(orbit.points, orbit.period, orbit.parameters, track=0)
    assert shooting.amplitude(orbit.points, orbit.period, orbit.parameters, runs, 0) == pytest.approx(radius, rel=1e-11)
    assert abs(runs[0].peak - radius) > 1e-13


def test_integrator_rejects_a_step_that_produced_nan():
    """ẋ = −2√x reaches 0 at t = 1; trial stages beyond it give NaN, which must shrink the step, not loop."""
    r = sp.Symbol("r")
    flow = Flow(SymbolicVectorField([-r * sp.sqrt(x), -y], (x, y), (r,)))
    with pytest.raises(IntegrationError, match="failed after"):
        flow.run([1.0, 0.0], 2.0, [2.0])


def test_integrator_gives_up_clearly_on_a_blow_up():
    """x' = x² from x = 1 blows up at t = 1: integrating to t = 2 must raise, not hang."""
    r = sp.Symbol("r")
    flow = Flow(SymbolicVectorField([r * x ** 2, -y], (x, y), (r,)))
    with pytest.raises(IntegrationError, match="failed after"):
        flow.run([1.0, 0.0], 2.0, [1.0])
    with pytest.raises(ValueError, match="≥ 0"):
        flow.run([1.0, 0.0], -1.0, [1.0])


def test_sensitivities_to_any_set_of_parameters():
    """ẋ = a x + b: x(t) = (x0 + b/a) e^{at} − b/a, so ∂x/∂a and ∂x/∂b are known in closed form."""
    a, b = sp.symbols("a b")
    flow = Flow(SymbolicVectorField([a * x + b, -y], (x, y), (a, b)))
    t, x0, av, bv = 0.7, 0.3, -0.8, 0.5
    run = flow.run([x0, 1.0], t, [av, bv], monodromy=True, sensitivities=(1, 0))
    e = np.exp(av * t)
    assert run.x[0] == pytest.approx((x0 + bv / av) * e - bv / av, rel=1e-12)
    assert run.monodromy == pytest.approx(np.diag([e, np.exp(-t)]), rel=1e-12)
    assert run.sensitivity[0, 0] == pytest.approx((e - 1) / av, rel=1e-10)
    assert run.sensitivity[0, 1] == pytest.approx(x0 * t * e + bv * (t * e / av - (e - 1) / av ** 2), rel=1e-10)


def test_exact_period_doubling(flip_system):
    flow, c = flip_system
    shooting = Shooting(flow, segments=2)
    first = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.05])
    second = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.04])
    assert sorted(first.multipliers.real) == pytest.approx(sorted([1, -np.exp(-0.1 * np.pi), -np.exp(-2 * np.pi)]), rel=1e-8)
    branch = orbit_branch(flow, first, second, (-0.1, 0.1), Scales(0.1, 2 * np.pi, 0.1), segments=2)
    (pd,) = branch.of_kind(Kind.PD)
    assert pd.converged
    assert pd.parameter == pytest.approx(0.0, abs=1e-10)
    assert pd.period == pytest.approx(2 * np.pi, rel=1e-10)
    # The unit eigenfunction turns with the plane, so ∫₀¹|v|²dτ = 1 is |v| = 1: c itself;
    # with ∫₀ᵀ|v|²dt = 1 instead, c/T.
    assert pd.coefficient == pytest.approx(c, rel=1e-7)
    assert pd.coefficient_invariant == pytest.approx(c / (2 * np.pi), rel=1e-7)


def test_a_pair_of_close_flips_is_not_stepped_over(monkeypatch):
    """rate = 0.05 − 125μ²: the multiplier −e^{2π rate} is below −1 only for |μ| < 0.02, flips at μ = ±0.02."""
    flow = Flow(half_twist_field(sp.Rational(1, 20) - 125 * mu ** 2, 0.7))
    shooting = Shooting(flow, segments=2)
    first, second = (shooting.correct([1.0, 0, 0], 2 * np.pi, [p]) for p in (-0.3, -0.29))

    def flips():
        branch = orbit_branch(flow, first, second, (-0.3, 0.3), Scales(0.1, 2 * np.pi, 1.0), segments=2,
                              coefficients=False)
        return [s.parameter for s in branch.of_kind(Kind.PD)]

    assert flips() == pytest.approx([-0.02, 0.02], abs=1e-8)
    # Without the limit on how far multipliers may move per step, both flips fall inside one step.
    monkeypatch.setattr(cycles, "MAX_MULTIPLIER_JUMP", np.inf)
    assert flips() == []


def test_symmetry_breaking_branch_point_of_cycles():
    """Without the symmetry (whole periods), ``examples.Z2Pitchfork``'s pitchfork is a branch point."""
    flow = Flow(examples.Z2Pitchfork().field)
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.0, 0.0, 0.0], 2 * np.pi, [p, 0.0]) for p in (-0.3, -0.28))
    branch = orbit_branch(flow, first, second, (-0.3, 0.3), Scales(1.0, 2 * np.pi, 0.3))
    assert [s.kind for s in branch.special] == [Kind.BP], "a multiplier through +1 without a fold is a branch point"
    (bp,) = branch.special
    assert bp.converged and bp.parameter == pytest.approx(0.0, abs=1e-8)
    assert bp.period == pytest.approx(2 * np.pi, rel=1e-8)


def torus_system(rate, turn):
    """Around the unit circle of (x, y), a plane (u, w) that turns by ``turn`` per revolution and grows by
    ``rate``: multipliers e^{2π(rate ± i turn)}.  rate = μ: a Neimark–Sacker bifurcation at μ = 0."""
    u, w = sp.symbols("u w")
    rho = x ** 2 + y ** 2
    return SymbolicVectorField([x * (1 - rho) - y, y * (1 - rho) + x,
                                rate * u - turn * w - u * (u ** 2 + w ** 2), rate * w + turn * u - w * (u ** 2 + w ** 2)],
                               (x, y, u, w), (mu,))


def test_neimark_sacker_is_located_and_a_neutral_saddle_is_not():
    flow = Flow(torus_system(mu, 0.3))
    shooting = Shooting(flow)
    first, second = (shooting.correct([1.0, 0.0, 0.0, 0.0], 2 * np.pi, [p]) for p in (-0.1, -0.09))
    branch = orbit_branch(flow, first, second, (-0.1, 0.1), Scales(1.0, 2 * np.pi, 0.1))
    (ns,) = branch.special
    assert ns.kind is Kind.NS and ns.converged and ns.parameter == pytest.approx(0.0, abs=1e-8)
    # A real pair ν, 1/ν passing through ν·(1/ν) = 1 makes the bialternate product vanish, but it is no torus.
    u, w = sp.symbols("u w")
    rho = x ** 2 + y ** 2
    saddle = Flow(SymbolicVectorField([x * (1 - rho) - y, y * (1 - rho) + x, (mu + 0.2) * u, (mu - 0.2) * w],
                                      (x, y, u, w), (mu,)))
    shooting = Shooting(saddle, segments=2)
    first, second = (shooting.correct([1.0, 0.0, 0.0, 0.0], 2 * np.pi, [p]) for p in (-0.05, -0.045))
    branch = orbit_branch(saddle, first, second, (-0.05, 0.05), Scales(1.0, 2 * np.pi, 0.05), segments=2)
    assert branch.special == []


def test_stuart_landau_cycle_is_exact():
    r = sp.Symbol("r")
    c3, nu, m = 1.5, 2.0, 0.4
    rho = x ** 2 + y ** 2
    flow = Flow(SymbolicVectorField([r * x - nu * y - rho * (c3 * x - m * y),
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


def test_continuation_reports_bad_starts_and_settings(fold_system):
    field, flow, _ = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    with pytest.raises(ValueError, match="outside the range"):
        hopf_branch(flow, hopf, (0.5, 1.0))
    with pytest.raises(ValueError, match="initial_amplitude .* must be a positive number"):
        hopf_branch(flow, hopf, (-1.5, 0.3), amplitude=-1.0)
    for bad, message in ((dict(step=0.0), "step must be a positive"), (dict(step=-0.01), "step must be a positive"),
                         (dict(max_points=0), "max_points must be"), (dict(step=1.0), "min_step ≤ step ≤ max_step"),
                         (dict(max_step=float("nan")), "max_step must be a positive number, got nan"),
                         (dict(max_points=2.5), "whole number")):
        with pytest.raises(ValueError, match=message):
            ContinuationSettings(**bad)


def test_corrector_accepts_its_noise_floor():
    """A corrector whose residual has rounding noise it cannot get below must converge there, not fail."""
    from wheelset.numerics import ContinuationProblem, Evaluation
    from wheelset.numerics.continuation.corrector import correct

    class NoisyCircle(ContinuationProblem):
        weights = np.ones(2)
        free = (1,)
        noise = np.random.default_rng(1)

        def evaluate(self, u):
            jitter = 1e-13 * self.noise.standard_normal()
            return Evaluation(u, np.array([u @ u - 1 + jitter]), 2 * u[None, :])

    problem = NoisyCircle()
    u, _, iterations = correct(problem, np.array([0.8, 0.7]), np.array([-0.7, 0.8]) / np.hypot(0.7, 0.8),
                               tolerance=1e-16, max_iterations=12)
    assert abs(u @ u - 1) < 1e-12 and iterations < 12


def test_a_failed_location_reports_its_bracket(fold_system, monkeypatch):
    """When the corrector fails inside the bracket, the special point says so, with the bracket, and the branch goes on."""
    from wheelset.numerics.continuation import locate

    field, flow, _ = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))

    def failing(*args, **kwargs):
        raise CorrectorFailure("injected failure")

    monkeypatch.setattr(locate, "correct", failing)
    branch = hopf_branch(flow, hopf, (-1.5, 0.3))
    (lpc,) = branch.special
    assert not lpc.converged and "corrector failed" in lpc.message and "injected" in lpc.message
    # The bracket is the ends of the step the fold was seen in: at a fold both lie on the same side of μ = −1.
    assert -1.0 <= min(lpc.bracket) and max(lpc.bracket) < -0.9
    assert branch.status is Status.LEFT_DOMAIN


def test_a_trial_the_corrector_carries_out_of_the_step_is_refused(fold_system, monkeypatch):
    """Near a singular point Newton can converge onto a distant part of the curve; such a trial must not become an
    end of the bracket (it once put a branch point 0.5 km/h from where it lies)."""
    from wheelset.numerics.continuation import locate

    field, flow, _ = fold_system
    hopf = locate_hopf(field, [0, 0], [-0.5], 0, (-0.5, 0.5))
    genuine = locate.correct

    def jumping(problem, predicted, *args, **kwargs):
        u, evaluation, iterations = genuine(problem, predicted, *args, **kwargs)
        return u + 10.0 / np.sqrt(problem.weights), evaluation, iterations

    monkeypatch.setattr(locate, "correct", jumping)
    (lpc,) = hopf_branch(flow, hopf, (-1.5, 0.3)).special
    assert not lpc.converged and "left the bracket" in lpc.message
    assert -1.0 <= min(lpc.bracket) and max(lpc.bracket) < -0.9


@pytest.fixture(scope="module")
def wheelset_branch(model_extended):
    hopf = model_extended.hopf()
    return model_extended, hopf, continue_cycles(model_extended, hopf, speed_kmh=(100.0, 200.0), progress=False)


def test_wheelset_branch_is_confirmed_by_direct_simulation(wheelset_branch):
    """A stable cycle of the branch is the attractor reached by integrating forward from a nearby state."""
    model, hopf, branch = wheelset_branch
    point = min((p for p in branch.points if p.stable), key=lambda p: abs(p.speed_kmh - 130.0))
    run = model.simulate(1.3 * point.orbit.state, speed=point.speed, t_end=40.0, samples=40001)
    simulated = np.abs(run.y[0, -5000:]).max()
    assert simulated == pytest.approx(point.amplitude, rel=1e-4)


def test_wheelset_branch_starts_at_the_hopf_point_and_folds(wheelset_branch):
    model, hopf, branch = wheelset_branch
    # The cycles the continuation found beyond its two starting ones (which are placed by the normal form) lie where
    # the normal form puts them, Δv = −Re c1 |z|² / d1 with z = amplitude / (2|q_1|), to a relative error that falls
    # with the amplitude A (like A: eq.(27) is not even, and its quadratic terms shift max |y| by O(|z|²)), and
    # have the period 2π/ω to O(A²).
    q = abs(hopf.normal_form.q[0])
    small = [p for p in branch.points[2:] if p.amplitude < 2e-4]
    assert len(small) >= 3
    errors = [(p.speed - hopf.speed) / (-hopf.lyapunov * (p.amplitude / (2 * q)) ** 2 / hopf.transversality) - 1
              for p in small]
    millimetres = np.array([p.amplitude for p in small]) * 1e3
    assert np.all(np.abs(errors) < 0.1 * millimetres) and np.all(np.diff(np.abs(errors)) > 0)
    assert all(abs(p.period * hopf.omega / (2 * np.pi) - 1) < 0.02 * a ** 2 for p, a in zip(small, millimetres))
    # Multipliers come from the corrector's last evaluation, within ~1e-6 of the accepted cycle (palc),
    # so the trivial one is 1 to about 1e-6 of the spectral radius (a little worse beside a fold, where
    # the two multipliers near 1 are ill-conditioned); at a located flip, to rounding.
    assert all(p.orbit.trivial_multiplier_error < 1e-5 * max(1.0, np.abs(p.multipliers).max()) for p in branch.points)
    assert all(s.orbit.trivial_multiplier_error < 1e-9 for s in branch.of_kind(Kind.PD))
    kinds = [s.kind for s in branch.special]
    assert kinds[0] is Kind.LPC
    lpc = branch.special[0]
    assert lpc.multipliers[np.argsort(np.abs(lpc.multipliers - 1))[1]] == pytest.approx(1.0, abs=1e-4)
    assert branch.points[1].stable and not branch.points[-1].stable
    # In its bracket, to the location's accuracy (a bracket's end may lie on the fold to rounding).
    slack = 1e-9 * lpc.speed_kmh
    assert lpc.bracket_kmh[0] - slack <= lpc.speed_kmh <= lpc.bracket_kmh[1] + slack


def test_wheelset_cycle_at_a_given_speed(wheelset_branch):
    model, hopf, branch = wheelset_branch
    near = min((p for p in branch.points if p.stable), key=lambda p: abs(p.speed_kmh - 125.0))
    again = cycle_at(model, near, speed_kmh=near.speed_kmh)
    assert again.period == pytest.approx(near.period, rel=1e-9) and again.amplitude == pytest.approx(near.amplitude, rel=1e-8)
    cycle = cycle_at(model, near, speed_kmh=125.0)
    assert cycle.speed_kmh == pytest.approx(125.0, rel=1e-14) and cycle.stable
    small = sorted((p for p in branch.points[:20] if p.stable), key=lambda p: p.speed_kmh)
    speeds, amplitudes = [p.speed_kmh for p in small], [p.amplitude for p in small]
    assert cycle.amplitude == pytest.approx(np.interp(125.0, speeds, amplitudes), rel=1e-2)


def test_branch_switching_onto_the_period_two_cycles(flip_system):
    """Past the flip the doubled orbit is exact: u ≡ √(−μ/c), period 4π (two turns of the half twist)."""
    flow, c = flip_system
    shooting = Shooting(flow, segments=2)
    first = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.05])
    second = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.04])
    branch = orbit_branch(flow, first, second, (-0.1, 0.1), Scales(0.1, 2 * np.pi, 0.1), segments=2)
    (pd,) = branch.of_kind(Kind.PD)
    problem, start, step = switch_at_flip(flow, pd, 0, Scales(0.1, 2 * np.pi, 0.1), amplitude=0.02, segments=2,
                                          amplitude_component=2, coefficients=False)
    doubled = continuation(problem, start, step, ContinuationSettings(max_points=30, bounds=((-0.05, 0.01),)),
                           start_is_special=True)
    assert all(s.index > 1 for s in doubled.special), "the flip it starts at is not found again"
    periodic = [p for p in doubled.points[1:] if p.parameter < -1e-3]
    assert len(periodic) >= 5
    for point in periodic:
        assert point.period == pytest.approx(4 * np.pi, rel=1e-8)
        assert point.amplitude == pytest.approx(np.sqrt(-point.parameter / c), rel=1e-6)


def test_a_restart_at_the_flip_reuses_what_the_branch_knows(flip_system):
    """``branch_from(branch, pd)``: the same period-2 cycles as the explicit switch, nothing re-supplied."""
    flow, c = flip_system
    shooting = Shooting(flow, segments=2)
    first = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.05])
    second = shooting.correct([1.01, 0, 0], 2 * np.pi, [-0.04])
    problem = PeriodicOrbitProblem(shooting, [-0.05], "mu", Scales(0.1, 2 * np.pi, 0.1), amplitude_component=2,
                                   coefficients=False)
    branch = from_orbits(problem, first, second, ContinuationSettings(bounds=((-0.1, 0.1),)))
    (pd,) = branch.of_kind(Kind.PD)
    doubled = branch_from(branch, pd, ContinuationSettings(max_points=30, bounds=((-0.05, 0.01),)), amplitude=0.02)
    periodic = [p for p in doubled.points[1:] if p.parameter < -1e-3]
    assert len(periodic) >= 5
    for point in periodic:
        assert point.period == pytest.approx(4 * np.pi, rel=1e-8)
        assert point.amplitude == pytest.approx(np.sqrt(-point.parameter / c), rel=1e-6)
    with pytest.raises(ValueError, match="not a special point of this branch"):
        branch_from(doubled, pd)


TYPE_B_ROUTE = [Kind.LPC, Kind.LPC, Kind.SBP, Kind.SBP, Kind.LPC, Kind.LPC, Kind.SBP, Kind.SBP, Kind.LPC]
"""Type-B conicity (amplitude 0.35) with F_T, 60–250 km/h: two folds, then four symmetry-breaking pitchforks,
two of them beside folds, before the cycles approach a heteroclinic cycle between two saddle equilibria."""


def ends_between_two_saddles(message: str) -> bool:
    """Whether a branch of symmetric cycles ended near a saddle off the centre line: the equilibrium x* its message
    names lies more than 1 mm aside and has an unstable eigenvalue, so the symmetric cycle passes near x* and its
    mirror image −x* alike: a heteroclinic cycle, not a homoclinic orbit of the origin."""
    state = re.search(r"x\* = \[([^\]]*)\]", message)
    unstable = re.search(r"unstable eigenvalues ([^)]*)\)", message)
    return (state is not None and unstable is not None and unstable.group(1) != "none"
            and abs(float(state.group(1).split()[0])) > 1e-3)


def type_b_branch(factor: float = 1.0):
    from wheelset import WheelsetModel, conicity

    model = WheelsetModel(conicity=conicity.type_b(0.35), lateral_force=True)
    settings = ContinuationSettings(step=0.02 * factor, min_step=1e-5 * factor, max_step=0.3 * factor)
    return model, continue_cycles(model, model.hopf(), speed_kmh=(60.0, 250.0), settings=settings, progress=False)


def half_period_tests(model, point):
    """det(H + I) and the fold test (the square half-period shooting Jacobian) at a point of the branch."""
    shooting = Shooting(model.flow, symmetry=model.symmetry)
    orbit = point.orbit
    _, jacobian, _ = shooting.system(orbit.points, orbit.period, orbit.parameters, (), orbit.state)
    return (np.linalg.det(orbit.half_map + np.eye(4)), np.linalg.det(jacobian))


@pytest.fixture(scope="module")
def type_b():
    return type_b_branch()


def test_symmetric_type_b_branch_tells_folds_from_pitchforks(type_b):
    """The issue's case: the odd equations are continued as symmetric cycles over half a period.

    Each pitchfork has det(H + I) changing sign across its bracket and an eigenvalue of H within 1e-6 of −1;
    each fold, the fold test (the square Jacobian of the half-period equations) changing sign across its
    bracket; the located points are exactly the sign changes of both between accepted points; and the branch
    ends with a reason, not at the point limit.
    """
    model, branch = type_b
    assert [s.kind for s in branch.special] == TYPE_B_ROUTE
    for special in branch.special:
        assert special.converged, special.message
        assert special.bracket_values[0] * special.bracket_values[1] <= 0, special
        if special.kind is Kind.SBP:
            assert np.min(np.abs(special.orbit.half_multipliers + 1)) < 1e-6
    tests = np.array([half_period_tests(model, p) for p in branch.points])
    changes = np.sum(np.sign(tests[:-1]) != np.sign(tests[1:]), axis=0)
    assert changes.tolist() == [TYPE_B_ROUTE.count(Kind.SBP), TYPE_B_ROUTE.count(Kind.LPC)]
    assert branch.status is Status.STOPPED and ends_between_two_saddles(branch.message), branch.message


def test_type_b_route_does_not_depend_on_the_step_sizes(type_b):
    """Steps × 0.99 and × 1.01: the same points, each within its location tolerance, and the same end."""
    _, branch = type_b
    for factor in (0.99, 1.01):
        _, other = type_b_branch(factor)
        assert [s.kind for s in other.special] == TYPE_B_ROUTE
        assert [s.speed_kmh for s in other.special] == pytest.approx([s.speed_kmh for s in branch.special], rel=1e-8)
        assert other.status is Status.STOPPED and ends_between_two_saddles(other.message)


ROUTE_SCRIPT = """
import json
from wheelset import WheelsetModel, conicity
from wheelset.continuation import continue_cycles
model = WheelsetModel(conicity=conicity.type_b(0.35), lateral_force=True)
branch = continue_cycles(model, model.hopf(), speed_kmh=(60.0, 250.0), progress=False)
print(json.dumps([[s.kind.name, s.speed_kmh, s.converged] for s in branch.special] + [branch.message]))
"""


def test_type_b_route_on_a_generic_cpu_with_an_empty_cache(type_b, tmp_path):
    """numba compiled for another target (as on a newcomer's machine), from an empty cache: the same route."""
    import json
    import os
    import subprocess
    import sys

    _, branch = type_b
    env = dict(os.environ, NUMBA_CPU_NAME="generic", WHEELSET_CACHE_DIR=str(tmp_path / "cache"), WHEELSET_PROGRESS="0")
    out = subprocess.run([sys.executable, "-c", ROUTE_SCRIPT], env=env, capture_output=True, text=True, timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    *points, message = json.loads(out.stdout.strip().splitlines()[-1])
    assert [kind for kind, _, _ in points] == [k.name for k in TYPE_B_ROUTE] and all(converged for _, _, converged in points)
    assert [speed for _, speed, _ in points] == pytest.approx([s.speed_kmh for s in branch.special], rel=1e-8)
    assert ends_between_two_saddles(message)
