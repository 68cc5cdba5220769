"""Parameter sweeps: one computation mapped over a grid of parameters, in this process, on a local process pool
or on a Dask cluster, into a table with one row per point.

``sweep(compute, grid, fields=(...))`` calls ``compute(**point)`` at every point of ``grid`` (a ``Grid``: the
Cartesian product of named axes) and returns a ``SweepResult`` whose ``table`` is a NumPy structured array: the
point's parameters, the ``fields`` that ``compute`` returned (a mapping of names to numbers), its
``status`` (a ``PointStatus``) and a ``message``.  A point whose computation raises is recorded as
``PointStatus.FAILED`` with the error in its message, and the sweep goes on.

Where it runs:

1. ``workers=1``: in this process, in grid order;
2. ``workers=n`` (default: every core): a pool of ``n`` forked processes, each inheriting what this one has
   loaded (compiled vector fields included);
3. ``client=`` a ``dask.distributed.Client``: on that cluster; Dask pickles ``compute`` with cloudpickle (a
   function defined in a notebook is fine), reschedules the tasks of a worker that dies, and workers load the
   compiled code from the disk cache (``fields.cache``) as any process does.

Points go to the workers in chunks of ``chunk`` points, so that scheduling costs little against the work
(default: four chunks per worker, but at most ``MAX_CHUNK`` points, so that an interruption loses little).

**Resuming.**  With ``store=`` a file path, every point is appended to that file (one JSON line, flushed and
synced) as soon as its chunk returns, keyed by its parameters and by what the computation depends on: ``code``,
either a string the caller makes of what defines a result (as ``reproduction.attractor_map.key`` does), or the
modules whose source is hashed (``code_hash``; by default the module that defines ``compute``, or the function's
own source if it has no module file, as in a notebook), not the commit: an unrelated change does not invalidate
a long map, a change to the computation recomputes it.  A sweep started again with the same store computes only
the points it does not find there, so an interrupted sweep loses at most the chunks that were running.
"""
from __future__ import annotations

import hashlib
import importlib
import inspect
import itertools
import json
import math
import os
from dataclasses import dataclass
from enum import IntEnum
from pathlib import Path

import numpy as np

from ..core.checks import whole

__all__ = ["Grid", "PointStatus", "SweepResult", "code_hash", "forked_map", "sweep", "table_dtype"]

MESSAGE_LENGTH = 200
"""Characters of an error message kept in the table."""
MAX_CHUNK = 32
"""The default chunk's largest size, in points."""


class PointStatus(IntEnum):
    """What happened at a point."""

    DONE = 0
    FAILED = 1


@dataclass(frozen=True)
class Grid:
    """The Cartesian product of named axes, the first varying slowest: ``Grid.of(speed_kmh=[...], offset=[...])``."""

    axes: tuple

    @classmethod
    def of(cls, **axes) -> "Grid":
        if not axes:
            raise ValueError("a grid needs at least one axis, e.g. Grid.of(speed_kmh=[140, 141])")
        clean = []
        for name, values in axes.items():
            values = np.atleast_1d(np.asarray(values, dtype=float))
            if values.ndim != 1 or values.size == 0 or not np.all(np.isfinite(values)):
                raise ValueError(f"axis {name} must be a non-empty sequence of finite numbers, got {values!r}")
            clean.append((name, tuple(float(v) for v in values)))
        return cls(tuple(clean))

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(name for name, _ in self.axes)

    @property
    def shape(self) -> tuple[int, ...]:
        return tuple(len(values) for _, values in self.axes)

    def points(self) -> list[tuple[float, ...]]:
        """Every point, as a tuple of the axes' values, in table order."""
        return list(itertools.product(*(values for _, values in self.axes)))

    def __len__(self) -> int:
        return math.prod(self.shape)


def code_hash(*modules) -> str:
    """SHA-256 of the source of ``modules`` (module objects or dotted names; a package counts all its ``.py``
    files), with their names: what a stored result depends on."""
    digest = hashlib.sha256()
    for module in sorted((importlib.import_module(m) if isinstance(m, str) else m for m in modules),
                         key=lambda m: m.__name__):
        path = Path(inspect.getfile(module))
        files = sorted(path.parent.rglob("*.py")) if path.name == "__init__.py" else [path]
        for file in files:
            digest.update(f"{module.__name__}:{file.relative_to(path.parent)}\n".encode())
            digest.update(file.read_bytes())
    return digest.hexdigest()[:16]


def _hash_of(compute) -> str:
    """The default code hash: of the module that defines ``compute``, or, for a function with no module file (a
    notebook's or an interactive session's), of the function's own source (or its bytecode)."""
    module = inspect.getmodule(compute)
    if module is not None:
        try:
            return code_hash(module)
        except (TypeError, OSError):
            pass
    try:
        text = inspect.getsource(compute).encode()
    except (TypeError, OSError):
        text = getattr(getattr(compute, "__code__", None), "co_code", repr(compute).encode())
    return hashlib.sha256(text).hexdigest()[:16]


def _key(names, values) -> str:
    """The store's key of a point: its names and exact values (``float.hex``)."""
    return json.dumps([[n, float(v).hex()] for n, v in zip(names, values)])


def _evaluate_chunk(compute, names, fields, chunk) -> list:
    """``[(values, outputs, status, message)]`` for the points of ``chunk``; an exception is the point's failure."""
    rows = []
    for values in chunk:
        try:
            result = compute(**dict(zip(names, values)))
            rows.append((values, [float(result[f]) for f in fields], PointStatus.DONE, ""))
        except Exception as err:  # a failed point is recorded, never stops the sweep
            message = f"{type(err).__name__}: {err}"[:MESSAGE_LENGTH]
            rows.append((values, [math.nan] * len(fields), PointStatus.FAILED, message))
    return rows


_POOL_JOB = None
"""The forked pool's job (set before the fork, so that it need not be picklable)."""


def _pool_job(task):
    return _POOL_JOB(task)


def forked_map(job, tasks, workers: int, *, ordered: bool = True):
    """``job`` over ``tasks`` in ``workers`` forked processes, each inheriting what this one has computed (so
    ``job`` may be a closure, which does not pickle; the tasks and the results are pickled); in this process when
    ``workers`` is 1.  An iterator of the
    results, in the order of ``tasks`` or, with ``ordered=False``, as they complete; exhaust it (the pool
    closes at its end)."""
    workers = whole(workers, "workers", minimum=1)
    if workers == 1:
        yield from map(job, tasks)
        return
    import multiprocessing

    global _POOL_JOB
    _POOL_JOB = job
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        yield from (pool.imap if ordered else pool.imap_unordered)(_pool_job, tasks)


def _run_chunks(job, chunks, workers: int, client):
    """Yield each chunk's rows as it completes: in this process, on a forked pool or on a Dask client."""
    if client is not None:
        from distributed import as_completed

        futures = client.map(job, chunks, pure=False)
        for future in as_completed(futures):
            yield future.result()
    else:
        yield from forked_map(job, chunks, workers, ordered=False)


@dataclass
class SweepResult:
    """The table of a sweep and how it was made."""

    table: np.ndarray
    """One row per grid point, in grid order: the parameters, the fields, ``status`` and ``message``."""
    grid: Grid
    fields: tuple
    code: str
    """What the computation depends on: the caller's key, or ``code_hash`` of its modules."""
    computed: int
    """Points computed by this call."""
    reused: int
    """Points read from the store."""
    backend: str

    @property
    def failed(self) -> int:
        return int(np.sum(self.table["status"] == PointStatus.FAILED))

    def array(self, name: str) -> np.ndarray:
        """A column shaped as the grid (axis k of the array is the grid's k-th axis)."""
        return self.table[name].reshape(self.grid.shape)

    def __repr__(self) -> str:
        return (f"SweepResult({len(self.grid)} points over {', '.join(self.grid.names)}; {self.computed} computed, "
                f"{self.reused} from the store, {self.failed} failed; {self.backend}; code {self.code})")


def _load(store: Path, code: str) -> dict:
    """The stored records of this code, by key (a partly written last line, from an interruption, is skipped)."""
    found = {}
    if store.exists():
        for line in store.read_text().splitlines():
            try:
                record = json.loads(line)
            except json.JSONDecodeError:
                continue
            if record.get("code") == code:
                found[record["key"]] = record
    return found


def sweep(compute, grid: Grid, *, fields, code=(), store=None, client=None, workers: int | None = None,
          chunk: int | None = None, progress: bool = True) -> SweepResult:
    """``compute(**point)`` at every point of ``grid``, as a table (see the module's docstring)."""
    if not callable(compute):
        raise TypeError(f"compute must be a function of the grid's parameters, got {compute!r}")
    if not isinstance(grid, Grid):
        raise TypeError(f"grid must be a Grid (Grid.of(name=values, ...)), got {type(grid).__name__}")
    fields = tuple(fields)
    if not fields or set(fields) & set(grid.names) or set(fields) & {"status", "message"}:
        raise ValueError(f"fields must be names of compute's outputs, distinct from the grid's {grid.names} and "
                         f"from status and message; got {fields}")
    workers = (os.cpu_count() or 1) if workers is None else int(workers)
    if workers < 1:
        raise ValueError(f"workers must be at least 1, got {workers}")
    code = code if isinstance(code, str) else code_hash(*code) if code else _hash_of(compute)
    names, points = grid.names, grid.points()
    path = None if store is None else Path(store)
    done = _load(path, code) if path is not None else {}
    todo = [p for p in points if _key(names, p) not in done]
    lanes = workers if client is None else max(1, len(client.scheduler_info()["workers"]))
    size = int(chunk) if chunk else max(1, min(MAX_CHUNK, math.ceil(len(todo) / (4 * lanes))))
    chunks = [todo[i:i + size] for i in range(0, len(todo), size)]

    def job(part):
        return _evaluate_chunk(compute, names, fields, part)

    bar = None
    if progress and todo:
        from tqdm.auto import tqdm
        bar = tqdm(total=len(todo), desc="sweep", leave=False, dynamic_ncols=True, delay=1.0)
    handle = open(path, "a") if path is not None else None
    try:
        for rows in _run_chunks(job, chunks, workers, client):
            for values, outputs, status, message in rows:
                record = {"key": _key(names, values), "code": code, "values": outputs, "status": int(status),
                          "message": message}
                done[record["key"]] = record
                if handle is not None:
                    handle.write(json.dumps(record) + "\n")
            if handle is not None:
                handle.flush()
                os.fsync(handle.fileno())
            if bar is not None:
                bar.update(len(rows))
    finally:
        if handle is not None:
            handle.close()
        if bar is not None:
            bar.close()
    table = _table(grid, fields, points, [done[_key(names, p)] for p in points])
    backend = "dask" if client is not None else ("serial" if workers == 1 else f"{workers} forked processes")
    return SweepResult(table, grid, fields, code, len(todo), len(points) - len(todo), backend)


def table_dtype(names, fields) -> np.dtype:
    """The dtype of a sweep's table: the grid's ``names`` and the ``fields`` as floats, then status and message."""
    return np.dtype([(n, float) for n in names] + [(f, float) for f in fields]
                    + [("status", np.int8), ("message", f"U{MESSAGE_LENGTH}")])


def _table(grid: Grid, fields, points, records) -> np.ndarray:
    table = np.zeros(len(points), dtype=table_dtype(grid.names, fields))
    for row, (values, record) in enumerate(zip(points, records)):
        table[row] = (*values, *record["values"], record["status"], record["message"])
    return table
