import importlib
import os

import numpy as np
import pytest

from wheelset.reproduction import paper_model


@pytest.fixture(scope="session")
def model_a():
    """Eq.(3) with λ_A1 (Type A, subcritical)."""
    return paper_model("A", 0.00253)


@pytest.fixture(scope="session")
def model_b():
    """Eq.(3) with λ_B1 (Type B, supercritical)."""
    return paper_model("B", 0.4982)


@pytest.fixture(scope="session")
def model_extended():
    """Eq.(26) with the eq.(27) conicity and F_T."""
    return paper_model("B27")


@pytest.fixture
def rng():
    return np.random.default_rng(20221)


def on_ci() -> bool:
    """Whether this run is CI's (``CI=true``), where every dependency the README installs must be there."""
    return os.environ.get("CI", "").lower() == "true"


def import_or_skip(name: str, install: str):
    """The module ``name``; where it is missing, the test module is skipped saying how to install it, except on CI,
    where a missing dependency is a failure."""
    try:
        return importlib.import_module(name)
    except ImportError as err:
        if on_ci():
            raise RuntimeError(f"{name} is not installed, but CI must run these tests ({install})") from err
        pytest.skip(f"{name} is not installed: {install}", allow_module_level=True)
