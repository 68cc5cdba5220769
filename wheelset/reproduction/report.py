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


STATUS_SYMBOL = {"reproduced": ("✔", "#1a7f37"), "differs": ("≠", "#bc4c00"), "pending": ("…", "#6e7781"),
                 "unavailable": ("—", "#6e7781"), "benchmark": ("◷", "#6e7781")}

GROUPS = (("reproduced", "check"), ("differs", "check"), ("reproduced", "calibration"),
          ("reproduced", "construction"), ("differs", "calibration"), ("benchmark", "reference"),
          ("unavailable", "unavailable"), ("pending", "check"))
GROUP_TITLES = {("reproduced", "check"): "Reproduced independently",
                ("differs", "check"): "Differs (each with its reason)",
                ("reproduced", "calibration"): "Inputs of the reconstruction or its calibration (agree by construction)",
                ("reproduced", "construction"): "True by construction of the computation",
                ("differs", "calibration"): "Inputs that cannot be met to their last digit",
                ("benchmark", "reference"): "MATCONT's timings (see Performance)",
                ("unavailable", "unavailable"): "Not reproducible: the paper's data are not published",
                ("pending", "check"): "Pending"}


def status_counts() -> dict[tuple[str, str], int]:
    """How many registry numbers fall in each (status, role) group."""
    counts: dict[tuple[str, str], int] = {}
    for number in registry.load().values():
        key = (number.status, number.role)
        counts[key] = counts.get(key, 0) + 1
    return counts


def summary() -> Table:
    """The counts of the reproduction report's groups."""
    counts = status_counts()
    rows = [(Raw(f'<span style="color:{STATUS_SYMBOL[s][1]}">{STATUS_SYMBOL[s][0]}</span>'), GROUP_TITLES[(s, r)],
             counts[(s, r)]) for s, r in GROUPS if counts.get((s, r))]
    return Table(("", "group", "numbers"), rows + [("", "all numbers the paper prints", sum(counts.values()))],
                 numeric=(2,), css_class="wheelset-table summary")


def _short(value: float) -> str:
    return f"{value:.10g}"


def reproduction_report() -> list[tuple[str, Table]]:
    """The whole registry, grouped by status and role, status first: [(group title, table), ...]."""
    out = []
    rows = report_rows()
    for status, role in GROUPS:
        group = [(n, ours, r) for n, ours, r in rows if (n.status, n.role) == (status, role)]
        if not group:
            continue
        for section in sorted({n.section for n, _, _ in group}):
            table_rows = []
            for number, ours, result in group:
                if number.section != section:
                    continue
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
            out.append((f"{GROUP_TITLES[(status, role)]} — §{section}",
                        Table(("status", "quantity", "where", "paper", "ours", "Δ (last digits)", "unit"),
                              table_rows, numeric=(3, 4, 5), css_class="wheelset-table report")))
    return out
