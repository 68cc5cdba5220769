"""Evidence for chaos (numerics.dynamics.chaos): Lorenz's attractor passes every criterion, a stable cycle fails them, the
two methods for the largest exponent agree, and the wheelset's two verdicts of the book hold over long runs."""
import numpy as np
import pytest

from wheelset.numerics import Flow, lyapunov_exponents
from wheelset.numerics.dynamics.chaos import AGREEMENT, chaos_evidence
from wheelset.numerics.fields.examples import lorenz, stuart_landau
from wheelset.numerics.dynamics.lyapunov import separation_exponent
from wheelset.reproduction import chaos

CLASSICAL = (10.0, 28.0, 8.0 / 3.0)


@pytest.fixture(scope="module")
def lorenz_evidence():
    return chaos_evidence(Flow(lorenz()), [[1.0, 1.0, 20.0], [-3.0, 2.0, 25.0]], CLASSICAL, time=1000.0,
                          separation_time=300.0, component=2, section_component=0, upward=True, transient=20.0,
                          divergence=-(CLASSICAL[0] + 1 + CLASSICAL[2]))


def test_lorenz_meets_every_criterion(lorenz_evidence):
    assert lorenz_evidence.chaotic, lorenz_evidence.criteria
    assert {c.name for c in lorenz_evidence.criteria} == {"converged", "reproducible", "second method",
                                                          "not a long period", "Liouville"}
    assert np.all(np.abs(lorenz_evidence.largest - 0.9056) < 0.03)        # Sprott (2003)
    period, misfit = lorenz_evidence.closest_return
    assert misfit > 0.1


def test_a_stable_cycle_is_not_chaotic():
    """The Stuart–Landau cycle of radius 1: a largest exponent 0, and section values that repeat with period 1."""
    flow = Flow(stuart_landau(1.0, 0.5, 1.0))
    evidence = chaos_evidence(flow, [[1.2, 0.0], [0.5, 0.3]], (1.0,), time=200.0, separation_time=50.0, component=0,
                              section_component=1, upward=True, transient=20.0, divergence=None)
    failed = {c.name for c in evidence.criteria if not c.holds}
    assert not evidence.chaotic and {"converged", "not a long period"} <= failed
    assert evidence.closest_return[1] < 1e-6       # every period fits a cycle that crosses once


def test_the_separation_of_two_trajectories_agrees_with_benettin_on_lorenz():
    benettin = lyapunov_exponents(Flow(lorenz()), [1.0, 1.0, 20.0], CLASSICAL, time=2000.0, interval=0.5,
                                  transient=20.0)
    separated = separation_exponent(lorenz(), [1.0, 1.0, 20.0], CLASSICAL, time=500.0, transient=20.0)
    apart = abs(separated.exponents[0] - benettin.exponents[0])
    assert apart < AGREEMENT * np.hypot(separated.standard_error[0], benettin.standard_error[0])
    assert 0 < benettin.standard_error[0] < 0.01 and benettin.drift[0] < 0.05


def test_bad_arguments_are_named():
    flow = Flow(lorenz())
    with pytest.raises(ValueError, match="at least two starts"):
        chaos_evidence(flow, [[1.0, 1.0, 20.0]], CLASSICAL, time=10.0, separation_time=10.0, component=2,
                       section_component=0)
    with pytest.raises(ValueError, match="separation_time must be a positive number"):
        chaos_evidence(flow, [[1.0, 1.0, 20.0]] * 2, CLASSICAL, time=10.0, separation_time=0.0, component=2,
                       section_component=0)
    with pytest.raises(ValueError, match="separation must be a positive number"):
        separation_exponent(lorenz(), [1.0, 1.0, 20.0], CLASSICAL, time=1.0, separation=0.0)


@pytest.mark.parametrize("case", [chaos.TYPE_B, chaos.WEAR], ids=["type B", "asymmetric wear"])
def test_the_books_verdicts_hold_over_long_runs(case):
    """The pages average over chaos.PAGE_RUN; here every criterion holds over chaos.LONG_RUN (bounded all the
    while), with the second method over twice the page's run."""
    found = chaos.evidence(case, time=chaos.LONG_RUN, separation_time=2 * chaos.SEPARATION_RUN)
    assert found.chaotic, chaos.table(found)
    assert found.spectra[0].time == chaos.LONG_RUN
