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
  − f_xx g_xx + f_yy g_yy]/(16ω), the coefficient of ṙ = a r³ in polar coordinates, and MATCONT's Re c1 = 2a;
  ``planar_lyapunov`` applies the same formula to any planar field at a Hopf point, in the eigenbasis of its
  Jacobian (where it reads [[0, −ω], [ω, 0]]): a check of a located generalised Hopf point by a second formula.
* ``ToyHunting``: ẋ = xg − yw, ẏ = yg + xw with g = μ + ℓ1ρ + ℓ2ρ² − ρ³, w = ω + kρ, ρ = x² + y², the toy of
  the book's interlude: every cycle, fold, multiplier and period in closed form (its docstring).
* ``lorenz``: Lorenz's system ẋ = σ(y − x), ẏ = x(ρ − z) − y, ż = xy − βz, whose divergence is the constant
  −(σ + 1 + β): the sum of its Lyapunov exponents is exactly that (at σ = 10, ρ = 28, β = 8/3 the largest is
  0.9056 and the smallest −14.5723; Sprott, *Chaos and Time-Series Analysis*, 2003).
* ``Z2Pitchfork``: the unit circle of (x, y) turning at ω = 1 + μ/2, with ż = z(μ + κ(x² − y²)/2 − z²) + ε,
  equivariant under S = −I when ε = 0: a symmetry-breaking pitchfork of cycles at μ = 0; the asymmetric cycles
  by quadrature (κ = 1) or in closed form (κ = 0), and for κ = 0 the imperfect pitchfork (ε ≠ 0) in closed form.
* ``half_twist``: around the unit circle of (x, y), a plane that turns by half a revolution per revolution,
  growing at ``rate`` with a cubic term ``c`` (and a quintic ``−e u⁵``): the multiplier −e^{2π·rate}; rate = μ
  gives a flip at μ = 0 whose map coefficient is c_map = −2πc and whose normal form (``∫₀¹|v|²dτ = 1``) has c
  itself; the period-2 cycles have amplitude u with μ + cu² − eu⁴ = 0, so for c > 0 and e > 0 the flip is
  subcritical, and the period-2 cycles turn back at a fold at μ = −c²/(4e), where large stable ones begin;
* ``exact_torus``: around the same circle, a transverse plane in which z = (ρ − 1) + iZ obeys
  ``ż = (μ + iν)z + c|z|²z``: the circle is a cycle with the multipliers e^{2π(μ ± iν)}, a Neimark–Sacker (torus)
  bifurcation at μ = 0 with the angle 2πν, and for c < 0 and μ > 0 a stable invariant torus ``|z| = √(−μ/c)``, which
  cuts the section θ = 0 in a circle.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import sympy as sp
from scipy.integrate import simpson

from .field import SymbolicVectorField
from .tensors import contract

__all__ = ["MONOMIALS", "ToyHunting", "Z2Pitchfork", "exact_cusp", "exact_flip", "exact_fold", "exact_torus",
           "half_twist", "lorenz", "planar_hopf", "planar_lyapunov", "stuart_landau"]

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


def lorenz() -> SymbolicVectorField:
    """Lorenz's system above; parameters (σ, ρ, β)."""
    sigma, rho, beta = sp.symbols("sigma rho beta")
    return SymbolicVectorField([sigma * (y - x), x * (rho - z) - y, x * y - beta * z], (x, y, z), (sigma, rho, beta))


def half_twist(rate, c: float, parameters, quintic: float = 0.0) -> SymbolicVectorField:
    """The half-twisting plane in (X, Y, Z) around the unit circle: u̇ = rate·u + cu³ − e u⁵ (e = ``quintic``),
    ẇ = −w, θ̇ = 1 in the turning frame, written with cos θ, sin θ only (smooth away from the axis)."""
    X, Y, Z = sp.symbols("X Y Z")
    rho = sp.sqrt(X ** 2 + Y ** 2)
    C, S = X / rho, Y / rho
    a, b = rho - 1, Z
    cos2, sin2, sincos = (1 + C) / 2, (1 - C) / 2, S / 2
    u_cos, u_sin = a * cos2 + b * sincos, a * sincos + b * sin2
    w_sin, w_cos = -a * sin2 + b * sincos, -a * sincos + b * cos2
    u2 = a ** 2 * cos2 + 2 * a * b * sincos + b ** 2 * sin2
    growth = rate + c * u2 - sp.nsimplify(quintic) * u2 ** 2
    adot = growth * u_cos + w_sin - b / 2
    bdot = growth * u_sin - w_cos + a / 2
    return SymbolicVectorField([adot * C - (1 + a) * S, adot * S + (1 + a) * C, bdot], (X, Y, Z), tuple(parameters))


def exact_flip(c: float = 0.7, quintic: float = 0.0) -> SymbolicVectorField:
    """``half_twist`` with rate μ: a flip of cycles at μ = 0, T = 2π."""
    mu = sp.Symbol("mu")
    return half_twist(mu, c, (mu,), quintic)


def exact_torus(c: float = -1.0, nu: float = 0.3) -> SymbolicVectorField:
    """The torus bifurcation above in (X, Y, Z); parameter μ."""
    X, Y, Z, mu = sp.symbols("X Y Z mu")
    rho = sp.sqrt(X ** 2 + Y ** 2)
    C, S = X / rho, Y / rho
    a, b = rho - 1, Z
    growth = mu + sp.nsimplify(c) * (a ** 2 + b ** 2)
    adot = growth * a - sp.nsimplify(nu) * b
    bdot = growth * b + sp.nsimplify(nu) * a
    return SymbolicVectorField([adot * C - (1 + a) * S, adot * S + (1 + a) * C, bdot], (X, Y, Z), (mu,))


MONOMIALS = (x ** 2, x * y, y ** 2, x ** 3, x ** 2 * y, x * y ** 2, y ** 3)
"""The terms of f and g in ``planar_hopf``, in the order of their coefficients."""


def planar_hopf(omega: float, f_coefficients, g_coefficients) -> tuple[SymbolicVectorField, float]:
    """The planar system above and its a (so Re c1 = 2a in MATCONT's normalisation); parameter r."""
    r = sp.Symbol("r")
    f = sum(sp.nsimplify(c) * m for c, m in zip(f_coefficients, MONOMIALS))
    g = sum(sp.nsimplify(c) * m for c, m in zip(g_coefficients, MONOMIALS))

    def d(expression, *variables):
        return float(sp.diff(expression, *variables).subs({x: 0, y: 0}))

    field = SymbolicVectorField([r * x - omega * y + f, omega * x + r * y + g], (x, y), (r,))
    return field, _guckenheimer_holmes(lambda i, *axes: d((f, g)[i], *[(x, y)[k] for k in axes]), omega)


def _guckenheimer_holmes(d, omega: float) -> float:
    """Guckenheimer & Holmes's a (their eq. 3.4.11) from ``d(i, *axes)``, the derivative of component ``i`` along
    the axes (0 for x, 1 for y) at the Hopf point, in coordinates where the Jacobian is [[0, −ω], [ω, 0]]."""
    return ((d(0, 0, 0, 0) + d(0, 0, 1, 1) + d(1, 0, 0, 1) + d(1, 1, 1, 1)) / 16
            + (d(0, 0, 1) * (d(0, 0, 0) + d(0, 1, 1)) - d(1, 0, 1) * (d(1, 0, 0) + d(1, 1, 1))
               - d(0, 0, 0) * d(1, 0, 0) + d(0, 1, 1) * d(1, 1, 1)) / (16 * omega))


def planar_lyapunov(field, state, parameters) -> float:
    """Guckenheimer & Holmes's a of a planar ``field`` at a Hopf point ``state`` (MATCONT's Re c1 = 2a), in the
    eigenbasis ``P = [Re q, −Im q]`` of its Jacobian, from the field's derivative tensors."""
    A = field.jacobian(state, parameters)
    values, vectors = np.linalg.eig(A)
    k = int(np.argmax(values.imag))
    P = np.column_stack([vectors[:, k].real, -vectors[:, k].imag])
    inverse = np.linalg.inv(P)
    tensors = {order: field.derivative(state, parameters, order) for order in (2, 3)}

    def d(i, *axes):
        return float((inverse @ contract(tensors[len(axes)], *(P[:, a] for a in axes)))[i])

    return _guckenheimer_holmes(d, float(values[k].imag))


@dataclass(frozen=True)
class ToyHunting:
    """A planar normal form with the shape of §5.1, every answer in closed form; parameters (μ, ℓ1).

    In polar coordinates ṙ = r g(ρ), θ̇ = ω + kρ with g = μ + ℓ1ρ + ℓ2ρ² − ρ³ and ρ = r², so ρ̇ = 2ρ g(ρ) does
    not depend on θ:

    * the origin has the eigenvalues μ ± iω: a Hopf point at μ = 0 with Re c1 = 2ℓ1 (MATCONT's normalisation;
      ṙ = r(μ + ℓ1 r²) + …), supercritical for ℓ1 < 0;
    * a cycle of radius r = √ρ exists where g(ρ) = 0, i.e. at μ = ρ³ − ℓ2ρ² − ℓ1ρ (``cycle_mu``), with period
      T = 2π/(ω + kρ) and non-trivial Floquet multiplier exp(2ρ g'(ρ) T), g' = ℓ1 + 2ℓ2ρ − 3ρ² (``multiplier``);
    * folds of cycles where also g'(ρ) = 0: ρ = (ℓ2 ± √(ℓ2² + 3ℓ1))/3 (``fold_rhos``); with ℓ2 > 0 and
      −ℓ2²/3 < ℓ1 < −ℓ2²/4 both lie at μ > 0, above a supercritical Hopf point, and two stable cycles coexist
      between them (the S of §5.1);
    * the two folds meet in a cusp at ℓ1 = −ℓ2²/3, ρ = ℓ2/3, μ = ℓ2³/27 (``cusp``); at ℓ1 = 0 the Hopf point
      changes type (a generalised Hopf point).
    """

    l2: float = 3.0
    omega: float = 1.0
    k: float = 0.5

    @cached_property
    def field(self) -> SymbolicVectorField:
        """The field, parameters (μ, ℓ1)."""
        mu, l1 = sp.symbols("mu l1")
        rho = x ** 2 + y ** 2
        g = mu + l1 * rho + sp.nsimplify(self.l2) * rho ** 2 - rho ** 3
        w = sp.nsimplify(self.omega) + sp.nsimplify(self.k) * rho
        return SymbolicVectorField([x * g - y * w, y * g + x * w], (x, y), (mu, l1))

    def g(self, rho, mu, l1):
        """The radial rate g(ρ): ṙ = r g."""
        return mu + l1 * rho + self.l2 * rho ** 2 - rho ** 3

    def cycle_mu(self, rho, l1):
        """The μ at which the cycle x² + y² = ρ exists."""
        return rho ** 3 - self.l2 * rho ** 2 - l1 * rho

    def period(self, rho):
        """T = 2π/(ω + kρ)."""
        return 2 * np.pi / (self.omega + self.k * rho)

    def multiplier(self, rho, l1):
        """The non-trivial Floquet multiplier of the cycle x² + y² = ρ: exp(2ρ g'(ρ) T)."""
        slope = l1 + 2 * self.l2 * rho - 3 * rho ** 2
        return np.exp(2 * rho * slope * self.period(rho))

    def fold_rhos(self, l1) -> np.ndarray:
        """ρ of the folds of cycles (g = g' = 0), the smaller first; none beyond the cusp."""
        disc = self.l2 ** 2 + 3 * l1
        if disc < 0:
            return np.array([])
        roots = (self.l2 + np.array([-1.0, 1.0]) * np.sqrt(disc)) / 3
        return roots[roots > 0]

    def cusp(self) -> tuple[float, float, float]:
        """(μ, ℓ1, ρ) of the cusp of cycles, where the two folds meet."""
        rho = self.l2 / 3
        return rho ** 3, -self.l2 ** 2 / 3, rho


@dataclass(frozen=True)
class Z2Pitchfork:
    """A symmetry-breaking pitchfork of cycles and its imperfect unfolding; parameters (μ, ε).

        ẋ = x(1 − ρ) − ωy,  ẏ = y(1 − ρ) + ωx,  ż = z(μ + κ(x² − y²)/2 − z²) + ε,  ρ = x² + y²,  ω = 1 + μ/2.

    The circle ρ = 1, z = 0 is a cycle of period T = 2π/ω at ε = 0, symmetric under S = −I (its half-period
    image is −x), with the multiplier e^{μT} in z: a pitchfork of symmetric cycles at μ = 0 (H = S·φ(T/2) has
    −1 there).  For μ > 0 the asymmetric pair z = ±ζ(t), S mapping one onto the other.

    * κ ≠ 0: on the circle x² − y² = cos 2ωt, and w = z⁻² solves the linear ẇ = −2(μ + (κ/2) cos 2ωt) w + 2,
      whose periodic solution is a quadrature (``asymmetric_z``); with ε ≠ 0 the equation is Abel's (no closed
      form), so the imperfection is checked at κ = 0.
    * κ = 0: z is constant on every cycle, a root of μz − z³ + ε = 0 (``imperfect_z``).  At ε = 0 the pitchfork
      z = ±√μ; at ε ≠ 0 the connected branch (z of ε's sign) has no special point, and the other pair is born
      at a fold at ``μ = 3(|ε|/2)^{2/3}``, ``z = −sign(ε)(|ε|/2)^{1/3}`` (``imperfect_fold``).
    """

    kappa: float = 1.0

    @cached_property
    def field(self) -> SymbolicVectorField:
        """The field, parameters (μ, ε)."""
        mu, eps = sp.symbols("mu epsilon")
        rho = x ** 2 + y ** 2
        omega = 1 + mu / 2
        kappa = sp.nsimplify(self.kappa)
        return SymbolicVectorField([x * (1 - rho) - omega * y, y * (1 - rho) + omega * x,
                                    z * (mu + kappa * (x ** 2 - y ** 2) / 2 - z ** 2) + eps], (x, y, z), (mu, eps))

    symmetry = -np.eye(3)
    """S: the field is equivariant under x → −x at ε = 0."""

    @staticmethod
    def period(mu):
        """T = 2π/ω of every cycle on the circle."""
        return 2 * np.pi / (1 + mu / 2)

    def asymmetric_z(self, t, mu, points: int = 4001):
        """ζ(t) > 0 of the asymmetric cycle at ε = 0, μ > 0 through (x, y) = (1, 0) at t = 0, by the periodic
        solution of ẇ = −2a(t)w + 2 (a = μ + (κ/2)cos 2ωt, period τ = π/ω) integrated with Simpson's rule."""
        if mu <= 0:
            raise ValueError(f"asymmetric cycles exist for mu > 0, got mu = {mu!r}")
        omega = 1 + mu / 2
        tau = np.pi / omega

        def A(s):
            return mu * s + self.kappa * np.sin(2 * omega * s) / (4 * omega)

        def w(t0):
            s = np.linspace(t0 - tau, t0, points)
            return simpson(2 * np.exp(-2 * (A(t0) - A(s))), x=s) / (1 - np.exp(-2 * A(tau)))

        return np.array([1 / np.sqrt(w(t0)) for t0 in np.atleast_1d(t)])

    @staticmethod
    def imperfect_z(mu, eps) -> np.ndarray:
        """The real roots z of μz − z³ + ε = 0 (κ = 0): the cycles' constant z at (μ, ε), ascending."""
        roots = np.roots([-1.0, 0.0, mu, eps])
        # Near the fold two real roots come out of np.roots with imaginary parts of order √(rounding).
        return np.sort(roots[np.abs(roots.imag) < 1e-6].real)

    @staticmethod
    def imperfect_fold(eps) -> tuple[float, float]:
        """(μ, z) of the fold of the disconnected branch (κ = 0, ε ≠ 0)."""
        if eps == 0:
            raise ValueError("at epsilon = 0 the pitchfork is perfect: no fold")
        root = (abs(eps) / 2) ** (1 / 3)
        return 3 * root ** 2, -np.sign(eps) * root
