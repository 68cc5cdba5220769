"""The three layers stay apart: the generic numerics import nothing of the wheelset or the reproduction, and within
the generic layer each group (subpackage) imports only from the groups before it."""
import ast
import importlib.util
import re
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


GROUPS = ["core", "fields", "dynamics", "continuation", "equilibria", "periodic", "codim2"]
"""The generic layer's groups, lowest first (``book/api.md`` lists them in this order)."""


def absolute_imports(path: Path):
    """The absolute name of every module a file imports (a ``from package import name`` counts as the package)."""
    # A package's __init__ and its modules share one __package__: the folder they lie in.
    package = ["wheelset", *path.relative_to(PACKAGE).parent.parts]
    for level, module in imported_modules(path):
        base = package[:len(package) - level + 1] if level else []
        yield ".".join(base + ([module] if module else []))


def test_numerics_imports_nothing_of_the_wheelset():
    offending = []
    for path in (PACKAGE / "numerics").rglob("*.py"):
        for module in absolute_imports(path):
            if module.split(".")[0] == "wheelset" and not module.startswith("wheelset.numerics"):
                offending.append((str(path.relative_to(PACKAGE)), module))
    assert offending == []


def test_the_groups_of_the_numerics_import_only_downward():
    assert sorted(GROUPS) == sorted(p.name for p in (PACKAGE / "numerics").iterdir() if (p / "__init__.py").exists())
    upward = []
    for rank, group in enumerate(GROUPS):
        for path in (PACKAGE / "numerics" / group).rglob("*.py"):
            for module in absolute_imports(path):
                parts = module.split(".")
                if parts[:2] == ["wheelset", "numerics"] and len(parts) > 2 and parts[2] in GROUPS:
                    if GROUPS.index(parts[2]) > rank:
                        upward.append(f"{group}/{path.name} imports {module}")
                elif parts[:2] == ["wheelset", "numerics"]:
                    upward.append(f"{group}/{path.name} imports the package {module}")
    assert not upward, "\n".join(upward)


def test_the_api_page_lists_the_groups_in_their_order():
    api = (PACKAGE.parent / "book" / "api.md").read_text(encoding="utf-8")
    assert re.findall(r"^## Generic numerics: .* \(`(\w+)`\)$", api, re.M) == GROUPS


def test_the_wheelset_layer_does_not_reach_into_the_reproduction():
    offending = []
    for path in PACKAGE.glob("*.py"):
        for level, module in imported_modules(path):
            if (level == 1 and module.split(".")[0] == "reproduction") or module.startswith("wheelset.reproduction"):
                offending.append((path.name, module))
    assert offending == []


def _exists(module: str) -> bool:
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


def test_every_import_of_the_package_resolves_to_a_module_that_exists():
    """The resolution the tests above rest on: a relative import resolved a level wrong names no module."""
    missing = [(str(path.relative_to(PACKAGE)), module) for path in PACKAGE.rglob("*.py")
               for module in absolute_imports(path) if module.startswith("wheelset") and not _exists(module)]
    assert not missing
