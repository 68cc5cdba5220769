"""Branch switching at a symmetry-breaking pitchfork of cycles, and its imperfect unfolding, on
``examples.Z2Pitchfork`` against its quadrature and closed forms."""
import numpy as np
import pytest

from wheelset.numerics import (ContinuationSettings, Flow, Kind, PeriodicOrbitProblem, Scales, Shooting, StartError,
                               continuation, from_orbits)
from wheelset.numerics.fields import examples
from wheelset.numerics.periodic import cycles, switching

SCALES = Scales(1.0, 2 * np.pi, 0.3)


def symmetric_branch(z2, bounds=(-0.3, 0.3)):
    """The symmetric cycles (continued over half a period) through μ = −0.3, ε = 0."""
    flow = Flow(z2.field)
    shooting = Shooting(flow, symmetry=z2.symmetry)
    first, second = (shooting.correct([1.0, 0.0, 0.0], z2.period(m), [m, 0.0]) for m in (-0.3, -0.29))
    problem = PeriodicOrbitProblem(shooting, first.parameters, 0, SCALES)
    return flow, from_orbits(problem, first, second, ContinuationSettings(bounds=(bounds,)))


def asymmetric_branch(flow, sbp, sign):
    problem, first, second = switching.switch_at_symmetry_breaking(flow, sbp, 0, SCALES, sign * 0.05)
    return continuation(problem, first, second, ContinuationSettings(bounds=((-0.3, 0.3),)), start_is_special=True)


def z_at(flow, branch, mu):
    """The asymmetric cycle at exactly μ, corrected from the branch's nearest point."""
    near = min(branch.points, key=lambda p: abs(p.parameter - mu))
    return Shooting(flow).correct(near.orbit.state, near.orbit.period, [mu, 0.0])


def phase(state, mu):
    """The time since the cycle through ``state`` passed (x, y) = (1, 0): on the circle the angle grows at
    ω = 1 + μ/2."""
    return np.arctan2(state[1], state[0]) / (1 + mu / 2)


@pytest.fixture(scope="module")
def pitchfork():
    z2 = examples.Z2Pitchfork()
    flow, branch = symmetric_branch(z2)
    (sbp,) = branch.special
    return z2, flow, branch, sbp


def test_the_symmetric_branch_has_one_pitchfork_at_zero(pitchfork):
    z2, _, branch, sbp = pitchfork
    assert sbp.kind is Kind.SBP and sbp.converged
    assert sbp.parameter == pytest.approx(0.0, abs=1e-8)
    assert sbp.period == pytest.approx(z2.period(0.0), rel=1e-9)
    assert np.min(np.abs(sbp.orbit.half_multipliers + 1)) < 1e-7


def test_the_switch_lands_on_the_asymmetric_pair_mapped_by_s(pitchfork):
    z2, flow, _, sbp = pitchfork
    mu = 0.2
    upper, lower = (z_at(flow, asymmetric_branch(flow, sbp, sign), mu) for sign in (1.0, -1.0))
    # The two branches go to μ > 0 (supercritical), one with z > 0 and its mirror with z < 0.
    assert abs(upper.state[2]) == pytest.approx(z2.asymmetric_z(phase(upper.state, mu), mu)[0], abs=1e-8)
    assert upper.state[2] * lower.state[2] < 0
    # S maps one onto the other: S applied to the lower cycle, run to the upper's phase, is the upper's state.
    mirrored = z2.symmetry @ lower.state
    lag = (phase(upper.state, mu) - phase(mirrored, mu)) % upper.period
    image = flow.run(mirrored, lag, lower.parameters).x
    assert np.abs(image - upper.state).max() < 1e-8
    assert upper.period == pytest.approx(z2.period(mu), rel=1e-10)


def test_a_switch_that_comes_back_to_the_symmetric_branch_is_refused(pitchfork, monkeypatch):
    """The check that the switch left the symmetric cycles: the landed cycle's |S x(T/2) − x(0)| grows like
    the step on the asymmetric branch; raise the floor above that and every step is refused, with the reason."""
    _, flow, _, sbp = pitchfork
    problem, first, second = switching.switch_at_symmetry_breaking(flow, sbp, 0, SCALES, 0.05)
    landed = problem.orbit(second)
    half = flow.run(landed.state, landed.period / 2, landed.parameters).x
    gap = np.abs(sbp.orbit.symmetry @ half - landed.state).max()
    assert gap > 10 * switching.ASYMMETRY_FLOOR * 0.05, "the accepted cycle is clearly asymmetric"
    monkeypatch.setattr(switching, "ASYMMETRY_FLOOR", 1e6)
    with pytest.raises(StartError, match="came back to the symmetric branch"):
        switching.switch_at_symmetry_breaking(flow, sbp, 0, SCALES, 0.05)


def test_a_first_step_that_runs_off_to_another_branch_is_refused(pitchfork, monkeypatch):
    """The corrected first step lies about one step length from the start on the new branch; a limit below that
    refuses every step, saying so."""
    _, flow, _, sbp = pitchfork
    monkeypatch.setattr(cycles, "JUMP_LIMIT", 0.5)
    with pytest.raises(StartError, match="steps away from the start"):
        switching.switch_at_symmetry_breaking(flow, sbp, 0, SCALES, 0.05)


def test_the_asymmetric_cycles_follow_the_quadrature_along_the_branch(pitchfork):
    z2, flow, _, sbp = pitchfork
    branch = asymmetric_branch(flow, sbp, 1.0)
    assert all(p.parameter > sbp.parameter - 1e-9 for p in branch.points), "supercritical: the pair exists for μ > 0"
    assert all(p.stable for p in branch.points if p.parameter > 0.01), "and is stable"
    for mu in (0.05, 0.15, 0.25):
        orbit = z_at(flow, branch, mu)
        assert abs(orbit.state[2]) == pytest.approx(z2.asymmetric_z(phase(orbit.state, mu), mu)[0], abs=1e-8)


@pytest.mark.parametrize("eps", [1e-3, -2e-3])
def test_the_imperfect_pitchfork_unfolds_into_a_connected_branch_and_a_fold(eps):
    """κ = 0, ε ≠ 0: no special point on the connected branch, a fold where the closed form says."""
    z2 = examples.Z2Pitchfork(kappa=0.0)
    flow = Flow(z2.field)
    shooting = Shooting(flow)

    def branch_from(z, mus):
        first, second = (shooting.correct([1.0, 0.0, z], z2.period(m), [m, eps]) for m in mus)
        problem = PeriodicOrbitProblem(shooting, first.parameters, 0, SCALES)
        return from_orbits(problem, first, second, ContinuationSettings(bounds=((-0.3, 0.3),)))

    connected = branch_from(z2.imperfect_z(-0.3, eps)[0], (-0.3, -0.29))
    assert list(connected.special) == []
    assert connected.points[-1].parameter > 0.29, "it runs through the whole range"
    for point in connected.points:
        roots = z2.imperfect_z(point.parameter, eps)
        # The connected branch keeps ε's sign of z: the outermost root on that side.
        assert point.orbit.state[2] == pytest.approx(roots[-1] if eps > 0 else roots[0], abs=1e-9)
        assert point.stable
    # The other pair, started at μ = 0.3 on the root of the sign opposite to ε, folds.
    roots = z2.imperfect_z(0.3, eps)
    start = roots[0] if eps > 0 else roots[-1]
    disconnected = branch_from(start, (0.3, 0.29))
    (fold,) = disconnected.special
    mu_fold, z_fold = z2.imperfect_fold(eps)
    assert fold.kind is Kind.LPC and fold.converged
    assert fold.parameter == pytest.approx(mu_fold, abs=1e-8)
    assert fold.orbit.state[2] == pytest.approx(z_fold, abs=1e-6)
