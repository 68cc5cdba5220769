"""Smooth equivalent-conicity functions λ(y) (paper §4, eqs.23, 24, 27; Table 2).

The paper fits measured equivalent conicity by sums of Gaussians,

    λ(y) = Σ_k A_k exp(−((y − c_k)/w_k)²),

``y`` the lateral displacement in metres.  A Gaussian has exact derivatives
of every order through the Hermite polynomials,
``dⁿ/dyⁿ exp(−u²) = (−1)ⁿ Hₙ(u) exp(−u²) / wⁿ`` with ``u = (y − c)/w``,
which the Hopf analysis (λ'(0), λ''(0)) and the model's exact Jacobian use.

Also two engineering indicators, as teaching aids: the nominal equivalent
conicity (λ at 3 mm) and Polach's nonlinearity parameter (slope of λ between
2 and 4 mm).  Strictly, equivalent conicity is a function of the *amplitude*
of a harmonic motion, not of the instantaneous displacement: the paper's use
of λ(x1) in eq.(2) is the heuristic its abstract warns about.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp
from numpy.polynomial import hermite

from .numerics.core.checks import positive
from .numerics.fields.field import check_smooth

NOMINAL_DISPLACEMENT = 0.003
"""Lateral displacement (m) at which the nominal equivalent conicity is taken."""

TYPE_A_WIDTHS = (0.00253, 0.00258, 0.00263, 0.00268)
"""Widths w of λ_A1..λ_A4 in Table 2 (eq.23 family), m."""

TYPE_B_AMPLITUDES = (0.4982, 0.3982, 0.2982, 0.1982)
"""Amplitudes of the narrow Gaussian of λ_B1..λ_B4 in Table 2 (eq.24 family)."""


@dataclass(frozen=True)
class GaussianSum:
    """λ(y) = Σ A exp(−((y − c)/w)²) for ``terms`` = ((A, c, w), ...), SI units."""

    terms: tuple[tuple[float, float, float], ...]
    name: str = "λ"

    def __post_init__(self):
        if len(self.terms) == 0:
            raise ValueError("a Gaussian sum needs at least one term")
        clean = []
        for term in self.terms:
            if len(term) != 3:
                raise ValueError(f"each term is (amplitude, centre, width), got {term!r}")
            try:
                amplitude, centre, width = (float(t) for t in term)
            except (TypeError, ValueError):
                raise ValueError(f"each term is three numbers (amplitude, centre m, width m), got {term!r}") from None
            if not all(math.isfinite(t) for t in (amplitude, centre, width)):
                raise ValueError(f"term {term!r} has a non-finite entry")
            if width <= 0:
                raise ValueError(f"Gaussian width must be positive, got {width}")
            clean.append((amplitude, centre, width))
        object.__setattr__(self, "terms", tuple(clean))

    def derivative(self, y, order: int = 0):
        """The ``order``-th derivative dⁿλ/dyⁿ at ``y`` (m), exact."""
        if order < 0:
            raise ValueError(f"derivative order must be >= 0, got {order}")
        y = np.asarray(y, dtype=float)
        coefficients = np.zeros(order + 1)
        coefficients[order] = 1.0
        total = np.zeros_like(y)
        for amplitude, centre, width in self.terms:
            u = (y - centre) / width
            total = total + amplitude * (-1) ** order * hermite.hermval(u, coefficients) \
                * np.exp(-u * u) / width ** order
        return total if total.ndim else float(total)

    def __call__(self, y):
        return self.derivative(y, 0)

    def expression(self, y: sp.Symbol) -> sp.Expr:
        """λ as a sympy expression in ``y`` with its numbers written in."""
        return sum(sp.Float(A) * sp.exp(-((y - sp.Float(c)) / sp.Float(w)) ** 2)
                   for A, c, w in self.terms)

    def parametrised(self, y: sp.Symbol):
        """``(λ(y), symbols, values)``: λ with each A, c, w a symbol, so that one compiled model
        serves every Gaussian sum with this number of terms (the values are run-time parameters)."""
        symbols = sp.symbols(" ".join(f"A{k} c{k} w{k}" for k in range(1, len(self.terms) + 1)), real=True)
        A, c, w = symbols[0::3], symbols[1::3], symbols[2::3]
        expression = sum(A[k] * sp.exp(-((y - c[k]) / w[k]) ** 2) for k in range(len(self.terms)))
        return expression, tuple(symbols), tuple(v for term in self.terms for v in term)


def nominal_conicity(conicity) -> float:
    """Nominal equivalent conicity: λ at 3 mm (§1)."""
    return float(conicity(NOMINAL_DISPLACEMENT))


def nonlinearity_parameter(conicity) -> float:
    """Polach's nonlinearity parameter NP = (λ(4 mm) − λ(2 mm)) / (2 mm), in 1/mm.

    Negative for "Type B" curves (falling around 3 mm), positive for "Type A".
    """
    return float((conicity(0.004) - conicity(0.002)) / 2.0)


def is_even(conicity) -> bool:
    """True if λ(−y) = λ(y) for every y: then the wheelset's equations are odd, equivariant under x → −x.

    A Gaussian sum is even when its terms pair off as (A, c, w) and (A, −c, w); a blend at ε = 0; a formula
    when λ(y) − λ(−y) simplifies to 0.
    """
    if isinstance(conicity, SymmetryBlend):
        return conicity.even_at(conicity.epsilon)
    if isinstance(conicity, GaussianSum):
        terms = sorted(conicity.terms)
        mirrored = sorted((A, -c if c else 0.0, w) for A, c, w in conicity.terms)
        return terms == mirrored
    y = ExpressionConicity.symbol
    return sp.simplify(conicity.expression(y) - conicity.expression(-y)) == 0


def is_symmetric(conicity, tol: float = 1e-12) -> bool:
    """True if λ'(0) = 0, the symmetric-wear condition under which B = 0 (§4.2)."""
    return abs(conicity.derivative(0.0, 1)) <= tol * max(1.0, abs(conicity.derivative(0.0, 2)))


def type_a(width: float = TYPE_A_WIDTHS[0]) -> GaussianSum:
    """The eq.(23) family: two Gaussians at ±3.387 mm of height 0.3378 (Table 2, λ_A); ``width`` in m."""
    width = positive(width, "the Type A width", "m")
    label = {w: f"λ_A{k}" for k, w in enumerate(TYPE_A_WIDTHS, start=1)}.get(width, f"λ_A(w={width:g})")
    return GaussianSum(((0.3378, 0.003387, width), (0.3378, -0.003387, width)), label)


def type_b(amplitude: float = TYPE_B_AMPLITUDES[0]) -> GaussianSum:
    """The eq.(24) family: a narrow central Gaussian on a wide one (Table 2, λ_B)."""
    amplitude = positive(amplitude, "the Type B amplitude")
    label = {A: f"λ_B{k}" for k, A in enumerate(TYPE_B_AMPLITUDES, start=1)}.get(amplitude, f"λ_B(A={amplitude:g})")
    return GaussianSum(((amplitude, 0.0, 0.0009375), (0.3153, 0.0, 0.009965)), label)


def type_b_extended() -> GaussianSum:
    """The 8-term fit of eq.(27), valid to 8 mm (§5, Fig.4)."""
    return GaussianSum((
        (1010.0, 0.01299, 0.001849),
        (10.92, -0.01006, 0.00141),
        (0.138, 0.0001089, 0.0009091),
        (0.08916, -0.0001739, 0.001229),
        (-0.01263, 0.0006772, 0.0004752),
        (0.3839, -14.08, 16.76),
        (0.107, 0.00253, 0.005892),
        (0.07366, -0.004705, 0.003604),
    ), "λ_B (eq.27)")


@dataclass(frozen=True)
class SymmetryBlend:
    """λ_ε(y) = E(y) + ε·O(y) with E, O the even and odd parts of a Gaussian sum λ: E(y) = (λ(y) + λ(−y))/2,
    O(y) = (λ(y) − λ(−y))/2.  ε = 0 is an even conicity (equations equivariant under x → −x), ε = 1 the sum
    itself; ε is a run-time shape parameter (``epsilon=``), so one compiled model serves the whole family."""

    base: GaussianSum
    epsilon: float = 1.0
    shape_names = ("epsilon",)

    @property
    def name(self) -> str:
        return f"{self.base.name}, ε = {self.epsilon:g}"

    def derivative(self, y, order: int = 0):
        """The ``order``-th derivative at ``y`` (m) at this blend's ε, exact."""
        y = np.asarray(y, dtype=float)
        here, mirror = self.base.derivative(y, order), (-1) ** order * self.base.derivative(-y, order)
        return (here + mirror) / 2 + self.epsilon * (here - mirror) / 2

    def __call__(self, y):
        return self.derivative(y, 0)

    def expression(self, y: sp.Symbol) -> sp.Expr:
        """λ_ε at this blend's ε, as a sympy expression."""
        here, mirror = self.base.expression(y), self.base.expression(-y)
        return (here + mirror) / 2 + sp.Float(self.epsilon) * (here - mirror) / 2

    @staticmethod
    def even_at(epsilon: float) -> bool:
        """Whether λ_ε is even at this ε (at ε = 0 only)."""
        return epsilon == 0

    def parametrised(self, y: sp.Symbol):
        """``(λ_ε(y), (ε,), (ε value,))``: the sum's numbers written in, ε a symbol."""
        epsilon = sp.Symbol("epsilon", real=True)
        here, mirror = self.base.expression(y), self.base.expression(-y)
        return (here + mirror) / 2 + epsilon * (here - mirror) / 2, (epsilon,), (float(self.epsilon),)


class ExpressionConicity:
    """λ(y) from a formula, e.g. ``ExpressionConicity("0.2 + 30*y**2")`` (y in m).

    The formula must be smooth: one with ``Abs``, ``Piecewise``, ``sign``,
    ``Max`` ... is rejected, because the normal form and the Jacobian need its
    derivatives at every point.
    """

    symbol = sp.Symbol("y", real=True)

    def __init__(self, formula, name: str = "λ"):
        expr = sp.sympify(formula, locals={"y": self.symbol})
        unknown = expr.free_symbols - {self.symbol}
        if unknown:
            raise ValueError(f"conicity formula {formula!r} may depend on y only, not {sorted(map(str, unknown))}")
        check_smooth([expr], "conicity function")
        self.formula = expr
        self.name = name
        self._functions = {}

    def expression(self, y: sp.Symbol) -> sp.Expr:
        return self.formula.subs(self.symbol, y)

    def parametrised(self, y: sp.Symbol):
        """``(λ(y), (), ())``: a formula has no run-time parameters (each formula is compiled once)."""
        return self.expression(y), (), ()

    def derivative(self, y, order: int = 0):
        f = self._compiled(order)
        value = np.asarray(f(np.asarray(y, dtype=float)), dtype=float) + np.zeros_like(np.asarray(y, dtype=float))
        return value if value.ndim else float(value)

    def _compiled(self, order: int):
        """λ⁽ᵒʳᵈᵉʳ⁾ as a numpy function, lambdified once per order (plotting calls it often)."""
        if order not in self._functions:
            self._functions[order] = sp.lambdify(self.symbol, sp.diff(self.formula, self.symbol, order), "numpy")
        return self._functions[order]

    def __call__(self, y):
        return self.derivative(y, 0)
