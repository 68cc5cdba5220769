"""The settings the package reads from the environment, read here only (the generic layer reads none).

* ``WHEELSET_CACHE_DIR``: where compiled vector fields are kept between processes; default
  ``$XDG_CACHE_HOME/wheelset``, or ``~/.cache/wheelset``.  It must be a directory only you can write to.
* ``WHEELSET_PROGRESS``: ``0``, ``false``, ``no`` or ``off`` switches every progress bar off.

``apply()`` runs when this module is imported, which the package does first: it tells the generic cache where to
look, and the environment is read when a field is first compiled, not before.
"""
from __future__ import annotations

import os
from pathlib import Path

from .numerics.fields import cache

CACHE_VARIABLE = "WHEELSET_CACHE_DIR"
PROGRESS_VARIABLE = "WHEELSET_PROGRESS"


def cache_directory() -> Path:
    """The cache directory the environment asks for."""
    configured = os.environ.get(CACHE_VARIABLE)
    if configured:
        return Path(configured).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "wheelset"


def progress_enabled() -> bool:
    """False if ``WHEELSET_PROGRESS`` switches progress bars off."""
    return os.environ.get(PROGRESS_VARIABLE, "1").strip().lower() not in ("0", "false", "no", "off")


def apply() -> None:
    """Configure the generic layer from the environment (read when first needed)."""
    cache.set_resolver(cache_directory)


apply()
