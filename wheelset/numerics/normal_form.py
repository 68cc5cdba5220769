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


class NotSimpleHopfError(ValueError):
    """The linearisation is not that of a simple Hopf point."""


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
