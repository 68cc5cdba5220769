"""The two stand-ins for Table 1: the reconstruction, kept as it was, and its calibration on three declared numbers."""
import numpy as np
import pytest

from wheelset import Parameters
from wheelset.reproduction import calibration, numbers, registry

RECONSTRUCTION_SECTION51_KMH = {"LPC": (143.0485652611552, 135.37624235442667, 144.48975119717667),
                                "PD": (143.57415567287728, 144.2052391845375)}
"""The §5.1 special speeds of the reconstruction as the project computed them before the new core (regression)."""


def test_the_reconstruction_keeps_its_section51_speeds():
    special = numbers.paper_branch("reconstruction").special
    for kind, speeds in RECONSTRUCTION_SECTION51_KMH.items():
        ours = [s.speed_kmh for s in special if s.kind == kind]
        assert ours == pytest.approx(speeds, rel=1e-8)


def test_the_calibration_inputs_are_declared_and_marked():
    entries = registry.load()
    assert calibration.INPUTS == ("s51.lpc1.speed", "s51.lpc2.speed", "s51.pd1.speed")
    assert all(entries[i].role == "calibration" for i in calibration.INPUTS)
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
    assert shift == pytest.approx(calibration.UNCERTAINTY["r0_b"], rel=1e-6)
