"""Sweeps on a Dask ``LocalCluster`` of two worker processes: the serial table, a killed worker that loses no
point, and a resumed sweep that recomputes nothing done.  Run apart from the parallel unit tests (the README's
second pytest command), each test under a time limit."""
import faulthandler
import os
import sys

import cloudpickle
import numpy as np
import pytest

from conftest import import_or_skip
from wheelset.numerics.dynamics.sweeps import Grid, sweep

distributed = import_or_skip("distributed", "pip install -r environment.txt")

CODE = ("wheelset.numerics.dynamics.sweeps",)
GRID = Grid.of(a=np.arange(8.0), b=[0.5, 1.5, 2.5])
FIELDS = ("value",)
LIMIT_S = 180
"""Each test's time limit: past it, faulthandler prints every thread's stack and ends the run."""

cloudpickle.register_pickle_by_value(sys.modules[__name__])  # the workers do not import the tests


@pytest.fixture(autouse=True)
def time_limit():
    faulthandler.dump_traceback_later(LIMIT_S, exit=True)
    yield
    faulthandler.cancel_dump_traceback_later()


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


def value(a, b):
    if a == 3.0 and b == 1.5:
        raise ValueError("a failure the sweep records")
    return {"value": a ** b}


def table(result):
    return [tuple(row) for row in result.table.tolist()]


def test_the_cluster_gives_the_serial_table(client):
    serial = sweep(value, GRID, fields=FIELDS, workers=1, progress=False, code=CODE)
    clustered = sweep(value, GRID, fields=FIELDS, client=client, chunk=2, progress=False, code=CODE)
    assert clustered.backend == "dask" and clustered.failed == 1
    assert repr(table(clustered)) == repr(table(serial))


def make_killer(marker):
    def killing(a, b):
        if a == 5.0 and not os.path.exists(marker):
            open(marker, "w").close()
            os._exit(1)  # the worker process dies mid-sweep; its nanny starts another
        return {"value": a ** b}
    return killing


def test_a_killed_worker_loses_no_point(client, tmp_path):
    marker = str(tmp_path / "killed")
    result = sweep(make_killer(marker), GRID, fields=FIELDS, client=client, chunk=3, progress=False,
                   store=tmp_path / "map.jsonl", code=CODE)
    assert os.path.exists(marker), "a worker was killed"
    assert result.failed == 0 and result.computed == len(GRID)
    assert result.table["value"].tolist() == [a ** b for a, b in GRID.points()]


def test_a_resumed_sweep_on_the_cluster_recomputes_nothing_done(client, tmp_path):
    store = tmp_path / "map.jsonl"
    half = Grid.of(a=np.arange(4.0), b=[0.5, 1.5, 2.5])
    sweep(value, half, fields=FIELDS, workers=1, progress=False, store=store, code=CODE)
    resumed = sweep(value, GRID, fields=FIELDS, client=client, progress=False, store=store, code=CODE)
    assert (resumed.computed, resumed.reused) == (len(GRID) - len(half), len(half))
    serial = sweep(value, GRID, fields=FIELDS, workers=1, progress=False, code=CODE)
    assert repr(table(resumed)) == repr(table(serial))
