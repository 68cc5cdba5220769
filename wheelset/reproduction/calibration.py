"""The last freedoms of Table 1, pinned openly: three soft directions fitted to three declared §5.1 numbers.

The reconstruction (``reconstruction.family_member``) fits ``(a1..a7, m)`` to
Table 2 and the three Hopf values.  Three directions remain that those
numbers do not pin:

* ``r0_b``, the family coordinate r0·b (m²); fits exist only for
  r0·b ≈ 0.3385–0.344 m² on the branch a1 < a5;
* ``q`` of eq.(8), which Table 2 fixes only to 0.0150 ± 0.0007;
* ``delta2``, δ2 of F_T (N/m⁵), printed to two digits (1.6e15 ± 3 %); only
  δ1/m is fixed (by the Hopf coefficient of §5), so the soft direction is
  the ratio δ2/δ1.

``INPUTS`` declares, before anything is computed, which numbers of the paper
pin them: the speeds of LPC1, LPC2 and PD1 (§5.1).  Every other number of §5
(PD2, the fold and flip coefficients, the codimension-2 points of §5.2, ...)
is then a prediction.  ``calibrate`` solves the three equations by Newton's
method with a finite-difference Jacobian, from a starting parameter set.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..conicity import type_b_extended
from ..continuation import continue_cycles
from ..model import WheelsetModel
from ..parameters import Parameters
from . import registry
from .numbers import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH
from .reconstruction import eq8_combinations, family_member

DIRECTIONS = ("r0_b", "q", "delta2")
"""The soft directions, in the order of ``Coordinates``."""

UNCERTAINTY = {"r0_b": 5e-4, "q": 1.5e-4, "delta2": 0.05e15}
"""How far each direction can move unseen by the paper's own numbers (absolute, in its unit): r0·b and q
(1 %) by as much as raises Table 2's misfit by about 0.1 unit of its last digits above its floor of 0.9
(``reconstruction.fit_table2``), δ2 by half a unit of its last printed digit."""

INPUTS = ("s51.lpc1.speed", "s51.lpc2.speed", "s51.pd1.speed")
"""The §5.1 numbers declared as calibration inputs (one per soft direction), chosen before computing."""


@dataclass(frozen=True)
class Coordinates:
    r0_b: float
    """r0·b, m²."""
    q: float
    """q of eq.(8)."""
    delta2: float
    """δ2 of F_T, N/m⁵."""

    def vector(self) -> np.ndarray:
        return np.array([self.r0_b, self.q, self.delta2])


def coordinates_of(parameters: Parameters) -> Coordinates:
    r0_b = parameters.r0 * parameters.b
    return Coordinates(r0_b, float(eq8_combinations(parameters.coefficients, r0_b)[3]), parameters.delta2)


def member(coordinates: Coordinates, start: Parameters) -> Parameters:
    """The family member at these coordinates, nearest ``start`` (b and L as in ``start``)."""
    fit = family_member(coordinates.r0_b, start, q=coordinates.q)
    base = fit.parameters(b=start.b, L=start.L)
    return base.replace(delta2=float(coordinates.delta2), delta1=start.delta1)


def model(parameters: Parameters) -> WheelsetModel:
    """Eq.(26) with eq.(27): the model of §5."""
    return WheelsetModel(parameters, type_b_extended(), lateral_force=True)


def section51(parameters: Parameters, stop_after: int | None = None, coefficients: bool = False):
    """The special points of the §5.1 branch for a parameter set."""
    m = model(parameters)
    branch = continue_cycles(m, m.hopf(), speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE,
                             stop_after=stop_after, coefficients=coefficients, progress=False)
    return branch.special


def input_speeds(special) -> np.ndarray:
    """LPC1, LPC2 and PD1 (km/h) of a list of special points; NaN where the route lacks one."""
    folds = [s.speed_kmh for s in special if s.kind == "LPC"]
    flips = [s.speed_kmh for s in special if s.kind == "PD"]
    return np.array([folds[0] if folds else np.nan, folds[1] if len(folds) > 1 else np.nan,
                     flips[0] if flips else np.nan])


def residuals(parameters: Parameters) -> np.ndarray:
    """Ours − paper for ``INPUTS`` (km/h)."""
    numbers = registry.load()
    paper = np.array([numbers[i].value for i in INPUTS])
    return input_speeds(section51(parameters, stop_after=3)) - paper


@dataclass(frozen=True)
class Calibration:
    parameters: Parameters
    coordinates: Coordinates
    residual_kmh: np.ndarray
    """Ours − paper for ``INPUTS`` at the solution."""
    history: list
    """(coordinates, residuals) at each Newton iterate."""


STEPS = np.array([2e-6, 2e-5, 2e-5])
"""Relative finite-difference steps of the Jacobian (r0·b moves LPC2 by kilometres per hour per 0.1 %)."""


def calibrate(start: Parameters, tolerance_kmh: float = 1e-6, max_iterations: int = 12) -> Calibration:
    """Newton on the three coordinates until LPC1, LPC2 and PD1 agree with the paper to ``tolerance_kmh``."""
    theta = coordinates_of(start).vector()
    history = []
    for _ in range(max_iterations):
        current = member(Coordinates(*theta), start)
        r = residuals(current)
        history.append((Coordinates(*theta), r))
        if not np.all(np.isfinite(r)):
            raise RuntimeError(f"the §5.1 route lost a calibration point at {Coordinates(*theta)} (residuals {r})")
        if np.abs(r).max() < tolerance_kmh:
            return Calibration(current, Coordinates(*theta), r, history)
        J = np.empty((3, 3))
        for k in range(3):
            shifted = theta.copy()
            shifted[k] += STEPS[k] * theta[k]
            J[:, k] = (residuals(member(Coordinates(*shifted), start)) - r) / (shifted[k] - theta[k])
        theta = theta - np.linalg.solve(J, r)
    raise RuntimeError(f"the calibration did not converge in {max_iterations} iterations; history {history}")


@dataclass(frozen=True)
class Sensitivity:
    """How far a number moves when one soft direction moves across its ``UNCERTAINTY``."""

    number_id: str
    direction: str
    value: float
    """The number on the base parameter set."""
    shift: float
    """The change per UNCERTAINTY of the direction (the number's unit, linear response, see ``PROBE``); NaN
    where the number ceases to exist on one side (the route of bifurcations changes)."""


def perturbed(base: Parameters, direction: str, size: float) -> Parameters:
    """The family member with one soft direction moved by ``size`` times its uncertainty."""
    coordinates = coordinates_of(base).vector()
    coordinates[DIRECTIONS.index(direction)] += size * UNCERTAINTY[direction]
    return member(Coordinates(*coordinates), base)


PROBE = 0.1
"""Sensitivities are central differences over ±PROBE uncertainties, scaled to one: a linear response, taken
small because the pair PD1/PD2 exists only in a sliver of the family (at full uncertainty it vanishes)."""


def sensitivities(base: Parameters, ids, evaluate, workers: int = 1) -> list[Sensitivity]:
    """The shift of every number in ``ids`` (``evaluate(id, parameters)``) per uncertainty of each soft direction.

    The six perturbed parameter sets are independent: with ``workers`` > 1 they are computed in that many
    forked processes (each inherits what this one has computed)."""
    values = {i: evaluate(i, base) for i in ids}
    jobs = [(direction, sign) for direction in DIRECTIONS for sign in (-1.0, 1.0)]

    def job(task):
        direction, sign = task
        P = perturbed(base, direction, sign * PROBE)
        out = {}
        for i in ids:
            try:
                out[i] = evaluate(i, P)
            except LookupError:  # the number ceases to exist there
                out[i] = np.nan
        return out

    if workers > 1:
        import multiprocessing

        global _JOB
        _JOB = job
        with multiprocessing.get_context("fork").Pool(workers) as pool:
            results = pool.map(_run_job, jobs)
    else:
        results = [job(task) for task in jobs]
    moved = {(i, task): result[i] for task, result in zip(jobs, results) for i in ids}
    return [Sensitivity(i, direction, values[i], (moved[i, (direction, 1.0)] - moved[i, (direction, -1.0)]) / (2 * PROBE))
            for direction in DIRECTIONS for i in ids]


_JOB = None


def _run_job(task):
    # A forked worker finds the closure of ``sensitivities`` here (closures do not pickle).
    return _JOB(task)


def spread(shifts) -> float:
    """The combined shift of a number over the three soft directions (root sum of squares of the finite ones)."""
    finite = [s for s in shifts if np.isfinite(s)]
    return float(np.sqrt(np.sum(np.square(finite)))) if finite else float("nan")


def route(parameters: Parameters) -> list[tuple[str, float]]:
    """The §5.1 route of a parameter set: [(kind, km/h), ...] along the branch from the Hopf point."""
    return [(s.kind, s.speed_kmh) for s in section51(parameters)]


def route_scan(base: Parameters, sizes=(-1.0, -0.5, 0.5, 1.0)) -> list[tuple[str, float, list]]:
    """The route with each soft direction moved by each of ``sizes`` uncertainties: [(direction, size, route)]."""
    return [(direction, size, route(perturbed(base, direction, size))) for direction in DIRECTIONS for size in sizes]
