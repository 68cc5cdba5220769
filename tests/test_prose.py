"""Every number the book's prose quotes is printed by its page, or is the paper's, or a constant of the field
(tests/prose.py says what counts and what binds): a change of a computation that moves a quoted number fails here.

The executed notebooks are the build's own (``conftest.built_book``), so this module runs beside the browser test,
after the parallel suite; ``book/*.md`` pages quote the registry, the constants and the notebooks' outputs.
"""
import json
from pathlib import Path

import pytest

from prose import (CONSTANTS, PRINTED, code_literals, output_text, plain_numerals, printed_numbers, quoted_numbers,
                   unbound, verbatim)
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


def _moved(notebook, quoted):
    """``notebook`` with every printed number that binds ``quoted`` moved by 1 %, or by three units of the quoted
    last digit where that is more (its code left as it is)."""
    factor = 1 + max(0.01, 3 * quoted.tolerance / abs(quoted.value))

    def move(match):
        number = float(match.group(0))
        return f"{number * factor:.10g}" if quoted.matches(number) else match.group(0)
    cells = []
    for cell in notebook["cells"]:
        cell = dict(cell)
        if cell["cell_type"] == "code":
            cell["outputs"] = [{"output_type": "stream", "name": "stdout",
                                "text": PRINTED.sub(move, plain_numerals(output_text(o)))}
                               for o in cell.get("outputs", [])]
        cells.append(cell)
    return {"cells": cells}


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_moving_what_a_page_prints_unbinds_the_prose_that_quotes_it(executed, name):
    """On each real page: every quoted number that its outputs alone bind (not an input of its code, not the
    paper's) is unbound once those outputs move (``_moved``): the prose cannot survive a change of what it quotes."""
    notebook = executed[name]
    literals = [v for cell in notebook["cells"] if cell["cell_type"] == "code"
                for v in code_literals("".join(cell["source"]))]
    markdown = [cell for cell in notebook["cells"] if cell["cell_type"] == "markdown"]
    bound = [q for cell in markdown for q in quoted_numbers("".join(cell["source"]))
             if not verbatim(q, ALLOWED) and not any(q.matches(v) for v in literals)]
    survivors = []
    for quoted in bound:
        if quoted.value != 0 and quoted not in unbound(_moved(notebook, quoted), ALLOWED):
            survivors.append(quoted)
    assert not survivors, f"{len(survivors)} quoted numbers of {name} still bound after their outputs moved:\n" + \
        _report(survivors)
