"""Following a curve of bifurcations of cycles through a point on it, in both directions (``curves``, ``torus``).

``track`` starts the curve's problem at a special point of a branch (an LPC, PD or NS cycle), corrects it
onto the curve, steps along the curve's null direction and runs the loop of ``palc`` with
``both_sides``: each end stops where it leaves the box of the settings, where the curve closes, where its
cycles shrink to an equilibrium (``CurveProblem.stop``), or where it fails, each said in the curve's ``ends``.
The points run from one end to the other; a turning point that coincides with another codimension-2 point
is reported once, as that point.
"""
from __future__ import annotations

import numpy as np

from ..continuation.corrector import correct
from ..continuation.palc import continuation
from ..continuation.results import Branch
from ..continuation.settings import ContinuationSettings
from ..core.errors import RECOVERABLE, StartError
from ..periodic.shooting import PeriodicOrbit, Shooting
from .codim2_events import merge_turning_points
from .curves import CurveProblem, CurveScales

__all__ = ["DEFAULT_SETTINGS", "track"]

DEFAULT_SETTINGS = ContinuationSettings(step=0.01, max_step=0.1, max_points=600)
"""The settings of a curve unless given (bounds and both sides are added by ``track``)."""


def _null_direction(jacobian: np.ndarray) -> np.ndarray:
    """The unit null vector of the N×(N+1) Jacobian of a curve."""
    _, _, vh = np.linalg.svd(jacobian)
    return vh[-1]


def track(curve: type[CurveProblem], flow, orbit: PeriodicOrbit, free: tuple[int, int], bounds, *,
          settings: ContinuationSettings | None = None, segments: int | None = None, scales: CurveScales | None = None,
          events=(), callback=None, progress=None, **options) -> Branch:
    """The curve of type ``curve`` (``FoldCurveProblem``, ``FlipCurveProblem``, ``TorusCurveProblem``) through
    ``orbit`` in the parameters ``free``, both ways, within ``bounds = ((lo_a, hi_a), (lo_b, hi_b))``.

    ``segments`` default to the orbit's; ``options`` go to the problem (``amplitude_component``, ``label``,
    ``shrink``); ``events`` are watched besides the curve's own (e.g. ``events.ParameterValue``); ``callback``
    and ``progress`` go to the loop.
    """
    free = tuple(flow.field.parameter_index(i) for i in free)
    settings = (settings or DEFAULT_SETTINGS).replace(bounds=tuple(bounds), both_sides=True)
    segments = len(orbit.points) if segments is None else segments
    problem = curve(Shooting(flow, segments), orbit.parameters, free, scales or CurveScales.of(orbit, free, bounds),
                    **options)
    extra = problem.initial_extra(orbit)
    try:
        start = problem.start(orbit, extra)
        start = _onto_curve(problem, start, settings)
        t = _null_direction(start.jacobian)
        t = t / np.sqrt(t @ (problem.weights * t))
        _, second, _ = correct(problem, start.u + settings.step * t, t, settings.newton_tolerance,
                               settings.newton_iterations)
    except RECOVERABLE as err:
        raise StartError(f"could not start the {problem.kind} curve at "
                         f"{problem.describe(problem.pack(orbit, extra))}: {err}") from err
    branch = continuation(problem, start, second, settings, events=events, callback=callback, progress=progress)
    branch.special = merge_turning_points(branch.special)
    return branch


def _onto_curve(problem: CurveProblem, start, settings):
    """Newton at the starting point (a located special point is on the curve up to its location tolerance)."""
    t = _null_direction(start.jacobian)
    u, evaluation, _ = correct(problem, start.u, t, settings.newton_tolerance * 1e-2, 3 * settings.newton_iterations,
                               anticipate=False)
    problem.accept(u, evaluation)
    return problem.evaluate(u)
