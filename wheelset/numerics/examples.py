"""Vector fields whose bifurcations are known in closed form: the test systems of the numerics and the book.

* ``stuart_landau``: the Hopf normal form, c1 = −2(c3 + iμ) in MATCONT's normalisation.
* ``exact_fold``: ẋ = xg − yω, ẏ = yg + xω with g = μ + 2ρ − ρ², ω = 1 + k(ρ − 1), ρ = x² + y²: a fold of
  cycles at μ = −1, r = 1, T = 2π, with LPC coefficient b = 2/k.
* ``exact_cusp``: the same rotation with g = β1 + β2ρ + (3/2)ρ² − ρ³, ω = 1 + k(ρ − ½): a curve of folds of
  cycles (g = g_ρ = 0) with a cusp at (β1, β2) = (1/8, −3/4), ρ = ½, T = 2π, CPC coefficient c = −1/k²
  (derived in ``tests/test_codim2.py``).
* ``planar_hopf``: ẋ = rx − ωy + f(x, y), ẏ = ωx + ry + g(x, y) with quadratic and cubic f, g: the Hopf point
  at r = 0 has, by Guckenheimer & Holmes's formula (their eq. 3.4.11, derived by hand, independently of the
  general normal-form formula), a = [f_xxx + f_xyy + g_xxy + g_yyy]/16 + [f_xy(f_xx + f_yy) − g_xy(g_xx + g_yy)
  − f_xx g_xx + f_yy g_yy]/(16ω), the coefficient of ṙ = a r³ in polar coordinates, and MATCONT's Re c1 = 2a.
* ``half_twist``: around the unit circle of (x, y), a plane that turns by half a revolution per revolution,
  growing at ``rate`` with a cubic term ``c``: the multiplier −e^{2π·rate}; rate = μ gives a flip at μ = 0 whose
  map coefficient is c_map = −2πc and whose normal form (∫₀¹|v|²dτ = 1) has c itself.
"""
from __future__ import annotations

import sympy as sp

from .field import SymbolicVectorField

x, y, z = sp.symbols("x y z")


def stuart_landau(c3: float, mu: float, nu: float) -> SymbolicVectorField:
    """ẋ = rx − νy − ρ(c3x − μy), ẏ = ry + νx − ρ(c3y + μx); parameter r, Hopf at r = 0."""
    r = sp.Symbol("r")
    rho = x ** 2 + y ** 2
    return SymbolicVectorField([r * x - nu * y - rho * (c3 * x - mu * y), r * y + nu * x - rho * (c3 * y + mu * x)],
                               (x, y), (r,))


def exact_fold(k: float = 0.5) -> SymbolicVectorField:
    """The planar fold of cycles above; parameter μ."""
    mu = sp.Symbol("mu")
    rho = x ** 2 + y ** 2
    g, omega = mu + 2 * rho - rho ** 2, 1 + k * (rho - 1)
    return SymbolicVectorField([x * g - y * omega, y * g + x * omega], (x, y), (mu,))


def exact_cusp(k: float = 0.5) -> SymbolicVectorField:
    """The cusp of cycles above; parameters (β1, β2)."""
    beta1, beta2 = sp.symbols("beta1 beta2")
    rho = x ** 2 + y ** 2
    g, omega = beta1 + beta2 * rho + sp.Rational(3, 2) * rho ** 2 - rho ** 3, 1 + k * (rho - sp.Rational(1, 2))
    return SymbolicVectorField([x * g - y * omega, y * g + x * omega], (x, y), (beta1, beta2))


def half_twist(rate, c: float, parameters) -> SymbolicVectorField:
    """The half-twisting plane in (X, Y, Z) around the unit circle: u̇ = rate·u + cu³, ẇ = −w, θ̇ = 1 in the
    turning frame, written with cos θ, sin θ only (smooth away from the axis)."""
    X, Y, Z = sp.symbols("X Y Z")
    rho = sp.sqrt(X ** 2 + Y ** 2)
    C, S = X / rho, Y / rho
    a, b = rho - 1, Z
    cos2, sin2, sincos = (1 + C) / 2, (1 - C) / 2, S / 2
    u_cos, u_sin = a * cos2 + b * sincos, a * sincos + b * sin2
    w_sin, w_cos = -a * sin2 + b * sincos, -a * sincos + b * cos2
    u2 = a ** 2 * cos2 + 2 * a * b * sincos + b ** 2 * sin2
    adot = (rate + c * u2) * u_cos + w_sin - b / 2
    bdot = (rate + c * u2) * u_sin - w_cos + a / 2
    return SymbolicVectorField([adot * C - (1 + a) * S, adot * S + (1 + a) * C, bdot], (X, Y, Z), tuple(parameters))


def exact_flip(c: float = 0.7) -> SymbolicVectorField:
    """``half_twist`` with rate μ: a flip of cycles at μ = 0, T = 2π."""
    mu = sp.Symbol("mu")
    return half_twist(mu, c, (mu,))


MONOMIALS = (x ** 2, x * y, y ** 2, x ** 3, x ** 2 * y, x * y ** 2, y ** 3)
"""The terms of f and g in ``planar_hopf``, in the order of their coefficients."""


def planar_hopf(omega: float, f_coefficients, g_coefficients) -> tuple[SymbolicVectorField, float]:
    """The planar system above and its a (so Re c1 = 2a in MATCONT's normalisation); parameter r."""
    r = sp.Symbol("r")
    f = sum(sp.nsimplify(c) * m for c, m in zip(f_coefficients, MONOMIALS))
    g = sum(sp.nsimplify(c) * m for c, m in zip(g_coefficients, MONOMIALS))

    def d(expression, *variables):
        return float(sp.diff(expression, *variables).subs({x: 0, y: 0}))

    a = ((d(f, x, x, x) + d(f, x, y, y) + d(g, x, x, y) + d(g, y, y, y)) / 16
         + (d(f, x, y) * (d(f, x, x) + d(f, y, y)) - d(g, x, y) * (d(g, x, x) + d(g, y, y))
            - d(f, x, x) * d(g, x, x) + d(f, y, y) * d(g, y, y)) / (16 * omega))
    field = SymbolicVectorField([r * x - omega * y + f, omega * x + r * y + g], (x, y), (r,))
    return field, a
