"""Tables for the book: markdown tables and the reproduction report (rendered, never typed)."""
from __future__ import annotations

import html

from . import registry
from .numbers import report_rows


def markdown_table(headers, rows) -> str:
    """A markdown table from a header list and rows of values (already formatted)."""
    lines = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    lines += ["| " + " | ".join(str(c) for c in row) + " |" for row in rows]
    return "\n".join(lines)


def parameters_table(parameters) -> str:
    """Table 1 (reconstruction) and the coefficients of eq.(4)."""
    symbols = {"m": ("m", "kg"), "J": ("J", "kg m²"), "k1x": ("k_{1x}", "N/m"), "k1y": ("k_{1y}", "N/m"),
               "b": ("b", "m"), "L": ("L", "m"), "W": ("W", "N"), "r0": ("r_0", "m"),
               "f11": ("f_{11}", "N"), "f22": ("f_{22}", "N")}
    rows = [(f"${symbol}$", f"{getattr(parameters, name):.6g}", unit) for name, (symbol, unit) in symbols.items()]
    coefficient_units = ("1/s²", "1/s²", "m/s²", "1/(m s²)", "1/s²", "1/s²", "m/s²")
    rows += [(f"$a_{k}$", f"{value:.6g}", unit)
             for k, (value, unit) in enumerate(zip(parameters.coefficients, coefficient_units), start=1)]
    return markdown_table(["quantity", "value", "units"], rows)


STATUS_STYLE = {"reproduced": "#1a7f37", "differs": "#bc4c00", "pending": "#6e7781",
                "unavailable": "#6e7781", "benchmark": "#6e7781"}


def reproduction_report_html() -> str:
    """The whole registry as one HTML table: paper, ours, difference, status, explanation."""
    head = ["quantity", "where", "paper", "ours", "rel. difference", "last digits", "role", "status"]
    out = ['<table class="reproduction-report"><thead><tr>'
           + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead><tbody>"]
    for number, ours, result in report_rows():
        if number.explanation:
            reason, page, label = registry.EXPLANATIONS[number.explanation]
            status = f'<a href="{page}.html#{label}" title="{html.escape(reason)}">{number.status}</a>'
        else:
            status = number.status
        if number.pending_on:
            status += f" ({html.escape(number.pending_on)})"
        cells = [html.escape(number.quantity), html.escape(number.location), number.printed,
                 "" if ours is None else f"{ours:.12g}",
                 "" if result is None else f"{result.relative_difference:.2e}",
                 "" if result is None else f"{result.in_last_digits:+.2f}",
                 number.role, f'<span style="color:{STATUS_STYLE[number.status]}">{status}</span>']
        out.append("<tr>" + "".join(f"<td>{c}</td>" for c in cells) + "</tr>")
    out.append("</tbody></table>")
    return "\n".join(out)


def status_counts() -> dict[str, int]:
    counts: dict[str, int] = {}
    for number in registry.load().values():
        counts[number.status] = counts.get(number.status, 0) + 1
    return counts
