"""How well a sweep scales: the speed-up on 2 workers against 1, the overhead per task, and what the book's
finest map costs on 1, 2 and 64 cores.

Not a test: run ``python benchmarks/sweep.py`` with nothing else running (the machine has 2 cores).  It writes
``benchmarks/sweep.json``.

* Work: the attractor map's own computation (``reproduction.attractor_map.attractor_at``), with ``settle``
  chosen so that a task takes a second or more, on the same 16 points for every backend; the compiled code is
  loaded from the disk cache (filled by one untimed call first).
* Speed-up: a forked pool and a Dask ``LocalCluster``, each with 1 and then 2 worker processes, one point per
  task, the best of ``REPEATS`` runs (the machine's timings vary by 10-20 % from run to run); the cluster is
  started before the clock starts (its start-up is timed apart).
* Overhead per task: 200 tasks that do nothing, through each backend, per task.
* Estimate for the fine map: its number of points × the mean time of a map point (settle as the map uses) /
  (cores × the efficiency measured on 2 workers); 64 cores is an extrapolation at that efficiency, stated as
  such.
"""
from __future__ import annotations

import json
import os
import platform
import time
from pathlib import Path

import numpy as np

from wheelset.numerics.dynamics.sweeps import Grid, sweep
from wheelset.reproduction import attractor_map

ROOT = Path(__file__).resolve().parents[1]
HEAVY_SETTLE_S = 400.0
POINTS = Grid.of(speed_kmh=[118.0, 124.0, 130.0, 136.0], radius_difference_mm=[-0.6, -0.2, 0.2, 0.6])
REPEATS = 3
FINE = (0.5, 0.05)
"""The fine map's steps (km/h, mm), as stored."""


def heavy(speed_kmh, radius_difference_mm):
    return attractor_map.attractor_at(speed_kmh, radius_difference_mm, settle=HEAVY_SETTLE_S)


def nothing(a):
    return {"x": a}


def timed(call, repeats: int = 1) -> float:
    """The shortest of ``repeats`` runs of ``call()``, s."""
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        call()
        best = min(best, time.perf_counter() - start)
    return best


def main() -> dict:
    from distributed import Client, LocalCluster

    heavy(130.0, 0.0)  # fills the compiled-code cache and this process's model
    serial_task = timed(lambda: heavy(130.0, 0.3))
    code = attractor_map.key()
    results = {"task_s": serial_task, "tasks": len(POINTS)}
    for workers in (1, 2):
        results[f"pool_{workers}_s"] = timed(lambda: sweep(heavy, POINTS, fields=attractor_map.FIELDS, code=code,
                                                           workers=workers, chunk=1, progress=False), REPEATS)
        start = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
        client.run(lambda: heavy(130.0, 0.0))  # each worker loads the model from the cache, untimed
        results[f"cluster_{workers}_startup_s"] = time.perf_counter() - start
        results[f"cluster_{workers}_s"] = timed(lambda: sweep(heavy, POINTS, fields=attractor_map.FIELDS, code=code,
                                                              client=client, chunk=1, progress=False), REPEATS)
        if workers == 2:
            many = Grid.of(a=np.arange(200.0))
            results["cluster_overhead_per_task_s"] = timed(
                lambda: sweep(nothing, many, fields=("x",), client=client, chunk=1, progress=False,
                              code=("wheelset.numerics.dynamics.sweeps",))) / len(many)
        client.close()
        cluster.close()
    many = Grid.of(a=np.arange(200.0))
    results["pool_overhead_per_task_s"] = timed(
        lambda: sweep(nothing, many, fields=("x",), workers=2, chunk=1, progress=False,
                      code=("wheelset.numerics.dynamics.sweeps",))) / len(many)
    results["pool_speedup"] = results["pool_1_s"] / results["pool_2_s"]
    results["cluster_speedup"] = results["cluster_1_s"] / results["cluster_2_s"]
    map_point = np.mean([timed(lambda v=v, d=d: attractor_map.attractor_at(v, d)) for v, d in POINTS.points()])
    fine = len(attractor_map.grid(*FINE))
    efficiency = results["cluster_speedup"] / 2
    results["fine_map"] = {"points": fine, "mean_point_s": float(map_point), "efficiency_2_workers": efficiency,
                           "estimate_s": {str(c): fine * map_point / (c * (1.0 if c == 1 else efficiency))
                                          for c in (1, 2, 64)},
                           "note": "64 cores: extrapolated at the 2-worker efficiency, not measured"}
    results["repeats"] = REPEATS
    results["machine"] = {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
                          "python": platform.python_version()}
    return results


if __name__ == "__main__":
    out = main()
    (ROOT / "benchmarks" / "sweep.json").write_text(json.dumps(out, indent=2) + "\n")
    print(json.dumps(out, indent=2))
