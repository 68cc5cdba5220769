"""The book's tables of record: the parameters (Table 1 stand-ins, eq.(4)), the reproduction report."""
from __future__ import annotations

import html

from . import registry
from .numbers import report_rows
from .tables import Raw, Table


SYMBOLS = {"m": ("m", "kg"), "J": ("J", "kg m²"), "k1x": ("k₁ₓ", "N/m"), "k1y": ("k₁ᵧ", "N/m"), "b": ("b", "m"),
           "L": ("L", "m"), "W": ("W", "N"), "r0": ("r₀", "m"), "f11": ("f₁₁", "N"), "f22": ("f₂₂", "N"),
           "delta1": ("δ₁", "N/m³"), "delta2": ("δ₂", "N/m⁵")}
COEFFICIENT_UNITS = ("1/s²", "1/s²", "m/s²", "1/(m s²)", "1/s²", "1/s²", "m/s²")


def parameters_table(*sets, names=None) -> Table:
    """Table 1 (stand-ins) and the coefficients a1..a7 of eq.(4), one column per parameter set."""
    names = names or [f"set {k + 1}" for k in range(len(sets))]
    rows = [(symbol, unit, *(f"{getattr(P, name):.7g}" for P in sets)) for name, (symbol, unit) in SYMBOLS.items()]
    rows += [(f"a{'₁₂₃₄₅₆₇'[k]}", unit, *(f"{P.coefficients[k]:.7g}" for P in sets))
             for k, unit in enumerate(COEFFICIENT_UNITS)]
    return Table(("quantity", "unit", *names), rows, numeric=tuple(range(2, 2 + len(sets))))


STATUS_SYMBOL = {"reproduced": ("✔", "#1a7f37"), "differs": ("≠", "#bc4c00"), "refuted": ("✘", "#cf222e"),
                 "pending": ("…", "#6e7781"), "unavailable": ("—", "#6e7781"), "benchmark": ("◷", "#6e7781")}


def grouped() -> list[tuple[registry.Category, list[registry.PaperNumber]]]:
    """The registry's numbers by report category (``registry.CATEGORIES``), in the categories' order."""
    numbers = list(registry.load().values())
    return [(category, [n for n in numbers if registry.category_of(n) is category]) for category in registry.CATEGORIES]


def headline() -> str:
    """The report's first sentence: how many dynamical numbers were reproduced to their printed digits, not inputs."""
    groups = dict((c.title, members) for c, members in grouped())
    reproduced = groups[registry.CATEGORIES[0].title]
    predictions = reproduced + groups[registry.CATEGORIES[1].title]
    named = "; ".join(n.quantity for n in reproduced)
    return (f"Of the {len(predictions)} dynamical numbers the paper prints that were not inputs of the stand-in for "
            f"Table 1, {len(reproduced)} {'is' if len(reproduced) == 1 else 'are'} reproduced to the printed digits"
            + (f": {named}." if reproduced else "."))


def summary() -> Table:
    """Every report category with its membership rule and its count."""
    rows = [(c.title, c.rule, len(members)) for c, members in grouped() if members]
    total = sum(count for _, _, count in rows)
    return Table(("category", "who belongs", "numbers"), rows + [("all numbers the paper prints", "", total)],
                 numeric=(2,), css_class="wheelset-table summary")


def _short(value: float) -> str:
    return f"{value:.10g}"


def reproduction_report() -> list[tuple[str, Table]]:
    """The whole registry, by category and then section: [(title, table), ...]."""
    computed = {n.id: (ours, result) for n, ours, result in report_rows()}
    out = []
    for category, members in grouped():
        for section in sorted({n.section for n in members}):
            table_rows = []
            for number in (n for n in members if n.section == section):
                ours, result = computed[number.id]
                symbol, colour = STATUS_SYMBOL[number.status]
                mark = f'<span style="color:{colour}">{symbol}</span>'
                if number.explanation:
                    reason, page, label = registry.EXPLANATIONS[number.explanation]
                    mark += f' <a href="{page}.html#{label}">{html.escape(reason)}</a>'
                elif number.pending_on:
                    mark += " " + html.escape(number.pending_on)
                table_rows.append((Raw(mark), number.quantity, number.location, number.printed,
                                   "" if ours is None else _short(ours),
                                   "" if result is None else registry.format_last_digits(result.in_last_digits),
                                   "" if number.units == "1" else number.units))
            out.append((f"{category.title} — §{section}",
                        Table(("status", "quantity", "where", "paper", "ours", "Δ (last digits)", "unit"),
                              table_rows, numeric=(3, 4, 5), css_class="wheelset-table report")))
    return out
