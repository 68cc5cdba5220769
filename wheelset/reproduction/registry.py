"""The registry of every number the paper reports (``data/paper_values.toml``).

Each entry records where the number is printed, its units, its printed digits
(from which the tolerance follows: half a unit of the last printed digit), its
*role* (independent check, or calibration input of the Table 1
reconstruction) and its *status* (reproduced, differs, pending, ...).

``check(id, ours)`` compares a computed value with the paper (``compare_with_paper``) and with our own recorded
value (``regression.check``: a change of ours, even one the paper's digits cannot see, fails), and raises
``RegistryMismatch`` whenever the computation contradicts the status:

* ``reproduced``: ``|ours − paper| ≤ tolerance``;
* ``differs``: ``|ours − paper| > tolerance`` (else the registry is stale and
  should say reproduced) and the relative difference is at most ``bound``, twice
  the difference reached (1.25 times above 10 %): context, how far from the
  paper we are, not a check of our value (the regression table is that);
* ``refuted``: a claim (``basis = "claim"``) that ``ours`` contradicts by more
  than the tolerance.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

from . import regression

ROLES = ("check", "calibration", "construction", "reference", "unavailable")
"""check: an independent reproduction; calibration: an input of the Table 1 reconstruction or its calibration,
so it agrees by construction; construction: true by how it is computed (e.g. a detector puts a multiplier
at −1), so it cannot fail; reference: a MATCONT timing; unavailable: needs unpublished data."""
COMPARISONS = ("equal", "at_most")
"""equal: |ours − paper| within half a unit of the last printed digit; at_most: the paper states an upper bound."""
STATUSES = ("reproduced", "differs", "refuted", "pending", "unavailable", "benchmark")
CHECKED = ("reproduced", "differs", "refuted")
"""Statuses whose numbers are computed and checked each time the book is built."""
BASES = ("dynamics", "arithmetic", "claim", "construction", "timing", "data")
"""What a number is (the registry file's header says each): the report's categories are built on it."""

EXPLANATIONS = {
    "raw-data": ("The measured conicity data behind the fits are not published.", "errata", "errata-raw-data"),
    "b4-label": ("§4.2 pairs λ_B4 with the speed Table 2 gives to λ_B1; we compute λ_B1.", "errata", "errata-b4-label"),
    "lambda0-digits": ("The printed λ(0) differ from the printed formulas in the 10th decimal.", "errata",
                       "errata-lambda0-digits"),
    "table2-digits": ("No parameter set fits all of Table 2 to its last digit (a numerically certified minimax bound).",
                      "recovering_table1", "table1-last-digits"),
    "matcont-mesh": ("Not explained. A coarse MATCONT mesh was a hypothesis (MATCONT's nf_LPC formula on a fixed "
                     "mesh of 20 intervals moves b by 0.4 %), but MATCONT 7p2's own run (external) gives our b to "
                     "5e-6 at 40 and 80 intervals, and does not locate LPC2 at 20.", "errata",
                     "cycles-coefficients"),
    "pd-normalisation": ("MATCONT's nf_PD multiplies by the pairing ⟨ŵ, v⟩ of an adjoint scaled by its 1-norm "
                         "(source cited); on our flips that gives −0.679 and −1.273, as MATCONT 7p2's own run does "
                         "(external): the paper's −1.53 and −2.79 are 2.2 times that, unexplained.", "errata",
                         "cycles-coefficients"),
    "s51-pd2": ("The pair PD1/PD2 lives in a sliver of the reconstruction (a tenth of the range the paper's numbers "
                "allow r0·b or δ2 makes it vanish); ours comes at 144.16 km/h, before a third fold the paper does "
                "not report.",
                "05_cycles", "cycles-pd2"),
    "s5-prediction": ("A prediction of the calibrated Table 1, within how far the directions the paper's numbers "
                      "leave soft move it (the calibration's sensitivity table).", "table1_soft_directions",
                      "table1-sensitivities"),
    "cpc2": ("CPC2 lies 2.1 km/h from the paper's, twice what the soft directions move it by, and a coarse mesh "
             "does not move it: not explained.", "errata", "codim2-cpc2"),
    "cpc-stale": ("MATCONT's published nf_CPC pairs B with a stale vector: its value then depends on where the "
                  "cycle starts and on the mesh; the formula as meant gives ours to 8 digits.", "errata",
                  "codim2-cpc-coefficient"),
    "fig7a-fourth": ("A fourth cycle (unstable, 7.3 mm) lies beyond a third fold LPC3 that the paper does not "
                     "report.", "05b_codim2", "codim2-fig7"),
    "fig7a-refuted": ("The largest cycle there is unstable (7.3 mm), and a release from rest at 5 mm grows past "
                      "8 mm: the displacement is not bounded by 6 mm.", "05b_codim2", "codim2-fig7"),
}
"""Explanation key -> (one-line reason, book page, label of the section that proves it)."""


class RegistryMismatch(AssertionError):
    """A computed value contradicts what the registry says about it."""


@dataclass(frozen=True)
class PaperNumber:
    id: str
    quantity: str
    location: str
    section: str
    printed: str
    units: str
    role: str
    status: str
    chapter: str
    basis: str = "dynamics"
    explanation: str | None = None
    bound: float | None = None
    pending_on: str | None = None
    comparison: str = "equal"

    @property
    def value(self) -> float:
        return float(self.printed)

    @property
    def tolerance(self) -> float:
        """Half a unit of the last printed digit (absolute, in ``units``)."""
        mantissa = self.printed.lower().split("e")[0]
        decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
        exponent = int(self.printed.lower().split("e")[1]) if "e" in self.printed.lower() else 0
        return 0.5 * 10.0 ** (exponent - decimals)

    def validate(self) -> None:
        if self.role not in ROLES:
            raise ValueError(f"{self.id}: unknown role {self.role!r}")
        if self.status not in STATUSES:
            raise ValueError(f"{self.id}: unknown status {self.status!r}")
        if self.basis not in BASES:
            raise ValueError(f"{self.id}: unknown basis {self.basis!r}")
        if self.status == "refuted" and (self.basis != "claim" or self.explanation not in EXPLANATIONS):
            raise ValueError(f"{self.id}: only a claim is refuted, and it needs a known explanation")
        if self.status == "differs" and (self.explanation not in EXPLANATIONS or self.bound is None):
            raise ValueError(f"{self.id}: a 'differs' entry needs a known explanation and a bound")
        if self.explanation is not None and self.explanation not in EXPLANATIONS:
            raise ValueError(f"{self.id}: unknown explanation {self.explanation!r}")
        if self.comparison not in COMPARISONS:
            raise ValueError(f"{self.id}: unknown comparison {self.comparison!r}")
        if self.status == "pending" and not self.pending_on:
            raise ValueError(f"{self.id}: a pending entry must say what it is pending on")
        float(self.printed)


@lru_cache(maxsize=1)
def load() -> dict[str, PaperNumber]:
    """All registry entries by id, validated."""
    text = resources.files("wheelset.data").joinpath("paper_values.toml").read_text(encoding="utf-8")
    entries: dict[str, PaperNumber] = {}
    for row in tomllib.loads(text)["number"]:
        number = PaperNumber(**row)
        number.validate()
        if number.id in entries:
            raise ValueError(f"duplicate registry id {number.id!r}")
        entries[number.id] = number
    return entries


@dataclass(frozen=True)
class CheckResult:
    number: PaperNumber
    ours: float

    @property
    def difference(self) -> float:
        return self.ours - self.number.value

    @property
    def relative_difference(self) -> float:
        return self.difference / self.number.value if self.number.value else math.inf

    @property
    def within_tolerance(self) -> bool:
        if self.number.comparison == "at_most":
            return self.difference <= self.number.tolerance
        return abs(self.difference) <= self.number.tolerance

    @property
    def in_last_digits(self) -> float:
        """The difference in units of the last printed digit."""
        return self.difference / (2 * self.number.tolerance)


def format_last_digits(units: float) -> str:
    """A difference in units of the last printed digit, capped where the count stops meaning anything."""
    if not math.isfinite(units):
        return "—"
    if abs(units) >= 1e6:
        return ("+" if units > 0 else "−") + "≫10⁶"
    return f"{units:+.2f}" if abs(units) < 100 else f"{units:+.3g}"


def check(number_id: str, ours: float) -> CheckResult:
    """Compare ``ours`` with the paper and with our recorded value; raise ``RegistryMismatch`` on contradiction."""
    result = compare_with_paper(number_id, ours)
    try:
        regression.check(number_id, ours)
    except regression.RegressionMismatch as err:
        raise RegistryMismatch(str(err)) from None
    return result


def compare_with_paper(number_id: str, ours: float) -> CheckResult:
    """Compare ``ours`` with the paper alone; raise ``RegistryMismatch`` where it contradicts the status."""
    number = load()[number_id]
    result = CheckResult(number, float(ours))
    if not math.isfinite(result.ours):
        raise RegistryMismatch(f"{number_id}: computed value is {ours}")
    if number.status == "reproduced" and not result.within_tolerance:
        raise RegistryMismatch(
            f"{number_id}: paper {number.printed}, ours {result.ours:.12g}, difference {result.difference:.3g} "
            f"exceeds the printed-digit tolerance {number.tolerance:.1g}")
    if number.status == "refuted" and result.within_tolerance:
        raise RegistryMismatch(f"{number_id}: the claim now holds (ours {result.ours:.6g}); it is no longer refuted")
    if number.status == "differs":
        if result.within_tolerance:
            raise RegistryMismatch(f"{number_id}: now within tolerance; mark it reproduced in the registry")
        if abs(result.relative_difference) > number.bound:
            raise RegistryMismatch(
                f"{number_id}: relative difference {result.relative_difference:.3g} is larger than the "
                f"{number.bound:.3g} that explanation {number.explanation!r} accounts for")
    if number.status in ("pending", "unavailable", "benchmark"):
        raise RegistryMismatch(f"{number_id}: status is {number.status}; update the registry before checking it")
    return result


@dataclass(frozen=True)
class Category:
    """A group of the reproduction report, with the rule that decides membership."""

    title: str
    rule: str
    members: object
    """PaperNumber → bool."""


CATEGORIES = (
    Category("Dynamical predictions reproduced to their printed digits",
             "computed from the model's dynamics (a speed, coefficient, amplitude or period of a Hopf point, a cycle "
             "or a codimension-2 point, or a count of cycles), not an input of Table 1, and within half a unit of "
             "the paper's last printed digit",
             lambda n: n.basis == "dynamics" and n.role == "check" and n.status == "reproduced"),
    Category("Dynamical predictions that differ",
             "computed from the model's dynamics, not an input, and outside half a unit of the last printed digit; "
             "each links its reason, and the registry bounds it a few times the difference reached",
             lambda n: n.basis == "dynamics" and n.role == "check" and n.status == "differs"),
    Category("Claims refuted",
             "a statement of the paper that the book's computation contradicts; the evidence is linked",
             lambda n: n.status == "refuted"),
    Category("Arithmetic on printed numbers",
             "follows from other numbers the paper prints by arithmetic alone, without the model (e.g. λ(0) as the "
             "sum of a conicity's amplitudes at y = 0)",
             lambda n: n.basis == "arithmetic"),
    Category("Inputs of the stand-in for Table 1",
             "used to fit (the reconstruction) or calibrate the stand-in for the lost Table 1, so they agree by "
             "construction, to the floor of the fit",
             lambda n: n.role == "calibration"),
    Category("True by construction",
             "placed by the computation itself (a detector puts the multiplier at ±1): it cannot fail",
             lambda n: n.role == "construction"),
    Category("MATCONT's timings",
             "elapsed times of MATCONT on unknown 2022 hardware: compared, as indications across machines, on the "
             "Performance page",
             lambda n: n.status == "benchmark"),
    Category("Not reproducible",
             "statistics of measured data the paper does not publish",
             lambda n: n.status == "unavailable"),
    Category("Pending", "not yet computed, with what it waits for", lambda n: n.status == "pending"),
)
"""The report's categories, in order; every registry number belongs to exactly one (a test checks it)."""


def category_of(number: PaperNumber) -> Category:
    """The one category of ``CATEGORIES`` that ``number`` belongs to."""
    (found,) = [c for c in CATEGORIES if c.members(number)]
    return found
