"""One public surface: every module of the generic layer is documented on the API page with exactly its
``__all__``, or named there as internal; ``numerics.__all__`` gathers documented names; and the edge, the
reproduction and the notebooks import nothing else from the generic layer."""
import ast
import importlib
import json
import pkgutil
import re
from pathlib import Path

import pytest

import wheelset.numerics as numerics

ROOT = Path(__file__).resolve().parents[1]
API = (ROOT / "book" / "api.md").read_text(encoding="utf-8")
INTERNAL = {"fields.codegen", "fields.compiled_field", "fields.llvm_ir", "fields.native", "fields.integrator",
            "fields.dop853", "continuation.corrector", "codim2.bordered", "periodic.homoclinic"}
"""The modules the API page names as internal (the compiler, and helpers the loop and the cycles reach)."""
GROUPS = {m.name for m in pkgutil.iter_modules(numerics.__path__) if m.ispkg}
MODULES = {m.name.removeprefix("wheelset.numerics.") for m in pkgutil.walk_packages(numerics.__path__, "wheelset.numerics.")
           if not m.ispkg}
"""Every module of the layer, as ``group.module``."""
DOCUMENTED = set(re.findall(r"automodule:: wheelset\.numerics\.(\w+\.\w+)\n", API))
LEAVES = {name.split(".")[1] for name in MODULES}


def test_every_module_is_documented_or_named_internal():
    assert DOCUMENTED | INTERNAL == MODULES and not DOCUMENTED & INTERNAL
    assert GROUPS == set(re.findall(r"automodule:: wheelset\.numerics\.(\w+)\n", API))
    assert all(m.ispkg for m in pkgutil.iter_modules(numerics.__path__)), "a module outside the groups"
    paragraph = API[API.index("Each module documented here"):API.index("## Generic numerics")]
    assert all(f"`{name}`" in paragraph for name in INTERNAL)


@pytest.mark.parametrize("name", sorted(DOCUMENTED))
def test_a_documented_module_shows_exactly_its_all(name):
    module = importlib.import_module(f"wheelset.numerics.{name}")
    assert hasattr(module, "__all__"), f"{name} has no __all__"
    assert all(hasattr(module, item) for item in module.__all__)
    directive = re.search(rf"automodule:: wheelset\.numerics\.{name}\n((?:   :.*\n)*)", API).group(1)
    assert re.search(r":members:\s*$", directive, re.M), f"{name}: :members: without a list documents __all__"


def test_the_package_gathers_documented_names():
    homes = {item for name in DOCUMENTED for item in importlib.import_module(f"wheelset.numerics.{name}").__all__}
    assert set(numerics.__all__) <= homes


def _generic_imports(source: str, package: str):
    """(module, name) for each ``from … import name`` of the generic layer in ``source`` (``package``: where a
    relative import starts)."""
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.ImportFrom):
            base = package.split(".")[:len(package.split(".")) - node.level + 1] if node.level else []
            module = ".".join(base + ([node.module] if node.module else []))
            if module.startswith("wheelset.numerics"):
                for alias in node.names:
                    yield module, alias.name
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name.startswith("wheelset.numerics."):
                    yield alias.name, None


def _sources():
    for path in (ROOT / "wheelset").rglob("*.py"):
        relative = path.relative_to(ROOT)
        if relative.parts[1] != "numerics":
            package = ".".join(relative.with_suffix("").parts[:-1])
            yield str(relative), path.read_text(encoding="utf-8"), package
    for path in sorted((ROOT / "book").glob("*.ipynb")):
        cells = json.loads(path.read_text(encoding="utf-8"))["cells"]
        code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
        yield path.name, "\n".join(line for line in code.splitlines() if not line.lstrip().startswith(("%", "!"))), ""


def test_the_edge_the_reproduction_and_the_notebooks_import_only_public_names():
    wrong = []
    for where, source, package in _sources():
        for module, name in _generic_imports(source, package):
            short = module.removeprefix("wheelset.numerics").lstrip(".")
            if name is not None and f"{short}.{name}" in MODULES:
                short, name = f"{short}.{name}", None
            if short and short not in DOCUMENTED | GROUPS:
                wrong.append(f"{where}: module {short} is internal")
            elif name is not None and name not in importlib.import_module(module).__all__:
                wrong.append(f"{where}: {module}.{name} is not in its __all__")
        for module, private in re.findall(rf"\b({'|'.join(sorted(LEAVES))})\.(_\w+)", source):
            wrong.append(f"{where}: {module}.{private} is private")
    assert not wrong, "\n".join(wrong)
