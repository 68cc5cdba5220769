"""The orbit diagram's comparison with the continuation (reproduction.orbit_diagram)."""
import numpy as np
import pytest

from wheelset import WheelsetModel, conicity
from wheelset.continuation import continue_cycles, switch_at_symmetry_breaking
from wheelset.numerics import ContinuationSettings, Kind
from wheelset.reproduction.orbit_diagram import (asymmetry, explained_by, period, section_values, stable_cycles_at,
                                                 unexplained)


def test_a_step_is_explained_by_the_reference_with_its_period_and_values():
    noise = 1e-4 * np.random.default_rng(1).uniform(-1.0, 1.0, 8)       # far below 0.2 % of 7 mm (0.014 mm)
    two = np.tile([6.87, 7.0], 4) + noise                                 # period 2
    references = [np.array([6.9]), np.array([6.87, 7.0])]
    j, difference = explained_by(two, references)
    assert j == 1 and difference < 1e-3
    assert period(two) == 2 and period(np.full(8, 6.9)) == 1
    assert explained_by(np.full(8, 6.95), references) == (None, None)   # period 1, 0.05 mm off: > 0.2 % of 6.95
    assert period(np.full(8, np.nan)) == 0 and explained_by(np.full(8, np.nan), references) == (None, None)
    assert explained_by(np.linspace(6.0, 7.0, 8), references) == (None, None)
    missing, found = unexplained([1.0, 2.0, 3.0], [two, np.full(8, 6.95), np.full(8, 6.95)],
                                 {1.0: references, 2.0: references, 3.0: references}, [True, True, False])
    assert missing == [2.0] and found[0][0] == 1


@pytest.fixture(scope="module")
def symmetric_branch(model_b):
    return continue_cycles(model_b, model_b.hopf(), speed_kmh=(60.0, 250.0), max_amplitude=0.004, progress=False)


def test_reference_cycles_are_the_simulated_maxima_and_symmetric_ones_their_own_mirror(model_b, symmetric_branch):
    speed = 0.5 * (symmetric_branch.points[3].speed_kmh + symmetric_branch.points[4].speed_kmh)
    (values,) = stable_cycles_at(model_b, symmetric_branch, speed, 1)
    cycles = stable_cycles_at(model_b, symmetric_branch, speed, 1, mirrored=True)
    assert len(cycles) == 2 and np.abs(cycles[0] - cycles[1]).max() < 1e-6       # S x(t) is the same cycle
    near = symmetric_branch.points[3]
    run = model_b.simulate(near.orbit.state, speed=near.speed, t_end=near.period, samples=40001)
    assert section_values(model_b, near, 1)[0] == pytest.approx(1e3 * run.y[0].max(), abs=1e-6)
    assert asymmetry(model_b, near) < 1e-3


def test_an_asymmetric_cycle_s_mirror_image_has_minus_its_minima_as_maxima():
    """Type B 0.35 with the lateral force breaks its symmetry at a pitchfork: past it, the mirror image's section
    values are minus the cycle's minima (from a simulation), and differ from the cycle's own maxima."""
    even = WheelsetModel(conicity=conicity.type_b(0.35), lateral_force=True)
    symmetric = continue_cycles(even, even.hopf(), speed_kmh=(60.0, 160.0), progress=False)
    sbp = symmetric.of_kind(Kind.SBP)[0]
    branch = switch_at_symmetry_breaking(even, sbp, speed_kmh=(60.0, 160.0), progress=False,
                                         settings=ContinuationSettings(max_points=12))
    cycle = branch.points[-1]
    run = even.simulate(cycle.orbit.state, speed=cycle.speed, t_end=cycle.period, samples=40001)
    maxima, mirrored = section_values(even, cycle, 1), section_values(even, cycle, 1, mirrored=True)
    assert maxima[0] == pytest.approx(1e3 * run.y[0].max(), abs=1e-6)
    assert mirrored[0] == pytest.approx(-1e3 * run.y[0].min(), abs=1e-6)
    assert abs(mirrored[0] - maxima[0]) > 0.1 and asymmetry(even, cycle) > 1e-2
