"""The paper's formulas exactly as printed (as they read in our copy), for comparison.

Nothing in the library computes with these; chapter 3 and the Errata page
compare them with the derivations of ``symbolic`` and the numerics of
``normal_form``.  Where our copy is a text extraction that may have garbled a
formula, the docstring says so; such places are not counted as the paper's
misprints.
"""
from __future__ import annotations

import numpy as np
import sympy as sp

from .numerics.equilibria.normal_form import critical_eigenvectors
from .symbolic import a1, a2, a3, a4, a5, a6, a7, l0, l1, l2, v, w

CHARACTERISTIC_COEFFICIENTS = (
    sp.Integer(1),
    (a3 + a7) / v,
    (a2 - a6) * l0 + a1 + a5 + a3 * a7 / v ** 2,
    ((a2 * a7 - a3 * a6) * l0 + a1 * a7 + a3 * a5) / v,
    -a2 * a6 * l0 ** 2 + (a2 * a5 - a1 * a6 + a3 * a4) * l0 + a1 * a5,
)
"""Eq.(5): c0 .. c4."""

_D = (((a2 + a6) ** 2 * l0 ** 2 + 2 * l0 * ((a2 + a6) * (a1 - a5) - a3 * a4) + (a1 - a5) ** 2) * a7
      - l0 * a3 ** 2 * a4 - a4 * l0 * a7 ** 2)
_N = ((a5 - a6 * l0) * a3 + a7 * (a2 * l0 + a1)) * (a3 + a7) * a7 * a3

DELTA3 = (_D * a3 * v ** 2 + _N) / v ** 4
"""Eq.(7), with its brackets balanced as the grouping of the printed terms requires."""

BIFURCATION_SPEED_SQUARED = -_N / (_D * a3)
"""Eq.(8), squared."""

OMEGA0_SQUARED = ((a5 - l0 * a6) * a3 + (a1 + l0 * a2) * a7) / (a3 + a7)
"""ω0² below eq.(8)."""


def quadratic_form(xi, eta) -> sp.Matrix:
    """Eq.(13)."""
    return sp.Matrix([0, -2 * a2 * xi[0] * eta[0] * l1, 0,
                      (-2 * a4 * xi[0] * eta[0] + a6 * (xi[0] * eta[2] + xi[2] * eta[0])) * l1])


def cubic_form(xi, eta, zeta) -> sp.Matrix:
    """Eq.(14) as printed: five components, −3a2 in the third, nothing from ẋ4."""
    return sp.Matrix([0, 0, -3 * a2 * xi[0] * eta[0] * zeta[0] * l2, 0, 0])


Q0 = sp.Matrix([sp.I * w, sp.I * w, (l0 * a2 - w ** 2 + a1) / a3 ** 3 + sp.I * w / v,
                -w ** 2 / v + sp.I * w * (l0 * a2 - w ** 2 + a1) / a3])
"""Eq.(15) as our copy reads (first component iω0, a3³ in the third)."""

P0_FIRST = (-l0 * a6 - w ** 2 + a5) / v - a7 * w ** 2 / (v * a3) + sp.I * w * ((l0 * a6 + w ** 2 - a5) / a3 - a7 / v ** 2)
"""The first component of eq.(16), the only one our copy renders legibly, and the third."""
P0_THIRD = a7 / v - sp.I * w


def first_lyapunov_eq25(q0, p0, lam2: float, a, omega: float) -> float:
    """Eq.(25) as printed: (1/2ω0) λ''(0) Re[(1/k̄)(−3a2 p̄2 − 3a4 + a6(q̄3 + 2q3))], k = ⟨p0, q0⟩."""
    k = np.vdot(p0, q0)
    bracket = -3 * a[1] * np.conj(p0[1]) - 3 * a[3] + a[5] * (np.conj(q0[2]) + 2 * q0[2])
    return float(lam2 * (bracket / np.conj(k)).real / (2 * omega))


def c1_eq20_as_printed(A, B, C) -> complex:
    """Eq.(20) with the ½ on the C-term only, as its line breaks print it.

    Kuznetsov's formula (and eq.21) has ½⟨p, C − 2B(q, A⁻¹B(q,q̄)) + B(q̄, (2iω − A)⁻¹B(q,q))⟩.
    The two agree when B = 0 (§4) but not for eq.(27), whose λ'(0) ≠ 0.
    """
    A = np.asarray(A, dtype=float)
    omega, q, p = critical_eigenvectors(A)
    qbar = np.conj(q)
    n = A.shape[0]
    return complex(0.5 * np.vdot(p, C(q, q, qbar))
                   - 2 * np.vdot(p, B(q, np.linalg.solve(A, B(q, qbar))))
                   + np.vdot(p, B(qbar, np.linalg.solve(2j * omega * np.eye(n) - A, B(q, q)))))


def eq25_bracket(q3, p2):
    """The bracket of eq.(25) as printed, λ''(0)(−3a2 p̄2 − 3a4 + a6(q̄3 + 2q3)), before the 1/k̄."""
    return l2 * (-3 * a2 * sp.conjugate(p2) - 3 * a4 + a6 * (sp.conjugate(q3) + 2 * q3))
