"""How each registry number is computed, and the reproduction report built from them.

``COMPUTATIONS`` maps a registry id to a function that computes our value
with the library (never a stored result).  Chapters call ``verify(ids)`` to
print paper vs ours and assert; the "Reproduction report" page calls
``report_rows()`` for the whole registry.
"""
from __future__ import annotations

from functools import lru_cache

from ..conicity import TYPE_A_WIDTHS, TYPE_B_AMPLITUDES, type_a, type_b, type_b_extended
from ..continuation import continue_cycles
from ..model import HopfPoint, WheelsetModel
from ..numerics.results import Branch
from ..parameters import Parameters
from . import registry


@lru_cache(maxsize=None)
def paper_model(family: str, argument: float | None = None) -> WheelsetModel:
    """The model with Table 1 (reconstruction) and a conicity of the paper.

    ``family`` is ``"A"`` (eq.23, ``argument`` = width), ``"B"`` (eq.24,
    ``argument`` = amplitude) or ``"B27"`` (eq.27 in eq.26, with F_T).
    """
    if family == "A":
        return WheelsetModel(Parameters.paper(), type_a(argument))
    if family == "B":
        return WheelsetModel(Parameters.paper(), type_b(argument))
    if family == "B27":
        return WheelsetModel(Parameters.paper(), type_b_extended(), lateral_force=True)
    raise ValueError(f"unknown conicity family {family!r}")


@lru_cache(maxsize=None)
def paper_hopf(family: str, argument: float | None = None) -> HopfPoint:
    return paper_model(family, argument).hopf()


SECTION51_SPEEDS_KMH = (100.0, 160.0)
"""The speed window of the §5.1 continuation (the paper's points lie in 135–148 km/h)."""

SECTION51_MAX_AMPLITUDE = 0.008
"""§5 considers |y| ≤ 8 mm (no flange contact); the branch stops beyond it (m)."""


@lru_cache(maxsize=None)
def paper_branch() -> Branch:
    """The cycles born at the Hopf point of eq.(26)+(27), continued by shooting (§5.1)."""
    return continue_cycles(paper_model("B27"), paper_hopf("B27"), speed_kmh=SECTION51_SPEEDS_KMH,
                           max_amplitude=SECTION51_MAX_AMPLITUDE, progress=False)


def _special(kind: str, k: int):
    """The k-th (from 1) special point of that kind along the §5.1 branch."""
    special = [s for s in paper_branch().special if s.kind == kind]
    if len(special) < k:
        raise LookupError(f"the §5.1 branch has {len(special)} {kind} points, not {k}")
    return special[k - 1]


def _table2():
    table = {}
    rows = [("A", k, w) for k, w in enumerate(TYPE_A_WIDTHS, start=1)] + \
           [("B", k, A) for k, A in enumerate(TYPE_B_AMPLITUDES, start=1)]
    for family, k, argument in rows:
        table[f"table2.lambda0.{family}{k}"] = (lambda f=family, a=argument: paper_model(f, a).lambda0)
        table[f"table2.vb.{family}{k}"] = (lambda f=family, a=argument: paper_hopf(f, a).speed_kmh)
    return table


COMPUTATIONS = {
    **_table2(),
    "s42.hopf_speed.A1": lambda: paper_hopf("A", TYPE_A_WIDTHS[0]).speed_kmh,
    "s42.lyapunov.A1": lambda: paper_hopf("A", TYPE_A_WIDTHS[0]).lyapunov,
    # The paper says λ_B4; the speed it prints is λ_B1's (see Errata).
    "s42.hopf_speed.B": lambda: paper_hopf("B", TYPE_B_AMPLITUDES[0]).speed_kmh,
    "s42.lyapunov.B": lambda: paper_hopf("B", TYPE_B_AMPLITUDES[0]).lyapunov,
    "s5.hopf_speed": lambda: paper_hopf("B27").speed_kmh,
    "s5.lyapunov": lambda: paper_hopf("B27").lyapunov,
    "s51.lpc1.speed": lambda: _special("LPC", 1).speed_kmh,
    "s51.lpc1.coefficient": lambda: _special("LPC", 1).coefficient,
    "s51.lpc2.speed": lambda: _special("LPC", 2).speed_kmh,
    "s51.lpc2.coefficient": lambda: _special("LPC", 2).coefficient,
    "s51.pd1.speed": lambda: _special("PD", 1).speed_kmh,
    "s51.pd1.coefficient": lambda: _special("PD", 1).coefficient,
    "s51.pd2.speed": lambda: _special("PD", 2).speed_kmh,
    "s51.pd2.coefficient": lambda: _special("PD", 2).coefficient,
    "s51.pd.multiplier": lambda: float(min(_special("PD", 1).multipliers, key=lambda m: abs(m + 1)).real),
    # The nontrivial multiplier nearest 1 (the trivial one is 1 on every cycle).
    "s51.lpc.multiplier": lambda: float(sorted(_special("LPC", 2).multipliers, key=lambda m: abs(m - 1))[1].real),
}


def verify(ids) -> list[registry.CheckResult]:
    """Compute, print paper vs ours, and assert every id (``RegistryMismatch`` on failure)."""
    results = [registry.check(i, COMPUTATIONS[i]()) for i in ids]
    print(format_results(results))
    return results


def format_results(results) -> str:
    lines = [f"{'number':28s} {'paper':>16s} {'ours':>20s} {'rel. diff':>10s} {'last digits':>11s}  status"]
    for r in results:
        lines.append(f"{r.number.id:28s} {r.number.printed:>16s} {r.ours:>20.12g} "
                     f"{r.relative_difference:>10.2e} {r.in_last_digits:>11.2f}  {r.number.status}")
    return "\n".join(lines)


def report_rows():
    """One row per registry number: the entry, our value (or None) and its check."""
    rows = []
    for number in registry.load().values():
        computation = COMPUTATIONS.get(number.id)
        if computation is None or number.status in ("pending", "unavailable", "benchmark"):
            rows.append((number, None, None))
        else:
            ours = computation()
            rows.append((number, ours, registry.check(number.id, ours)))
    return rows


def chapter_ids(chapter: str) -> list[str]:
    """The registry ids a chapter checks (status reproduced or differs)."""
    return [i for i, n in registry.load().items()
            if n.chapter == chapter and n.status in ("reproduced", "differs")]


def verify_chapter(chapter: str) -> list[registry.CheckResult]:
    """Verify every number the registry assigns to ``chapter``."""
    return verify(chapter_ids(chapter))
