"""Long symbolic results (§3's eqs.7, 8, 14) typeset to fit the book's column.

MathJax 3 does not break display equations, so a sum too wide for the page
is broken here, at its top-level + and − signs, into the lines of an
``aligned`` environment; a fraction with a long denominator names it D and
breaks D; a column vector gets one line per component.
"""
from __future__ import annotations

import re

import sympy as sp
from IPython.display import Math

WIDTH = 64
"""Visible characters per line (about 700 px of MathJax at the book's font size)."""


def visible_length(latex: str) -> int:
    """A rough count of the characters a LaTeX string shows (commands count one, sub/superscripts too)."""
    text = re.sub(r"\\(left|right|big|Big|bigg|Bigg)\b", "", latex)
    text = re.sub(r"\\[a-zA-Z]+", "x", text)
    return len(re.sub(r"[{}_^\s]", "", text))


def top_level_terms(latex: str) -> list[str]:
    """Split a LaTeX sum at its top-level ``+``/``−`` signs (outside braces and \\left … \\right)."""
    pieces, depth, start, k = [], 0, 0, 0
    while k < len(latex):
        delimiter = re.match(r"\\(left|right)(?![a-zA-Z])", latex[k:])  # not \leftarrow, \rightarrow
        if delimiter:
            depth += 1 if delimiter.group(1) == "left" else -1
            k += delimiter.end()
            continue
        ch = latex[k]
        depth += {"{": 1, "}": -1}.get(ch, 0)
        if depth == 0 and ch in "+-" and k > 0 and latex[k - 1] == " " and k + 1 < len(latex) \
                and latex[k + 1] == " ":
            pieces.append(latex[start:k].strip())
            start = k
        k += 1
    pieces.append(latex[start:].strip())
    return [p for p in pieces if p]


def _lines(latex: str, width: int) -> list[str]:
    lines, current = [], ""
    for term in top_level_terms(latex):
        if current and visible_length(current + term) > width:
            lines.append(current)
            current = term
        else:
            current = f"{current} {term}".strip()
    return lines + [current]


def _rows(lhs: str, expr, width: int) -> list[str]:
    latex = sp.latex(expr)
    numerator, denominator = sp.fraction(expr)
    if denominator != 1 and visible_length(sp.latex(denominator)) > width:
        return ([rf"{lhs} &= \frac{{{sp.latex(numerator)}}}{{D}},"]
                + _rows("D", denominator, width))
    first, *rest = _lines(latex, width)
    return [rf"{lhs} &= {first}"] + [rf"&\quad {line}" for line in rest]


def long_equation(lhs: str, expr, width: int = WIDTH, note: str = "") -> Math:
    """``lhs = expr`` as display maths that fits the column; a column vector gives ``lhs_1 … lhs_n``.

    ``note`` (plain text) goes on a first line of its own.
    """
    if isinstance(expr, sp.MatrixBase):
        rows = [row for k, entry in enumerate(expr) for row in _rows(f"{lhs}_{{{k + 1}}}", entry, width)]
    else:
        rows = _rows(lhs, expr, width)
    if note:
        rows.insert(0, rf"&\text{{{note}}}")
    return Math(r"\begin{aligned}" + r"\\ ".join(rows) + r"\end{aligned}")
