"""Every number the book's prose quotes is printed by its page, or is the paper's, or a constant of the field
(tests/prose.py says what counts and what binds): a change of a computation that moves a quoted number fails here.

The executed notebooks are the build's own (``conftest.built_book``), so this module runs beside the browser test,
after the parallel suite; ``book/*.md`` pages quote the registry, the constants and the notebooks' outputs.
The same build tells which regression values the book compared.
"""
import json
from pathlib import Path

import pytest

from prose import CONSTANTS, code_literals, output_text, printed_numbers, quoted_numbers, unbound, verbatim
from test_registry import INPUTS
from wheelset.reproduction import registry

BOOK = Path(__file__).resolve().parents[1] / "book"
NOTEBOOKS = sorted(p.stem for p in BOOK.glob("*.ipynb"))
PAGES = sorted(p.stem for p in BOOK.glob("*.md"))
ALLOWED = [n.printed for n in registry.load().values()] + sorted(INPUTS) + sorted(CONSTANTS)
"""Numbers a page may quote verbatim without printing them: the paper's, and the field's constants."""


@pytest.fixture(scope="module")
def executed(built_book):
    return {name: json.loads((built_book / "jupyter_execute" / "book" / f"{name}.ipynb").read_text())
            for name in NOTEBOOKS}


def _report(missing) -> str:
    return "\n".join(f"{q.text!r} in «…{q.context}…»" for q in missing)


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_each_notebook_prints_what_its_prose_quotes(executed, name):
    missing = unbound(executed[name], ALLOWED)
    assert not missing, f"{len(missing)} numbers of {name}'s prose that the page does not print:\n" + _report(missing)


@pytest.mark.parametrize("name", PAGES)
def test_each_markdown_page_quotes_the_paper_or_the_notebooks(executed, name):
    shown = []
    for notebook in executed.values():
        for cell in notebook["cells"]:
            if cell["cell_type"] == "code":
                shown += code_literals("".join(cell["source"]))
                shown += [n for o in cell.get("outputs", []) for n in printed_numbers(output_text(o))]
    text = (BOOK / f"{name}.md").read_text()
    missing = [q for q in quoted_numbers(text) if not verbatim(q, ALLOWED) and not any(q.matches(v) for v in shown)]
    assert not missing, f"{len(missing)} numbers of {name}.md that no page prints:\n" + _report(missing)



def test_the_build_compared_every_regression_value(built_book):
    """The tests' build of the book compared each value of the regression table (``regression.SEEN_VARIABLE``): no
    entry is left unchecked by a loop that ran shorter or a cell that no longer calls it."""
    from conftest import REGRESSION_SEEN
    from wheelset.reproduction import regression

    seen_file = built_book.parent / REGRESSION_SEEN
    if not seen_file.exists():
        pytest.skip("the tests reused a build made outside them (_build newer than every source), which did not "
                    "record what it compared; remove _build to have the tests build the book")
    seen = set(seen_file.read_text(encoding="utf-8").split())
    assert sorted(set(regression.load()) - seen) == []
