"""The kinds of special point, as types: ``Kind.LPC`` rather than the string ``"LPC"``.

Each member's ``label`` is what tables and plots print (MATCONT's abbreviations, plus SBP for a
symmetry-breaking pitchfork); the registry of the paper's numbers keeps its own string ids.
"""
from __future__ import annotations

from enum import Enum

__all__ = ["Kind"]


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
    UZ = ("UZ", "a user-chosen value of a free parameter (AUTO's UZR)")

    def __init__(self, label: str, description: str):
        self.label = label
        self.description = description

    def __str__(self) -> str:
        return self.label

    def __repr__(self) -> str:
        return f"Kind.{self.name}"
