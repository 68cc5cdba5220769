"""Regression values: what our computations gave, kept (``data/regression.toml``) so that any change is seen.

The registry (``registry``) compares a number with the *paper*, within the paper's printed digits or, where we
differ, within a bound that is context, not a check.  This table compares a number with *ourselves*: every
computed registry number, and every value a page asserts that no closed form, second method or inequality
decides (a speed located on a branch, a ratio of two of them), has its value here with a tolerance that its
computation keeps (``TOLERANCES``, by how it is computed): a changed sign, or a change of 1 % or much less,
fails.

``check(id, ours)`` raises ``RegressionMismatch`` where ``ours`` moved beyond its tolerance.  The chapters call it
through ``registry.check`` (registry numbers) or directly (a page's own values), so that nbval's run of the book
checks the whole table; ``tests/test_regression.py`` checks that every entry is used and that perturbing each
value fails.

A deliberate change of the numerics moves values: run the book with ``WHEELSET_REGRESSION_RECORD=values.jsonl``
(``check`` then records each value there instead of comparing it) and write them into the table with
``python -m wheelset.reproduction.regression values.jsonl``; the diff of the table shows what moved.

With ``WHEELSET_REGRESSION_SEEN=file`` set, ``check`` also appends each id it compared to ``file``: the tests'
build of the book sets it, so that a test sees that the build compared every entry (``tests/test_browser.py``).
"""
from __future__ import annotations

import json
import math
import os
import re
import sys
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

__all__ = ["RECORD_VARIABLE", "SEEN_VARIABLE", "RegressionMismatch", "RegressionValue", "TOLERANCES", "check", "load"]

RECORD_VARIABLE = "WHEELSET_REGRESSION_RECORD"
SEEN_VARIABLE = "WHEELSET_REGRESSION_SEEN"

TOLERANCES = {
    "closed form": (1e-10, "a closed form or the eigenvalues of a 4×4 matrix: rounding only"),
    "located": (2e-8, "a point located on a branch of cycles: Newton's tolerance 1e-9 and the location's 1e-9 of a "
                      "step; steps ×0.99 and ×1.01 and a generic CPU move the type-B route's points by < 1e-8"),
    "on a curve": (1e-6, "a point located on a curve in two parameters, whose steps are longer"),
    "coefficient": (1e-6, "a normal-form coefficient at a located point, which carries the location's error"),
    "at a fold": (1e-6, "the second multiplier near 1 at a fold of cycles, where the two split like the square root of "
                        "the location's error: steps ×0.99 and ×1.01 move it by 8e-8"),
    "on a mesh": (5e-4, "MATCONT's printed flip coefficient, whose normalisation depends on the collocation mesh and on "
                        "where on the cycle the located orbit starts: steps ×0.99 and ×1.01 move it by 5e-5"),
    "interpolated": (1e-4, "read off a curve by cubic interpolation between its points: moves with the curve's steps"),
    "simulation": (1e-5, "a value read off a time simulation by LSODA at rtol 1e-9 to 1e-10"),
    "fit": (1e-6, "a least-squares or minimax fit, converged to its optimiser's tolerance"),
    "count": (0.0, "a count of computed things: exact"),
}
"""Tolerance class → (relative tolerance, why it is what the computation keeps)."""


class RegressionMismatch(AssertionError):
    """A computed value moved beyond the tolerance of its regression value."""


@dataclass(frozen=True)
class RegressionValue:
    id: str
    value: float
    kind: str
    """A key of ``TOLERANCES``."""
    what: str

    @property
    def tolerance(self) -> float:
        """The absolute tolerance: the class's relative one times the value."""
        return TOLERANCES[self.kind][0] * abs(self.value)

    def agrees(self, ours: float) -> bool:
        return math.isfinite(ours) and abs(ours - self.value) <= self.tolerance


@lru_cache(maxsize=1)
def load() -> dict[str, RegressionValue]:
    """Every regression value by id, validated."""
    with open(table_path(), encoding="utf-8") as handle:
        text = handle.read()
    entries = {}
    for row in tomllib.loads(text)["value"]:
        entry = RegressionValue(**row)
        if entry.kind not in TOLERANCES:
            raise ValueError(f"{entry.id}: unknown tolerance class {entry.kind!r}; choose one of {sorted(TOLERANCES)}")
        if entry.id in entries:
            raise ValueError(f"duplicate regression id {entry.id!r}")
        if entry.value == 0 and entry.kind != "count":
            raise ValueError(f"{entry.id}: a value of 0 has no relative tolerance; record a non-zero quantity")
        entries[entry.id] = entry
    return entries


def check(value_id: str, ours) -> float:
    """``ours`` as a float, if it agrees with the regression value ``value_id``; else ``RegressionMismatch``.

    With ``WHEELSET_REGRESSION_RECORD`` set, records ``ours`` in that file instead (module docstring)."""
    ours = float(ours)
    record = os.environ.get(RECORD_VARIABLE)
    if record:
        with open(record, "a", encoding="utf-8") as handle:
            handle.write(json.dumps({"id": value_id, "value": ours}) + "\n")
        return ours
    entries = load()
    if value_id not in entries:
        raise RegressionMismatch(f"{value_id}: no regression value; record one (see wheelset.reproduction.regression)")
    entry = entries[value_id]
    if os.environ.get(SEEN_VARIABLE):
        with open(os.environ[SEEN_VARIABLE], "a", encoding="utf-8") as handle:
            handle.write(value_id + "\n")
    if not entry.agrees(ours):
        raise RegressionMismatch(
            f"{value_id} ({entry.what}): ours {ours!r}, recorded {entry.value!r}; the difference "
            f"{ours - entry.value:.3g} exceeds the tolerance {entry.tolerance:.3g} of a {entry.kind!r} value "
            f"({TOLERANCES[entry.kind][1]})")
    return ours


def table_path() -> str:
    """The regression table's file."""
    return str(resources.files("wheelset.data").joinpath("regression.toml"))


def write_recorded(path: str, table: str | None = None) -> list[str]:
    """Write the values recorded in ``path`` into the table (``table``, default ``table_path()``; the last value
    recorded for each id), keeping each entry's class and description: the ids that changed."""
    recorded = {}
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            row = json.loads(line)
            recorded[row["id"]] = row["value"]
    target = table or table_path()
    with open(target, encoding="utf-8") as handle:
        text = handle.read()
    changed = []

    def replace(match):
        value_id, old = match.group(1), float(match.group(3))
        new = recorded.get(value_id, old)
        if new != old:
            changed.append(value_id)
        return f'{match.group(0)[:match.start(3) - match.start(0)]}{new!r}'

    text = re.sub(r'id = "([^"]+)"\n((?:(?!id = ).*\n)*?)value = (\S+)', replace, text)
    unknown = sorted(set(recorded) - set(re.findall(r'id = "([^"]+)"', text)))
    if unknown:
        raise ValueError(f"recorded ids without an entry (add them to regression.toml first): {unknown}")
    with open(target, "w", encoding="utf-8") as handle:
        handle.write(text)
    return changed


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit("python -m wheelset.reproduction.regression RECORDED.jsonl")
    print("changed:", ", ".join(write_recorded(sys.argv[1])) or "nothing")
