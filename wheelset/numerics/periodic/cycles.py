"""Branches of periodic orbits in one parameter: shooting as a continuation problem, its starts and drivers.

``PeriodicOrbitProblem`` poses the shooting equations of ``shooting`` with
one free parameter, unknowns ``u = (X, T, p)``, for the loop of ``palc``.
It brings its own events (``events``), its own end condition (an approach
to a homoclinic orbit, ``homoclinic``) and its starts:

* at a Hopf point (``start_at_hopf``): cycles of amplitude ``|z|`` exist at
  ``p − p_H ≈ −Re c1 |z|² / d1``, on either side, with period
  ``2π / (ω + Im c1 |z|²)``;
* through two nearby orbits (``start_at_orbits``);
* on a branch that crosses another at a known point along a known direction
  (``start_along``): the period-2 branch of a flip, the asymmetric branch of
  a symmetry-breaking pitchfork (``switching``).

A sign test sees an odd number of crossings only, so a step is also halved
when a multiplier near the unit circle moves by more than
``MAX_MULTIPLIER_JUMP``: a multiplier that dips below −1 and comes back
within one long step would otherwise hide two flips.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.linalg import norm

from ..continuation.corrector import correct
from ..continuation.events import BranchPoint
from ..continuation.palc import continuation
from ..continuation.problem import ContinuationProblem, Evaluation, free_position
from ..continuation.results import Branch
from ..core.checks import positive
from ..core.errors import RECOVERABLE, CorrectorFailure, IntegrationError, StartError
from ..core.kinds import Kind
from ..fields.flow import Flow
from . import cycle_events as cev
from . import homoclinic
from .cycle_points import CyclePoint, SpecialCycle
from .shooting import PeriodicOrbit, Shooting, check_symmetry

__all__ = ["CycleData", "MAX_MULTIPLIER_JUMP", "PeriodicOrbitProblem", "RELATIVE_AMPLITUDE", "Scales", "cycle_at",
           "first_amplitude", "from_hopf", "from_orbits"]

MAX_MULTIPLIER_JUMP = 0.1
"""Largest accepted change of a Floquet multiplier of modulus ≤ 2 between consecutive points."""


def watched_multipliers(orbit: PeriodicOrbit) -> np.ndarray:
    """The multipliers the events test: those of the half-period map for a symmetric cycle, else the Floquet ones."""
    return orbit.multipliers if orbit.half_map is None else orbit.half_multipliers


def multiplier_jump(old: np.ndarray, new: np.ndarray) -> float:
    """How far the multipliers near the unit circle moved: each new one to the nearest old one."""
    near = new[np.abs(new) <= 2.0]
    if near.size == 0:
        return 0.0
    return float(max(np.min(np.abs(old - m)) for m in near))


def _initial_amplitude(value, component: int) -> float:
    return positive(value, f"initial_amplitude (of the first cycle from a Hopf point, in the units of state "
                           f"component {component})")


RELATIVE_AMPLITUDE = 1e-2
"""The default first cycle from a Hopf point: this fraction of the equilibrium's size in the component the
amplitude is measured in (at least 1), so that it suits an equilibrium far from the origin as well as one at it,
and a component of order one beside a large one (the reactor's conversion beside its temperature)."""

START_TOLERANCE, START_ITERATIONS = 1e-9, 20
"""Newton's tolerance (in the continuation's weighted norm) and its iterations for a branch's first points."""


def first_amplitude(hopf, component: int = 0) -> float:
    """The default first amplitude at ``hopf``, in state ``component``:
    ``RELATIVE_AMPLITUDE · max(1, |x_H[component]|)``."""
    return RELATIVE_AMPLITUDE * max(1.0, float(abs(hopf.state[component])))


@dataclass(frozen=True)
class Scales:
    """The typical sizes of the unknowns, which set the arclength's metric (so that they weigh alike)."""

    state: object
    """One size per state component (or one for all)."""
    period: float
    parameter: float

    def weights(self, n: int, segments: int) -> np.ndarray:
        """The diagonal metric of ``u = (X, T, p)``: one over each size squared."""
        state = np.broadcast_to(np.asarray(self.state, dtype=float), (n,))
        return np.concatenate([np.tile(1 / state ** 2, segments), [1 / self.period ** 2, 1 / self.parameter ** 2]])


@dataclass
class CycleData:
    """What one evaluation of the shooting equations computed (the ``data`` of its ``Evaluation``)."""

    shooting: Shooting
    points: np.ndarray
    period: float
    parameters: np.ndarray
    runs: list

    @cached_property
    def orbit(self) -> PeriodicOrbit:
        """The orbit with its monodromy and multipliers (and half-period map, for a symmetric cycle)."""
        return self.shooting.orbit(self.points, self.period, self.parameters, self.runs)


class PeriodicOrbitProblem(ContinuationProblem):
    """Cycles of ``shooting.flow`` with parameter ``parameter_index`` free; ``u = (X, T, p)``.

    ``coefficients`` says whether the normal-form coefficients of located folds and flips are computed;
    the branch ends where its cycles come within ``homoclinic_distance`` of an equilibrium (``homoclinic``);
    ``label(u)`` says where a point is, for messages (default: the parameter's value).
    """

    def __init__(self, shooting: Shooting, parameters, parameter_index, scales: Scales, *,
                 amplitude_component: int = 0, coefficients: bool = True,
                 homoclinic_distance: float = homoclinic.DISTANCE, label=None,
                 initial_amplitude: float | None = None):
        self.shooting, self.flow = shooting, shooting.flow
        self.base = np.array(parameters, dtype=float)
        self.parameter_index = shooting.flow.field.parameter_index(parameter_index)
        n, m = shooting.dim, shooting.segments
        self.size = n * m + 1
        self.free = (self.size,)
        self.scales = scales
        self.weights = scales.weights(n, m)
        self.state_scale = np.sqrt(1 / self.weights[:n])
        self.amplitude_component = int(amplitude_component)
        self.coefficients = bool(coefficients)
        self.homoclinic = homoclinic.HomoclinicStop(self.flow, self, homoclinic_distance)
        self.label = label
        self.initial_amplitude = (None if initial_amplitude is None
                                  else _initial_amplitude(initial_amplitude, self.amplitude_component))
        self.reference = None

    @classmethod
    def for_hopf(cls, shooting: Shooting, hopf, initial_amplitude: float | None = None,
                 scales: Scales | None = None, **options) -> "PeriodicOrbitProblem":
        """The problem for the cycles born at ``hopf``, scaled (unless ``scales`` are given) by its eigenvector,
        ω and parameter.

        The first cycle's amplitude (in component ``amplitude_component``) is ``initial_amplitude``, by default
        ``RELATIVE_AMPLITUDE`` times the size of the equilibrium in that component (``first_amplitude``).  The states are weighed
        by 100 times the first cycle's size in each component, the period by 2π/ω and the parameter by its value.
        """
        component = options.get("amplitude_component", 0)
        initial_amplitude = (first_amplitude(hopf, component) if initial_amplitude is None
                             else _initial_amplitude(initial_amplitude, component))
        if scales is None:
            q = hopf.normal_form.q
            scales = Scales(2 * np.abs(q) / abs(q[component]) * initial_amplitude * 100, 2 * np.pi / hopf.omega,
                            abs(hopf.parameter) or 1.0)
        return cls(shooting, hopf.parameters, hopf.parameter_index, scales, initial_amplitude=initial_amplitude,
                   **options)

    def pack(self, orbit: PeriodicOrbit) -> np.ndarray:
        """The unknowns ``u`` of an orbit."""
        return np.concatenate([orbit.points.ravel(), [orbit.period, orbit.parameters[self.parameter_index]]])

    def unpack(self, u):
        """``(points, period, parameters)`` of the unknowns ``u``."""
        n, m = self.shooting.dim, self.shooting.segments
        p = self.base.copy()
        p[self.parameter_index] = u[-1]
        return u[:n * m].reshape(m, n), float(u[n * m]), p

    def evaluate(self, u) -> Evaluation:
        """The shooting residual and Jacobian in (X, T, p) at ``u``; ``data`` is a ``CycleData`` (rule 3)."""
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
        """The residual with the states divided by their scales and the phase row by ``|f|`` (rule 8)."""
        n, m = self.shooting.dim, self.shooting.segments
        scaled = residual[:n * m] / np.tile(self.state_scale, m)
        f_scale = np.linalg.norm(self.flow.rhs(self.reference, self.base)) if self.reference is not None else 1.0
        return float(np.linalg.norm(np.append(scaled, residual[-1] / (max(f_scale, 1e-300) * self.state_scale.max()))))

    def accept(self, u, evaluation) -> None:
        """The phase condition's anchor moves to the accepted cycle."""
        self.reference = self.unpack(u)[0][0].copy()

    def step_change(self, previous, current) -> float:
        """How far the watched multipliers moved, as a fraction of ``MAX_MULTIPLIER_JUMP`` (rule 9)."""
        return multiplier_jump(watched_multipliers(previous.data.orbit),
                               watched_multipliers(current.data.orbit)) / MAX_MULTIPLIER_JUMP

    def orbit(self, evaluation) -> PeriodicOrbit:
        """The orbit an evaluation computed (``problem.CycleProblem``)."""
        return evaluation.data.orbit

    def events(self) -> tuple:
        """Folds, flips (for symmetric cycles: pitchforks), tori and branch points."""
        if self.shooting.symmetry is not None:
            return (cev.Fold(coefficients=self.coefficients, bordered=True), cev.SymmetryBreaking(),
                    cev.NeimarkSacker(), BranchPoint())
        return (cev.Fold(coefficients=self.coefficients), cev.PeriodDoubling(coefficients=self.coefficients),
                cev.NeimarkSacker(), BranchPoint())

    def stop(self, point, points) -> str | None:
        """The branch ends where its cycles approach a homoclinic or heteroclinic orbit."""
        return self.homoclinic(point, points)

    def advice(self, points) -> str | None:
        """The discretisation's advice on the last cycle (rule 15; ``Shooting.advice``)."""
        return self.shooting.advice(points[-1].orbit) if points else None

    def _cycle(self, evaluation, u) -> dict:
        points, period, p = self.unpack(u)
        computed = evaluation.data.orbit
        orbit = PeriodicOrbit(points.copy(), period, p, computed.monodromy, computed.multipliers,
                              computed.segment_monodromies, computed.half_map, computed.symmetry)
        amplitude = self.shooting.amplitude(points, period, p, evaluation.data.runs, self.amplitude_component)
        return dict(parameter=float(u[-1]), period=period, amplitude=amplitude, multipliers=orbit.multipliers,
                    stable=orbit.stable, orbit=orbit)

    def point(self, evaluation, u) -> CyclePoint:
        """The ``results.CyclePoint`` of an accepted ``u`` (rule 4)."""
        return CyclePoint(**self._cycle(evaluation, u))

    def special_point(self, located, kind: Kind, coefficients, message) -> SpecialCycle:
        """The ``results.SpecialCycle`` of a located event (rule 5)."""
        bracket = (float(located.bracket[0][0]), float(located.bracket[1][0]))
        coefficient, invariant = coefficients
        return SpecialCycle(**self._cycle(located.state.evaluation, located.state.u), kind=kind,
                            coefficient=coefficient, coefficient_invariant=invariant, converged=located.converged,
                            bracket=bracket, message=message, bracket_values=located.bracket_values)

    def describe(self, u) -> str:
        """The caller's ``label`` of ``u``, or the parameter's value (rule 11)."""
        return self.label(u) if self.label is not None else f"parameter {u[-1]:.8g}"

    def describe_problem(self) -> str:
        """Which cycles, by how many shooting segments, with which parameter free (rule 12)."""
        kind = "symmetric cycles over half a period" if self.shooting.symmetry is not None else "cycles"
        return (f"{kind} of a {self.shooting.dim}-dimensional field by {self.shooting.segments}-segment shooting, "
                f"parameter {self.flow.field.parameter_names[self.parameter_index]} free")

    def work(self) -> tuple[int, int]:
        """The flow's integrations and steps so far (rule 14)."""
        return self.flow.integrations, self.flow.steps

    def free_position(self, parameter) -> int:
        """Where the free parameter ``parameter`` (name or index) sits in ``u`` (rule 13)."""
        return free_position(self.flow.field, (self.parameter_index,), self.free, parameter)

    def evaluation_of(self, orbit: PeriodicOrbit) -> Evaluation:
        """The evaluation at an orbit already on the branch (no Newton step); its anchor becomes the orbit's point."""
        self.reference = orbit.state.copy()
        return self.evaluate(self.pack(orbit))

    def start_at_orbits(self, first: PeriodicOrbit, second: PeriodicOrbit) -> tuple[Evaluation, Evaluation]:
        """The two starting evaluations of a branch through two nearby orbits."""
        return self.evaluation_of(first), self.evaluation_of(second)

    def start_at_hopf(self, hopf, amplitude: float | None = None) -> tuple[Evaluation, Evaluation]:
        """The two cycles at distances ``amplitude`` and twice that from ``hopf`` along its normal form's
        prediction, each corrected with the parameter free (``hopf_cycle``)."""
        if amplitude is None:
            amplitude = (first_amplitude(hopf, self.amplitude_component) if self.initial_amplitude is None
                         else self.initial_amplitude)
        if self.shooting.symmetry is not None:
            check_symmetry(self.flow, self.shooting.symmetry, hopf.parameters)
            q = hopf.normal_form.q
            if not np.allclose(self.shooting.symmetry @ q, -q, atol=1e-9):
                raise ValueError("the Hopf eigenvector q is not odd under the symmetry (S q ≠ −q): the cycles born "
                                 "here are not symmetric in the sense x(t + T/2) = S x(t)")
        return self.start_at_orbits(*(self.hopf_cycle(hopf, size) for size in (amplitude, 2 * amplitude)))

    def hopf_cycle(self, hopf, size: float) -> PeriodicOrbit:
        """The cycle of amplitude about ``size`` born at ``hopf``.

        The normal form predicts it (``p − p_H ≈ −Re c1 |z|² / d1``, period ``2π / (ω + Im c1 |z|²)``); Newton
        corrects it on the hyperplane through the prediction normal to its offset from the Hopf point, with the
        parameter and the period free.  At a fixed parameter the correction is ill-posed near the Hopf point
        (the cycle's radial multiplier is ``1 − O(|c1| |z|²)``); with the parameter free it is regular.
        """
        q, component = hopf.normal_form.q, self.amplitude_component
        z = size / (2 * abs(q[component]))
        p = np.array(hopf.parameters, dtype=float)
        p[hopf.parameter_index] = hopf.parameter - hopf.lyapunov * z ** 2 / hopf.transversality
        period = 2 * np.pi / (hopf.omega + hopf.c1.imag * z ** 2)
        where = (f"from the Hopf point at {self.describe(np.array([hopf.parameter]))} with amplitude {size:g} "
                 f"(in state component {component})")
        try:
            points = self.shooting.initial_points(hopf.state + 2 * np.real(z * q), period, p)
            predicted = np.concatenate([points.ravel(), [period, p[self.parameter_index]]])
            origin = np.concatenate([np.tile(hopf.state, self.shooting.segments),
                                     [2 * np.pi / hopf.omega, hopf.parameter]])
            self.reference = points[0].copy()
            u, evaluation, _ = correct(self, predicted, predicted - origin, START_TOLERANCE, START_ITERATIONS,
                                       anticipate=False)
        except RECOVERABLE as err:
            raise StartError(f"could not start {where}: {err}. A first cycle too small or too large for the "
                             f"problem fails so: try another initial_amplitude (larger if the Hopf point is "
                             f"nearly degenerate, smaller if the prediction is poor), or more shooting segments "
                             f"for a long or strongly unstable cycle") from err
        finally:
            self.reference = None
        orbit = self.shooting.orbit(*self.unpack(u), evaluation.data.runs)
        if np.linalg.norm(self.flow.rhs(orbit.state, orbit.parameters)) <= 1e-10 * max(1.0, norm(orbit.state)):
            raise StartError(f"the first cycle {where} collapsed onto the equilibrium; try a larger "
                             "initial_amplitude")
        return orbit

    def start_along(self, base: PeriodicOrbit, direction: np.ndarray, amplitude: float, where: str, reject=None):
        """A branch through ``base`` along ``direction`` (unknowns' space): ``base``'s evaluation and a corrected
        point at ``amplitude`` along it (in the state's units, as measured by its most heavily weighted
        component), retried shorter: how far Newton reaches the new branch depends on where on the cycle the
        section lies.  ``reject(orbit, size)``, if given, returns why a corrected orbit is not on the new branch
        (then the next size is tried), or None."""
        n = self.shooting.dim
        u0 = self.evaluation_of(base).u
        direction = direction / np.sqrt(direction @ (self.weights * direction))
        tried = []
        for size in amplitude / 2.0 ** np.arange(5):
            h = size * np.sqrt(self.weights[:n].max())
            try:
                u, evaluation, _ = correct(self, u0 + h * direction, direction, START_TOLERANCE,
                                           START_ITERATIONS)
            except RECOVERABLE as err:
                tried.append(f"{size:.3g}: {err}")
                continue
            second = self.shooting.orbit(*self.unpack(u), evaluation.data.runs)
            distance = np.sqrt((u - u0) @ (self.weights * (u - u0)))
            try:
                # the step fixes the distance along ``direction``; Newton may still have run off to another branch
                reason = (f"jumped {distance / abs(h):.3g} steps away from the start (onto another branch)"
                          if distance > JUMP_LIMIT * abs(h) else None if reject is None else reject(second, size))
            except RECOVERABLE as err:
                reason = f"could not be checked: {err}"
            if reason is None:
                return self.start_at_orbits(base, second)
            tried.append(f"{size:.3g}: {reason}")
        raise StartError(f"could not step onto the new branch at {where}; first steps tried "
                         f"(amplitude: outcome): {'; '.join(tried)}")


def from_orbits(problem: PeriodicOrbitProblem, first: PeriodicOrbit, second: PeriodicOrbit, settings=None,
                **loop) -> Branch:
    """Continue ``problem``'s branch through two nearby orbits (``loop``: ``palc.continuation``'s keywords)."""
    return continuation(problem, *problem.start_at_orbits(first, second), settings, **loop)


def from_hopf(problem: PeriodicOrbitProblem, hopf, settings=None, **loop) -> Branch:
    """Continue the cycles born at ``hopf`` (``problem`` from ``PeriodicOrbitProblem.for_hopf``)."""
    lo_hi = settings.bounds[0] if settings is not None and settings.bounds else None
    if lo_hi is not None and not lo_hi[0] <= hopf.parameter <= lo_hi[1]:
        raise ValueError(f"the Hopf point ({hopf.parameter:g}) lies outside the range [{lo_hi[0]:g}, {lo_hi[1]:g}]")
    return continuation(problem, *problem.start_at_hopf(hopf), settings, **{"start_is_special": True, **loop})


JUMP_LIMIT = 3.0
"""A first step onto a new branch whose corrected point lies more than this many step lengths from the start (in
the continuation's weighted norm) has converged onto some other branch, and is refused."""

def cycle_at(flow: Flow, near: CyclePoint, parameter: float, parameter_index, segments: int | None = None,
             amplitude_component: int = 0, other: CyclePoint | None = None) -> CyclePoint:
    """The cycle at exactly ``parameter``, corrected by shooting from the nearby branch point ``near``.

    For comparisons at a given parameter (e.g. with time integration) without
    interpolating along the branch.  With ``other``, a neighbour of ``near``
    on the branch on the far side of ``parameter``, Newton starts from the
    linear interpolation between the two (needed for strongly unstable
    cycles, whose Newton basin is small).  Raises ``ShootingError`` if Newton fails.
    """
    p = np.array(near.orbit.parameters, dtype=float)
    p[flow.field.parameter_index(parameter_index)] = parameter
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
