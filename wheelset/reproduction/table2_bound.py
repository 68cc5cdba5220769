"""No Table 1 fits all of Table 2 to its last printed digit: a certificate by linear programming over eq.(8).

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
region where every d_i > 0, either prunes every box (a proof that no
parameter set meets Table 2 to within ``t`` units, whatever Table 1 was) or
stops at a box too small to split, reporting its best point.
"""
from __future__ import annotations

import heapq
from dataclasses import dataclass

import numpy as np
from scipy.optimize import linprog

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


def _region(lam0) -> np.ndarray:
    """The bounding box [[p_lo, p_hi], [q_lo, q_hi]] of the (convex) set where every |p + q·l_i| < √l_i."""
    A = np.vstack([np.column_stack([np.ones_like(lam0), lam0]), -np.column_stack([np.ones_like(lam0), lam0])])
    b = np.concatenate([np.sqrt(lam0), np.sqrt(lam0)])
    box = []
    for k in (0, 1):
        c = np.zeros(2)
        c[k] = 1.0
        lo = linprog(c, A_ub=A, b_ub=b, bounds=[(None, None)] * 2, method="highs").fun
        hi = -linprog(-c, A_ub=A, b_ub=b, bounds=[(None, None)] * 2, method="highs").fun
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
    result = linprog(np.zeros(4), A_ub=A / scale[:, None], b_ub=b / scale,
                     bounds=[(None, None), (None, None), (-1, 1), (-1, 1)], method="highs")
    if result.status == 2:
        return False, None
    if result.status != 0:
        # Undecided (HiGHS reports numerical trouble on some thin boxes): never prune it, split it further.
        return True, np.array([X[0], X[1], P, Q])
    y = result.x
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
    result = linprog([0, 0, 1], A_ub=rows / norm[:, None], b_ub=rhs / norm,
                     bounds=[(None, None), (None, None), (0, None)], method="highs")
    if result.status != 0:
        return None
    return np.array([X[0] + scale * result.x[0], X[1] + scale * result.x[1], p, q])


def certify(lam0, speeds_kmh, last_digits, threshold: float = 0.5, max_boxes: int = 200_000,
            min_width: float = 1e-12) -> Certificate:
    """Prove (or fail to prove) that no (x1, x2, p, q) meets every row of Table 2 to within ``threshold``
    units of its last printed digit.  ``last_digits`` are the units u_i of the last printed digits (km/h)."""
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
        candidate = best_at(point[2], point[3], lam0, V, u)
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
            heapq.heappush(queue, (float(misfit) if np.isfinite(misfit) else np.inf, tick, child))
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


def minimax_fit(lam0, speeds_kmh, last_digits, start_threshold: float = 0.8, margin: float = 0.01) -> Minimax:
    """The smallest t such that some (x1, x2, p, q) meets every row of Table 2 to within t units.

    A branch-and-bound point meeting ``start_threshold`` starts a Nelder–Mead descent over (p, q) of the
    Chebyshev fit in (x1, x2) (``best_at``); ``certify`` then proves ``misfit − margin`` infeasible,
    so the optimum lies in (lower_bound, misfit].
    """
    from scipy.optimize import minimize

    if not 0 < margin < start_threshold:
        raise ValueError(f"margin must lie in (0, start_threshold = {start_threshold:g}), got {margin!r}")
    lam0 = np.asarray(lam0, float)
    V, u = np.asarray(speeds_kmh, float) / KMH_PER_MS, np.asarray(last_digits, float) / KMH_PER_MS
    start = certify(lam0, speeds_kmh, last_digits, threshold=start_threshold)
    if start.proved or start.best is None or start.best_misfit > start_threshold:
        raise ValueError(f"found no fit within {start_threshold:g} units ({start.message}): raise start_threshold")

    def largest(pq):
        fit = best_at(pq[0], pq[1], lam0, V, u)
        return np.inf if fit is None else float(np.abs(misfits(fit, lam0, speeds_kmh, last_digits)).max())

    descent = minimize(largest, start.best[2:], method="Nelder-Mead",
                       options=dict(xatol=1e-12, fatol=1e-10, maxiter=4000))
    fit = best_at(*descent.x, lam0, V, u)
    row_misfits = misfits(fit, lam0, speeds_kmh, last_digits)
    misfit = float(np.abs(row_misfits).max())
    proof = certify(lam0, speeds_kmh, last_digits, threshold=misfit - margin)
    if not proof.proved:
        raise RuntimeError(f"the descent stopped at {misfit:.4f} units, but {misfit - margin:.4f} could not be "
                           f"proven infeasible ({proof.message}): a better fit exists, e.g. {proof.best}")
    # Nelder–Mead levels the binding rows to a few 1e-4 units: a fifth of the margin tells them apart.
    binding = tuple(int(i) for i in np.flatnonzero(np.abs(row_misfits) >= misfit - margin / 5))
    return Minimax(misfit, misfit - margin, fit, row_misfits, binding, proof)
