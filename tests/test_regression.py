"""The regression table (wheelset.reproduction.regression): every value in it is used, and a changed sign or a
1 % change of any of them, or of any computed registry number (away from the paper), fails."""
import json
import re
import shutil
from pathlib import Path

import pytest

from wheelset.reproduction import numbers, regression, registry
from wheelset.reproduction.registry import RegistryMismatch
from wheelset.reproduction.regression import RegressionMismatch

BOOK = Path(__file__).resolve().parents[1] / "book"


def _perturbed(value: float, kind: str):
    """A sign change and 1 % changes either way (a count: one more and one fewer)."""
    if kind == "count":
        return (value + 1, value - 1, -value - 1)
    return (-value, 1.01 * value, 0.99 * value)


def test_every_class_is_known_and_tighter_than_one_per_cent():
    assert all(0 <= tolerance < 1e-3 for tolerance, _ in regression.TOLERANCES.values())
    assert {entry.kind for entry in regression.load().values()} <= set(regression.TOLERANCES)


@pytest.mark.parametrize("value_id", sorted(regression.load()))
def test_each_value_passes_and_each_perturbation_fails(value_id):
    entry = regression.load()[value_id]
    assert regression.check(value_id, entry.value) == entry.value
    for changed in _perturbed(entry.value, entry.kind):
        with pytest.raises(RegressionMismatch, match=re.escape(value_id)):
            regression.check(value_id, changed)


def test_every_computed_registry_number_has_a_value_and_fails_when_moved_from_the_paper():
    entries = regression.load()
    assert set(numbers.COMPUTATIONS) <= set(entries)
    for number_id in numbers.COMPUTATIONS:
        ours, paper = entries[number_id].value, registry.load()[number_id].value
        away = ours + 0.01 * abs(ours) * (1.0 if ours >= paper else -1.0)
        for changed in (away, -ours):
            with pytest.raises(RegistryMismatch):
                registry.check(number_id, changed)


def test_every_value_is_checked_somewhere():
    """Each entry is a registry computation or is checked by name on a page of the book (an f-string's fields
    stand for any text)."""
    sources = "".join("".join(cell["source"]) for notebook in BOOK.glob("*.ipynb")
                      for cell in json.loads(notebook.read_text())["cells"])
    templates = re.findall(r'regression\.check\(\s*f?"([^"]+)"', sources)
    patterns = [re.compile(re.sub(r"\\\{[^}]*\\\}", ".+", re.escape(t)) + "$") for t in templates]
    unused = [i for i in regression.load() if i not in numbers.COMPUTATIONS and not any(p.match(i) for p in patterns)]
    assert unused == []


def test_unknown_ids_are_refused():
    with pytest.raises(RegressionMismatch, match="no regression value"):
        regression.check("no.such.value", 1.0)


def test_recording_mode_writes_values_and_the_table_takes_them(tmp_path, monkeypatch):
    recorded = tmp_path / "values.jsonl"
    monkeypatch.setenv(regression.RECORD_VARIABLE, str(recorded))
    entry = regression.load()["s5.hopf_speed"]
    assert regression.check("s5.hopf_speed", 2 * entry.value) == 2 * entry.value     # recorded, not compared
    table = tmp_path / "regression.toml"
    shutil.copy(regression.table_path(), table)
    assert regression.write_recorded(str(recorded), str(table)) == ["s5.hopf_speed"]
    assert f"value = {2 * entry.value!r}" in table.read_text()
    recorded.write_text(json.dumps({"id": "no.such.value", "value": 1.0}) + "\n")
    with pytest.raises(ValueError, match="no.such.value"):
        regression.write_recorded(str(recorded), str(table))
