"""Tables for the book, as HTML (rendered, never typed).

``Table`` is what a notebook cell returns to show a real table; its cells
are text (maths in them is written with Unicode, e.g. k₁ₓ, so that it needs
no typesetting).
"""
from __future__ import annotations

import html
from dataclasses import dataclass


@dataclass
class Table:
    """A table shown as HTML in a notebook (and as aligned text when printed)."""

    headers: tuple
    rows: list
    caption: str = ""
    numeric: tuple = ()
    """Indices of right-aligned (number) columns."""
    css_class: str = "wheelset-table"

    def _repr_html_(self) -> str:
        def cell(tag, value, k):
            align = ' class="number"' if k in self.numeric else ""
            return f"<{tag}{align}>{value if isinstance(value, Raw) else html.escape(str(value))}</{tag}>"

        caption = f"<caption>{html.escape(self.caption)}</caption>" if self.caption else ""
        head = "".join(cell("th", h, k) for k, h in enumerate(self.headers))
        body = "".join("<tr>" + "".join(cell("td", c, k) for k, c in enumerate(row)) + "</tr>" for row in self.rows)
        return (f'<div class="table-wrapper"><table class="{self.css_class}">{caption}<thead><tr>{head}</tr></thead>'
                f"<tbody>{body}</tbody></table></div>")

    def __str__(self) -> str:
        rows = [tuple(str(c) for c in self.headers)] + [tuple(str(c) for c in r) for r in self.rows]
        widths = [max(len(r[k]) for r in rows) for k in range(len(self.headers))]
        return "\n".join("  ".join(c.ljust(w) for c, w in zip(r, widths)) for r in rows)


class Raw(str):
    """A cell already written in HTML (a link, a symbol with colour)."""
