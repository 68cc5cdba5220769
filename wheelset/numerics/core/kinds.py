"""The kinds of special point, as types: ``Kind.LPC`` rather than the string ``"LPC"``.

Each member's ``label`` is what tables and plots print (MATCONT's abbreviations, plus SBP for a
symmetry-breaking pitchfork); the registry of the paper's numbers keeps its own string ids.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

__all__ = ["Kind", "UserKind", "is_kind"]


class Kind(Enum):
    """A kind of special point along a curve."""

    LP = ("LP", "fold (limit point) of equilibria")
    H = ("H", "Hopf point of an equilibrium")
    LPC = ("LPC", "fold (limit point) of cycles")
    PD = ("PD", "period doubling (flip) of cycles: a multiplier −1")
    NS = ("NS", "Neimark–Sacker (torus) bifurcation of cycles: a pair e^{±iθ}")
    BP = ("BP", "branch point: two branches cross")
    SBP = ("SBP", "symmetry-breaking pitchfork of symmetric cycles: H has an eigenvalue −1")
    CPC = ("CPC", "cusp of cycles: the fold coefficient vanishes on a fold curve")
    LPPD = ("LPPD", "fold–flip: multipliers +1 and −1 at once")
    GPD = ("GPD", "generalised flip: the flip coefficient vanishes on a flip curve")
    R1 = ("R1", "1:1 resonance: the multiplier 1 triple")
    R2 = ("R2", "1:2 resonance: the multiplier −1 double")
    LPNS = ("LPNS", "fold–Neimark–Sacker")
    PDNS = ("PDNS", "flip–Neimark–Sacker")
    TP = ("TP", "turning point of a curve in one of its parameters")
    GH = ("GH", "generalised Hopf (Bautin) point: the first Lyapunov coefficient vanishes")
    BT = ("BT", "Bogdanov–Takens point: a double zero eigenvalue of an equilibrium")
    CP = ("CP", "cusp of equilibria: the fold coefficient vanishes on a fold curve")
    ZH = ("ZH", "fold–Hopf (zero–Hopf) point: a zero eigenvalue and a pair ±iω")
    HH = ("HH", "double Hopf point: two pairs of eigenvalues on the imaginary axis")
    UZ = ("UZ", "a user-chosen value of a free parameter (AUTO's UZR)")

    def __init__(self, label: str, description: str):
        self.label = label
        self.description = description

    def __str__(self) -> str:
        return self.label

    def __repr__(self) -> str:
        return f"Kind.{self.name}"


@dataclass(frozen=True)
class UserKind:
    """A kind of special point a user's event brings (``Kind`` lists the library's): ``UserKind("ZC", "a zero
    crossing of x")``; compared by its label."""

    label: str
    description: str = field(default="", compare=False)

    def __post_init__(self):
        if not isinstance(self.label, str) or not self.label:
            raise ValueError(f"a kind's label must be a non-empty string, got {self.label!r}")
        if self.label in Kind.__members__:
            raise ValueError(f"{self.label!r} is the library's Kind.{self.label}: use that")

    def __str__(self) -> str:
        return self.label


def is_kind(kind) -> bool:
    """True for a ``Kind`` or a ``UserKind``."""
    return isinstance(kind, (Kind, UserKind))
