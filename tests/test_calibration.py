"""The two stand-ins for Table 1: the reconstruction, kept as it was, and its calibration on three §5.1 numbers."""
import numpy as np
import pytest

from wheelset import Parameters
from wheelset.numerics import Kind
from wheelset.reproduction import calibration, numbers, reconstruction, registry

RECONSTRUCTION_SECTION51_KMH = {Kind.LPC: (143.0485652611552, 135.37624235442667, 144.48975119717667),
                                Kind.PD: (143.57415567287728, 144.2052391845375)}
"""The §5.1 special speeds of the reconstruction as the project computed them before the new core (regression)."""


def test_the_reconstruction_keeps_its_section51_speeds():
    special = numbers.paper_branch("reconstruction").special
    for kind, speeds in RECONSTRUCTION_SECTION51_KMH.items():
        ours = [s.speed_kmh for s in special if s.kind is kind]
        assert ours == pytest.approx(speeds, rel=1e-8)


def test_the_calibration_inputs_are_marked_as_inputs_and_nothing_else_is():
    """The registry's §5 inputs are exactly the calibration's and the reconstruction's: a number fitted to cannot
    be reported as a prediction, and a prediction is not marked as fitted."""
    entries = registry.load()
    section5_inputs = {i for i, n in entries.items() if n.section.startswith("5") and n.role == "calibration"}
    hopf_inputs = {i for i, _, _ in reconstruction.HOPF_CONSTRAINTS if i.startswith("s5")}
    assert section5_inputs == set(calibration.INPUTS) | hopf_inputs
    assert len(calibration.INPUTS) == len(calibration.DIRECTIONS)


def test_the_stored_calibration_solves_its_equations():
    """Parameters.calibrated() is a member of the family at its own coordinates, and reproduces the inputs."""
    P = Parameters.calibrated()
    again = calibration.member(calibration.coordinates_of(P), Parameters.reconstruction())
    assert again.coefficients == pytest.approx(P.coefficients, rel=1e-7)
    assert again.delta2 == pytest.approx(P.delta2, rel=1e-12)
    assert np.abs(calibration.residuals(P)).max() < 1e-6
    assert Parameters.paper() == P


def test_sensitivities_are_the_same_in_worker_processes():
    from wheelset.reproduction import calibration

    base = Parameters.paper()
    ids = ["r0_b", "delta2"]

    def evaluate(i, P):
        return P.r0 * P.b if i == "r0_b" else P.delta2

    serial = calibration.sensitivities(base, ids, evaluate)
    forked = calibration.sensitivities(base, ids, evaluate, workers=2)
    assert [(s.number_id, s.direction) for s in serial] == [(s.number_id, s.direction) for s in forked]
    assert all(np.isclose(a.shift, b.shift, rtol=1e-12, atol=0) for a, b in zip(serial, forked))
    # Moving r0·b by one uncertainty moves r0·b by exactly that much (the linear response of the identity).
    (shift,) = [s.shift for s in serial if s.number_id == "r0_b" and s.direction == "r0_b"]
    assert shift == pytest.approx(calibration.uncertainties()["r0_b"], rel=1e-6)


def test_the_scales_of_the_soft_directions_are_computed():
    """q's from Table 2's misfit profile (the printed "q ± 0.0007" is a rise of one unit of the last digit), δ2's
    from its printed digits; r0·b is not pinned by Table 2 at all (its misfit does not move with it)."""
    from wheelset.reproduction import reconstruction

    R = Parameters.reconstruction()
    start = reconstruction.eq8_combinations(R.coefficients, R.r0 * R.b)
    q0, below, above = reconstruction.q_uncertainty(start, rise=1.0)
    assert 0.0149 < q0 < 0.0151 and 4e-4 < min(below, above) and max(below, above) < 1e-3
    scales = calibration.uncertainties()
    assert scales["delta2"] == pytest.approx(0.05e15) and 5e-5 < scales["q"] < 3e-4
    q = calibration.coordinates_of(R).q
    misfits = [np.abs(reconstruction.family_member(R.r0 * R.b + d, R, q=q).residual_last_digits[:8]).max()
               for d in (-5e-4, 0.0, 5e-4)]
    assert np.ptp(misfits) < 1e-6
