"""Benettin's method on Lorenz's system: the largest exponent against the literature, the sum against the
divergence (exact), the middle one against zero (a flow's exponent along the trajectory), and bad input."""
import numpy as np
import pytest

from wheelset.numerics import Flow, lyapunov_exponents
from wheelset.numerics.fields.examples import lorenz

CLASSICAL = (10.0, 28.0, 8.0 / 3.0)


@pytest.fixture(scope="module")
def spectrum():
    return lyapunov_exponents(Flow(lorenz()), [1.0, 1.0, 20.0], CLASSICAL, time=4000.0, interval=0.5, transient=50.0)


def test_lorenz_spectrum(spectrum):
    largest, middle, smallest = spectrum.exponents
    assert abs(largest - 0.9056) < 0.01 and abs(smallest + 14.5723) < 0.01  # Sprott (2003)
    assert abs(middle) < 0.005
    assert abs(spectrum.exponents.sum() + (CLASSICAL[0] + 1 + CLASSICAL[2])) < 1e-6
    assert spectrum.drift.max() < 0.02 and spectrum.time == 4000.0


def test_the_estimate_does_not_depend_on_the_interval(spectrum):
    other = lyapunov_exponents(Flow(lorenz()), [1.0, 1.0, 20.0], CLASSICAL, time=4000.0, interval=0.25, transient=50.0)
    assert np.allclose(other.exponents, spectrum.exponents, atol=0.01)


def test_bad_input_names_the_argument():
    with pytest.raises(ValueError, match="time must be a positive number"):
        lyapunov_exponents(Flow(lorenz()), [1.0, 1.0, 20.0], CLASSICAL, time=0.0)
    with pytest.raises(ValueError, match="x0"):
        lyapunov_exponents(Flow(lorenz()), [1.0, 1.0], CLASSICAL, time=1.0)
