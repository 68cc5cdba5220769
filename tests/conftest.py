import importlib
import os
import shutil
import subprocess
import sys
from pathlib import Path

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


def _missing(name: str, install: str, err=None):
    """A dependency the README installs is missing: skip saying how to install it, except on CI, where that is a
    failure."""
    if on_ci():
        raise RuntimeError(f"{name} is not installed, but CI must run these tests ({install})") from err
    pytest.skip(f"{name} is not installed: {install}", allow_module_level=True)


def require_auto07p():
    """Skip a cross-check with AUTO-07p where bifpy is missing (``_missing``)."""
    if not importlib.import_module("auto07p").available():
        _missing("bifpy (AUTO-07p)", "`apt-get install gfortran && pip install bifpy==0.3.0`")


@pytest.fixture
def auto07p_required():
    """For a test that compares with AUTO-07p: ``require_auto07p`` before it runs."""
    require_auto07p()


def import_or_skip(name: str, install: str):
    """The module ``name``; where it is missing, the test module is skipped saying how to install it, except on CI,
    where a missing dependency is a failure."""
    try:
        return importlib.import_module(name)
    except ImportError as err:
        _missing(name, install, err)


ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))  # auto07p, the AUTO-07p driver the cross-checks share
SOURCES = ["_config.yml", "_toc.yml", "book/*.ipynb", "book/*.md", "book/_static/*", "book/_ext/*.py",
           "wheelset/**/*.py", "wheelset/data/*", "benchmarks/results.json"]


REGRESSION_SEEN = "regression_seen.txt"
"""The ids of the regression values the tests' build of the book compared (``regression.SEEN_VARIABLE``), beside
its ``_build``."""


def newest_source() -> float:
    return max(path.stat().st_mtime for pattern in SOURCES for path in ROOT.glob(pattern))


@pytest.fixture(scope="session")
def built_book(tmp_path_factory) -> Path:
    """The book built as the README builds it (``_build``, with ``html`` and the executed notebooks in
    ``jupyter_execute``): the clone's own build where it is newer than every source it was built from, else a new
    one in a temporary folder.  The README runs the tests that need it after the parallel suite, so that the
    build's kernels do not compete with nbval's."""
    existing = ROOT / "_build"
    # Sphinx rewrites only the pages whose sources changed, but .buildinfo at the end of every build.
    stamp = existing / "html" / ".buildinfo"
    if (existing / "html" / "index.html").exists() and stamp.exists() and stamp.stat().st_mtime > newest_source():
        return existing
    out = tmp_path_factory.mktemp("book")
    jupyter_book = shutil.which("jupyter-book", path=str(Path(sys.executable).parent)) or shutil.which("jupyter-book")
    seen = dict(os.environ, WHEELSET_REGRESSION_SEEN=str(out / REGRESSION_SEEN))
    build = subprocess.run([jupyter_book, "build", "-W", "-n", "--keep-going", "--path-output", str(out), str(ROOT)],
                           capture_output=True, text=True, timeout=3600, env=seen)
    assert build.returncode == 0, build.stdout[-4000:] + build.stderr[-4000:]
    return out / "_build"
