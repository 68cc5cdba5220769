import json
from importlib import resources

import pytest

import numpy as np

from wheelset.numerics import ConvergenceError
from wheelset.parameters import Parameters
from wheelset.reproduction.reconstruction import constraint_residuals, family_member


def test_the_stored_reconstruction_is_read_back():
    data = json.loads(resources.files("wheelset.data").joinpath("table1_reconstruction.json").read_text())
    P = Parameters.reconstruction()
    assert P.coefficients == pytest.approx(data["a"], rel=1e-12)
    assert P.m == pytest.approx(data["m"])
    assert (P.r0, P.b) == (0.46, 0.7465)


def test_reconstruction_is_a_member_of_the_family():
    """Both stored Table 1s satisfy Table 2 (to its lower bound) and the three Hopf values; the reconstruction
    refits to itself (the calibrated one at its own q, see test_calibration)."""
    for P in (Parameters.reconstruction(), Parameters.calibrated()):
        residuals = constraint_residuals(P.coefficients, P.m)
        assert np.abs(residuals[:8]).max() < 1.0  # A3 and A4 cannot do better than 0.9 (fit_table2)
        assert np.abs(residuals[8:]).max() < 0.05
        assert P.a1 < P.a5  # the branch p < 0 of eq.(8)
    P = Parameters.reconstruction()
    member = family_member(P.r0 * P.b, P)
    assert member.coefficients == pytest.approx(P.coefficients, rel=1e-6)
    assert member.m == pytest.approx(P.m, rel=1e-6)


def test_family_member_reports_a_start_far_from_the_family():
    far = Parameters.paper().replace(W=Parameters.paper().W * 50)
    with pytest.raises(ConvergenceError, match="no family member"):
        family_member(0.2, far, max_nfev=40)


def test_coefficients_of_eq4():
    P = Parameters(m=1000, J=800, k1x=2e6, k1y=1e6, b=0.75, L=1.0, W=1e5, r0=0.45, f11=1e7, f22=9e6)
    assert P.a1 == pytest.approx(1e3)
    assert P.a2 == pytest.approx(1e5 / 750)
    assert P.a3 == pytest.approx(1.8e4)
    assert P.a4 == pytest.approx(2e7 * 0.75 / (0.45 * 800))
    assert P.a5 == pytest.approx(2e6 / 800)
    assert P.a6 == pytest.approx(1e5 * 0.75 / 800)
    assert P.a7 == pytest.approx(2e7 * 0.5625 / 800)
    again = Parameters.from_coefficients(P.coefficients, P.m, P.b, P.r0, P.L)
    assert again.coefficients == pytest.approx(P.coefficients)


@pytest.mark.parametrize("field, value, message", [
    ("m", -1.0, "parameter m must be a positive number of kg, got -1.0"), ("J", 0.0, "J must be a positive"),
    ("k1x", -5.0, "stiffness k1x must be a finite number ≥ 0 of N/m, got -5.0"),
    ("f11", float("nan"), "f11 must be a positive number of N, got nan"), ("W", "heavy", "W must be a positive number"),
])
def test_rejects_unphysical(field, value, message):
    with pytest.raises(ValueError, match=message):
        Parameters.paper().replace(**{field: value})


def test_replace_rejects_unknown_field():
    with pytest.raises(ValueError, match="unknown"):
        Parameters.paper().replace(mass=3.0)


def test_from_coefficients_checks_r0_b():
    P = Parameters.paper()
    with pytest.raises(ValueError, match="r0·b"):
        Parameters.from_coefficients(P.coefficients, P.m, P.b, 2 * P.r0)
