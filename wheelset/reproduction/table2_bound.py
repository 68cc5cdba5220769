"""No Table 1 fits all of Table 2 to its last printed digit: a numerical certificate by linear programming over eq.(8).

Eq.(8) depends on the parameters only through ``(x1, x2, p, q)``
(``reconstruction.eq8_combinations``): v_b² = (x1 + x2·l)/d(l), d(l) = l − (p + q·l)².
Row i of Table 2 (λ(0) = l_i, printed speed V_i in m/s, last printed digit
u_i) is met to within ``t`` units of its last digit exactly when

    (V_i − t·u_i)² · d_i ≤ x1 + x2·l_i ≤ (V_i + t·u_i)² · d_i,     d_i = l_i − s_i² > 0,  s_i = p + q·l_i.

``d_i`` is concave in ``(p, q)``.  Over a box of ``(p, q)`` each ``s_i`` lies in
an interval; there the chord of s² lies above s² and its tangents below, so

    x1 + x2·l_i ≥ (V_i − t·u_i)² · (l_i − chord_i(s_i)),   x1 + x2·l_i ≤ (V_i + t·u_i)² · (l_i − tangent_ik(s_i))

hold at every point of the box that meets ``t``: a *relaxation* that is
linear in ``(x1, x2, p, q)``.  If its linear program is infeasible, no point
of the box meets ``t``.  Branch and bound over ``(p, q)``, from the whole
region where every d_i > 0, either prunes every box or stops at a box too
small to split, reporting its best point.

What "proved" means here: every box was pruned because HiGHS (the solver of
scipy's ``linprog``) reported its relaxation infeasible, a floating-point status, and
the boxes' bounds use √l_i in floating point.  So a proof is *numerically
certified*, not verified in exact arithmetic (a Farkas certificate checked in
rational arithmetic would be); the book says "numerically certified".
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
import highspy

from ..numerics.core.errors import ConvergenceError
from ..units import KMH_PER_MS


@dataclass(frozen=True)
class Certificate:
    proved: bool
    """True if no ``(x1, x2, p, q)`` meets every row to within ``threshold`` units of its last digit."""
    threshold: float
    boxes: int
    """Boxes of (p, q) examined."""
    best: np.ndarray | None
    """The best ``(x1, x2, p, q)`` met on the way (its misfit bounds the optimum from above)."""
    best_misfit: float
    """Its largest row misfit, in units of the last printed digit."""
    binding: tuple
    """Indices of the rows at that largest misfit (within 1 %)."""
    message: str


def misfits(combinations, lam0, speeds_kmh, last_digits) -> np.ndarray:
    """(eq.(8) − printed) for each row, in units of its last printed digit."""
    x1, x2, p, q = combinations
    lam0 = np.asarray(lam0, float)
    square = (x1 + x2 * lam0) / (lam0 - (p + q * lam0) ** 2)
    # Where eq.(8) has no real speed the row cannot be met at all.
    speeds = np.sqrt(np.where(square > 0, square, np.nan)) * KMH_PER_MS
    return np.nan_to_num((speeds - np.asarray(speeds_kmh, float)) / np.asarray(last_digits, float), nan=np.inf)


OPTIMAL, INFEASIBLE, UNDECIDED = "optimal", "infeasible", "undecided"


def linear_program(cost, A_ub, b_ub, lower, upper) -> tuple[str, np.ndarray | None]:
    """min costᵀx subject to A_ub x ≤ b_ub and lower ≤ x ≤ upper, by HiGHS (``highspy``, the solver behind
    scipy's ``linprog``, called directly: the branch and bound solves tens of thousands of these, and scipy's
    wrapper costs five times the solve).  Returns (``OPTIMAL``, x), (``INFEASIBLE``, None) or (``UNDECIDED``, None)."""
    A_ub = np.asarray(A_ub, dtype=float)
    rows, columns = A_ub.shape
    lp = highspy.HighsLp()
    lp.num_col_, lp.num_row_ = columns, rows
    lp.col_cost_ = np.asarray(cost, dtype=float)
    lp.col_lower_ = np.where(np.isfinite(lower), lower, -highspy.kHighsInf).astype(float)
    lp.col_upper_ = np.where(np.isfinite(upper), upper, highspy.kHighsInf).astype(float)
    lp.row_lower_ = np.full(rows, -highspy.kHighsInf)
    lp.row_upper_ = np.asarray(b_ub, dtype=float)
    lp.a_matrix_.format_ = highspy.MatrixFormat.kRowwise
    lp.a_matrix_.start_ = np.arange(0, rows * columns + 1, columns)
    lp.a_matrix_.index_ = np.tile(np.arange(columns), rows)
    lp.a_matrix_.value_ = A_ub.ravel()
    solver = highspy.Highs()
    solver.setOptionValue("output_flag", False)
    solver.passModel(lp)
    solver.run()
    status = solver.getModelStatus()
    if status == highspy.HighsModelStatus.kOptimal:
        return OPTIMAL, np.array(solver.getSolution().col_value)
    if status == highspy.HighsModelStatus.kInfeasible:
        return INFEASIBLE, None
    return UNDECIDED, None


def _region(lam0) -> np.ndarray:
    """The bounding box [[p_lo, p_hi], [q_lo, q_hi]] of the (convex) set where every |p + q·l_i| < √l_i."""
    A = np.vstack([np.column_stack([np.ones_like(lam0), lam0]), -np.column_stack([np.ones_like(lam0), lam0])])
    b = np.concatenate([np.sqrt(lam0), np.sqrt(lam0)])
    box = []
    for k in (0, 1):
        c = np.zeros(2)
        c[k] = 1.0
        free = np.full(2, np.inf)
        lo = linear_program(c, A, b, -free, free)[1][k]
        hi = linear_program(-c, A, b, -free, free)[1][k]
        box.append((lo, hi))
    return np.array(box)


def _relaxation(box, lam0, V, u, t):
    """The relaxed LP over a (p, q) box, in variables centred on the box and scaled to it.

    Returns (feasible, (x1, x2, p, q) at the LP's solution or None).  A program the solver cannot
    decide counts as feasible, at the box centre: only a proven infeasibility prunes.
    """
    (p0, p1), (q0, q1) = box
    P, Q = 0.5 * (p0 + p1), 0.5 * (q0 + q1)
    hp, hq = 0.5 * (p1 - p0), 0.5 * (q1 - q0)
    s_lo, s_hi = p0 + q0 * lam0, p1 + q1 * lam0
    if np.any(np.minimum(s_lo ** 2, s_hi ** 2) * (s_lo * s_hi > 0) >= lam0):
        return False, None  # some d_i ≤ 0 on the whole box: no valid point
    lower, upper = (V - t * u) ** 2, (V + t * u) ** 2
    centre = lam0 - (P + Q * lam0) ** 2
    # x1 + x2·l centred at the least-squares fit of V²·d at the box centre, in units of the narrowest band.
    X = np.linalg.lstsq(np.column_stack([np.ones_like(lam0), lam0]), V ** 2 * centre, rcond=None)[0]
    width = np.maximum(np.min(2 * V * u * t * np.abs(centre)), 1e-300)
    rows, rhs = [], []
    # Lower bands: −(x1 + x2 l) − L·a·(p + q l) ≤ −L·(l + b) with chord s² ≤ a s − b, a = s_lo + s_hi, b = s_lo s_hi.
    a, bb = s_lo + s_hi, s_lo * s_hi
    for i, l in enumerate(lam0):
        coefficients = np.array([-width, -width * l, -lower[i] * a[i] * hp, -lower[i] * a[i] * hq * l])
        constant = -(X[0] + X[1] * l) - lower[i] * a[i] * (P + Q * l) + lower[i] * (l + bb[i])
        rows.append(coefficients), rhs.append(-constant)
    # Upper bands, one per tangent point s_k of s²: x1 + x2 l ≤ U·(l − 2 s_k s + s_k²).
    for s_k in (s_lo, 0.5 * (s_lo + s_hi), s_hi):
        for i, l in enumerate(lam0):
            coefficients = np.array([width, width * l, upper[i] * 2 * s_k[i] * hp, upper[i] * 2 * s_k[i] * hq * l])
            constant = (X[0] + X[1] * l) + upper[i] * 2 * s_k[i] * (P + Q * l) - upper[i] * (l + s_k[i] ** 2)
            rows.append(coefficients), rhs.append(-constant)
    A, b = np.array(rows), np.array(rhs)
    scale = np.maximum(np.abs(A).max(axis=1), np.abs(b))
    scale[scale == 0] = 1.0
    status, y = linear_program(np.zeros(4), A / scale[:, None], b / scale, np.array([-np.inf, -np.inf, -1, -1]),
                               np.array([np.inf, np.inf, 1, 1]))
    if status == INFEASIBLE:
        return False, None
    if status == UNDECIDED:
        # HiGHS reports numerical trouble on some thin boxes: never prune one, split it further.
        return True, np.array([X[0], X[1], P, Q])
    return True, np.array([X[0] + width * y[0], X[1] + width * y[1], P + hp * y[2], Q + hq * y[3]])


def best_at(p: float, q: float, lam0, V, u):
    """The Chebyshev fit of (x1, x2) at fixed (p, q), bands linearised (2·V·u·t·d ≫ (u·t)²·d): (x1, x2, p, q)."""
    d = lam0 - (p + q * lam0) ** 2
    if np.any(d <= 0):
        return None
    X = np.linalg.lstsq(np.column_stack([np.ones_like(lam0), lam0]), V ** 2 * d, rcond=None)[0]
    residual = V ** 2 * d - (X[0] + X[1] * lam0)
    width = 2 * V * u * d
    scale = width.min()
    # Variables (y1, y2, t): x = X + scale·y;  |scale·(y1 + y2 l) − residual| ≤ width·t.
    rows = np.vstack([np.column_stack([scale * np.ones_like(lam0), scale * lam0, -width]),
                      np.column_stack([-scale * np.ones_like(lam0), -scale * lam0, -width])])
    rhs = np.concatenate([residual, -residual])
    norm = np.abs(rows).max(axis=1)
    status, y = linear_program([0, 0, 1], rows / norm[:, None], rhs / norm, np.array([-np.inf, -np.inf, 0]),
                               np.full(3, np.inf))
    if status != OPTIMAL:
        return None
    return np.array([X[0] + scale * y[0], X[1] + scale * y[1], p, q])


def certify(lam0, speeds_kmh, last_digits, threshold: float = 0.5, max_boxes: int = 200_000,
            min_width: float = 1e-12, witness: bool = True) -> Certificate:
    """Certify (or fail to certify) that no (x1, x2, p, q) meets every row of Table 2 to within ``threshold``
    units of its last printed digit.  ``last_digits`` are the units u_i of the last printed digits (km/h).

    With ``witness`` (the default) each box that cannot be pruned is also searched for a point that meets the
    threshold, which ends the search early where one exists; without, only the pruning runs (fewer linear
    programs), for a threshold already known to lie below the optimum.
    """
    lam0 = np.asarray(lam0, float)
    V = np.asarray(speeds_kmh, float) / KMH_PER_MS
    u = np.asarray(last_digits, float) / KMH_PER_MS
    if not (lam0.shape == V.shape == u.shape) or lam0.ndim != 1 or len(lam0) < 4:
        raise ValueError("lam0, speeds_kmh and last_digits must be equal-length vectors of at least four rows")
    if threshold <= 0:
        raise ValueError(f"threshold must be positive, got {threshold!r}")
    region = _region(lam0)
    queue = [(0.0, 0, region)]
    count, tick = 0, 1
    best, best_misfit = None, np.inf
    while queue:
        _, _, box = heapq.heappop(queue)
        count += 1
        if count > max_boxes:
            return _result(False, threshold, count, best, best_misfit, lam0, speeds_kmh, last_digits,
                           f"gave up after {max_boxes} boxes")
        feasible, point = _relaxation(box, lam0, V, u, threshold)
        if not feasible:
            continue
        candidate = best_at(point[2], point[3], lam0, V, u) if witness else None
        misfit = np.abs(misfits(candidate, lam0, speeds_kmh, last_digits)).max() if candidate is not None else np.inf
        point = candidate if candidate is not None else point
        if np.isfinite(misfit) and misfit < best_misfit:
            best, best_misfit = point, misfit
        if misfit <= threshold:
            return _result(False, threshold, count, best, best_misfit, lam0, speeds_kmh, last_digits,
                           "found a point that meets the threshold")
        widths = (box[:, 1] - box[:, 0]) / (region[:, 1] - region[:, 0])
        k = int(np.argmax(widths))
        if box[k, 1] - box[k, 0] < min_width:
            return _result(False, threshold, count, best, best_misfit, lam0, speeds_kmh, last_digits,
                           f"a box narrower than {min_width:g} could not be pruned")
        middle = 0.5 * (box[k, 0] + box[k, 1])
        for half in ((box[k, 0], middle), (middle, box[k, 1])):
            child = box.copy()
            child[k] = half
            tick += 1
            # Promising boxes first when searching for a witness; otherwise the largest first.
            priority = float(misfit) if witness and np.isfinite(misfit) else -float(np.prod(widths))
            heapq.heappush(queue, (priority, tick, child))
    return _result(True, threshold, count, best, best_misfit, lam0, speeds_kmh, last_digits,
                   f"every box of (p, q) pruned: no parameter set meets Table 2 to within {threshold:g} units")


def _result(proved, threshold, count, best, best_misfit, lam0, speeds, digits, message) -> Certificate:
    binding = ()
    if best is not None:
        r = np.abs(misfits(best, lam0, speeds, digits))
        binding = tuple(int(i) for i in np.flatnonzero(r >= 0.99 * r.max()))
    return Certificate(proved, threshold, count, best, float(best_misfit), binding, message)


@dataclass(frozen=True)
class Minimax:
    """The Chebyshev fit of eq.(8) to Table 2, bracketed by a certificate."""

    misfit: float
    """The largest row misfit of the best fit found (units of the last printed digit): the optimum is ≤ it."""
    lower_bound: float
    """A threshold proven infeasible (``certificate``): the optimum is above it."""
    combinations: np.ndarray
    """(x1, x2, p, q) of the best fit."""
    row_misfits: np.ndarray
    binding: tuple
    """Rows at the largest misfit (within a fifth of the margin): the ones that fix the optimum."""
    certificate: Certificate


def minimax_fit(lam0, speeds_kmh, last_digits, start_threshold: float = 0.8, margin: float = 0.01,
                start=None) -> Minimax:
    """The smallest t such that some (x1, x2, p, q) meets every row of Table 2 to within t units.

    A Nelder–Mead descent over (p, q) of the Chebyshev fit in (x1, x2) (``best_at``) starts from ``start``'s (p, q)
    (e.g. the least-squares fit), or, without one, from a branch-and-bound point meeting ``start_threshold``;
    ``certify`` then shows ``misfit − margin`` infeasible, so the optimum lies in (lower_bound, misfit] whatever
    local optimum the descent found.
    """
    from scipy.optimize import minimize

    if not 0 < margin < start_threshold:
        raise ValueError(f"margin must lie in (0, start_threshold = {start_threshold:g}), got {margin!r}")
    lam0 = np.asarray(lam0, float)
    V, u = np.asarray(speeds_kmh, float) / KMH_PER_MS, np.asarray(last_digits, float) / KMH_PER_MS
    if start is None:
        found = certify(lam0, speeds_kmh, last_digits, threshold=start_threshold)
        if found.proved or found.best is None or found.best_misfit > start_threshold:
            raise ValueError(f"found no fit within {start_threshold:g} units ({found.message}): raise start_threshold")
        start = found.best

    def largest(pq):
        fit = best_at(pq[0], pq[1], lam0, V, u)
        return np.inf if fit is None else float(np.abs(misfits(fit, lam0, speeds_kmh, last_digits)).max())

    descent = minimize(largest, np.asarray(start, float)[2:], method="Nelder-Mead",
                       options=dict(xatol=1e-12, fatol=1e-10, maxiter=4000))
    fit = best_at(*descent.x, lam0, V, u)
    row_misfits = misfits(fit, lam0, speeds_kmh, last_digits)
    misfit = float(np.abs(row_misfits).max())
    proof = certify(lam0, speeds_kmh, last_digits, threshold=misfit - margin, witness=False)
    if not proof.proved:
        raise ConvergenceError(f"the descent stopped at {misfit:.4f} units, but {misfit - margin:.4f} could not be "
                           f"proven infeasible ({proof.message}): a better fit exists, e.g. {proof.best}")
    # Nelder–Mead levels the binding rows to a few 1e-4 units: a fifth of the margin tells them apart.
    binding = tuple(int(i) for i in np.flatnonzero(np.abs(row_misfits) >= misfit - margin / 5))
    return Minimax(misfit, misfit - margin, fit, row_misfits, binding, proof)
