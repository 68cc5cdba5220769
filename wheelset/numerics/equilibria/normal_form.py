"""The first Lyapunov coefficient of a Hopf point, for any smooth system.

Implements eqs.(17)-(21) of the paper (Kuznetsov, *Elements of Applied
Bifurcation Theory*, 3rd ed., eq.(3.20) and §8.7): at a simple Hopf point the
restriction of ``x' = A x + B(x, x)/2 + C(x, x, x)/6 + ...`` to the centre
manifold has the normal form ``z' = i ω z + c1 z|z|^2 + O(|z|^4)`` with

    c1 = ½ ⟨p, C(q,q,q̄) + B(q̄, h20) + 2 B(q, h11)⟩,
    h20 = (2iω I − A)⁻¹ B(q, q),   h11 = −A⁻¹ B(q, q̄),

where ``A q = iω q``, ``Aᵀ p = −iω p`` and ``⟨p, q⟩ = p̄ᵀ q = 1``.

Conventions (the paper's numbers depend on them):

* ``c1`` scales with ``|q|²``, so a normalisation of ``q`` must be fixed.  As
  in MATCONT (``nf_H.m``) we take ``⟨q, q⟩ = 1``.
* MATCONT prints ``Re c1`` and calls it the "first Lyapunov coefficient"
  (``HopfNormalForm.lyapunov``).  Kuznetsov's textbook ``l1 = Re c1 / ω``
  (``HopfNormalForm.lyapunov_kuznetsov``), which is what the paper's eq.(21)
  writes; the paper's printed values are MATCONT's.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from ..core.errors import NotSimpleHopfError


__all__ = ["HopfNormalForm", "critical_eigenvectors", "first_lyapunov_coefficient", "second_lyapunov_coefficient"]


@dataclass(frozen=True)
class HopfNormalForm:
    """Normal-form data of a simple Hopf point.

    ``q`` is normalised to ``⟨q, q⟩ = 1`` and ``p`` to ``⟨p, q⟩ = 1``.
    """

    omega: float
    c1: complex
    q: np.ndarray
    p: np.ndarray

    @property
    def lyapunov(self) -> float:
        """MATCONT's first Lyapunov coefficient, ``Re c1`` (no 1/ω)."""
        return float(self.c1.real)

    @property
    def lyapunov_kuznetsov(self) -> float:
        """Kuznetsov's textbook first Lyapunov coefficient ``l1 = Re c1 / ω``."""
        return float(self.c1.real / self.omega)


def critical_eigenvectors(A: np.ndarray, rtol: float = 1e-6):
    """Return ``(ω, q, p)`` of the simple imaginary pair ``±iω`` of ``A``.

    ``q`` and ``p`` are normalised as in MATCONT.  Raises
    ``NotSimpleHopfError`` when there is no such pair, when it is not simple,
    when another eigenvalue is also critical (e.g. a zero eigenvalue, or a
    second imaginary pair), so that the Hopf formula would not apply.
    """
    A = np.asarray(A, dtype=float)
    eigenvalues = np.linalg.eigvals(A)
    scale = max(1.0, float(np.max(np.abs(eigenvalues))))
    critical = eigenvalues[np.abs(eigenvalues.real) <= rtol * scale]
    upper = critical[critical.imag > rtol * scale]
    if len(upper) == 0:
        nearest = eigenvalues[np.argmin(np.abs(eigenvalues.real))]
        raise NotSimpleHopfError(
            f"no eigenvalue pair on the imaginary axis (nearest eigenvalue {nearest:.6g}, "
            f"tolerance |Re| <= {rtol * scale:.3g}); not a Hopf point")
    if len(critical) != 2 or len(upper) != 1:
        raise NotSimpleHopfError(
            f"critical eigenvalues {np.sort_complex(critical)} are not one simple pair ±iω: "
            "a Hopf point with a zero eigenvalue, a double pair or two pairs is degenerate "
            "(codimension two) and the first Lyapunov coefficient does not decide it")
    omega = float(upper[0].imag)

    n = A.shape[0]
    q = _null_vector(A - 1j * omega * np.eye(n))
    q = q / np.linalg.norm(q)
    p = _null_vector(A.T + 1j * omega * np.eye(n))
    pq = np.vdot(p, q)
    if abs(pq) < 1e-12:
        raise NotSimpleHopfError("⟨p, q⟩ = 0: the imaginary eigenvalue is not semisimple")
    p = p / np.conj(pq)
    return omega, q, p


def _null_vector(M: np.ndarray) -> np.ndarray:
    """The right singular vector of the smallest singular value of ``M``."""
    _, _, vh = np.linalg.svd(M)
    return np.conj(vh[-1])


def first_lyapunov_coefficient(A: np.ndarray,
                               B: Callable[[np.ndarray, np.ndarray], np.ndarray],
                               C: Callable[[np.ndarray, np.ndarray, np.ndarray], np.ndarray],
                               rtol: float = 1e-6) -> HopfNormalForm:
    """Normal form ``c1`` of a Hopf point from ``A = f_x`` and the forms ``B``, ``C``.

    ``B(u, v)`` and ``C(u, v, w)`` are the multilinear forms of eqs.(11)-(12),
    evaluated at the equilibrium; they must accept complex vectors.
    """
    A = np.asarray(A, dtype=float)
    omega, q, p = critical_eigenvectors(A, rtol)
    n = A.shape[0]
    qbar = np.conj(q)
    h20 = np.linalg.solve(2j * omega * np.eye(n) - A, B(q, q))
    h11 = -np.linalg.solve(A, B(q, qbar))
    c1 = 0.5 * np.vdot(p, C(q, q, qbar) + B(qbar, h20) + 2.0 * B(q, h11))
    return HopfNormalForm(omega=omega, c1=complex(c1), q=q, p=p)


def second_lyapunov_coefficient(A: np.ndarray, B, C, D, E, rtol: float = 1e-6) -> float:
    """MATCONT's second Lyapunov coefficient ``l2 = Re G32 / 12`` at a generalised Hopf (Bautin) point.

    Kuznetsov, SIAM J. Numer. Anal. 36 (1999), and MATCONT's ``nf_GH``: with
    ``q, p`` normalised as above and ``B .. E`` the 2nd–5th derivative forms::

        h20 = (2iω − A)⁻¹ B(q,q),  h11 = −A⁻¹ B(q,q̄),
        h30 = (3iω − A)⁻¹ [C(q,q,q) + 3B(q,h20)],
        h̃21 = C(q,q,q̄) + B(q̄,h20) + 2B(q,h11),  G21 = ⟨p, h̃21⟩,
        (iω − A) h21 = h̃21 − G21 q  with ⟨p, h21⟩ = 0,
        h31 = (2iω − A)⁻¹ [D(q,q,q,q̄) + 3C(q,q,h11) + 3C(q,q̄,h20) + 3B(h20,h11) + B(q̄,h30)
                          + 3B(q,h21) − 3 G21 h20],
        h22 = −A⁻¹ [D(q,q,q̄,q̄) + 4C(q,q̄,h11) + C(q̄,q̄,h20) + C(q,q,h̄20) + 2B(h11,h11)
                    + 2B(q,h̄21) + 2B(q̄,h21) + B(h̄20,h20)],
        G32 = ⟨p, E(q,q,q,q̄,q̄) + D(q,q,q,h̄20) + 3D(q,q̄,q̄,h20) + 6D(q,q,q̄,h11) + C(q̄,q̄,h30)
                  + 3C(q,q,h̄21) + 6C(q,q̄,h21) + 3C(q,h̄20,h20) + 6C(q,h11,h11) + 6C(q̄,h20,h11)
                  + 2B(q̄,h31) + 3B(q,h22) + B(h̄20,h30) + 3B(h̄21,h20) + 6B(h11,h21)⟩.

    At a GH point Re G21 = 0, so the term −4 Re(G21) h11 of h22 is left out
    (as MATCONT does).  The normal form ``ż = iωz + c1 z|z|² + c2 z|z|⁴`` has
    ``c2 = G32/12``; like ``lyapunov``, no 1/ω (Kuznetsov's textbook l2 is this / ω).
    """
    A = np.asarray(A, dtype=float)
    omega, q, p = critical_eigenvectors(A, rtol)
    n = A.shape[0]
    I = np.eye(n)
    qb = np.conj(q)
    h20 = np.linalg.solve(2j * omega * I - A, B(q, q))
    h11 = -np.linalg.solve(A, B(q, qb))
    h30 = np.linalg.solve(3j * omega * I - A, C(q, q, q) + 3 * B(q, h20))
    h21_tilde = C(q, q, qb) + B(qb, h20) + 2 * B(q, h11)
    G21 = np.vdot(p, h21_tilde)
    bordered = np.block([[1j * omega * I - A, q[:, None]], [np.conj(p)[None, :], np.zeros((1, 1))]])
    h21 = np.linalg.solve(bordered, np.concatenate([h21_tilde - G21 * q, [0.0]]))[:n]
    h20b, h21b = np.conj(h20), np.conj(h21)
    h31 = np.linalg.solve(2j * omega * I - A, D(q, q, q, qb) + 3 * C(q, q, h11) + 3 * C(q, qb, h20)
                          + 3 * B(h20, h11) + B(qb, h30) + 3 * B(q, h21) - 3 * G21 * h20)
    h22 = -np.linalg.solve(A, D(q, q, qb, qb) + 4 * C(q, qb, h11) + C(qb, qb, h20) + C(q, q, h20b)
                           + 2 * B(h11, h11) + 2 * B(q, h21b) + 2 * B(qb, h21) + B(h20b, h20))
    G32 = np.vdot(p, E(q, q, q, qb, qb) + D(q, q, q, h20b) + 3 * D(q, qb, qb, h20) + 6 * D(q, q, qb, h11)
                  + C(qb, qb, h30) + 3 * C(q, q, h21b) + 6 * C(q, qb, h21) + 3 * C(q, h20b, h20)
                  + 6 * C(q, h11, h11) + 6 * C(qb, h20, h11) + 2 * B(qb, h31) + 3 * B(q, h22)
                  + B(h20b, h30) + 3 * B(h21b, h20) + 6 * B(h11, h21))
    return float((G32 / 12).real)
