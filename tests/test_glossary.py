"""Every glossary term is linked where a chapter first uses it.

The prose of each page is read in order (markdown cells; code, math, headings and link targets removed) and
tokenised; for each glossary entry (a definition with its aliases, e.g. SLC and ULC), the first occurrence of
any of its names must be a ``{term}`` link to that entry.  An occurrence inside a link to another entry
("bifurcation" inside "Hopf bifurcation") does not count.
"""
from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

BOOK = Path(__file__).resolve().parents[1] / "book"
PAGES = ["01_introduction", "02_model", "toy_model", "03_hopf", "04_conicity", "05_cycles", "05b_codim2",
         "06_conclusions", "your_own_model", "beyond_the_paper", "beyond_asymmetric_wear",
         "explorer", "recovering_table1", "table1_soft_directions", "errata", "performance", "reproduction_report"]
LETTER = r"A-Za-zÀ-ÿα-ωΑ-Ω"


def entries() -> list[tuple[str, ...]]:
    """The glossary's entries, each the tuple of its names (the term lines before one definition)."""
    out, names, inside = [], [], False
    for line in (BOOK / "glossary.md").read_text().splitlines():
        if line.startswith("```{glossary}"):
            inside = True
        elif line.startswith("```"):
            inside = False
        elif inside and line and not line[0].isspace():
            names.append(line.strip())
        elif inside and names:
            out.append(tuple(names))
            names = []
    return out


ROLE = re.compile(r"\{term\}`([^`<]*?)(?:\s*<([^>]+)>)?`")
BLANKED = [re.compile(r"\$\$.*?\$\$", re.S), re.compile(r"\$[^$\n]+\$"), re.compile(r"(?<!\{term\})(?<!`)`[^`\n]+`"),
           re.compile(r"\[[^\]\n]*\]\([^)]*\)"), re.compile(r"\{(?:ref|doc|cite:\w+|numref|eq|download)\}`[^`]*`"),
           re.compile(r'"[^"]{0,400}"|“[^”]{0,400}”'), re.compile(r"<[^>\n]*>"),
           re.compile(r"^\s*(?:#|:|```|\(\S*\)=).*$", re.M)]
"""What is not prose: math, code, link targets, cross-references, quotations (the paper's words), HTML,
headings, directive lines and labels."""


def blank(text: str) -> str:
    """``text`` with everything but prose and ``{term}`` links replaced by spaces (offsets kept)."""
    roles = [m.span() for m in ROLE.finditer(text)]
    out = list(text)
    for a, b in roles:  # hidden from the patterns, restored below
        out[a:b] = ["\x01" if c in "`<>$\"" else c for c in text[a:b]]
    for pattern in BLANKED:
        for m in pattern.finditer("".join(out)):
            out[m.start():m.end()] = [c if c == "\n" else " " for c in out[m.start():m.end()]]
    for a, b in roles:
        if "\x01" in out[a:b]:
            out[a:b] = text[a:b]
    return "".join(out)


def cells(page: str) -> list[str]:
    """The sources of the page's markdown cells, in order."""
    return ["".join(c["source"]) for c in json.loads((BOOK / f"{page}.ipynb").read_text())["cells"]
            if c["cell_type"] == "markdown"]


def occurrences(text: str, name: str):
    """(start, end) of ``name`` as a word in ``text`` (abbreviations case-sensitive; a plural or a subscript
    may follow)."""
    flags = 0 if name.upper() == name or len(name) <= 3 else re.I
    words = r"\s+".join(map(re.escape, name.split()))
    return [m.span() for m in re.finditer(rf"(?<![{LETTER}]){words}(?:s|es)?(?![{LETTER}])", text, flags)]


def unlinked_first_uses(page: str) -> list[tuple[tuple[str, ...], int, int, int]]:
    """For each entry whose first use on ``page`` is not a link to it: (names, markdown cell, start, end)."""
    texts = [blank(source) for source in cells(page)]
    bad = []
    for names in entries():
        uses = []
        for k, text in enumerate(texts):
            links = [(m.start(), m.end(), (m.group(2) or m.group(1)).strip()) for m in ROLE.finditer(text)]
            for name in names:
                for at, end in occurrences(text, name):
                    target = next((t for a, b, t in links if a <= at < b), None)
                    if target is None or target in names:
                        uses.append((k, at, end, target is not None))
            uses += [(k, a, b, True) for a, b, t in links if t in names]
        if uses and not min(uses)[3]:
            bad.append((names, *min(uses)[:3]))
    return bad


def test_glossary_has_the_terms_the_chapters_need():
    names = {name for entry in entries() for name in entry}
    for required in ("LPC", "PD", "NS", "BP", "CPC", "LPPD", "GH", "SLC", "ULC", "H⁺", "H⁻", "T₁⁺", "T₂⁻", "T₃⁺",
                     "Floquet multiplier", "monodromy matrix", "Poincaré map", "shooting", "pseudo-arclength",
                     "normal form", "first Lyapunov coefficient", "Re c₁", "l₁", "codimension",
                     "equivalent conicity", "nominal conicity", "NP", "creep", "creepage", "hunting",
                     "critical speed", "half-period map"):
        assert required in names, required


def test_every_link_names_a_term():
    names = {name.lower() for entry in entries() for name in entry}  # Sphinx looks terms up case-insensitively
    for page in PAGES:
        for m in ROLE.finditer("\n".join(map(blank, cells(page)))):
            assert (m.group(2) or m.group(1)).strip().lower() in names, (page, m.group(0))


@pytest.mark.parametrize("page", PAGES)
def test_each_term_is_linked_at_its_first_use(page):
    texts = cells(page)
    bad = [f"{names[0]!r} first used unlinked: …{texts[k][max(0, a - 40):b + 40]!r}…"
           for names, k, a, b in unlinked_first_uses(page)]
    assert not bad, "\n".join(bad)
