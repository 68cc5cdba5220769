"""Closed forms of §3–§4.2: eqs.(5), (7), (8), ω0, (15), (16), (22) and (25); Klingel's frequency and how far the
Hopf frequency lies from it; the divergence of the field; and the offset equilibrium of a rolling-radius difference.

Everything here is a function of the coefficients ``a = (a1..a7)`` of eq.(4),
``λ0 = λ(0)`` and, where needed, the speed ``v`` (m/s).  These formulas are
*checked against*, not used by, the generic numerics: ``model.hopf()`` finds
the Hopf point from eigenvalues and its coefficient from the general formula
of ``normal_form``; tests and chapter 3 compare both.

Eqs.(15)–(16) are given here as derived (and as the book shows, as they
must read): ``q0 = (1, iω, ·, ·)`` and ``p0 = (·, ·, a7/v − iω, 1)``.
"""
from __future__ import annotations

import math

import numpy as np


def jacobian_at_origin(a, lam0: float, speed: float) -> np.ndarray:
    """A0 of eq.(4)."""
    a1, a2, a3, a4, a5, a6, a7 = a
    v = speed
    return np.array([[0.0, 1.0, 0.0, 0.0],
                     [-a1 - a2 * lam0, -a3 / v, a3, 0.0],
                     [0.0, 0.0, 0.0, 1.0],
                     [-a4 * lam0, 0.0, -a5 + a6 * lam0, -a7 / v]])


def klingel_frequency(a, lam0: float, speed: float) -> float:
    """Klingel's kinematic frequency at ``speed``: ω_K = v √(λ0/(r0 b)) = v √(λ0 a4/a7), since a4/a7 = 1/(r0 b)."""
    return speed * math.sqrt(lam0 * a[3] / a[6])


def suspension_frequencies(a, lam0: float) -> tuple[float, float]:
    """``(ω_y², ω_ψ²) = (a1 + a2λ0, a5 − a6λ0)`` (1/s²): the squared natural frequencies of the lateral and the yaw
    suspension, the gravitational stiffness included."""
    a1, a2, a3, a4, a5, a6, a7 = a
    return a1 + a2 * lam0, a5 - a6 * lam0


def klingel_gap(a, lam0: float, speed: float) -> float:
    """ω_K² − ω0² at the Hopf speed ``speed``, exactly: v_b² (ω_y² − ω_ψ²)² / (a3 + a7)².

    Here ω_y², ω_ψ² are the squared natural frequencies of the lateral and the yaw suspension
    (``suspension_frequencies``), and ω0² = (ω_ψ² a3 + ω_y² a7)/(a3 + a7) is their mean weighted by
    the creep coefficients (``hopf_frequency``): the suspension sets the frequency of hunting, the speed having
    dropped out.
    From P(iω0) = 0: the imaginary part gives that ω0²; the real part, c4 = ω0²(c2 − ω0²) with
    c4 = ω_y²ω_ψ² + a3a4λ0 and c2 − ω0² = (ω_y² a3 + ω_ψ² a7)/(a3 + a7) + a3a7/v², gives
    a3a4λ0 = ω0² a3a7/v² + a3a7(ω_y² − ω_ψ²)²/(a3 + a7)², and dividing by a3a7/v² this identity.  So v_b is where
    Klingel's frequency, which grows with the speed, has reached the suspension's, and passed it by this much: not at
    all when ω_y = ω_ψ.
    """
    lateral, yaw = suspension_frequencies(a, lam0)
    return speed ** 2 * (lateral - yaw) ** 2 / (a[2] + a[6]) ** 2


def divergence(a, speed: float) -> float:
    """The divergence tr f_x of eq.(3) and eq.(26) at every state: −(a3 + a7)/v, the creep damping alone.

    The speed enters ẋ2 and ẋ4 only through −a3x2/v and −a7x4/v; λ(x1), F_T(x1) and a rolling-radius difference
    multiply x1 and x3, off the diagonal of f_x.  So the Lyapunov exponents of any trajectory sum to it
    (Liouville's formula), and it is −c1 of eq.(5).
    """
    return -(a[2] + a[6]) / speed


def offset_equilibrium(a, lam0: float, radius_difference: float) -> tuple[float, float]:
    """(y, ψ) of the equilibrium with a rolling-radius difference Δr₀ (m), for the linear conicity λ ≡ λ0.

    At rest ẋ2 = ẋ4 = 0.  The lateral equation gives a3ψ = (a1 + a2λ0)y + a2Δr₀/2, and the yaw equation
    −a4(λ0 y + Δr₀/2) − (a5 − a6λ0)ψ = 0 then

        y = −(Δr₀/2)(a4 + (a5 − a6λ0)a2/a3) / (a4λ0 + (a5 − a6λ0)(a1 + a2λ0)/a3).

    Exact without F_T for a constant λ; for any λ(y) and F_T it is the slope dy/dΔr₀ at Δr₀ = 0 (the terms
    λ'(0)y² and F_T are of second order and higher).
    """
    a1, a2, a3, a4, a5, a6, a7 = a
    yaw = a5 - a6 * lam0
    y = -(radius_difference / 2) * (a4 + yaw * a2 / a3) / (a4 * lam0 + yaw * (a1 + a2 * lam0) / a3)
    return y, ((a1 + a2 * lam0) * y + a2 * radius_difference / 2) / a3


def quadratic_form(a, lam1: float):
    """B(ξ, η) of eq.(13) at O, ``lam1 = λ'(0)``."""
    a1, a2, a3, a4, a5, a6, a7 = a

    def B(xi, eta):
        zero = 0 * xi[0] * eta[0]
        return np.array([zero,
                         -2 * a2 * lam1 * xi[0] * eta[0],
                         zero,
                         lam1 * (-2 * a4 * xi[0] * eta[0] + a6 * (xi[0] * eta[2] + xi[2] * eta[0]))])
    return B


def cubic_form(a, lam2: float, cubic: float = 0.0):
    """C(ξ, η, ζ) at O: eq.(14) as it must read (four rows, the fourth nonzero).

    ``lam2 = λ''(0)``; ``cubic = δ1/m`` adds the F_T term of eq.(26).
    """
    a1, a2, a3, a4, a5, a6, a7 = a

    def C(xi, eta, zeta):
        x111 = xi[0] * eta[0] * zeta[0]
        zero = 0 * x111
        return np.array([zero,
                         (-3 * a2 * lam2 - 6 * cubic) * x111,
                         zero,
                         lam2 * (-3 * a4 * x111 + a6 * (xi[0] * eta[0] * zeta[2] + xi[0] * eta[2] * zeta[0]
                                                       + xi[2] * eta[0] * zeta[0]))])
    return C


def characteristic_coefficients(a, lam0: float, speed: float) -> tuple[float, ...]:
    """``(c0, ..., c4)`` of the characteristic polynomial (5) of A0."""
    a1, a2, a3, a4, a5, a6, a7 = a
    v = speed
    return (1.0,
            (a3 + a7) / v,
            (a2 - a6) * lam0 + a1 + a5 + a3 * a7 / v ** 2,
            ((a2 * a7 - a3 * a6) * lam0 + a1 * a7 + a3 * a5) / v,
            -a2 * a6 * lam0 ** 2 + (a2 * a5 - a1 * a6 + a3 * a4) * lam0 + a1 * a5)


def hurwitz_delta3(a, lam0: float, speed: float) -> float:
    """The Hurwitz determinant Δ3 = c1 c2 c3 − c0 c3² − c1² c4 of eq.(7)."""
    c0, c1, c2, c3, c4 = characteristic_coefficients(a, lam0, speed)
    return c1 * c2 * c3 - c0 * c3 ** 2 - c1 ** 2 * c4


def _delta3_numerator_terms(a, lam0: float):
    """``(D, N)`` with v⁴Δ3 = D a3 v² + N, read off eq.(7)."""
    a1, a2, a3, a4, a5, a6, a7 = a
    D = (((a2 + a6) ** 2 * lam0 ** 2 + 2 * lam0 * ((a2 + a6) * (a1 - a5) - a3 * a4) + (a1 - a5) ** 2) * a7
         - lam0 * a3 ** 2 * a4 - a4 * lam0 * a7 ** 2)
    N = ((a5 - a6 * lam0) * a3 + a7 * (a2 * lam0 + a1)) * (a3 + a7) * a7 * a3
    return D, N


def bifurcation_speed(a, lam0: float) -> float:
    """The bifurcation speed v_b of eq.(8), m/s.

    Raises ``ValueError`` if the radicand is not positive: then Δ3 has no
    positive root and the equilibrium loses no stability through a Hopf point.
    """
    D, N = _delta3_numerator_terms(a, lam0)
    radicand = -N / (D * a[2])
    if not radicand > 0:
        raise ValueError(f"eq.(8) has no real speed for λ(0) = {lam0:g} (radicand {radicand:.4g})")
    return math.sqrt(radicand)


def hopf_frequency(a, lam0: float) -> float:
    """ω0 = sqrt(c3/c1) at v_b (rad/s); independent of the speed."""
    a1, a2, a3, a4, a5, a6, a7 = a
    return math.sqrt(((a5 - lam0 * a6) * a3 + (a1 + lam0 * a2) * a7) / (a3 + a7))


def hopf_eigenvectors(a, lam0: float, speed: float, omega: float):
    """``(q0, p0)`` with ``A0 q0 = iω q0``, ``A0ᵀ p0 = −iω p0`` (eqs.15–16, as derived)."""
    a1, a2, a3, a4, a5, a6, a7 = a
    v, w = speed, omega
    s = (a1 + a2 * lam0 - w ** 2) / a3
    q0 = np.array([1.0, 1j * w, s + 1j * w / v, -w ** 2 / v + 1j * w * s])
    r = (a5 - a6 * lam0 - w ** 2) / a3
    p0 = np.array([(a5 - a6 * lam0 - w ** 2) / v - a7 * w ** 2 / (v * a3) + 1j * w * (-r - a7 / v ** 2),
                   r - 1j * w * a7 / (v * a3),
                   a7 / v - 1j * w,
                   1.0])
    return q0, p0


def alpha(a, lam0: float, speed: float, omega: float, cubic: float = 0.0, lam2: float = 1.0,
          as_printed: bool = False) -> complex:
    """The bracket α of eq.(25), with ``q = q0`` of eq.(15) unnormalised.

    The paper sets ``p = p0/k`` with ``k = ⟨p0, q0⟩``, which gives
    ``⟨p, q⟩ = k/k̄``, not 1; the correct normalisation is ``p = p0/k̄``, which
    turns the printed ``1/k̄`` of eq.(25) into ``1/k``.  ``as_printed=True``
    keeps the paper's ``1/k̄`` (see the Errata page).

    Generalised to eq.(26): ``cubic = δ1/m`` adds ``−6 (δ1/m)/λ''(0)`` to the
    ``−3 a2`` of eq.(25) (pass ``lam2 = λ''(0)``); with ``cubic = 0`` it is eq.(25).
    """
    a1, a2, a3, a4, a5, a6, a7 = a
    q0, p0 = hopf_eigenvectors(a, lam0, speed, omega)
    k = np.vdot(p0, q0)
    c2 = -3 * a2 - 6 * cubic / lam2
    bracket = c2 * np.conj(p0[1]) - 3 * a4 + a6 * (np.conj(q0[2]) + 2 * q0[2])
    return bracket / (np.conj(k) if as_printed else k)


def first_lyapunov_closed_form(a, lam0: float, lam2: float, speed: float, omega: float,
                               cubic: float = 0.0) -> dict:
    """Eq.(25) evaluated four ways, to make its conventions and its misprint visible.

    Valid when λ'(0) = 0 (then B = 0 and only ⟨p, C(q,q,q̄)⟩ survives);
    ``cubic = δ1/m`` for eq.(26).  Returns a dict:

    ``matcont``          Re c1 with ⟨q,q⟩ = 1, ⟨p,q⟩ = 1: what MATCONT prints;
    ``kuznetsov``        Re c1 / ω with the same normalisation (textbook l1);
    ``eq25_as_printed``  λ''(0) Re(α) / (2ω0) exactly as printed: q = q0 and 1/k̄;
    ``eq25_normalised``  as printed (1/k̄) but with ⟨q,q⟩ = 1 and no 1/ω, i.e.
                         what the printed formula gives in MATCONT's scaling.
    """
    q0, _ = hopf_eigenvectors(a, lam0, speed, omega)
    q0_norm2 = np.vdot(q0, q0).real
    c1_real = 0.5 * lam2 * alpha(a, lam0, speed, omega, cubic, lam2).real / q0_norm2
    printed = 0.5 * lam2 * alpha(a, lam0, speed, omega, cubic, lam2, as_printed=True).real
    return {"matcont": c1_real, "kuznetsov": c1_real / omega,
            "eq25_as_printed": printed / omega, "eq25_normalised": printed / q0_norm2}
