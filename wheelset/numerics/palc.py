"""One pseudo-arclength continuation loop, for every kind of curve, and its settings.

Each step predicts along the tangent ``t`` and corrects with Newton's method
on ``F(u) = 0`` plus ``tᵀ W (u − u_pred) = 0`` (``W`` the problem's diagonal
metric).  After each accepted step the events' test functions are compared
with the previous ones; an event that changed sign is located by the
Illinois (regula falsi) method on the arclength of the step, each trial
point corrected onto the curve.  A location that fails is reported with the
bracket it reached and ``converged = False``; it never raises.

The loop does not know what the problem is: cycles in one parameter and
codimension-2 curves in two run through the same code (``problem``).
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass, fields

import numpy as np

from .problem import ContinuationProblem, Evaluation
from .results import STATUS_CLOSED, STATUS_FAILED, STATUS_LEFT_DOMAIN, STATUS_MAX_POINTS, STATUS_STOPPED, Branch


ANTICIPATION_LIMIT = 1e3
"""An anticipated convergence is accepted only within this many tolerances of the evaluated point,
so that the multipliers reported with an accepted point are accurate to about 1e3·tolerance."""


class CorrectorFailure(RuntimeError):
    """Newton's method did not converge onto the curve from a predicted point."""


@dataclass(frozen=True)
class ContinuationSettings:
    """Step sizes (in the problem's weighted arclength), tolerances and limits of a continuation."""

    step: float = 0.02
    min_step: float = 1e-5
    max_step: float = 0.3
    max_points: int = 400
    newton_tolerance: float = 1e-9
    """Converged when the weighted Newton step is below this."""
    newton_iterations: int = 8
    locate_tolerance: float = 1e-9
    """A location stops when its arclength bracket is below this fraction of the step."""
    locate_iterations: int = 40
    growth: float = 1.5
    """Factor by which the step grows after an easy step (at most 3 Newton iterations)."""
    min_turn_cosine: float = 0.95
    """A step whose tangent turns by more than arccos of this (18°) is retried shorter: the curve bends
    there, and a long step may have crossed a fold onto another part of it (and over any event between)."""

    def __post_init__(self):
        for f in fields(self):
            value = getattr(self, f.name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                    or value <= 0:
                raise ValueError(f"continuation setting {f.name} must be a positive finite number, got {value!r}")
        for name in ("max_points", "newton_iterations", "locate_iterations"):
            if int(getattr(self, name)) != getattr(self, name):
                raise ValueError(f"continuation setting {name} must be a whole number, got {getattr(self, name)!r}")
        if self.max_points < 2:
            raise ValueError(f"max_points must be at least 2 (the two starting points), got {self.max_points}")
        if not self.min_step <= self.step <= self.max_step:
            raise ValueError(f"the steps must satisfy min_step ≤ step ≤ max_step, got {self.min_step} ≤ "
                             f"{self.step} ≤ {self.max_step}")
        if self.growth <= 1:
            raise ValueError(f"growth must be larger than 1, got {self.growth}")
        if self.min_turn_cosine >= 1:
            raise ValueError(f"min_turn_cosine must be below 1, got {self.min_turn_cosine}")


@dataclass
class State:
    """An accepted point of the curve: ``u``, its unit tangent and the corrector's last evaluation."""

    u: np.ndarray
    tangent: np.ndarray
    evaluation: Evaluation


@dataclass
class Located:
    """The outcome of locating an event between two accepted points."""

    state: State
    converged: bool
    bracket: tuple
    """The free parameters' values at the two ends of the final bracket."""
    message: str
    bracket_values: tuple = (np.nan, np.nan)
    """The event's test function at the two ends of the final bracket (opposite signs, or one of them 0)."""
    position: float = np.nan
    """Where in the step (arclength from its start) the point lies: events found in one step are ordered by it."""


def weighted_norm(vector: np.ndarray, weights: np.ndarray) -> float:
    return float(np.sqrt(vector @ (weights * vector)))


def tangent(jacobian: np.ndarray, previous: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """The unit tangent (weighted norm) of the curve, oriented like ``previous``."""
    bordered = np.vstack([jacobian, previous * weights])
    t = np.linalg.solve(bordered, np.concatenate([np.zeros(jacobian.shape[0]), [1.0]]))
    return t / weighted_norm(t, weights)


def correct(problem: ContinuationProblem, predicted: np.ndarray, direction: np.ndarray, tolerance: float,
            max_iterations: int, anticipate: bool = True):
    """Newton onto the curve on the hyperplane through ``predicted`` ⟂ ``direction``.

    Converged when the weighted step is below ``tolerance``; with
    ``anticipate``, also when quadratic convergence predicts the next step
    (‖Δ_k‖³/‖Δ_{k−1}‖²) below it and ‖Δ_k‖ is below ``ANTICIPATION_LIMIT``
    tolerances, which saves the iteration that would only confirm it (the
    returned evaluation is then that small step away from ``u``: close
    enough for tangents, multipliers and test-function signs, not for
    locating an event, which therefore calls with ``anticipate=False``).
    Also converged when the step stalls at the noise floor: the residual
    is at rounding level and further steps only wander.  Returns
    ``(u, evaluation, iterations)``; raises ``CorrectorFailure`` saying what
    it reached.
    """
    W = problem.weights
    u = predicted.copy()
    row = direction * W
    previous_step = previous_residual = math.inf
    for iteration in range(1, max_iterations + 1):
        evaluation = problem.evaluate(u)
        residual = np.append(evaluation.residual, row @ (u - predicted))
        residual_norm = problem.residual_norm(evaluation.residual)
        if not np.all(np.isfinite(residual)):
            raise CorrectorFailure(f"the residual is not finite after {iteration} Newton iterations")
        try:
            step = np.linalg.solve(np.vstack([evaluation.jacobian, row]), -residual)
        except np.linalg.LinAlgError as err:
            raise CorrectorFailure(f"singular Jacobian at Newton iteration {iteration}: {err}") from err
        u = u + step
        size = weighted_norm(step, W)
        if size < tolerance or (anticipate and iteration >= 2 and size < ANTICIPATION_LIMIT * tolerance
                                and size ** 3 < tolerance * previous_step ** 2):
            return u, evaluation, iteration
        if iteration >= 3 and residual_norm < 1e-11 and residual_norm > 0.1 * previous_residual \
                and size > 0.5 * previous_step and size < 1e3 * tolerance:
            return u - step, evaluation, iteration
        previous_step, previous_residual = size, residual_norm
    raise CorrectorFailure(f"Newton did not converge in {max_iterations} iterations (last weighted step "
                           f"{size:.2e}, residual {residual_norm:.2e})")


class ProgressBar:
    """A tqdm bar over the points of a continuation, with the position and the special points so far.

    It appears only once a continuation has run for ``delay`` seconds (short ones stay silent) and
    disappears when it ends; ``WHEELSET_PROGRESS=0`` in the environment switches every bar off.
    """

    def __init__(self, total: int, describe, description: str = "continuation", delay: float = 1.0):
        from tqdm.auto import tqdm

        disable = os.environ.get("WHEELSET_PROGRESS", "1").strip().lower() in ("0", "false", "no", "off")
        self.bar = tqdm(total=total, desc=description, leave=False, dynamic_ncols=True, delay=delay,
                        disable=disable)
        self.describe = describe
        self.found: list[str] = []

    def update(self, u, new_special=()):
        self.found += [s.kind for s in new_special]
        tail = f" | {' '.join(self.found)}" if self.found else ""
        self.bar.set_postfix_str(self.describe(u) + tail, refresh=False)
        self.bar.update(1)

    def close(self):
        self.bar.close()


def continuation(problem: ContinuationProblem, first: Evaluation, second: Evaluation,
                 settings: ContinuationSettings, events=(), inside=None, stop=None, closes=None,
                 stop_after: int | None = None, callback=None, progress=None) -> Branch:
    """Continue the curve of ``problem`` from two nearby points on it (``first`` → ``second``).

    ``events`` are ``events.Event`` objects.  ``inside(u)`` is False once the
    curve leaves its domain (parameter range, box); ``stop(point)`` ends it
    on the problem's own condition (e.g. an amplitude limit) and returns a
    message or None; ``closes(u)`` is True when the curve has come back to
    its start; ``stop_after`` ends it after that many special points.
    ``callback(point)`` sees every accepted point; ``progress`` is a
    ``ProgressBar`` or None.
    """
    W = problem.weights
    t0 = second.u - first.u
    t0 = t0 / weighted_norm(t0, W)
    current = State(second.u, tangent(second.jacobian, t0, W), second)
    problem.accept(first.u, first)
    points = [problem.point(first, first.u)]
    problem.accept(second.u, second)
    points.append(problem.point(second, second.u))
    for point in points:
        if callback:
            callback(point)
    values = [event.value(problem, current) for event in events]
    special = []
    h = settings.step
    status, message = STATUS_MAX_POINTS, f"reached {settings.max_points} points"
    while len(points) < settings.max_points:
        predicted = current.u + h * current.tangent
        try:
            u, evaluation, iterations = correct(problem, predicted, current.tangent,
                                                settings.newton_tolerance, settings.newton_iterations)
            if weighted_norm(u - predicted, W) > h:
                # Newton left the neighbourhood of the prediction: it found another branch, or none.
                raise CorrectorFailure(f"the correction ({weighted_norm(u - predicted, W):.3g}) was larger "
                                       f"than the step ({h:.3g})")
            new = State(u, tangent(evaluation.jacobian, current.tangent, W), evaluation)
        except (CorrectorFailure, np.linalg.LinAlgError, ArithmeticError, RuntimeError) as err:
            h /= 2
            if h < settings.min_step:
                status = STATUS_FAILED
                message = (f"the corrector failed at {problem.describe(current.u)} with every step down to "
                           f"{settings.min_step:g} (last: {err})")
                break
            continue
        change = problem.step_change(current.evaluation, new.evaluation)
        if change > 1 and h / 2 >= settings.min_step:
            h = max(h * min(0.5, 0.8 / change), settings.min_step)
            continue
        if new.tangent @ (W * current.tangent) < settings.min_turn_cosine and h / 2 >= settings.min_step:
            h /= 2
            continue
        new_values = [event.value(problem, new) for event in events]
        found = []
        for event, before, after in zip(events, values, new_values):
            if event.crossed(before, after, current, new):
                located = locate(problem, event, current, new.u, h, before, after, settings)
                found.append((located.position, event.special_point(problem, located)))
        found = [point for _, point in sorted(found, key=lambda item: item[0])]
        special += found
        problem.accept(new.u, new.evaluation)
        point = problem.point(new.evaluation, new.u)
        points.append(point)
        current, values = new, new_values
        if callback:
            callback(point)
        if progress is not None:
            progress.update(new.u, found)
        if inside is not None and not inside(new.u):
            status, message = STATUS_LEFT_DOMAIN, f"left the domain at {problem.describe(new.u)}"
            break
        reason = stop(point) if stop is not None else None
        if reason:
            status, message = STATUS_STOPPED, reason
            break
        if stop_after is not None and len(special) >= stop_after:
            status = STATUS_STOPPED
            message = f"stopped after {len(special)} special points, at {problem.describe(new.u)}"
            break
        if closes is not None and len(points) > 3 and closes(new.u):
            status, message = STATUS_CLOSED, f"the curve closed at {problem.describe(new.u)}"
            break
        if iterations <= 3:
            h = min(h * settings.growth, settings.max_step)
        elif iterations >= 6:
            h = max(h * 0.7, settings.min_step)
        if change > 0:
            # Aim the next step at 80 % of what the problem allows, rather than overshoot and halve.
            h = max(min(h, h * 0.8 / change), settings.min_step)
    if progress is not None:
        progress.close()
    return Branch(points, special, status, message)


def locate(problem: ContinuationProblem, event, start: State, end: np.ndarray, h: float, g0: float, g1: float,
           settings: ContinuationSettings) -> Located:
    """The zero of ``event``'s test function on the arclength ``s ∈ (0, h)`` from ``start``.

    Illinois method; a trial point whose corrector fails is replaced by the
    bracket's midpoint, and if that fails too the location ends, not
    converged, with the bracket it reached.  A bracket whose ends lie on two
    branches (close in arclength, apart in state) counts as converged only
    if they are within a thousandth of the step, and says so.
    """
    def trial(s):
        u, evaluation, _ = correct(problem, start.u + s * start.tangent, start.tangent,
                                   1e-2 * settings.newton_tolerance, 3 * settings.newton_iterations,
                                   anticipate=False)
        state = State(u, tangent(evaluation.jacobian, start.tangent, problem.weights), evaluation)
        return state, event.value(problem, state)

    a, b, ga, gb = 0.0, h, g0, g1
    ends = {0.0: start.u, h: end}
    values = {0.0: g0, h: g1}
    best, converged, message = None, False, ""
    for _ in range(settings.locate_iterations):
        s = b - gb * (b - a) / (gb - ga) if gb != ga else 0.5 * (a + b)
        if not min(a, b) < s < max(a, b):
            s = 0.5 * (a + b)
        try:
            state, g = trial(s)
        except (CorrectorFailure, np.linalg.LinAlgError, ArithmeticError, RuntimeError):
            s = 0.5 * (a + b)
            try:
                state, g = trial(s)
            except (CorrectorFailure, np.linalg.LinAlgError, ArithmeticError, RuntimeError) as err:
                message = f"the corrector failed inside the bracket ({err})"
                break
        best = state
        ends[s] = state.u
        values[s] = g
        if np.sign(g) == np.sign(gb):
            ga *= 0.5
        else:
            a, ga = b, gb
        width = abs(s - b)
        b, gb = s, g
        if g == 0 or width <= settings.locate_tolerance * h:
            # A bracket can also shrink onto a jump: trial points that the corrector carried onto a crossing
            # branch lie close in arclength but far apart in state.  (The test function itself is no guide:
            # at a genuine branch point the tangent, and with it the BP test function, is ill-conditioned.)
            # Beside a branch point the two branches are close, so ends on both still locate it, to their gap:
            # accepted up to a thousandth of the step, and said.
            gap = weighted_norm(ends[s] - ends[a], problem.weights)
            if gap > 10 * (abs(s - a) + settings.newton_tolerance):
                converged = gap <= 1e-3 * h
                message = (f"the bracket shrank in arclength to {abs(s - a):.2g} but its ends lie {gap:.2g} apart "
                           f"(the step was {h:.2g}): the corrector reached two branches there"
                           + (", so the point is located only to that gap" if converged else ""))
            else:
                converged = True
            break
    else:
        message = f"no convergence in {settings.locate_iterations} iterations"
    if best is None:
        best = start
    lower, upper = sorted((a, b))
    bracket = (problem.free_values(ends[lower]), problem.free_values(ends[upper]))
    position = 0.5 * (a + b) if np.isfinite(a + b) else np.nan
    located = Located(best, converged, bracket, message, (float(values[lower]), float(values[upper])), position)
    return event.confirm(problem, located) if located.converged else located
