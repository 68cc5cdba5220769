"""Recovering Table 1: what Table 2 and the Hopf values determine, and which conventions admit a Table 1.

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
from ..numerics.core.errors import ConvergenceError
from ..numerics.equilibria.normal_form import first_lyapunov_coefficient
from ..parameters import DELTA1, Parameters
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


def fit_table2(lam0, speeds_kmh, last_digit, start, q: float | None = None) -> Table2Fit:
    """Best four combinations for Table 2, each row weighted by its last printed digit (least squares).

    ``start`` is an initial ``(x1, x2, p, q)``, e.g. ``eq8_combinations`` of
    ``Parameters.paper()``; the fit is local (p has two sign branches).  With
    ``q`` given, only (x1, x2, p) are fitted, q held there (a profile of the misfit).
    """
    lam0, speeds, unit = (np.asarray(x, dtype=float) for x in (lam0, speeds_kmh, last_digit))
    start = np.asarray(start, dtype=float)
    free = slice(0, 4) if q is None else slice(0, 3)

    def combinations(theta):
        return theta if q is None else np.append(theta, q)

    def residual(theta):
        return (speed_from_combinations(combinations(theta), lam0) * KMH_PER_MS - speeds) / unit

    result = least_squares(residual, start[free], x_scale=np.abs(start[free]), xtol=1e-14, ftol=1e-14, gtol=1e-14,
                           max_nfev=20000)
    if not result.success:
        raise ConvergenceError(f"the Table 2 fit did not converge: {result.message}")
    theta = combinations(result.x)
    return Table2Fit(theta, speed_from_combinations(theta, lam0) * KMH_PER_MS, result.fun)


def table2_rows():
    """λ(0) (from the printed formulas), the printed speeds (km/h) and their last printed digits, row by row."""
    numbers = registry.load()
    lam0 = [float(c(0.0)) for _, c in TABLE2_ROWS]
    speeds = [numbers[i].value for i, _ in TABLE2_ROWS]
    digits = [2 * numbers[i].tolerance for i, _ in TABLE2_ROWS]
    return np.array(lam0), np.array(speeds), np.array(digits)


def q_uncertainty(start, rise: float = 0.1) -> tuple[float, float, float]:
    """How far q of eq.(R1) can move before Table 2's largest misfit rises by ``rise`` units of the last printed digit.

    The misfit is that of the least-squares fit of (x1, x2, p) with q held (``fit_table2``), from ``start``'s
    combinations.  Returns ``(q at the best fit, Δq below, Δq above)``, each found by Brent's method.
    """
    from scipy.optimize import brentq

    lam0, speeds, digits = table2_rows()
    best = fit_table2(lam0, speeds, digits, start)
    floor = float(np.abs(best.residual_last_digits).max())
    q0 = float(best.combinations[3])

    def excess(q):
        return float(np.abs(fit_table2(lam0, speeds, digits, best.combinations, q=q).residual_last_digits).max()) \
            - floor - rise

    edges = []
    for sign in (-1.0, 1.0):
        far = q0
        while excess(far) < 0:
            far += sign * 0.01 * q0
        edges.append(abs(brentq(excess, q0, far, xtol=1e-9 * q0) - q0))
    return q0, edges[0], edges[1]


def family_edges(start: Parameters, step: float = 2.5e-4, resolution: float = 3e-5, max_nfev: int = 400,
                 limits=(0.0, np.inf)):
    """How far in r0·b (m²) the family of ``start``'s branch reaches Table 2's floor and the three Hopf values
    (``fits``): walked outward from ``start`` with warm starts, each step halved where no member is found, until
    the step falls below ``resolution`` or the walk reaches ``limits``.  Returns ``(lowest, highest)`` r0·b
    reached: the family exists at least over that range (a search, so its ends are bounds, not edges)."""
    reached = []
    for direction, limit in ((-1.0, limits[0]), (1.0, limits[1])):
        here, member, h = start.r0 * start.b, start, step
        while h >= resolution and direction * (limit - here) > 0:
            target = here + direction * min(h, abs(limit - here))
            try:
                found = family_member(target, member, max_nfev=max_nfev)
            except ConvergenceError:
                h /= 2
                continue
            here, member = target, found.parameters(b=start.b, L=start.L)
        reached.append(here)
    return tuple(reached)


def family_parameters(b: float = 0.7465, L: float = 1.0) -> dict[float, Parameters]:
    """Members of the family on the branch a1 > a5 (``data/table1_family.json``), keyed by r0·b (m²).

    This is the branch first explored; the book's
    reconstruction lies on the other one, a1 < a5.
    """
    data = json.loads(resources.files("wheelset.data").joinpath("table1_family.json").read_text())
    members = {m["r0_b"]: Parameters.from_coefficients(m["a"], m["m"], b, m["r0_b"] / b, L) for m in data["members"]}
    return dict(sorted(members.items()))


TABLE2_ROWS = tuple([(f"table2.vb.A{k}", type_a(w)) for k, w in enumerate(TYPE_A_WIDTHS, start=1)]
                    + [(f"table2.vb.B{k}", type_b(A)) for k, A in enumerate(TYPE_B_AMPLITUDES, start=1)])
"""Registry ids of Table 2's speeds and their conicities (eqs.23–24)."""

FAMILY_SPAN_R0B = (0.333, 0.353)
"""r0·b (m²) over which ``tests/test_table1.py`` walks the family and finds members meeting Table 2's floor and the
three Hopf values: the family exists at least there."""

HOPF_CONSTRAINTS = (("s42.lyapunov.A1", type_a(TYPE_A_WIDTHS[0]), False),
                    ("s42.lyapunov.B", type_b(TYPE_B_AMPLITUDES[0]), False),
                    ("s5.lyapunov", type_b_extended(), True))
"""The three Hopf coefficients: registry id, conicity, whether F_T (δ1/m) enters (eq.26)."""


CONVENTIONS = ("matcont", "kuznetsov", "kmh", "eq25-printed")
"""How the paper's numbers might have been computed: MATCONT's Re c1 with v in m/s inside the model; Kuznetsov's
l1 = Re c1/ω with v in m/s; MATCONT's Re c1 with v in km/h inside the model (the a_k then absorb the unit); and
eq.(25) as printed, with 1/k̄ where the normalisation ⟨p, q⟩ = 1 needs 1/k: Re(c1·k/k̄), k = ⟨p0, q0⟩ with the
q0, p0 of eqs.(15)–(16) (0.25 % from MATCONT's value at λ_A1)."""


def _check_convention(convention: str) -> str:
    if convention not in CONVENTIONS:
        raise ValueError(f"convention must be one of {CONVENTIONS}, got {convention!r}")
    return convention


def hopf_coefficient(a, m: float, conicity, lateral_force: bool, convention: str = "matcont") -> float:
    """The Hopf coefficient at the Hopf point of eq.(3) or (26), from the closed-form A, B, C of §3, in the
    ``convention`` (``CONVENTIONS``)."""
    lam0, lam1, lam2 = (float(conicity.derivative(0.0, order)) for order in (0, 1, 2))
    speed = linear.bifurcation_speed(a, lam0)
    A = linear.jacobian_at_origin(a, lam0, speed)
    C = linear.cubic_form(a, lam2, DELTA1 / m if lateral_force else 0.0)
    result = first_lyapunov_coefficient(A, linear.quadratic_form(a, lam1), C)
    convention = _check_convention(convention)
    if convention == "kuznetsov":
        return result.lyapunov_kuznetsov
    if convention == "eq25-printed":
        q0, p0 = linear.hopf_eigenvectors(a, lam0, speed, result.omega)
        k = np.vdot(p0, q0)
        return float((result.c1 * k / np.conj(k)).real)
    return result.lyapunov


def constraint_residuals(a, m: float, convention: str = "matcont") -> np.ndarray:
    """Table 2's eight speeds, then the three Hopf coefficients: (ours − printed) in last printed digits."""
    numbers = registry.load()
    to_kmh = 1.0 if _check_convention(convention) == "kmh" else KMH_PER_MS
    residuals = []
    for number_id, conicity in TABLE2_ROWS:
        number = numbers[number_id]
        ours = linear.bifurcation_speed(a, float(conicity(0.0))) * to_kmh
        residuals.append((ours - number.value) / (2 * number.tolerance))
    for number_id, conicity, lateral_force in HOPF_CONSTRAINTS:
        number = numbers[number_id]
        ours = hopf_coefficient(a, m, conicity, lateral_force, convention)
        residuals.append((ours - number.value) / (2 * number.tolerance))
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


def _fit(r0_b: float, a_start, m_start: float, convention: str, q: float | None, max_nfev: int):
    """Least squares of ``constraint_residuals`` over (a1, a2, a3, a5, a6, a7, m) at fixed r0·b = a7/a4."""
    def unpack(theta):
        a1, a2, a3, a5, a6, a7, m = np.exp(theta)
        return np.array([a1, a2, a3, a7 / r0_b, a5, a6, a7]), m

    def residual(theta):
        a, m = unpack(theta)
        try:
            r = constraint_residuals(a, m, convention)
        except ValueError:  # no Hopf point for some row: far from any solution
            r = np.full(len(TABLE2_ROWS) + len(HOPF_CONSTRAINTS), 1e6)
        return r if q is None else np.append(r, 1e8 * (eq8_combinations(a, r0_b)[3] / q - 1))

    a = np.asarray(a_start, float)
    theta = np.log([a[0], a[1], a[2], a[4], a[5], a[6], m_start])
    result = least_squares(residual, theta, xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=max_nfev)
    a, m = unpack(result.x)
    return a, float(m), result.fun[:len(TABLE2_ROWS) + len(HOPF_CONSTRAINTS)]


def family_member(r0_b: float, start: Parameters, max_nfev: int = 5000, q: float | None = None) -> FamilyMember:
    """The member of the family at ``r0·b`` (m²) nearest ``start`` (which fixes the sign branch of p).

    Table 2 determines ``q`` of eq.(8) only to a few per cent (``fit_table2``);
    the fit takes the best value, or holds ``q`` at the given value (to 1e-8
    relative) so that the effect of that weak direction can be measured.
    ``max_nfev`` bounds the evaluations of the least-squares fit.  Raises
    ``ConvergenceError`` if the fit does not reach Table 2's lower bound
    (about one unit of the last digit, see ``fit_table2``) and the Hopf values
    to their printed digits: then ``start`` was too far from the family.
    """
    a, m, r = _fit(r0_b, start.coefficients, start.m, "matcont", q, max_nfev)
    if not fits(r):
        raise ConvergenceError(f"no family member at r0·b = {r0_b:g} near the start: residuals {np.round(r, 3)} "
                           "(last printed digits; Table 2 rows then Hopf values)")
    return FamilyMember(float(r0_b), a, m, r)


def fits(residuals) -> bool:
    """Whether ``constraint_residuals`` reach Table 2's floor (1.5 units; ``table2_bound``) and the Hopf values
    to their printed digits."""
    r = np.asarray(residuals)
    return bool(np.abs(r[:len(TABLE2_ROWS)]).max() <= 1.5 and np.abs(r[len(TABLE2_ROWS):]).max() <= 0.5)


def coefficients_from_combinations(combinations, r0_b: float, a3: float, a7: float) -> np.ndarray:
    """The (a1..a7) with the given eq.(8) combinations, r0·b = a7/a4, a3 and a7 (the inverse of
    ``eq8_combinations`` on the remaining freedom)."""
    x1, x2, p, q = combinations
    S, root = a3 + a7, np.sqrt(r0_b)
    a5 = x1 / r0_b - a7 * p / root
    a1 = a5 + p * S / root
    a2 = x2 / r0_b + a3 * q / root
    a6 = q * S / root - a2
    return np.array([a1, a2, a3, a7 / r0_b, a5, a6, a7])


PLAUSIBLE = {"m": (500.0, 3000.0), "J": (100.0, 3000.0), "k1x": (1e5, 1e8), "k1y": (1e5, 1e8), "b": (0.6, 0.8),
             "W": (4e4, 3e5), "r0": (0.3, 0.6), "f11": (1e5, 1e8), "f22": (1e5, 1e8)}
"""Ranges of real wheelsets for each Table 1 quantity (SI: axle loads of about 4–30 t; L = 1 m, since only
k1x·L² enters).  Any plausible set has r0·b within ``PLAUSIBLE_R0_B``."""

PLAUSIBLE_R0_B = (PLAUSIBLE["r0"][0] * PLAUSIBLE["b"][0], PLAUSIBLE["r0"][1] * PLAUSIBLE["b"][1])


def plausible_parameters(a, m: float, r0_b: float) -> Parameters | None:
    """A physical Table 1 with these (a1..a7, m) whose every quantity lies in ``PLAUSIBLE``, for some half gauge
    b in its range (scanned), or None."""
    if np.any(np.asarray(a) <= 0) or m <= 0:
        return None
    for b in np.linspace(*PLAUSIBLE["b"], 41):
        P = Parameters.from_coefficients(a, m, b, r0_b / b, 1.0)
        if all(lo <= getattr(P, name) <= hi for name, (lo, hi) in PLAUSIBLE.items()):
            return P
    return None


@dataclass(frozen=True)
class SearchResult:
    convention: str
    branch: str
    """The sign branch of p: "a1 < a5" or "a1 > a5"."""
    starts: int
    solutions: list
    """[(r0·b, a1..a7, m)] of the starts that reproduced all three Hopf values to their printed digits (Table 2
    holds by construction)."""
    plausible: Parameters | None
    """A plausible Table 1 among the solutions, if any."""
    best_residual: float
    """The smallest largest residual of the two §4.2 Hopf values over the starts (last printed digits)."""

    @property
    def negative_mass(self) -> int:
        """How many solutions meet the §5 value only with m ≤ 0 (the F_T term of c1 then has the wrong sign)."""
        return sum(m <= 0 for _, _, m in self.solutions)


B4_READING = (HOPF_CONSTRAINTS[0], ("s42.lyapunov.B", type_b(TYPE_B_AMPLITUDES[-1]), False), HOPF_CONSTRAINTS[2])
"""The Hopf constraints with −3979.408 read as §4.2 prints it, for λ_B4 (the Errata page tests this reading)."""


def convention_search(convention: str, starts: int = 16, seed: int = 1, max_nfev: int = 60,
                      constraints=HOPF_CONSTRAINTS) -> list[SearchResult]:
    """Is there a plausible Table 1 if the paper's numbers were computed in ``convention``?

    Table 2 is held at its best fit (``fit_table2``, per sign branch of p), so (a1..a7) follow from a3, a7 and
    r0·b (``coefficients_from_combinations``).  From ``starts`` random points with r0·b in ``PLAUSIBLE_R0_B``
    and a3, a7 in [1, 1e5], least squares solves the two §4.2 Hopf values; the §5 value, affine in δ1/m,
    then gives m.  A negative answer is evidence from many starts, not a proof; MATCONT's convention is the
    control (the search must find the book's reconstruction).  ``constraints`` (e.g. ``B4_READING``) says which
    conicity each Hopf value belongs to.
    """
    _check_convention(convention)
    numbers = registry.load()
    lam0 = [float(c(0.0)) for _, c in TABLE2_ROWS]
    speeds = np.array([numbers[i].value for i, _ in TABLE2_ROWS])
    digits = np.array([2 * numbers[i].tolerance for i, _ in TABLE2_ROWS])
    if convention == "kmh":
        # The model's own speed numbers are then the printed km/h values.
        speeds, digits = speeds * KMH_PER_MS, digits * KMH_PER_MS
    reference = eq8_combinations(Parameters.reconstruction().coefficients, 0.3434)
    (a_id, a_conicity, _), (b_id, b_conicity, _), (s5_id, s5_conicity, _) = constraints
    targets = [numbers[i] for i in (a_id, b_id, s5_id)]
    rng = np.random.default_rng(seed)
    lower = np.array([0.0, 0.0, PLAUSIBLE_R0_B[0]])
    upper = np.array([np.log(1e5), np.log(1e5), PLAUSIBLE_R0_B[1]])
    out = []
    for name, sign in (("a1 < a5", 1.0), ("a1 > a5", -1.0)):
        start = reference * np.array([1.0, 1.0, sign, 1.0])
        if convention == "kmh":
            start = start * np.array([KMH_PER_MS ** 2, KMH_PER_MS ** 2, 1.0, 1.0])
        combinations = fit_table2(lam0, speeds, digits, start).combinations

        def coefficients(theta):
            return coefficients_from_combinations(combinations, theta[2], *np.exp(theta[:2]))

        def residual(theta):
            a = coefficients(theta)
            try:
                return np.array([(hopf_coefficient(a, 1.0, c, False, convention) - n.value) / (2 * n.tolerance)
                                 for n, c in ((targets[0], a_conicity), (targets[1], b_conicity))])
            except (ValueError, np.linalg.LinAlgError):
                return np.full(2, 1e9)

        solutions, plausible, best = [], None, np.inf
        for _ in range(starts):
            fit = least_squares(residual, rng.uniform(lower, upper), bounds=(lower, upper), xtol=1e-15, ftol=1e-15,
                                gtol=1e-15, max_nfev=max_nfev)
            best = min(best, float(np.abs(fit.fun).max()))
            if np.abs(fit.fun).max() > 0.5:
                continue
            a = coefficients(fit.x)
            # Re c1 of eq.(26) is affine in δ1/m: two evaluations give the m that meets §5's value.
            without = hopf_coefficient(a, np.inf, s5_conicity, True, convention)
            slope = hopf_coefficient(a, DELTA1, s5_conicity, True, convention) - without  # at δ1/m = 1
            m = DELTA1 * slope / (targets[2].value - without)
            solutions.append((float(fit.x[2]), a, float(m)))
            plausible = plausible or plausible_parameters(a, m, float(fit.x[2]))
        out.append(SearchResult(convention, name, starts, solutions, plausible, best))
    return out
