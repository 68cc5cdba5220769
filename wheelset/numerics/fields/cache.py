"""The disk cache of generated code: where it lives, who may write it, and how entries are written and read.

The cache holds code that gets compiled and run (a field's LLVM IR, the
integrator's Python source with numba's compiled machine code beside it), so
it must belong to the user and be writable by no one else
(``UnsafeCacheError`` otherwise).  An entry is a directory named by its key,
under ``fields/`` or ``integrator/``, holding files ``<name><suffix>`` (a
field's parts, ``core.ll``, ``d2.ll``, …; ``integrator.py``), each with its
metadata ``<name>.json`` (the key and the file's SHA-256).  Each is written
atomically under a lock, so that parallel processes generate it once, and it
is regenerated when stale or corrupt, never used (``read``).  numba pickles
its compiled code into ``__pycache__`` beside the source; a damaged file
there is detected when it is loaded (``raised_by_numba_cache``) and rebuilt.

The directory is set by the caller (``set_directory``): the generic layer
reads no environment variables.  Until then it is ``DEFAULT``.
"""
from __future__ import annotations

import contextlib
import hashlib
import importlib.util
import json
import os
import stat
import sys
import tempfile
from pathlib import Path

from ..core.errors import UnsafeCacheError

__all__ = ["DEFAULT", "directory", "set_directory", "set_resolver"]

DEFAULT = Path.home() / ".cache" / "wheelset"
"""The cache directory when none has been set."""

_configured: Path | None = None
_resolver = None


def set_directory(path) -> None:
    """Keep compiled code in ``path`` from now on (created private if missing; checked at first use)."""
    global _configured
    _configured = Path(path).expanduser()


def set_resolver(resolve) -> None:
    """Ask ``resolve()`` for the directory when it is first needed, unless one is set (``set_directory``): how
    an application supplies its own default without doing anything at import."""
    global _resolver
    _resolver = resolve


def directory() -> Path:
    """The cache directory (created, private), checked to be writable by this user only."""
    root = _configured or (Path(_resolver()).expanduser() if _resolver is not None else DEFAULT)
    root.mkdir(parents=True, exist_ok=True, mode=0o700)
    check_private(root)
    return root


def check_private(path: Path) -> None:
    """Raise ``UnsafeCacheError`` unless ``path`` is owned by this user and not group/world-writable."""
    info = os.stat(path)
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        raise UnsafeCacheError(f"the cache directory {path} belongs to user id {info.st_uid}, not to you "
                               f"({os.getuid()}); choose a cache directory of your own")
    if info.st_mode & (stat.S_IWGRP | stat.S_IWOTH):
        raise UnsafeCacheError(f"the cache directory {path} can be written by others (mode "
                               f"{stat.filemode(info.st_mode)}); compiled code there could be replaced. Run "
                               f"`chmod go-w {path}` or choose a private cache directory")


def entry(key: str, kind: str = "fields") -> Path:
    """The directory of the entry ``key`` among the ``kind`` of entries (created, private)."""
    path = directory() / kind / key[:24]
    path.mkdir(parents=True, exist_ok=True, mode=0o700)
    check_private(path)
    return path


@contextlib.contextmanager
def locked(path: Path):
    """An exclusive lock on ``path`` (so that parallel processes generate an entry once)."""
    try:
        import fcntl
    except ImportError:  # not POSIX: atomic replacement alone keeps entries whole
        yield
        return
    with open(path / ".lock", "a+") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def write_atomically(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in the same directory, replaced in one step."""
    fd, temporary = tempfile.mkstemp(dir=path.parent, prefix=path.name + ".", suffix=".tmp")
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(text)
        os.replace(temporary, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise


def read(path: Path, key: str, name: str, suffix: str) -> str | None:
    """The text of the entry's file ``name + suffix`` if its metadata (``name.json``) names ``key`` and records the
    text's SHA-256; ``None`` if it is missing, stale or corrupt (then it is to be written anew, never used)."""
    try:
        meta = json.loads((path / f"{name}.json").read_text(encoding="utf-8"))
        data = (path / f"{name}{suffix}").read_bytes()
    except (OSError, ValueError):
        return None
    if meta.get("key") != key or meta.get("sha256") != hashlib.sha256(data).hexdigest():
        return None
    return data.decode("utf-8")


def store(path: Path, key: str, text: str, name: str, suffix: str, **meta) -> None:
    """Write the entry's file ``name + suffix`` and its metadata ``name.json`` (under ``locked``)."""
    write_atomically(path / f"{name}{suffix}", text)
    record = {"key": key, "sha256": hashlib.sha256(text.encode("utf-8")).hexdigest(), **meta}
    write_atomically(path / f"{name}.json", json.dumps(record, indent=1))


def import_entry(path: Path, name: str, module_name: str):
    """Import the entry's module ``name.py`` under the name ``module_name``."""
    spec = importlib.util.spec_from_file_location(module_name, path / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[module_name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        sys.modules.pop(module_name, None)
        raise
    return module


def raised_by_numba_cache(error: BaseException) -> bool:
    """True if ``error`` was raised while numba loaded its cache (a damaged index or data file)."""
    tb = error.__traceback__
    while tb is not None:
        if Path(tb.tb_frame.f_code.co_filename).match("numba/core/caching.py"):
            return True
        tb = tb.tb_next
    return False


def clear_compiled(path: Path) -> None:
    """Delete numba's compiled files of an entry (they are rebuilt at the next call)."""
    import shutil

    shutil.rmtree(path / "__pycache__", ignore_errors=True)
