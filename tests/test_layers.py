"""The three layers stay apart: the generic numerics import nothing of the wheelset or the reproduction."""
import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "wheelset"
WHEELSET_MODULES = {p.stem for p in PACKAGE.glob("*.py")} - {"__init__"} | {"reproduction", "data"}


def imported_modules(path: Path):
    """(level, module) of every import in a file; level > 0 for relative imports."""
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield 0, alias.name
        elif isinstance(node, ast.ImportFrom):
            yield node.level, node.module or ""


def test_numerics_imports_nothing_of_the_wheelset():
    offending = []
    for path in (PACKAGE / "numerics").glob("*.py"):
        for level, module in imported_modules(path):
            if level == 0 and module.split(".")[0] == "wheelset" and not module.startswith("wheelset.numerics"):
                offending.append((path.name, module))
            if level >= 2:  # from .. import x: out of numerics
                offending.append((path.name, "." * level + module))
    assert offending == []


def test_the_wheelset_layer_does_not_reach_into_the_reproduction():
    offending = []
    for path in PACKAGE.glob("*.py"):
        for level, module in imported_modules(path):
            if (level == 1 and module.split(".")[0] == "reproduction") or module.startswith("wheelset.reproduction"):
                offending.append((path.name, module))
    assert offending == []
