"""Branches of periodic orbits in one parameter: shooting as a continuation problem, and its drivers.

``PeriodicOrbitProblem`` poses the shooting equations of ``shooting`` with
one free parameter, unknowns ``u = (X, T, p)``, for the loop of ``palc``.
The drivers start it

* from a Hopf point (``from_hopf``): cycles of amplitude ``|z|`` exist at
  ``p − p_H ≈ −Re c1 |z|² / d1``, on either side, with period
  ``2π / (ω + Im c1 |z|²)``;
* from two nearby orbits (``from_orbits``);
* on the period-2 branch of a flip (``from_period_doubling``), along the
  flip eigenfunction.

A sign test sees an odd number of crossings only, so a step is also halved
when a multiplier near the unit circle moves by more than
``MAX_MULTIPLIER_JUMP``: a multiplier that dips below −1 and comes back
within one long step would otherwise hide two flips.
"""
from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from . import events as ev
from . import homoclinic
from .flow import Flow, IntegrationError
from .palc import ContinuationSettings, continuation, correct, CorrectorFailure
from .problem import ContinuationProblem, Evaluation
from .results import Branch, CyclePoint, SpecialCycle
from .shooting import PeriodicOrbit, Shooting, ShootingError, check_symmetry

MAX_MULTIPLIER_JUMP = 0.1
"""Largest accepted change of a Floquet multiplier of modulus ≤ 2 between consecutive points."""


class ContinuationError(RuntimeError):
    """A continuation could not start: says where, and what was tried."""


def watched_multipliers(orbit: PeriodicOrbit) -> np.ndarray:
    """The multipliers the events test: those of the half-period map for a symmetric cycle, else the Floquet ones."""
    return orbit.multipliers if orbit.half_map is None else orbit.half_multipliers


def multiplier_jump(old: np.ndarray, new: np.ndarray) -> float:
    """How far the multipliers near the unit circle moved: each new one to the nearest old one."""
    near = new[np.abs(new) <= 2.0]
    if near.size == 0:
        return 0.0
    return float(max(np.min(np.abs(old - m)) for m in near))


def arclength_weights(n: int, segments: int, state_scale, period_scale: float, parameter_scale: float) -> np.ndarray:
    """Diagonal weights of ``(X, T, p)`` in the arclength, from their typical scales."""
    state_scale = np.broadcast_to(np.asarray(state_scale, dtype=float), (n,))
    return np.concatenate([np.tile(1 / state_scale ** 2, segments), [1 / period_scale ** 2, 1 / parameter_scale ** 2]])


@dataclass
class CycleData:
    """What one evaluation of the shooting equations computed."""

    shooting: Shooting
    points: np.ndarray
    period: float
    parameters: np.ndarray
    runs: list

    @cached_property
    def orbit(self) -> PeriodicOrbit:
        return self.shooting.orbit(self.points, self.period, self.parameters, self.runs)


class PeriodicOrbitProblem(ContinuationProblem):
    """Cycles of ``shooting.flow`` with parameter ``parameter_index`` free; ``u = (X, T, p)``."""

    def __init__(self, shooting: Shooting, parameters, parameter_index: int, *, state_scale, period_scale: float,
                 parameter_scale: float, amplitude_component: int = 0, label=None):
        self.shooting, self.flow = shooting, shooting.flow
        self.label = label
        self.base = np.array(parameters, dtype=float)
        self.parameter_index = int(parameter_index)
        n, m = shooting.dim, shooting.segments
        self.size = n * m + 1
        self.free = (self.size,)
        self.weights = arclength_weights(n, m, state_scale, period_scale, parameter_scale)
        self.state_scale = np.sqrt(1 / self.weights[:n])
        self.amplitude_component = int(amplitude_component)
        self.reference = None

    def pack(self, orbit: PeriodicOrbit) -> np.ndarray:
        return np.concatenate([orbit.points.ravel(), [orbit.period, orbit.parameters[self.parameter_index]]])

    def unpack(self, u):
        n, m = self.shooting.dim, self.shooting.segments
        p = self.base.copy()
        p[self.parameter_index] = u[-1]
        return u[:n * m].reshape(m, n), float(u[n * m]), p

    def evaluate(self, u) -> Evaluation:
        points, period, p = self.unpack(u)
        if not np.isfinite(period) or period <= 0:
            raise CorrectorFailure(f"the period went to {period:g}")
        reference = points[0] if self.reference is None else self.reference
        try:
            residual, jacobian, runs = self.shooting.system(points, period, p, (self.parameter_index,), reference,
                                                            track=self.amplitude_component)
        except IntegrationError as err:
            raise CorrectorFailure(f"the flow could not be integrated there: {err}") from err
        return Evaluation(np.array(u, dtype=float), residual, jacobian, CycleData(self.shooting, points, period, p, runs))

    def residual_norm(self, residual) -> float:
        n, m = self.shooting.dim, self.shooting.segments
        scaled = residual[:n * m] / np.tile(self.state_scale, m)
        f_scale = np.linalg.norm(self.flow.rhs(self.reference, self.base)) if self.reference is not None else 1.0
        return float(np.linalg.norm(np.append(scaled, residual[-1] / (max(f_scale, 1e-300) * self.state_scale.max()))))

    def accept(self, u, evaluation) -> None:
        self.reference = self.unpack(u)[0][0].copy()

    def step_change(self, previous, current) -> float:
        return multiplier_jump(watched_multipliers(previous.data.orbit),
                               watched_multipliers(current.data.orbit)) / MAX_MULTIPLIER_JUMP

    def orbit(self, evaluation) -> PeriodicOrbit:
        return evaluation.data.orbit

    def _cycle(self, evaluation, u) -> dict:
        points, period, p = self.unpack(u)
        computed = evaluation.data.orbit
        orbit = PeriodicOrbit(points.copy(), period, p, computed.monodromy, computed.multipliers,
                              computed.segment_monodromies, computed.half_map, computed.symmetry)
        amplitude = self.shooting.amplitude(points, period, p, evaluation.data.runs, self.amplitude_component)
        return dict(parameter=float(u[-1]), period=period, amplitude=amplitude, multipliers=orbit.multipliers,
                    stable=orbit.stable, orbit=orbit)

    def point(self, evaluation, u) -> CyclePoint:
        return CyclePoint(**self._cycle(evaluation, u))

    def special_point(self, kind, located, coefficient, invariant, message) -> SpecialCycle:
        bracket = (float(located.bracket[0][0]), float(located.bracket[1][0]))
        return SpecialCycle(**self._cycle(located.state.evaluation, located.state.u), kind=kind,
                            coefficient=coefficient, coefficient_invariant=invariant, converged=located.converged,
                            bracket=bracket, message=message, bracket_values=located.bracket_values)

    def describe(self, u) -> str:
        return self.label(u) if self.label is not None else f"parameter {u[-1]:.8g}"

    def evaluation_of(self, orbit: PeriodicOrbit) -> Evaluation:
        """The evaluation at an orbit already on the branch (no Newton step)."""
        u = self.pack(orbit)
        self.reference = orbit.state.copy()
        return self.evaluate(u)


def cycle_events(coefficients: bool = True, symmetric: bool = False) -> tuple:
    """The events watched along a branch of cycles (of symmetric cycles: folds, pitchforks, tori; ``events``)."""
    if symmetric:
        return (ev.Fold(coefficients=coefficients, bordered=True), ev.SymmetryBreaking(), ev.NeimarkSacker(),
                ev.BranchPoint())
    return (ev.Fold(coefficients=coefficients), ev.PeriodDoubling(coefficients=coefficients), ev.NeimarkSacker(),
            ev.BranchPoint())


def from_orbits(flow: Flow, first: PeriodicOrbit, second: PeriodicOrbit, parameter_index: int, parameter_range,
                *, state_scale, period_scale: float, parameter_scale: float, segments: int = 1,
                amplitude_component: int = 0, settings: ContinuationSettings | None = None,
                coefficients: bool = True, stop=None, stop_after: int | None = None, callback=None,
                progress=None, label=None, symmetry=None, homoclinic_distance: float = homoclinic.DISTANCE) -> Branch:
    """Continue the branch through two nearby orbits ``first`` → ``second`` (same number of segments).

    ``stop(point)`` may end the branch with a message; ``progress(problem)``
    makes a ``palc.ProgressBar``; ``label(u)`` says where a point is, for
    progress and messages (default: the parameter's value).  With
    ``symmetry = S`` the orbits are symmetric cycles over half a period (``shooting``).
    The branch also ends, saying so, where its cycles approach a homoclinic or heteroclinic orbit
    (``homoclinic``: within ``homoclinic_distance`` of an equilibrium, relative to their size).
    """
    settings = ContinuationSettings() if settings is None else settings
    shooting = Shooting(flow, segments, symmetry=symmetry)
    problem = PeriodicOrbitProblem(shooting, first.parameters, parameter_index, state_scale=state_scale,
                                   period_scale=period_scale, parameter_scale=parameter_scale,
                                   amplitude_component=amplitude_component, label=label)
    lo, hi = parameter_range
    start = problem.evaluation_of(first)
    then = problem.evaluation_of(second)
    if progress is not None:
        progress = progress(problem)
    global_stop = homoclinic.HomoclinicStop(flow, problem, homoclinic_distance,
                                            describe=lambda point: problem.describe(problem.pack(point.orbit)))

    def stops(point):
        return (stop(point) if stop is not None else None) or global_stop(point)

    return continuation(problem, start, then, settings, cycle_events(coefficients, symmetry is not None),
                        inside=lambda u: lo <= u[-1] <= hi, stop=stops, stop_after=stop_after, callback=callback,
                        progress=progress)


def first_cycles(flow: Flow, hopf, amplitude: float, amplitude_component: int, segments: int = 1, symmetry=None):
    """The two cycles of amplitudes ``amplitude`` and ``2·amplitude`` predicted by the Hopf normal form."""
    shooting = Shooting(flow, segments, symmetry=symmetry)
    q = hopf.normal_form.q

    def start(size):
        z = size / (2 * abs(q[amplitude_component]))
        offset = -hopf.lyapunov * z ** 2 / hopf.transversality
        p = np.array(hopf.parameters, dtype=float)
        p[hopf.parameter_index] = hopf.parameter + offset
        period = 2 * np.pi / (hopf.omega + hopf.c1.imag * z ** 2)
        try:
            return shooting.correct(hopf.state + 2 * np.real(z * q), period, p)
        except (ShootingError, IntegrationError) as err:
            raise ContinuationError(f"could not start from the Hopf point at parameter {hopf.parameter:.8g} with "
                                    f"amplitude {size:g}: {err}") from err

    return start(amplitude), start(2 * amplitude)


def from_hopf(flow: Flow, hopf, parameter_range, *, segments: int = 1, initial_amplitude: float = 1e-5,
              amplitude_component: int = 0, state_scale=None, parameter_scale: float | None = None,
              symmetry=None, **options) -> Branch:
    """Continue the cycles born at ``hopf`` while its parameter stays in ``parameter_range``.

    ``initial_amplitude`` is the first cycle's amplitude in component
    ``amplitude_component``; ``state_scale`` (per component, default from the
    Hopf eigenvector) and ``parameter_scale`` (default |p_H|) set the weights
    of the states and the parameter in the arclength; the period is scaled by
    2π/ω.  With ``symmetry = S`` (checked: the field must be equivariant, and the Hopf eigenvector odd,
    ``S q = −q``, so that the cycles born there are symmetric) the cycles are continued over half a period.
    Further ``options`` are those of ``from_orbits``.
    """
    lo, hi = parameter_range
    if not lo <= hopf.parameter <= hi:
        raise ValueError(f"the Hopf point ({hopf.parameter:g}) lies outside the range [{lo:g}, {hi:g}]")
    if isinstance(initial_amplitude, bool) or not isinstance(initial_amplitude, numbers.Real) \
            or not 0 < initial_amplitude < math.inf:
        raise ValueError(f"initial_amplitude (of the first cycle, in the units of state component "
                         f"{amplitude_component}) "
                         f"must be a positive finite number, got {initial_amplitude!r}")
    q = hopf.normal_form.q
    if state_scale is None:
        state_scale = 2 * np.abs(q) / abs(q[amplitude_component]) * initial_amplitude * 100
    if parameter_scale is None:
        parameter_scale = abs(hopf.parameter) or 1.0
    if symmetry is not None:
        symmetry = check_symmetry(flow, symmetry, hopf.parameters)
        if not np.allclose(symmetry @ q, -q, atol=1e-9):
            raise ValueError("the Hopf eigenvector q is not odd under the symmetry (S q ≠ −q): the cycles born here "
                             "are not symmetric in the sense x(t + T/2) = S x(t)")
    first, second = first_cycles(flow, hopf, initial_amplitude, amplitude_component, segments, symmetry)
    return from_orbits(flow, first, second, hopf.parameter_index, (lo, hi), state_scale=state_scale,
                       period_scale=2 * np.pi / hopf.omega, parameter_scale=parameter_scale, segments=segments,
                       amplitude_component=amplitude_component, symmetry=symmetry, **options)


def from_period_doubling(flow: Flow, pd: SpecialCycle, parameter_index: int, parameter_range, *, state_scale,
                         parameter_scale: float, amplitude: float, segments: int = 1, **options) -> Branch:
    """The period-2 branch born at the flip ``pd``: start from the doubled orbit along the flip eigenfunction."""
    orbit = pd.orbit
    values, vectors = np.linalg.eig(orbit.monodromy)
    v0 = np.real(vectors[:, int(np.argmin(np.abs(values + 1)))])
    v0 /= np.abs(v0).max()
    doubled_period = 2 * orbit.period
    base, direction = [], []
    for t in np.arange(segments) * doubled_period / segments:
        run = flow.run(orbit.state, t, orbit.parameters, direction=v0)
        base.append(run.x)
        direction.append(run.z1)
    shooting = Shooting(flow, segments)
    doubled = shooting.orbit(np.array(base), doubled_period, orbit.parameters)
    problem = PeriodicOrbitProblem(shooting, orbit.parameters, parameter_index, state_scale=state_scale,
                                   period_scale=doubled_period, parameter_scale=parameter_scale,
                                   amplitude_component=options.get("amplitude_component", 0))
    problem.reference = doubled.state.copy()
    n = flow.dim
    direction = np.concatenate([np.array(direction).ravel(), [0.0, 0.0]])
    direction /= np.sqrt(direction @ (problem.weights * direction))
    u0 = problem.pack(doubled)
    # The period-2 branch leaves the flip quadratically in the parameter; how far Newton reaches it
    # depends on where on the cycle the section lies, so a first step too long is retried shorter.
    tried = []
    for size in amplitude / 2.0 ** np.arange(5):
        h = size / np.abs(v0).max() * np.sqrt(problem.weights[:n].max())
        try:
            u, evaluation, _ = correct(problem, u0 + h * direction, direction, 1e-9, 20)
            break
        except (CorrectorFailure, np.linalg.LinAlgError) as err:
            tried.append(f"{size:.3g}: {err}")
    else:
        raise ContinuationError(f"could not step onto the period-2 branch at parameter {pd.parameter:.8g}; "
                                f"first steps tried (amplitude: outcome): {'; '.join(tried)}")
    second = Shooting(flow, segments).orbit(*problem.unpack(u), evaluation.data.runs)
    return from_orbits(flow, doubled, second, parameter_index, parameter_range, state_scale=state_scale,
                       period_scale=doubled_period, parameter_scale=parameter_scale, segments=segments, **options)


def cycle_at(flow: Flow, near: CyclePoint, parameter: float, parameter_index: int, segments: int | None = None,
             amplitude_component: int = 0, other: CyclePoint | None = None) -> CyclePoint:
    """The cycle at exactly ``parameter``, corrected by shooting from the nearby branch point ``near``.

    For comparisons at a given parameter (e.g. with time integration) without
    interpolating along the branch.  With ``other``, a neighbour of ``near``
    on the branch on the far side of ``parameter``, Newton starts from the
    linear interpolation between the two (needed for strongly unstable
    cycles, whose Newton basin is small).  Raises ``ShootingError`` if Newton fails.
    """
    p = np.array(near.orbit.parameters, dtype=float)
    p[parameter_index] = parameter
    shooting = Shooting(flow, len(near.orbit.points) if segments is None else segments,
                        symmetry=near.orbit.symmetry)
    state, period = near.orbit.state, near.period
    if other is not None and other.parameter != near.parameter:
        t = (parameter - near.parameter) / (other.parameter - near.parameter)
        state = (1 - t) * near.orbit.state + t * other.orbit.state
        period = (1 - t) * near.period + t * other.period
    orbit = shooting.correct(state, period, p)
    runs = shooting.runs(orbit.points, orbit.period, p, track=amplitude_component)
    amplitude = shooting.amplitude(orbit.points, orbit.period, p, runs, amplitude_component)
    return CyclePoint(float(parameter), orbit.period, amplitude, orbit.multipliers, orbit.stable, orbit)
