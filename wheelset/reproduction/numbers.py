"""How each registry number is computed, and the checks the chapters display.

``COMPUTATIONS`` maps a registry id to a function that computes our value
with the library (never a stored result).  Chapters call ``verify(ids)``,
which asserts every id against the registry and returns a table (HTML in a
notebook); the "Reproduction report" page calls ``report_rows()`` for the
whole registry.

Every computation runs on a named parameter set (``parameters=``):
``"paper"`` (the calibrated Table 1, the default) or ``"reconstruction"``
(the set fitted before the calibration, kept for comparison).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from ..codim2 import crossings, nearest_point, track
from ..conicity import TYPE_A_WIDTHS, TYPE_B_AMPLITUDES, type_a, type_b, type_b_extended
from ..continuation import continue_cycles, cycle_at
from ..model import HopfPoint, WheelsetModel
from ..numerics.periodic import matcont
from ..numerics.periodic.collocation import Mesh
from ..numerics.core.kinds import Kind
from ..numerics.continuation.results import Branch
from ..parameters import Parameters
from ..units import m_to_mm, n_to_mn
from . import registry
from .tables import Table

PARAMETER_SETS = {"paper": Parameters.paper, "calibrated": Parameters.calibrated,
                  "reconstruction": Parameters.reconstruction}


def parameter_set(name) -> Parameters:
    """A named stand-in for Table 1 (or a ``Parameters`` object, returned as it is)."""
    if isinstance(name, Parameters):
        return name
    try:
        return PARAMETER_SETS[name]()
    except KeyError:
        raise ValueError(f"unknown parameter set {name!r}; choose one of {sorted(PARAMETER_SETS)}") from None


@lru_cache(maxsize=None)
def _model(P: Parameters, family: str, argument) -> WheelsetModel:
    if family == "A":
        return WheelsetModel(P, type_a(argument))
    if family == "B":
        return WheelsetModel(P, type_b(argument))
    if family == "B27":
        return WheelsetModel(P, type_b_extended(), lateral_force=True)
    raise ValueError(f"unknown conicity family {family!r}")


def paper_model(family: str, argument: float | None = None, parameters="paper") -> WheelsetModel:
    """The model with a stand-in for Table 1 (named, or a ``Parameters``) and a conicity of the paper.

    ``family`` is ``"A"`` (eq.23, ``argument`` = width), ``"B"`` (eq.24,
    ``argument`` = amplitude) or ``"B27"`` (eq.27 in eq.26, with F_T).
    """
    return _model(parameter_set(parameters), family, argument)


@lru_cache(maxsize=None)
def _hopf(P: Parameters, family: str, argument) -> HopfPoint:
    return _model(P, family, argument).hopf()


def paper_hopf(family: str, argument: float | None = None, parameters="paper") -> HopfPoint:
    return _hopf(parameter_set(parameters), family, argument)


SECTION51_SPEEDS_KMH = (100.0, 160.0)
"""The speed window of the §5.1 continuation (the paper's points lie in 135–148 km/h)."""

SECTION51_MAX_AMPLITUDE = 0.008
"""§5 considers |y| ≤ 8 mm (no flange contact); the branch stops beyond it (m)."""

SECTION52_BOX = dict(speed_kmh=(80.0, 220.0), f11_mn=(0.2, 2.0))
"""The window of the (v, f11) plane in which §5.2's curves are followed: it holds every point §5.2 names."""

FIG7A = dict(speed_kmh=140.0, f11_mn=1.5)
"""The point of Fig.7a/c, between the three parts of the fold curve."""


@lru_cache(maxsize=None)
def _branch(P: Parameters) -> Branch:
    return continue_cycles(_model(P, "B27", None), _hopf(P, "B27", None), speed_kmh=SECTION51_SPEEDS_KMH,
                           max_amplitude=SECTION51_MAX_AMPLITUDE, progress=False)


def paper_branch(parameters="paper") -> Branch:
    """The cycles born at the Hopf point of eq.(26)+(27), continued by shooting (§5.1)."""
    return _branch(parameter_set(parameters))


def special_point(kind: Kind, k: int, parameters="paper"):
    """The k-th (from 1) special point of that kind along the §5.1 branch."""
    special = paper_branch(parameters).of_kind(kind)
    if len(special) < k:
        raise LookupError(f"the §5.1 branch has {len(special)} {kind} points, not {k}")
    return special[k - 1]


@lru_cache(maxsize=None)
def _branch_at(P: Parameters, f11_mn: float, coefficients: bool = True) -> Branch:
    model = _model(P, "B27", None)
    return continue_cycles(model, model.hopf(f11_mn=f11_mn), speed_kmh=SECTION51_SPEEDS_KMH,
                           max_amplitude=SECTION51_MAX_AMPLITUDE, coefficients=coefficients, progress=False)


def _start_of(P: Parameters, kind: Kind):
    """LPC1 or PD1 of the branch at Table 1's f11 to start the curve from; for a flip curve whose pair PD1/PD2
    does not exist at that f11 (it lives in a sliver of f11, see the calibration page), the first flip of
    the branch at a slightly lower f11, on the same curve."""
    for factor in (1.0, 0.99, 0.98, 0.96):
        branch = _branch(P) if factor == 1.0 else _branch_at(P, factor * n_to_mn(P.f11))
        found = branch.of_kind(kind)
        if found:
            return found[0]
    raise LookupError(f"no {kind} on the §5.1 branch at f11 between 0.96 and 1 times Table 1's")


@lru_cache(maxsize=None)
def _curve(P: Parameters, kind: Kind) -> Branch:
    return track(_model(P, "B27", None), _start_of(P, kind), progress=False, **SECTION52_BOX)


def paper_curve(kind: Kind, parameters="paper") -> Branch:
    """§5.2's fold curve (``Kind.LPC``, from LPC1) or flip curve (``Kind.PD``, from PD1) in (v, f11)."""
    return _curve(parameter_set(parameters), kind)


def codim2_point(kind: Kind, k: int, parameters="paper"):
    """The k-th CPC (on the fold curve) or LPPD (on the flip curve), numbered by decreasing speed as in §5.2."""
    curve = paper_curve(Kind.LPC if kind is Kind.CPC else Kind.PD, parameters)
    points = sorted(curve.of_kind(kind), key=lambda s: -s.speed_kmh)
    if len(points) < k:
        raise LookupError(f"the §5.2 curve has {len(points)} {kind} points, not {k}")
    return points[k - 1]


def flip_curve_f11_at(speed_kmh: float, parameters="paper") -> float:
    """f11 (MN) of the flip curve where it passes ``speed_kmh``, on its arc through PD1 (Fig.7b's point)."""
    here = special_point(Kind.PD, 1, parameters).f11_mn
    found = [f for v, f in crossings(paper_curve(Kind.PD, parameters), speed_kmh=speed_kmh) if abs(f - here) < 0.05]
    if not found:
        raise LookupError(f"the flip curve through PD1 does not pass {speed_kmh} km/h near PD1")
    return min(found, key=lambda f: abs(f - here))


@lru_cache(maxsize=None)
def _cycles_at(P: Parameters, speed_kmh: float, f11_mn: float) -> tuple:
    model, branch = _model(P, "B27", None), _branch_at(P, f11_mn, coefficients=False)
    return tuple(cycle_at(model, a, speed_kmh=speed_kmh, other=b) for a, b in zip(branch.points, branch.points[1:])
                 if (a.speed_kmh - speed_kmh) * (b.speed_kmh - speed_kmh) <= 0 and a.speed_kmh != b.speed_kmh)


def cycles_at(speed_kmh: float, f11_mn: float, parameters="paper") -> tuple:
    """Every cycle of the branch born at the Hopf point, at exactly (speed, f11), within 8 mm (Fig.7a/c)."""
    return _cycles_at(parameter_set(parameters), speed_kmh, f11_mn)


def _table2():
    table = {}
    rows = [("A", k, w) for k, w in enumerate(TYPE_A_WIDTHS, start=1)] + \
           [("B", k, A) for k, A in enumerate(TYPE_B_AMPLITUDES, start=1)]
    for family, k, argument in rows:
        table[f"table2.lambda0.{family}{k}"] = (lambda P, f=family, a=argument: _model(P, f, a).lambda0)
        table[f"table2.vb.{family}{k}"] = (lambda P, f=family, a=argument: _hopf(P, f, a).speed_kmh)
    return table


MATCONT_FLIP_MESH = (80, 4)
"""NTST × NCOL on which MATCONT's nf_PD has converged for the wheelset (book chapter 5, the mesh table)."""


def _matcont_flip(P: Parameters, k: int) -> float:
    """The k-th flip's coefficient as MATCONT's nf_PD prints it (its own normalisation, 2(ŵ·v)²·c)."""
    point = special_point(Kind.PD, k, P)
    return matcont.period_doubling(_model(P, "B27", None).flow, point.orbit, Mesh(*MATCONT_FLIP_MESH)).printed


def _nearest_multiplier(point, value: float) -> float:
    """The nontrivial multiplier nearest ``value`` (the trivial 1 of every cycle set aside)."""
    rest = point.orbit.nontrivial_multipliers
    return float(rest[np.argmin(np.abs(rest - value))].real)


SECTION5 = {
    "s5.hopf_speed": lambda P: _hopf(P, "B27", None).speed_kmh,
    "s5.lyapunov": lambda P: _hopf(P, "B27", None).lyapunov,
    "s51.lpc1.speed": lambda P: special_point(Kind.LPC, 1, P).speed_kmh,
    "s51.lpc1.coefficient": lambda P: special_point(Kind.LPC, 1, P).coefficient,
    "s51.lpc2.speed": lambda P: special_point(Kind.LPC, 2, P).speed_kmh,
    "s51.lpc2.coefficient": lambda P: special_point(Kind.LPC, 2, P).coefficient,
    "s51.pd1.speed": lambda P: special_point(Kind.PD, 1, P).speed_kmh,
    "s51.pd1.coefficient": lambda P: _matcont_flip(P, 1),
    "s51.pd2.speed": lambda P: special_point(Kind.PD, 2, P).speed_kmh,
    "s51.pd2.coefficient": lambda P: _matcont_flip(P, 2),
    "s51.pd.multiplier": lambda P: _nearest_multiplier(special_point(Kind.PD, 1, P), -1.0),
    "s51.lpc.multiplier": lambda P: _nearest_multiplier(special_point(Kind.LPC, 2, P), 1.0),
    "s52.cpc1.speed": lambda P: codim2_point(Kind.CPC, 1, P).speed_kmh,
    "s52.cpc1.f11": lambda P: codim2_point(Kind.CPC, 1, P).f11_mn,
    "s52.cpc1.coefficient": lambda P: codim2_point(Kind.CPC, 1, P).coefficient,
    "s52.cpc2.speed": lambda P: codim2_point(Kind.CPC, 2, P).speed_kmh,
    "s52.cpc2.f11": lambda P: codim2_point(Kind.CPC, 2, P).f11_mn,
    "s52.cpc2.coefficient": lambda P: codim2_point(Kind.CPC, 2, P).coefficient,
    "s52.lppd1.speed": lambda P: codim2_point(Kind.LPPD, 1, P).speed_kmh,
    "s52.lppd1.f11": lambda P: codim2_point(Kind.LPPD, 1, P).f11_mn,
    "s52.lppd2.speed": lambda P: codim2_point(Kind.LPPD, 2, P).speed_kmh,
    "s52.lppd2.f11": lambda P: codim2_point(Kind.LPPD, 2, P).f11_mn,
    # At a fold-flip the flip curve's −1 is joined by a +1; the detector puts it there (by construction).
    "s52.lppd.multipliers": lambda P: _nearest_multiplier(codim2_point(Kind.LPPD, 1, P), -1.0),
    "s52.fig7a.cycles": lambda P: len(cycles_at(**FIG7A, parameters=P)),
    # The paper's claim is that the displacement stays below 6 mm: the largest cycle there says otherwise.
    "s52.fig7a.max_amplitude": lambda P: m_to_mm(max(c.amplitude for c in cycles_at(**FIG7A, parameters=P))),
    "s52.fig7b.f11": lambda P: flip_curve_f11_at(143.574, P),
}
"""How each §5 number follows from a parameter set (used for the calibration table and its sensitivities)."""

COMPUTATIONS = {
    **_table2(),
    "s42.hopf_speed.A1": lambda P: _hopf(P, "A", TYPE_A_WIDTHS[0]).speed_kmh,
    "s42.lyapunov.A1": lambda P: _hopf(P, "A", TYPE_A_WIDTHS[0]).lyapunov,
    # The paper says λ_B4; the speed it prints is λ_B1's (see Errata).
    "s42.hopf_speed.B": lambda P: _hopf(P, "B", TYPE_B_AMPLITUDES[0]).speed_kmh,
    "s42.lyapunov.B": lambda P: _hopf(P, "B", TYPE_B_AMPLITUDES[0]).lyapunov,
    **SECTION5,
}
"""Registry id → function of a parameter set computing our value."""


def compute(number_id: str, parameters="paper") -> float:
    """Our value of a registry number on a parameter set (default: ``Parameters.paper()``)."""
    return float(COMPUTATIONS[number_id](parameter_set(parameters)))


class Checks(list):
    """The results of ``verify``: a list of ``registry.CheckResult``, shown as a table."""

    HEADERS = ("number", "where", "paper", "ours", "unit", "relative difference", "last digits", "category")

    def table(self) -> Table:
        rows = [(r.number.quantity, r.number.location, r.number.printed, f"{r.ours:.10g}",
                 "" if r.number.units == "1" else r.number.units, f"{r.relative_difference:+.1e}",
                 registry.format_last_digits(r.in_last_digits), registry.category_of(r.number).title)
                for r in self]
        return Table(self.HEADERS, rows, numeric=(2, 3, 5, 6), css_class="wheelset-table checks")

    def __str__(self) -> str:
        return str(self.table())

    def _repr_html_(self) -> str:
        return self.table()._repr_html_()


def verify(ids) -> Checks:
    """Compute and assert every id against the registry (``RegistryMismatch`` on failure); a table of them."""
    return Checks(registry.check(i, compute(i)) for i in ids)


def report_rows():
    """One row per registry number: the entry, our value (or None) and its check."""
    rows = []
    for number in registry.load().values():
        computation = COMPUTATIONS.get(number.id)
        if computation is None or number.status in ("pending", "unavailable", "benchmark"):
            rows.append((number, None, None))
        else:
            ours = compute(number.id)
            rows.append((number, ours, registry.check(number.id, ours)))
    return rows


def chapter_ids(chapter: str) -> list[str]:
    """The registry ids a chapter checks (status reproduced or differs)."""
    return [i for i, n in registry.load().items()
            if n.chapter == chapter and n.status in registry.CHECKED]


def verify_chapter(chapter: str) -> Checks:
    """Verify every number the registry assigns to ``chapter``."""
    return verify(chapter_ids(chapter))


def fold_curve_parts(parameters="paper") -> list:
    """The fold curve cut at its cusps into parts labelled as Fig.6 does, by the sign of b:
    T₁ holds LPC1 (where the curve starts), T₂ the part between the cusps (it holds LPC2), T₃ the other.
    Returns [(label, points), ...] with the label carrying the sign, e.g. "T₁⁺"."""
    from ..numerics.periodic.periodic_normal_form import fold_coefficient

    P = parameter_set(parameters)
    curve = paper_curve(Kind.LPC, P)
    points = curve.points
    cuts = sorted(s.index for s in curve.of_kind(Kind.CPC))
    ends = list(zip([0] + cuts, cuts + [len(points) - 1]))
    pieces = [points[a:b + 1] for a, b in ends]
    here = nearest_point(curve, special_point(Kind.LPC, 1, P).speed_kmh, n_to_mn(P.f11))
    start = next(k for k, (a, b) in enumerate(ends) if a <= here <= b)
    order = [start] + [k for k in range(len(pieces)) if k != start and 0 < k < len(pieces) - 1] + \
            [k for k in range(len(pieces)) if k != start and not 0 < k < len(pieces) - 1]
    model = _model(P, "B27", None)
    parts = []
    for number, k in enumerate(order, start=1):
        middle = pieces[k][len(pieces[k]) // 2]
        sign = "⁺" if fold_coefficient(model.flow, middle.orbit) > 0 else "⁻"
        parts.append((f"T{'₀₁₂₃₄₅'[number]}{sign}", pieces[k]))
    return parts


def paper_codim2_points() -> list:
    """The paper's §5.2 points as printed: [("CPC₁", v km/h, f11 MN), ("CPC₂", ...), ("LPPD₁", ...), ("LPPD₂", ...)]."""
    numbers = registry.load()
    return [(f"{kind}{'₀₁₂'[k]}", numbers[f"s52.{kind.label.lower()}{k}.speed"].value,
             numbers[f"s52.{kind.label.lower()}{k}.f11"].value)
            for kind in (Kind.CPC, Kind.LPPD) for k in (1, 2)]


def codim2_points(parameters="paper") -> list:
    """§5.2's named points on our curves: [("CPC₁", point), ("CPC₂", ...), ("LPPD₁", ...), ("LPPD₂", ...)]."""
    return [(f"{kind}{'₀₁₂'[k]}", codim2_point(kind, k, parameters)) for kind in (Kind.CPC, Kind.LPPD) for k in (1, 2)]
