"""The last freedoms of Table 1, pinned openly: three soft directions fitted to three §5.1 numbers.

The reconstruction (``reconstruction.family_member``) fits ``(a1..a7, m)`` to
Table 2 and the three Hopf values.  Three directions remain that those
numbers do not pin:

* ``r0_b``, the family coordinate r0·b (m²); on the branch a1 < a5, members that meet Table 2's floor and the
  three Hopf values exist over at least r0·b ∈ [0.333, 0.353] m² (``tests/test_table1.py``; an earlier, coarser
  scan had found 0.3385–0.344);
* ``q`` of eq.(8), which Table 2 fixes only to 0.0150 ± 0.0007;
* ``delta2``, δ2 of F_T (N/m⁵), printed to two digits (1.6e15 ± 3 %); only
  δ1/m is fixed (by the Hopf coefficient of §5), so the soft direction is
  the ratio δ2/δ1.

``INPUTS`` names the numbers of the paper that pin them: the speeds of LPC1,
LPC2 and PD1 (§5.1).  They were not chosen blind.  The uncalibrated
reconstruction had already been compared with them (the project's history,
2026-12-13: LPC1 and LPC2 within 3e-6 and 6e-5 relative, PD1 within 1.5e-6)
before they were made the calibration's inputs (2026-12-14); PD2, then
already known to be 3.6 km/h off, stayed a prediction.  Every number of §5
other than the inputs (PD2, the fold and flip coefficients, the
codimension-2 points of §5.2, ...) is a prediction of the calibrated set.
``calibrate`` solves the three equations by Newton's method with a
finite-difference Jacobian, from a starting parameter set; ``inputs``
selects other numbers for the explorations of the book (e.g. LPC1, PD1 and
PD2 together).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from ..conicity import type_b_extended
from ..continuation import continue_cycles
from ..model import WheelsetModel
from ..numerics.core.errors import ConvergenceError
from ..numerics.core.kinds import Kind
from ..numerics.continuation.settings import ContinuationSettings
from ..numerics.dynamics.sweeps import forked_map
from ..parameters import Parameters
from . import registry
from .numbers import SECTION51_MAX_AMPLITUDE, SECTION51_SPEEDS_KMH
from .reconstruction import eq8_combinations, family_member, q_uncertainty

DIRECTIONS = ("r0_b", "q", "delta2")
"""The soft directions, in the order of ``Coordinates``."""

R0B_PROBE = 5e-4
"""The step in r0·b (m²) over which responses are measured.  Not an uncertainty: the paper's numbers do not pin
r0·b at all (the family meets Table 2 and the Hopf values over a wide range of it, ``reconstruction.family_edges``)."""

DELTA2_PRINTED = "1.6e15"
"""δ2 as the paper prints it (N/m⁵); its uncertainty is half a unit of the last printed digit."""

TABLE2_RISE = 0.1
"""q's uncertainty: how far it moves before Table 2's largest misfit rises by this many units of the last digit."""


@lru_cache(maxsize=1)
def uncertainties() -> dict[str, float]:
    """The scale of each soft direction (absolute, in its unit), computed: q from Table 2's misfit profile
    (``reconstruction.q_uncertainty`` with ``TABLE2_RISE``, the larger side), δ2 from its printed digits, and for
    r0·b the probe ``R0B_PROBE``."""
    start = Parameters.reconstruction()
    _, below, above = q_uncertainty(eq8_combinations(start.coefficients, start.r0 * start.b), TABLE2_RISE)
    delta2 = registry.PaperNumber("δ2", "", "", "", DELTA2_PRINTED, "N/m⁵", "check", "reproduced", "").tolerance
    return {"r0_b": R0B_PROBE, "q": max(below, above), "delta2": delta2}

INPUTS = ("s51.lpc1.speed", "s51.lpc2.speed", "s51.pd1.speed")
"""The §5.1 numbers the calibration is fitted to (one per soft direction); see the module docstring for how
they were chosen."""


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
    settings = ContinuationSettings(stop_after=stop_after)
    branch = continue_cycles(m, m.hopf(), speed_kmh=SECTION51_SPEEDS_KMH, max_amplitude=SECTION51_MAX_AMPLITUDE,
                             settings=settings, coefficients=coefficients, progress=False)
    return branch.special


ROUTE_POSITIONS = {"s51.lpc1.speed": (Kind.LPC, 0), "s51.lpc2.speed": (Kind.LPC, 1), "s51.pd1.speed": (Kind.PD, 0),
                   "s51.pd2.speed": (Kind.PD, 1)}
"""Which special point of the §5.1 route each speed is: (kind, position among the points of that kind), in the
paper's order along the branch."""


def input_speeds(special, inputs=INPUTS) -> np.ndarray:
    """The speeds (km/h) of ``inputs`` (``ROUTE_POSITIONS``) in a list of special points; NaN where the route lacks one."""
    out = []
    for number_id in inputs:
        kind, k = ROUTE_POSITIONS[number_id]
        speeds = [s.speed_kmh for s in special if s.kind is kind]
        out.append(speeds[k] if len(speeds) > k else np.nan)
    return np.array(out)


def residuals(parameters: Parameters, inputs=INPUTS) -> np.ndarray:
    """Ours − paper for ``inputs`` (km/h)."""
    numbers = registry.load()
    paper = np.array([numbers[i].value for i in inputs])
    # The branch can stop after the last input (the route's order is the paper's), with one point to spare.
    last = max(list(ROUTE_POSITIONS).index(i) for i in inputs) + 1
    return input_speeds(section51(parameters, stop_after=last + 1), inputs) - paper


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


def calibrate(start: Parameters, tolerance_kmh: float = 1e-6, max_iterations: int = 12, inputs=INPUTS) -> Calibration:
    """Newton on the three coordinates until the three ``inputs`` (default LPC1, LPC2 and PD1) agree with the paper
    to ``tolerance_kmh``."""
    if len(inputs) != len(DIRECTIONS):
        raise ValueError(f"inputs must name {len(DIRECTIONS)} speeds of §5.1 (one per soft direction), got {inputs!r}")
    theta = coordinates_of(start).vector()
    history = []
    for _ in range(max_iterations):
        current = member(Coordinates(*theta), start)
        r = residuals(current, inputs)
        history.append((Coordinates(*theta), r))
        if not np.all(np.isfinite(r)):
            raise ConvergenceError(f"the §5.1 route lost a calibration point at {Coordinates(*theta)} (residuals {r})")
        if np.abs(r).max() < tolerance_kmh:
            return Calibration(current, Coordinates(*theta), r, history)
        J = np.empty((3, 3))
        for k in range(3):
            shifted = theta.copy()
            shifted[k] += STEPS[k] * theta[k]
            J[:, k] = (residuals(member(Coordinates(*shifted), start), inputs) - r) / (shifted[k] - theta[k])
        theta = theta - np.linalg.solve(J, r)
    raise ConvergenceError(f"the calibration did not converge in {max_iterations} iterations; history {history}")


@dataclass(frozen=True)
class Sensitivity:
    """How far a number moves when one soft direction moves by its scale (``uncertainties``)."""

    number_id: str
    direction: str
    value: float
    """The number on the base parameter set."""
    shift: float
    """The change per scale of the direction (the number's unit, linear response, see ``PROBE``); NaN
    where the number ceases to exist on one side (the route of bifurcations changes)."""


def perturbed(base: Parameters, direction: str, size: float) -> Parameters:
    """The family member with one soft direction moved by ``size`` times its uncertainty."""
    coordinates = coordinates_of(base).vector()
    coordinates[DIRECTIONS.index(direction)] += size * uncertainties()[direction]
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

    results = list(forked_map(job, jobs, workers))
    moved = {(i, task): result[i] for task, result in zip(jobs, results) for i in ids}
    return [Sensitivity(i, direction, values[i], (moved[i, (direction, 1.0)] - moved[i, (direction, -1.0)]) / (2 * PROBE))
            for direction in DIRECTIONS for i in ids]


def spread(shifts) -> float:
    """The combined shift of a number over the three soft directions (root sum of squares of the finite ones)."""
    finite = [s for s in shifts if np.isfinite(s)]
    return float(np.sqrt(np.sum(np.square(finite)))) if finite else float("nan")


def route(parameters: Parameters) -> list[tuple[Kind, float]]:
    """The §5.1 route of a parameter set: [(kind, km/h), ...] along the branch from the Hopf point."""
    return [(s.kind, s.speed_kmh) for s in section51(parameters)]


def route_scan(base: Parameters, sizes=(-1.0, -0.5, 0.5, 1.0), workers: int = 1) -> list[tuple[str, float, list]]:
    """The route with each soft direction moved by each of ``sizes`` uncertainties: [(direction, size, route)],
    computed in ``workers`` processes as ``sensitivities`` is."""
    tasks = [(direction, size) for direction in DIRECTIONS for size in sizes]
    routes = list(forked_map(lambda task: route(perturbed(base, *task)), tasks, workers))
    return [(direction, size, found) for (direction, size), found in zip(tasks, routes)]
