"""One continuation loop, for every kind of curve: pseudo-arclength (or, for teaching, natural) continuation.

Each step predicts (along the tangent ``t``, or in the first free parameter
alone, ``settings.predictor``) and corrects with Newton's method
(``corrector``).  After each accepted step (the one between the two given
starting points too, unless the curve starts at a special point) the events' test functions are
compared with the previous ones; every event that changed sign is located
(``locate``) and the problem builds its special point.  The loop stops at
the settings' ``bounds`` (on their edge: the step that leaves the box is
corrected onto the edge it crosses, as AUTO's boundary), at ``max_points``, after ``stop_after`` special
points, when the curve closes, when the problem's or the caller's stop
condition says so, when an event's ``confirm`` finds that it turned back on itself (``errors.TurnedBack``), or
when the corrector fails with every step down to ``min_step``; with ``both_sides`` it then continues backwards
from the first point and joins the two halves.

The loop does not know what the problem is: cycles in one parameter and
codimension-2 curves in two run through the same code (``problem``).
"""
from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..core.errors import RECOVERABLE, CorrectorFailure, TurnedBack
from .contract import check_special_point, check_start
from .corrector import correct, tangent, weighted_norm
from .locate import locate
from .problem import ContinuationProblem, Evaluation, State
from .results import Branch, Counts, End, Status
from .settings import ContinuationSettings, Predictor

__all__ = ["NATURAL_SLOPE_LIMIT", "continuation"]

NATURAL_SLOPE_LIMIT = 10.0
"""With the natural predictor the state is corrected at a fixed parameter, so its correction is the branch's
slope times the step: accepted up to this slope (weighted), beyond which the step is retried shorter.  Near a
fold the slope grows without bound and the method fails there, rather than jump onto another branch."""


@dataclass
class _Side:
    """The running record of one side of a curve."""

    points: list = field(default_factory=list)
    special: list = field(default_factory=list)
    evaluations: int = 0
    newton_iterations: int = 0
    rejected: int = 0
    locations: int = 0
    farthest: float = 0.0
    """The largest weighted distance from the side's first point so far (for closing)."""


class _Counting:
    """The problem seen through a counter of its evaluations (the loop's, not the problem's, business)."""

    def __init__(self, problem, side: _Side):
        self.problem, self.side = problem, side

    def __getattr__(self, name):
        return getattr(self.problem, name)

    def evaluate(self, u):
        self.side.evaluations += 1
        return self.problem.evaluate(u)


def _predictor(settings, problem, state: State, h: float) -> tuple[np.ndarray, np.ndarray]:
    """The predicted point and the normal of the corrector's hyperplane."""
    if settings.predictor is Predictor.PSEUDO_ARCLENGTH:
        return state.u + h * state.tangent, state.tangent
    axis = np.zeros_like(state.u)
    position = problem.free[0]
    axis[position] = np.sign(state.tangent[position]) or 1.0
    # The parameter moves so that the weighted step is h, as along a tangent of the same length.
    return state.u + h * axis / np.sqrt(problem.weights[position]), axis


def _step(problem, current: State, h: float, settings, side: _Side):
    """One predicted and corrected step of length ``h``: the new state and Newton's iteration count."""
    predicted, normal = _predictor(settings, problem, current, h)
    u, evaluation, iterations = correct(problem, predicted, normal, settings.newton_tolerance,
                                        settings.newton_iterations)
    side.newton_iterations += iterations
    limit = h if settings.predictor is Predictor.PSEUDO_ARCLENGTH else NATURAL_SLOPE_LIMIT * h
    if weighted_norm(u - predicted, problem.weights) > limit:
        # Newton left the neighbourhood of the prediction: it found another branch, or none.
        raise CorrectorFailure(f"the correction ({weighted_norm(u - predicted, problem.weights):.3g}) was larger "
                               f"than {limit:.3g} (the step {h:.3g})")
    return State(u, tangent(evaluation.jacobian, current.tangent, problem.weights), evaluation), iterations


def _onto_edge(problem, current: State, new: State, settings) -> State:
    """``new`` if it lies in the box, else the point where the step from ``current`` crosses the box's edge,
    corrected onto it with the crossing parameter held (``new`` itself if that correction fails)."""
    values, before = problem.free_values(new.u), problem.free_values(current.u)
    if settings.inside(values) or not settings.inside(before):
        return new
    fractions = [((high if v > high else low) - b) / (v - b) if not low <= v <= high else np.inf
                 for v, b, (low, high) in zip(values, before, settings.bounds)]
    k = int(np.argmin(fractions))
    low, high = settings.bounds[k]
    position = problem.free[k]
    predicted = current.u + fractions[k] * (new.u - current.u)
    predicted[position] = high if values[k] > high else low
    axis = np.zeros_like(predicted)
    axis[position] = 1.0
    try:
        u, evaluation, _ = correct(problem, predicted, axis, settings.newton_tolerance, settings.newton_iterations,
                                   anticipate=False)
    except RECOVERABLE:
        return new
    u[position] = predicted[position]
    return State(u, tangent(evaluation.jacobian, current.tangent, problem.weights), evaluation)


def _events_found(problem, events, values, new_values, current: State, new: State, settings, side):
    """The special points of the step from ``current`` to ``new``, in the order of their arclength."""
    found = []
    # Where the new point lies along the tangent: h for pseudo-arclength, not for the natural predictor.
    reach = float(current.tangent @ (problem.weights * (new.u - current.u)))
    for event, before, after in zip(events, values, new_values):
        if event.crossed(problem, before, after, current, new):
            located = locate(problem, event, current, new.u, reach, before, after, settings)
            side.locations += 1
            coefficients, message = event.coefficients_reported(problem, located)
            point = problem.special_point(located, event.kind, coefficients, message)
            check_special_point(problem, point)
            point = event.annotate(point)
            found.append((located.position, replace(point, index=len(side.points))))
    return [point for _, point in sorted(found, key=lambda item: item[0])]


def _end_reason(problem, settings, side: _Side, new: State, point, stop, first_u) -> tuple[Status, str] | None:
    """Why the side ends at the point just accepted, or None to go on."""
    where = problem.describe(new.u)
    if not settings.inside(problem.free_values(new.u)):
        return Status.LEFT_DOMAIN, f"left the domain at {where}"
    if settings.on_edge(problem.free_values(new.u)):
        return Status.LEFT_DOMAIN, f"reached the domain's edge at {where}"
    reason = (stop(point, side.points) if stop is not None else None) or problem.stop(point, side.points)
    if reason:
        return Status.STOPPED, reason
    if (enough := _enough(settings, side, where)) is not None:
        return enough
    distance = weighted_norm(new.u - first_u, problem.weights)
    side.farthest = max(side.farthest, distance)
    if len(side.points) > 3 and side.farthest > 3 * settings.max_step and distance < settings.max_step:
        return Status.CLOSED, f"the curve closed at {where}"
    return None


def _enough(settings, side: _Side, where: str) -> tuple[Status, str] | None:
    """The end after ``settings.stop_after`` special points, or None before it."""
    if settings.stop_after is not None and len(side.special) >= settings.stop_after:
        return Status.STOPPED, f"stopped after {len(side.special)} special points, at {where}"
    return None


def _test_values(problem, events, state: State) -> list:
    """Each event's test function at ``state``."""
    return [event.value(problem, state) for event in events]


def _first_step(problem, events, first: Evaluation, current: State, values, settings, side, progress):
    """The special points between the two given points (``continuation``'s ``start_is_special``), or the end of
    the side if an event found the continuation turned back there."""
    start = State(first.u, tangent(first.jacobian, current.tangent, problem.weights), first)
    found, end = _events_or_end(problem, events, _test_values(problem, events, start), values, start, current,
                                settings, side)
    if end is None:
        side.special += found
        if found and progress is not None:
            progress.update(current.u, found)
    return end


def _events_or_end(problem, events, values, new_values, current: State, new: State, settings, side):
    """``(special points, None)`` of the step from ``current`` to ``new``, or ``(None, end)`` where an event
    found that the continuation turned back on itself there."""
    try:
        return _events_found(problem, events, values, new_values, current, new, settings, side), None
    except TurnedBack as err:
        return None, (Status.FAILED, _advised(problem, side, str(err)))


def _next_step(h: float, iterations: int, change: float, settings) -> float:
    """The length of the next step after an accepted one."""
    if iterations <= 3:
        h = min(h * settings.growth, settings.max_step)
    elif iterations >= 6:
        h = max(h * 0.7, settings.min_step)
    if change > 0:
        # Aim the next step at 80 % of what the problem allows, rather than overshoot and halve.
        h = max(min(h, h * 0.8 / change), settings.min_step)
    return h


def _accept(problem, side: _Side, u, evaluation: Evaluation, callback):
    problem.accept(u, evaluation)
    point = problem.point(evaluation, u)
    side.points.append(point)
    if callback is not None:
        callback(point)
    return point


def _retry(h: float, settings, side: _Side) -> float | None:
    """A shorter step after a rejection, or None below the minimum."""
    side.rejected += 1
    return h / 2 if h / 2 >= settings.min_step else None


def _one_side(problem, first: Evaluation, second: Evaluation, settings, events, stop, callback, progress,
              start_is_special: bool):
    """Continue from ``first`` through ``second``: the ``_Side`` record and how it ended."""
    side = _Side()
    problem = _Counting(problem, side)
    W = problem.weights
    start_direction = (second.u - first.u) / weighted_norm(second.u - first.u, W)
    _accept(problem, side, first.u, first, callback)
    current = State(second.u, tangent(second.jacobian, start_direction, W), second)
    values = _test_values(problem, events, current)
    if not start_is_special and (end := _first_step(problem, events, first, current, values, settings, side,
                                                     progress)) is not None:
        return side, *end
    _accept(problem, side, second.u, second, callback)
    if (enough := _enough(settings, side, problem.describe(second.u))) is not None:
        return side, *enough
    h = settings.step
    while len(side.points) < settings.max_points:
        try:
            new, iterations = _step(problem, current, h, settings, side)
        except RECOVERABLE as err:
            if (h := _retry(h, settings, side)) is None:
                return side, Status.FAILED, _advised(problem, side, (
                    f"the corrector failed at {problem.describe(current.u)} with every step down to "
                    f"{settings.min_step:g} (last: {err})"))
            continue
        change = problem.step_change(current.evaluation, new.evaluation)
        turned = new.tangent @ (W * current.tangent) < settings.min_turn_cosine
        if (change > 1 or turned) and h / 2 >= settings.min_step:
            side.rejected += 1
            h = max(h * min(0.5, 0.8 / change), settings.min_step) if change > 1 else h / 2
            continue
        new = _onto_edge(problem, current, new, settings)
        new_values = _test_values(problem, events, new)
        found, end = _events_or_end(problem, events, values, new_values, current, new, settings, side)
        if end is not None:
            return side, *end
        side.special += found
        point = _accept(problem, side, new.u, new.evaluation, callback)
        current, values = new, new_values
        if progress is not None:
            progress.update(new.u, found)
        ended = _end_reason(problem, settings, side, new, point, stop, first.u)
        if ended:
            return side, *ended
        h = _next_step(h, iterations, change, settings)
    return side, Status.MAX_POINTS, _advised(problem, side, f"reached {settings.max_points} points")


def _advised(problem, side: _Side, message: str) -> str:
    """``message`` with the problem's advice on why the side ended so (rule 15), if it has any."""
    advice = problem.advice(side.points)
    return message if advice is None else f"{message}; {advice}"


def _backwards(problem, first: Evaluation, second: Evaluation, settings) -> Evaluation:
    """The second point of the side behind ``first``: one corrected step the other way."""
    W = problem.weights
    back = -(second.u - first.u) / weighted_norm(second.u - first.u, W)
    direction = tangent(first.jacobian, back, W)
    problem.accept(first.u, first)
    _, evaluation, _ = correct(problem, first.u + settings.step * direction, direction, settings.newton_tolerance,
                               settings.newton_iterations)
    return evaluation


def _join(behind: _Side, ahead: _Side, ends, settings, problem) -> Branch:
    """The two sides as one curve, from the far end behind to the far end ahead (special points re-indexed)."""
    L = len(behind.points)
    points = list(reversed(behind.points[1:])) + ahead.points
    special = ([replace(s, index=L - s.index) for s in reversed(behind.special)]
               + [replace(s, index=L - 1 + s.index) for s in ahead.special])
    failed = [end for end in ends if end.status is Status.FAILED]
    status = (failed or [ends[1]])[0].status
    message = f"one end: {ends[0].message}; the other: {ends[1].message}"
    return Branch(points, special, status, message, settings, problem.describe_problem(),
                  _counts(behind) + _counts(ahead), tuple(ends))


def _counts(side: _Side) -> Counts:
    return Counts(side.evaluations, side.newton_iterations, side.rejected, side.locations)


def continuation(problem: ContinuationProblem, first: Evaluation, second: Evaluation,
                 settings: ContinuationSettings | None = None, events=None, stop=None, callback=None,
                 progress=None, start_is_special: bool = False) -> Branch:
    """Continue the curve of ``problem`` from two nearby points on it (``first`` → ``second``).

    ``events`` (the caller's, e.g. ``events.ParameterValue``) are watched besides the problem's own
    (``problem.events()``), never instead of them; ``stop(point, points)`` may end a side with a message (besides
    the problem's own ``stop``); ``callback(point)`` sees every accepted point; ``progress`` is an object with
    ``update(u, found)`` and ``close()`` (``progress.ProgressBar``) or None.  With ``settings.both_sides`` the
    curve is also continued backwards from ``first``, unless the first side closed.

    The events are watched from ``first`` on, the step to ``second`` included, unless ``start_is_special``: the
    curve starts at one of its own special points (the cycles from a Hopf point, a branch switch at a flip or a
    pitchfork), whose zero the first step would find again; then each side
    (the one behind too, with ``both_sides``) is watched from its second point on.
    """
    settings = ContinuationSettings() if settings is None else settings
    events = tuple(problem.events()) + tuple(events or ())
    check_start(problem, first, second, events, settings)
    work = problem.work()
    try:
        ahead, status, message = _one_side(problem, first, second, settings, events, stop, callback, progress,
                                           start_is_special)
        if settings.both_sides and status is not Status.CLOSED:
            behind_second = _backwards(problem, first, second, settings)
            behind, back_status, back_message = _one_side(problem, first, behind_second, settings, events, stop,
                                                          callback, progress, start_is_special)
            branch = _join(behind, ahead, (End(back_status, back_message), End(status, message)), settings, problem)
        else:
            branch = Branch(ahead.points, ahead.special, status, message, settings, problem.describe_problem(),
                            _counts(ahead), (End(status, message),))
    finally:
        if progress is not None:
            progress.close()
    done = problem.work()
    branch.counts = replace(branch.counts, integrations=done[0] - work[0], integration_steps=done[1] - work[1])
    branch.source = problem
    return branch
