"""The registry of every number the paper reports (``data/paper_values.toml``).

Each entry records where the number is printed, its units, its printed digits
(from which the tolerance follows: half a unit of the last printed digit), its
*role* (independent check, or calibration input of the Table 1
reconstruction) and its *status* (reproduced, differs, pending, ...).

``check(id, ours)`` compares a computed value with the paper and raises
``RegistryMismatch`` whenever the computation contradicts the status:

* ``reproduced``: ``|ours − paper| ≤ tolerance``;
* ``differs``: ``|ours − paper| > tolerance`` (else the registry is stale and
  should say reproduced) and the relative difference is at most ``bound``,
  the size the linked explanation accounts for.
"""
from __future__ import annotations

import math
import tomllib
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

ROLES = ("check", "calibration", "reference", "unavailable")
STATUSES = ("reproduced", "differs", "pending", "unavailable", "benchmark")

EXPLANATIONS = {
    "raw-data": ("The measured conicity data behind the fits are not published.", "errata", "errata-raw-data"),
    "b4-label": ("§4.2 pairs λ_B4 with the speed Table 2 gives to λ_B1; we compute λ_B1.", "errata", "errata-b4-label"),
    "lambda0-digits": ("The printed λ(0) differ from the printed formulas in the 10th decimal.", "errata", "errata-lambda0-digits"),
    "s51-branch": ("Table 1 is reconstructed (r0 = 0.46 m, not fitted to §5): LPC1, LPC2 and PD1 agree to 3e-6, 6e-5 "
                   "and 2e-6 in speed, the fold coefficients to 2e-4 and 3e-3, not to every printed digit.", "errata",
                   "errata-s51-branch"),
    "s51-pd2": ("On our branch PD2 comes at 144.21 km/h, just before a third fold of cycles (144.49 km/h) that the "
                "paper does not report; we cannot tell which of the two differs.", "errata", "errata-s51-branch"),
    "pd-normalisation": ("MATCONT's printed PD coefficient carries a factor set by its mesh (nf_PD.m scales the discrete "
                         "adjoint by its 1-norm); only the sign is comparable, and it agrees.", "05_cycles",
                         "cycles-coefficients"),
    "table2-digits": ("No parameter set fits all of Table 2 to its last digit; ours is a reconstruction.",
                      "errata", "errata-table2-digits"),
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
    explanation: str | None = None
    bound: float | None = None
    pending_on: str | None = None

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
        if self.status == "differs" and (self.explanation not in EXPLANATIONS or self.bound is None):
            raise ValueError(f"{self.id}: a 'differs' entry needs a known explanation and a bound")
        if self.explanation is not None and self.explanation not in EXPLANATIONS:
            raise ValueError(f"{self.id}: unknown explanation {self.explanation!r}")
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
        return abs(self.difference) <= self.number.tolerance

    @property
    def in_last_digits(self) -> float:
        """The difference in units of the last printed digit."""
        return self.difference / (2 * self.number.tolerance)


def check(number_id: str, ours: float) -> CheckResult:
    """Compare ``ours`` with the paper; raise ``RegistryMismatch`` on contradiction."""
    number = load()[number_id]
    result = CheckResult(number, float(ours))
    if not math.isfinite(result.ours):
        raise RegistryMismatch(f"{number_id}: computed value is {ours}")
    if number.status == "reproduced" and not result.within_tolerance:
        raise RegistryMismatch(
            f"{number_id}: paper {number.printed}, ours {result.ours:.12g}, difference {result.difference:.3g} "
            f"exceeds the printed-digit tolerance {number.tolerance:.1g}")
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
