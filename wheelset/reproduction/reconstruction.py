"""Recovering Table 1: what Table 2 and the Hopf values determine (see ``shared/paper/TABLE1.md``).

Eq.(8) depends on the parameters only through four combinations.  With
``c = r0·b``, ``S = a3 + a7`` and ``l = λ(0)`` it reads exactly

    v_b² = (x1 + x2·l) / (l − (p + q·l)²),
    x1 = c(a3a5 + a7a1)/S,  x2 = c(a7a2 − a3a6)/S,  p = √c(a1 − a5)/S,  q = √c(a2 + a6)/S.

``fit_table2`` finds the best ``(x1, x2, p, q)`` for the eight rows of Table 2,
each row weighted by half a unit of its last printed digit.  Its residuals are
a lower bound for *any* parameter set: a row it cannot fit to the printed
digit, no Table 1 can.

``family_member`` adds the three Hopf coefficients of §4.2 and §5 (MATCONT's
convention; the §5 one fixes δ1/m, hence m) and solves for ``(a1..a7, m)`` at
a given ``r0·b = a7/a4``: seven unknowns, seven independent constraints, so
``r0·b`` runs along a one-parameter family.  Eq.(8) has two sign branches of
``p`` (``a1 > a5`` or ``a1 < a5``); each carries its own family.
"""
from __future__ import annotations

import json
from dataclasses import dataclass
from importlib import resources

import numpy as np
from scipy.optimize import least_squares

from .. import linear
from ..conicity import TYPE_A_WIDTHS, TYPE_B_AMPLITUDES, type_a, type_b, type_b_extended
from ..model import DELTA1
from ..numerics.normal_form import first_lyapunov_coefficient
from ..parameters import Parameters
from ..units import KMH_PER_MS
from . import registry


def eq8_combinations(a, r0_b: float) -> np.ndarray:
    """``(x1, x2, p, q)`` of a coefficient set ``a = (a1..a7)`` and ``r0·b``."""
    a1, a2, a3, a4, a5, a6, a7 = a
    S = a3 + a7
    return np.array([r0_b * (a3 * a5 + a7 * a1) / S, r0_b * (a7 * a2 - a3 * a6) / S,
                     np.sqrt(r0_b) * (a1 - a5) / S, np.sqrt(r0_b) * (a2 + a6) / S])


def speed_from_combinations(combinations, lam0) -> np.ndarray:
    """v_b (m/s) of eq.(8) written with the four combinations."""
    x1, x2, p, q = combinations
    lam0 = np.asarray(lam0, dtype=float)
    return np.sqrt((x1 + x2 * lam0) / (lam0 - (p + q * lam0) ** 2))


@dataclass(frozen=True)
class Table2Fit:
    combinations: np.ndarray
    speeds_kmh: np.ndarray
    residual_last_digits: np.ndarray
    """(fitted − printed) in units of each row's last printed digit."""


def fit_table2(lam0, speeds_kmh, last_digit, start) -> Table2Fit:
    """Best four combinations for Table 2, each row weighted by its last printed digit.

    ``start`` is an initial ``(x1, x2, p, q)``, e.g. ``eq8_combinations`` of
    ``Parameters.paper()``; the fit is local (p has two sign branches).
    """
    lam0, speeds, unit = (np.asarray(x, dtype=float) for x in (lam0, speeds_kmh, last_digit))

    def residual(theta):
        return (speed_from_combinations(theta, lam0) * KMH_PER_MS - speeds) / unit

    start = np.asarray(start, dtype=float)
    result = least_squares(residual, start, x_scale=np.abs(start), xtol=1e-14, ftol=1e-14, gtol=1e-14,
                           max_nfev=20000)
    if not result.success:
        raise RuntimeError(f"the Table 2 fit did not converge: {result.message}")
    return Table2Fit(result.x, speed_from_combinations(result.x, lam0) * KMH_PER_MS, result.fun)


def family_parameters(b: float = 0.7465, L: float = 1.0) -> dict[float, Parameters]:
    """Members of the family on the branch a1 > a5 (``data/table1_family.json``), keyed by r0·b (m²).

    This is the branch first explored (``shared/paper/TABLE1.md``); the book's
    reconstruction lies on the other one, a1 < a5.
    """
    data = json.loads(resources.files("wheelset.data").joinpath("table1_family.json").read_text())
    members = {m["r0_b"]: Parameters.from_coefficients(m["a"], m["m"], b, m["r0_b"] / b, L) for m in data["members"]}
    return dict(sorted(members.items()))


TABLE2_ROWS = tuple([(f"table2.vb.A{k}", type_a(w)) for k, w in enumerate(TYPE_A_WIDTHS, start=1)]
                    + [(f"table2.vb.B{k}", type_b(A)) for k, A in enumerate(TYPE_B_AMPLITUDES, start=1)])
"""Registry ids of Table 2's speeds and their conicities (eqs.23–24)."""

HOPF_CONSTRAINTS = (("s42.lyapunov.A1", type_a(TYPE_A_WIDTHS[0]), False),
                    ("s42.lyapunov.B", type_b(TYPE_B_AMPLITUDES[0]), False),
                    ("s5.lyapunov", type_b_extended(), True))
"""The three Hopf coefficients: registry id, conicity, whether F_T (δ1/m) enters (eq.26)."""


def hopf_coefficient(a, m: float, conicity, lateral_force: bool) -> float:
    """MATCONT's Re c1 at the Hopf point of eq.(3) or (26), from the closed-form A, B, C of §3."""
    lam0, lam1, lam2 = (float(conicity.derivative(0.0, order)) for order in (0, 1, 2))
    A = linear.jacobian_at_origin(a, lam0, linear.bifurcation_speed(a, lam0))
    C = linear.cubic_form(a, lam2, DELTA1 / m if lateral_force else 0.0)
    return first_lyapunov_coefficient(A, linear.quadratic_form(a, lam1), C).lyapunov


def constraint_residuals(a, m: float) -> np.ndarray:
    """Table 2's eight speeds, then the three Hopf coefficients: (ours − printed) in last printed digits."""
    numbers = registry.load()
    residuals = []
    for number_id, conicity in TABLE2_ROWS:
        number = numbers[number_id]
        ours = linear.bifurcation_speed(a, float(conicity(0.0))) * KMH_PER_MS
        residuals.append((ours - number.value) / (2 * number.tolerance))
    for number_id, conicity, lateral_force in HOPF_CONSTRAINTS:
        number = numbers[number_id]
        residuals.append((hopf_coefficient(a, m, conicity, lateral_force) - number.value) / (2 * number.tolerance))
    return np.array(residuals)


@dataclass(frozen=True)
class FamilyMember:
    r0_b: float
    coefficients: np.ndarray
    """``(a1..a7)`` of eq.(4)."""
    m: float
    residual_last_digits: np.ndarray
    """``constraint_residuals``: Table 2's eight rows, then the three Hopf values."""

    def parameters(self, b: float = 0.7465, L: float = 1.0) -> Parameters:
        """Physical values with the given ``b`` and ``L`` (``r0 = r0_b / b``)."""
        return Parameters.from_coefficients(self.coefficients, self.m, b, self.r0_b / b, L)


def family_member(r0_b: float, start: Parameters, max_nfev: int = 5000, q: float | None = None) -> FamilyMember:
    """The member of the family at ``r0·b`` (m²) nearest ``start`` (which fixes the sign branch of p).

    Table 2 determines ``q`` of eq.(8) only to a few per cent (``fit_table2``);
    the fit takes the best value, or holds ``q`` at the given value (to 1e-8
    relative) so that the effect of that weak direction can be measured.
    ``max_nfev`` bounds the evaluations of the least-squares fit.  Raises
    ``RuntimeError`` if the fit does not reach Table 2's lower bound
    (about one unit of the last digit, see ``fit_table2``) and the Hopf values
    to their printed digits: then ``start`` was too far from the family.
    """
    def unpack(theta):
        a1, a2, a3, a5, a6, a7, m = np.exp(theta)
        return np.array([a1, a2, a3, a7 / r0_b, a5, a6, a7]), m

    def residual(theta):
        a, m = unpack(theta)
        try:
            r = constraint_residuals(a, m)
        except ValueError:  # no Hopf point for some row: far from any solution
            r = np.full(len(TABLE2_ROWS) + len(HOPF_CONSTRAINTS), 1e6)
        return r if q is None else np.append(r, 1e8 * (eq8_combinations(a, r0_b)[3] / q - 1))

    a = start.coefficients
    theta = np.log([a[0], a[1], a[2], a[4], a[5], a[6], start.m])
    result = least_squares(residual, theta, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=max_nfev)
    a, m = unpack(result.x)
    r = result.fun[:len(TABLE2_ROWS) + len(HOPF_CONSTRAINTS)]
    if np.abs(r[:len(TABLE2_ROWS)]).max() > 1.5 or np.abs(r[len(TABLE2_ROWS):]).max() > 0.5:
        raise RuntimeError(f"no family member at r0·b = {r0_b:g} near the start: residuals {np.round(r, 3)} "
                           "(last printed digits; Table 2 rows then Hopf values)")
    return FamilyMember(float(r0_b), a, float(m), r)
