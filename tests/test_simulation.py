"""Time simulation as an independent check: the stepped orbit diagram against a closed form."""
import numpy as np
import pytest

from wheelset.numerics import Flow, period_on_section, stepped_ramp
from wheelset.numerics.fields.examples import ToyHunting

TOY = ToyHunting(l2=3.0, omega=1.0, k=0.5)
L1 = -2.6
LOWER_FOLD, UPPER_FOLD = sorted(TOY.cycle_mu(rho, L1) for rho in TOY.fold_rhos(L1))
"""The folds of cycles (μ ≈ 0.503 and 0.697): two stable cycles coexist between them."""


def stable_radii(mu):
    """The radii √ρ of the stable cycles at μ, from the roots of g(ρ) = 0 with g'(ρ) < 0, smallest first."""
    roots = np.roots([-1.0, TOY.l2, L1, mu])
    rho = np.sort(roots[(abs(roots.imag) < 1e-12) & (roots.real > 0)].real)
    return np.sqrt([r for r in rho if L1 + 2 * TOY.l2 * r - 3 * r ** 2 < 0])


def test_stepped_orbit_diagram_follows_the_closed_form_up_and_down():
    """Stepped up, the motion stays on the small cycles past the lower fold and jumps at the upper one; stepped
    down, the reverse: each section value is the radius of the stable cycle the closed form says it is on."""
    up, down = [0.1, 0.3, 0.5, 0.6, 0.65, 0.72, 0.8], [0.72, 0.65, 0.6, 0.55, 0.45]
    field = Flow(TOY.field).field
    ramp = stepped_ramp(field, [0.05, 0.0], [up[0], L1], 0, up + down, settle=150.0, tail=10.0, crossings=4,
                        section_component=1, upward=True)
    assert ramp.sections.shape == (len(up + down), 4)
    assert up[-3] < UPPER_FOLD < up[-2] and down[-1] < LOWER_FOLD < down[-2], "each sweep crosses a fold"
    for k, (mu, values) in enumerate(zip(up + down, ramp.sections)):
        radii = stable_radii(mu)
        going_up = k < len(up)
        expected = radii[0] if going_up and mu < UPPER_FOLD or not going_up and mu < LOWER_FOLD else radii[-1]
        assert period_on_section(values, 1e-8) == 1
        assert np.abs(values - expected).max() < 1e-8, (mu, values, radii)
        # the amplitude is the largest of 200 samples a second: within 1e-4 of the radius
        assert ramp.amplitudes[k] == pytest.approx(expected, rel=1e-4)
    assert len(stable_radii(0.65)) == 2
    assert not np.allclose(ramp.sections[up.index(0.65)], ramp.sections[len(up) + down.index(0.65)], atol=0.1)


def test_stepped_ramp_without_a_section_records_none_and_names_a_missing_one():
    field = Flow(TOY.field).field
    ramp = stepped_ramp(field, [0.05, 0.0], [0.3, L1], 0, [0.3], settle=5.0, tail=1.0)
    assert ramp.sections is None
    with pytest.raises(ValueError, match="section_component"):
        stepped_ramp(field, [0.05, 0.0], [0.3, L1], 0, [0.3], settle=5.0, tail=1.0, crossings=2)
    with pytest.raises(ValueError, match="crossings"):
        stepped_ramp(field, [0.05, 0.0], [0.3, L1], 0, [0.3], settle=5.0, tail=1.0, crossings=-1,
                     section_component=1)
    with pytest.raises(ValueError, match="section_component = 1 records nothing"):
        stepped_ramp(field, [0.05, 0.0], [0.3, L1], 0, [0.3], settle=5.0, tail=1.0, section_component=1)


def test_period_on_section_counts_distinct_values():
    assert period_on_section([1.0, 2.0, 1.0 + 1e-5, 2.0 - 1e-5], 1e-3) == 2
    assert period_on_section([1.0, 1.0, np.nan], 1e-3) == 1
    assert period_on_section(np.linspace(0.0, 1.0, 8), 1e-3) == 8     # a cloud: every value its own
    with pytest.raises(ValueError, match="tolerance"):
        period_on_section([1.0], 0.0)
