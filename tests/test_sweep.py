"""Sweeps in this process and on a forked pool: one table either way, failures recorded, a store that resumes."""
import subprocess
import sys
import textwrap

import numpy as np
import pytest

from wheelset.numerics.dynamics import sweeps
from wheelset.numerics.dynamics.sweeps import Grid, PointStatus, sweep

CODE = ("wheelset.numerics.dynamics.sweeps",)


def product(a, b):
    if a == 2.0 and b == 20.0:
        raise ZeroDivisionError("the point the test fails on purpose")
    return {"product": a * b, "sum": a + b}


GRID = Grid.of(a=[1.0, 2.0, 3.0], b=[10.0, 20.0])


def test_serial_table_has_a_row_per_point_and_records_the_failure():
    result = sweep(product, GRID, fields=("product", "sum"), workers=1, progress=False, code=CODE)
    assert len(result.table) == 6 and result.computed == 6 and result.reused == 0 and result.failed == 1
    assert result.table["a"].tolist() == [1, 1, 2, 2, 3, 3] and result.table["b"].tolist() == [10, 20] * 3
    failed = result.table[result.table["status"] == PointStatus.FAILED]
    assert (failed["a"], failed["b"]) == (2.0, 20.0) and "ZeroDivisionError" in failed["message"][0]
    assert np.isnan(failed["product"][0])
    ok = result.table["status"] == PointStatus.DONE
    assert np.array_equal(result.table["product"][ok], (result.table["a"] * result.table["b"])[ok])
    assert result.array("sum").shape == (3, 2)


def test_a_forked_pool_gives_the_same_table():
    serial = sweep(product, GRID, fields=("product", "sum"), workers=1, progress=False, code=CODE)
    pooled = sweep(product, GRID, fields=("product", "sum"), workers=2, chunk=1, progress=False, code=CODE)
    assert pooled.backend == "2 forked processes"
    for name in serial.table.dtype.names:
        assert np.array_equal(serial.table[name], pooled.table[name], equal_nan=name not in ("message",))


def test_a_store_resumes_and_a_code_change_recomputes(tmp_path):
    store = tmp_path / "map.jsonl"
    first = sweep(product, GRID, fields=("product", "sum"), workers=1, progress=False, store=store, code=CODE)
    again = sweep(product, GRID, fields=("product", "sum"), workers=1, progress=False, store=store, code=CODE)
    assert (again.computed, again.reused) == (0, 6)
    assert np.array_equal(first.table["product"], again.table["product"], equal_nan=True)
    other = sweep(product, GRID, fields=("product", "sum"), workers=1, progress=False, store=store,
                  code=("wheelset.numerics.fields.examples",))
    assert other.computed == 6 and other.code != first.code


INTERRUPTED = """
import os, signal, sys
from wheelset.numerics.dynamics.sweeps import Grid, sweep

def square_until_killed(a):
    if a == KILLED_AT:  # the process dies here, as under a power cut: no cleanup, no flush
        os.kill(os.getpid(), signal.SIGKILL)
    return {"square": a * a}

KILLED_AT = int(sys.argv[2])
sweep(square_until_killed, Grid.of(a=range(60)), fields=("square",), workers=1, chunk=1, progress=False,
      store=sys.argv[1], code=("wheelset.numerics.dynamics.sweeps",))
"""
KILLED_AT = 25


def square(a):
    return {"square": a * a}


def test_an_interrupted_sweep_loses_nothing_and_recomputes_nothing_done(tmp_path):
    store, script = tmp_path / "map.jsonl", tmp_path / "run.py"
    script.write_text(textwrap.dedent(INTERRUPTED))
    killed = subprocess.run([sys.executable, str(script), str(store), str(KILLED_AT)], timeout=300)
    assert killed.returncode == -9
    stored = len({line for line in store.read_text().splitlines() if line.endswith("}")})
    assert stored == KILLED_AT        # every point before the one that killed it, each stored as its chunk returned
    resumed = sweep(square, Grid.of(a=range(60)), fields=("square",), workers=1, progress=False, store=store,
                    code=CODE)
    assert (resumed.computed, resumed.reused) == (60 - stored, stored)
    assert resumed.table["square"].tolist() == [a * a for a in range(60)] and resumed.failed == 0


@pytest.mark.parametrize("kwargs, message", [
    (dict(fields=()), "fields must be names"), (dict(fields=("a",)), "distinct from the grid's"),
    (dict(fields=("x",), workers=0), "workers must be at least 1")])
def test_bad_arguments_are_named(kwargs, message):
    with pytest.raises(ValueError, match=message):
        sweep(product, GRID, progress=False, **kwargs)


def test_bad_grids_are_named():
    with pytest.raises(ValueError, match="axis a must be a non-empty sequence of finite numbers"):
        Grid.of(a=[1.0, float("nan")])
    with pytest.raises(TypeError, match="grid must be a Grid"):
        sweep(product, {"a": [1]}, fields=("x",))


def test_code_hash_reads_the_sources():
    assert sweeps.code_hash("wheelset.numerics.dynamics.sweeps") == sweeps.code_hash(sweeps)
    assert sweeps.code_hash("wheelset.numerics") != sweeps.code_hash(sweeps)


def test_a_function_without_a_module_file_is_hashed_by_its_source():
    """A notebook's function lives in a module with no file: the default hash falls back to the function."""
    namespace = {"__name__": "not_a_module_on_disk"}
    exec("def square(a):\n    return {'square': a * a}\n", namespace)
    result = sweep(namespace["square"], Grid.of(a=[1.0, 2.0]), fields=("square",), workers=1, progress=False)
    assert result.table["square"].tolist() == [1.0, 4.0] and len(result.code) == 16
