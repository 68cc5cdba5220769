"""Maps of the attractor reached from a disturbance, over speed and rolling-radius difference (Beyond the paper).

At each point (v, Δr₀) the wheelset of eq.(26) with eq.(27)'s conicity starts ``KICK`` = 1 mm beside its
equilibrium and is simulated for ``settle`` seconds (ODEPACK's LSODA, independent of the shooting); the last
``TAIL`` seconds decide what it has reached (``classify``):

* ``Attractor.ESCAPE``: |y| reached 8 mm, the flange and the end of eq.(27)'s fit;
* ``Attractor.EQUILIBRIUM``: the motion has died out (half peak-to-peak of y below 1 µm);
* ``Attractor.CYCLE``: a periodic motion, with ``period`` the number of distinct maxima of y over the last ``TAIL``
  seconds (1, 2, …; maxima closer than 0.2 % of the amplitude are one): a settled cycle's period, a count where
  the motion does not repeat.

``drift`` (the change of the amplitude between the last two windows of ``TAIL`` seconds, relative) tells a
settled point from a slow transient, near a bifurcation: ``settled(row)`` is False where it exceeds
``DRIFT_LIMIT``, and a comparison of two maps skips such points (``disagreements``, which also tells a
difference inside a region from one at its boundary).

``attractor_at(speed_kmh, radius_difference_mm, settle)`` is the sweep's computation (``numerics.dynamics.sweeps``);
``STORED`` is the fine map kept in the repository with the command, grid and ``key`` that made it.  The key is
what defines a row, and nothing else: the field's expressions (``SymbolicVectorField.expressions_key``), Table 1's values, the
settings of a run and the code of the functions that simulate and classify it, without their docstrings and
comments (``key``, ``code_of``), so that a change of
any of them is seen and a refactoring elsewhere does not force 4961 runs again.  The book asserts it against the
code it builds with, and recomputes every point a sentence names (the stored map draws the figure only).
"""
from __future__ import annotations

import ast
import hashlib
import inspect
import json
import textwrap
from dataclasses import asdict
from enum import IntEnum
from functools import lru_cache
from importlib import resources

import numpy as np

from .. import conicity
from ..model import WheelsetModel
from ..numerics.dynamics import simulation
from ..numerics.dynamics.simulation import period_on_section
from ..numerics.dynamics.sweeps import Grid, sweep, table_dtype

KICK = 1e-3
"""The initial lateral displacement from the equilibrium, m."""
TAIL = 4.0
"""Seconds at the end of a run that decide the attractor (two such windows measure the drift)."""
SAMPLES_PER_SECOND = 400
DISTINCT_FRACTION = 2e-3
"""Maxima of y closer than this fraction of the amplitude are one (the period's count)."""
DRIFT_LIMIT = 1e-3
"""Relative change of the amplitude between the last two windows above which a point has not settled."""
BOUND = 0.008
"""|y| (m) at which a run ends as an escape."""
SETTLE = 40.0
"""Seconds each run lasts (``attractor_at``'s default)."""
FIELDS = ("attractor", "period", "amplitude", "drift")
STORED = "attractor_map_fine.json"
"""The fine map, in ``wheelset/data``."""


class Attractor(IntEnum):
    """What a run from the disturbance reaches."""

    EQUILIBRIUM = 0
    CYCLE = 1
    ESCAPE = 2


@lru_cache(maxsize=1)
def model() -> WheelsetModel:
    """Eq.(26) with eq.(27)'s conicity, built once per process (a worker's first point loads it from the cache)."""
    return WheelsetModel(conicity=conicity.type_b_extended(), lateral_force=True)


def classify(y: np.ndarray, window: int) -> dict:
    """The attractor of a sampled lateral displacement ``y`` (m) from its last two windows of ``window`` samples."""
    last, previous = y[-window:], y[-2 * window:-window]
    amplitude, before = np.ptp(last) / 2, np.ptp(previous) / 2
    if amplitude < 1e-6:
        return {"attractor": Attractor.EQUILIBRIUM, "period": 0, "amplitude": amplitude, "drift": 0.0}
    peaks = last[1:-1][(last[1:-1] > last[:-2]) & (last[1:-1] >= last[2:])]
    period = period_on_section(peaks, DISTINCT_FRACTION * amplitude)
    return {"attractor": Attractor.CYCLE, "period": period, "amplitude": amplitude,
            "drift": abs(amplitude - before) / amplitude}


def attractor_at(speed_kmh: float, radius_difference_mm: float, settle: float = SETTLE) -> dict:
    """The attractor reached from ``KICK`` beside the equilibrium at this speed (km/h) and Δr₀ (mm)."""
    wheelset = model()
    start = wheelset.equilibrium(speed_kmh=speed_kmh, radius_difference_mm=radius_difference_mm)
    start = start + np.array([KICK, 0.0, 0.0, 0.0])
    run = wheelset.simulate(start, speed_kmh=speed_kmh, radius_difference_mm=radius_difference_mm, t_end=settle,
                            samples=int(settle * SAMPLES_PER_SECOND) + 1, max_displacement=BOUND)
    if run.status == 1:
        return {"attractor": Attractor.ESCAPE, "period": 0, "amplitude": BOUND, "drift": 0.0}
    return classify(run.y[0], int(TAIL * SAMPLES_PER_SECOND))


def grid(speed_step_kmh: float, offset_step_mm: float) -> Grid:
    """The map's grid over 100–160 km/h and −1…1 mm; the steps must divide the ranges, so that a coarse grid's
    points are exactly points of a fine one (values rounded to 1e-9)."""
    speeds = np.round(100.0 + speed_step_kmh * np.arange(round(60.0 / speed_step_kmh) + 1), 9)
    offsets = np.round(-1.0 + offset_step_mm * np.arange(round(2.0 / offset_step_mm) + 1), 9)
    return Grid.of(speed_kmh=speeds, radius_difference_mm=offsets)


def compute(speed_step_kmh: float, offset_step_mm: float, **options):
    """The map on ``grid(speed_step_kmh, offset_step_mm)`` (``options`` go to ``numerics.dynamics.sweeps.sweep``)."""
    return sweep(attractor_at, grid(speed_step_kmh, offset_step_mm), fields=FIELDS, code=key(), **options)


def _code_of_a_row() -> list:
    """The functions a row's value depends on: this module's run and classification, the model's simulation and
    the integrator they call."""
    return [attractor_at, classify, period_on_section, WheelsetModel.simulate, WheelsetModel.equilibrium,
            *simulation.IMPLEMENTATION]


def code_of(function) -> str:
    """A function's code as Python reads it: its source parsed and written back without its docstring and comments,
    so that a reworded docstring or comment does not change what defines a row."""
    definition = ast.parse(textwrap.dedent(inspect.getsource(function))).body[0]
    body = definition.body
    if body and isinstance(body[0], ast.Expr) and isinstance(getattr(body[0], "value", None), ast.Constant) \
            and isinstance(body[0].value.value, str):
        definition.body = body[1:] or [ast.Pass()]
    return ast.unparse(definition)


def key() -> str:
    """What defines a row of a map (module docstring), hashed: the stored map's rows hold for this key."""
    wheelset = model()
    parts = {"field": wheelset.field.expressions_key, "parameters": asdict(wheelset.parameters),
             "conicity": repr(wheelset.conicity),
             "settings": {"kick": KICK, "tail": TAIL, "samples_per_second": SAMPLES_PER_SECOND,
                          "distinct_fraction": DISTINCT_FRACTION, "bound": BOUND, "settle": SETTLE},
             "code": [code_of(function) for function in _code_of_a_row()]}
    return hashlib.sha256(json.dumps(parts, sort_keys=True).encode()).hexdigest()[:16]


def settled(row) -> bool:
    """A point that has settled (not a slow transient)."""
    return row["attractor"] != Attractor.CYCLE or row["drift"] <= DRIFT_LIMIT


def label(row) -> tuple[int, int]:
    """What a comparison of two maps compares at a point: the attractor and its period."""
    return int(row["attractor"]), int(row["period"])


def disagreements(table: np.ndarray, fine: np.ndarray, shape: tuple[int, int]) -> tuple[list, list, int]:
    """Compare a map with a fine one (``fine`` in grid order, of grid ``shape``) at their common points, both
    settled: ``(inside, at_boundary, compared)``, the points (speed, Δr₀) whose attractor or period differ where
    all the fine map's neighbours share its label, and where they do not (a point beside a bifurcation, where
    the last digits of another machine may tip the classification), and the number compared."""
    labels = np.array([label(row) for row in fine], dtype=int).reshape(*shape, 2)
    position = {(row["speed_kmh"], row["radius_difference_mm"]): divmod(k, shape[1]) for k, row in enumerate(fine)}
    inside, boundary, compared = [], [], 0
    for row in table:
        where = (row["speed_kmh"], row["radius_difference_mm"])
        if where not in position:
            continue
        i, j = position[where]
        other = fine[i * shape[1] + j]
        if not (settled(row) and settled(other)):
            continue
        compared += 1
        if label(row) != label(other):
            block = labels[max(i - 1, 0):i + 2, max(j - 1, 0):j + 2].reshape(-1, 2)
            interior = np.all(block == labels[i, j])
            (inside if interior else boundary).append(tuple(float(x) for x in where))
    if compared == 0:
        raise ValueError("the two maps have no settled point in common")
    return inside, boundary, compared


def save(result, path, command: str) -> None:
    """A map as JSON with the command, the key and the grid that made it."""
    payload = {"command": command, "key": result.code, "grid": {n: list(v) for n, v in result.grid.axes},
               "fields": list(result.fields), "rows": [list(map(_plain, row)) for row in result.table.tolist()]}
    with open(path, "w") as handle:
        json.dump(payload, handle)


def _plain(value):
    return value if isinstance(value, str) else float(value)


def load_stored() -> tuple[dict, np.ndarray]:
    """The stored fine map: (its command, key and grid, and how it was re-keyed if it was; its table)."""
    payload = json.loads(resources.files("wheelset.data").joinpath(STORED).read_text())
    table = np.array([tuple(row) for row in payload["rows"]], dtype=table_dtype(payload["grid"], payload["fields"]))
    return {k: payload[k] for k in ("command", "key", "grid", "rekeyed") if k in payload}, table


def main(argv=None) -> None:
    """``python -m wheelset.reproduction.attractor_map SPEED_STEP_KMH OFFSET_STEP_MM OUT.json [STORE.jsonl]``: a map,
    resumable through the store, saved with the command that made it."""
    import sys

    args = sys.argv[1:] if argv is None else argv
    if len(args) not in (3, 4):
        raise SystemExit(main.__doc__)
    speed_step, offset_step = float(args[0]), float(args[1])
    result = compute(speed_step, offset_step, store=args[3] if len(args) == 4 else None)
    command = " ".join(["python -m wheelset.reproduction.attractor_map", *args])
    save(result, args[2], command)
    print(result)


if __name__ == "__main__":
    main()
