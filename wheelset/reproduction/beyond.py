"""*Beyond the paper*: symmetry breaking on an even conicity, the way from eq.(27)'s even part to eq.(27), the
orbit diagrams against the continuation, and the period-doubling cascade (the page shows and checks these).

* ``even_model``: type B with amplitude 0.35 and the lateral force (even conicity: equivariant under S = −I);
  ``symmetric_branch`` its cycles from the Hopf point, continued as symmetric cycles over half a period;
  ``pitchforks`` the branch of asymmetric cycles switched onto at each symmetry-breaking pitchfork and what
  it does as it leaves (``Leaving``);
* ``blend_model`` and ``epsilon_routes``: eq.(27) as E + εO (its even and odd parts), the §5.1 route at several ε,
  and ``epsilon_curves``, the flip and fold curves in the plane (v, ε);
* ``orbit_diagrams``: the two stepped orbit diagrams of the page (eq.(27) across the bubble, type B across the
  cascade), computed side by side; ``reached`` names the continuation's cycle each settled step is;
* ``cascade``: the flips of the period-doubling cascade of type B's asymmetric cycles; ``periodic_window``, a
  window of periodic motion above it, confirmed by shooting (``shoot_settled``).
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np

from .. import conicity
from ..codim2 import track
from ..continuation import continue_cycles, period_doubling_cascade, switch_at_period_doubling, \
    switch_at_symmetry_breaking
from ..model import WheelsetModel
from ..numerics import ContinuationSettings, Kind, lyapunov_exponents, poincare_section
from ..numerics.core.errors import RECOVERABLE
from ..numerics.dynamics.sweeps import forked_map
from ..units import MM_PER_M
from . import numbers
from .orbit_diagram import period, section_values, stable_cycles_at, unexplained

__all__ = ["EQ27_DOWN_AND_UP", "EVEN_SPAN_KMH", "Leaving", "NEAR_SPECIAL_KMH", "blend_model", "branch_section_values", "cascade",
           "distance_from_critical", "epsilon_curves", "epsilon_routes", "even_model", "orbit_diagrams",
           "period_two_branch", "periodic_window", "Window", "pitchforks", "spectra_on_the_branch", "Reached", "reached", "settled_steps", "symmetric_branch"]

EVEN_SPAN_KMH = (60.0, 250.0)
"""The speeds over which type B's cycles are followed."""
NEAR_SPECIAL_KMH = 0.03
"""A step of an orbit diagram within this of a located fold or flip has not settled (a multiplier near ±1)."""


@lru_cache(maxsize=1)
def even_model() -> WheelsetModel:
    return WheelsetModel(conicity=conicity.type_b(0.35), lateral_force=True)


@lru_cache(maxsize=1)
def symmetric_branch():
    model = even_model()
    return continue_cycles(model, model.hopf(), speed_kmh=EVEN_SPAN_KMH, progress=False)


def distance_from_critical(special) -> float:
    """How far the located point's half-period map is from its critical eigenvalue: −1 at a pitchfork; the second
    +1 at a fold (a double eigenvalue there, which an error ε of the location splits by about √ε)."""
    h = special.orbit.half_multipliers
    if special.kind is Kind.SBP:
        return float(np.min(np.abs(h + 1.0)))
    return float(sorted(np.abs(h - 1.0))[1])


@dataclass(frozen=True)
class Leaving:
    """What the asymmetric cycles born at a pitchfork do as they leave it."""

    pitchfork: object
    branch: object
    nearest_fold_kmh: float
    """Speed from the pitchfork to the nearest fold of the symmetric branch."""
    before_flip: int
    """Cycles of the branch between the pitchfork and its first flip."""
    stable_before_flip: int
    """Of those, the stable ones."""
    largest_multiplier: float
    """The largest modulus of a non-trivial multiplier among them, past the first step."""

    @property
    def flip(self):
        return self.branch.of_kind(Kind.PD)[0]

    def summary(self) -> str:
        special = ", ".join(f"{s.kind.label} {s.speed_kmh:.3f}" for s in self.branch.special)
        return (f"{self.stable_before_flip} of {self.before_flip} cycles before the flip stable (largest multiplier "
                f"{self.largest_multiplier:.3f}); {special}")


@lru_cache(maxsize=1)
def pitchforks() -> tuple[Leaving, ...]:
    """The asymmetric branch at each pitchfork of ``symmetric_branch`` (60 cycles; four shooting segments past the
    first, where the cycles are long and unstable) and how it leaves."""
    model, symmetric = even_model(), symmetric_branch()
    folds = [s.speed_kmh for s in symmetric.of_kind(Kind.LPC)]
    found = []
    for k, sbp in enumerate(symmetric.of_kind(Kind.SBP)):
        branch = switch_at_symmetry_breaking(model, sbp, speed_kmh=EVEN_SPAN_KMH, progress=False,
                                             segments=1 if k == 0 else 4,
                                             settings=ContinuationSettings(max_points=60))
        flips = branch.of_kind(Kind.PD)
        before = branch.points[1:flips[0].index] if flips else branch.points[1:]
        largest = max((float(np.abs(c.orbit.nontrivial_multipliers).max()) for c in before[1:]), default=np.nan)
        found.append(Leaving(sbp, branch, min(abs(sbp.speed_kmh - f) for f in folds), len(before),
                             sum(c.stable for c in before), largest))
    return tuple(found)


@lru_cache(maxsize=1)
def blend_model() -> WheelsetModel:
    return WheelsetModel(conicity=conicity.SymmetryBlend(conicity.type_b_extended()), lateral_force=True)


@lru_cache(maxsize=None)
def epsilon_routes(epsilons=(0.0, 0.5, 0.9, 1.0)) -> dict:
    """ε → (its Hopf point, the §5.1 route to 8 mm at that ε): at ε = 0 symmetric cycles (half-period map)."""
    model = blend_model()

    def route(epsilon):
        hopf = model.hopf(epsilon=epsilon, speed_kmh=(20.0, 400.0))
        return hopf, continue_cycles(model, hopf, speed_kmh=(100.0, 220.0), max_amplitude=0.008, progress=False)
    return dict(zip(epsilons, forked_map(route, epsilons, workers=2)))


EPSILON_BOX = dict(speed_kmh=(100.0, 200.0), epsilon=(-0.05, 1.05))


@lru_cache(maxsize=1)
def epsilon_curves():
    """(the flip curve through eq.(27)'s PD₁, the fold curves through its three folds) in (v, ε)."""
    model = blend_model()
    route = epsilon_routes()[1.0][1]
    flip = track(model, route.of_kind(Kind.PD)[0], progress=False, **EPSILON_BOX)
    return flip, tuple(track(model, s, progress=False, **EPSILON_BOX) for s in route.of_kind(Kind.LPC))


def curve_in_epsilon(curve) -> np.ndarray:
    """(v km/h, ε) of each point of a curve in the plane (v, ε)."""
    index = blend_model().shape_parameters["epsilon"]
    return np.array([[p.speed_kmh, p.parameters[index]] for p in curve.points])


@lru_cache(maxsize=1)
def period_two_branch():
    """The period-2 branch of §5.1, switched onto at PD₁ and followed to its first special point."""
    branch = numbers.paper_branch()
    pd1, pd2 = branch.of_kind(Kind.PD)
    return switch_at_period_doubling(numbers.paper_model("B27"), pd1,
                                     speed_kmh=(pd1.speed_kmh - 1, pd2.speed_kmh + 1), amplitude=2e-4,
                                     settings=ContinuationSettings(max_points=200, stop_after=1))


EQ27_DOWN_AND_UP = [*np.arange(134.0, 143.0, 2.0), *np.round(np.arange(143.0, 144.41, 0.05), 2)]
"""Eq.(27)'s diagram, stepped up (every 2 km/h across LPC₂, then every 0.05 km/h through the bubble)."""
EVEN_UP = sorted({*np.round(np.arange(151.0, 156.51, 0.25), 2), 156.3, 156.35})
"""Type B's diagram, stepped up (every 0.25 km/h, and between the last two flips of the cascade)."""
SETTLE = 20.0
CROSSINGS = 8


def _there_and_back(up) -> list:
    return list(up) + list(up)[-2::-1]


def _diagram(which: int) -> np.ndarray:
    if which == 0:
        return numbers.paper_model("B27").orbit_diagram(speed_kmh=_there_and_back(EQ27_DOWN_AND_UP),
                                                        x0=[1e-3, 0.0, 0.0, 0.0], settle=SETTLE, crossings=CROSSINGS)
    return even_model().orbit_diagram(speed_kmh=_there_and_back(EVEN_UP), x0=[4e-3, 0.0, 0.0, 0.0], settle=SETTLE,
                                      crossings=CROSSINGS)


@lru_cache(maxsize=1)
def orbit_diagrams() -> tuple:
    """((speeds, y at the maxima in mm) for eq.(27), the same for type B): each stepped up from a small kick that
    owes nothing to a continuation and back down, ``SETTLE`` seconds a step, ``CROSSINGS`` maxima each; the two
    run side by side on the machine's cores (``numerics.dynamics.sweeps.forked_map``)."""
    eq27, even = forked_map(_diagram, range(2), workers=2)
    return ((_there_and_back(EQ27_DOWN_AND_UP), MM_PER_M * eq27), (_there_and_back(EVEN_UP), MM_PER_M * even))


def branch_section_values(model, points, crossings: int) -> np.ndarray:
    """The section values (mm) of each of ``points`` (cycles of ``model``, of ``crossings`` returns), computed on the
    machine's cores."""
    return np.array(list(forked_map(lambda c: section_values(model, c, crossings), points, workers=2)))


def spectra_on_the_branch(speeds, time: float = 500.0) -> dict:
    """speed → Benettin's spectrum at that speed of eq.(27), from 1 % beside the §5.1 branch's nearest stable cycle,
    after 40 s, over ``time`` (the speeds computed on the machine's cores)."""
    model, branch = numbers.paper_model("B27"), numbers.paper_branch()

    def spectrum(v):
        near = min((c for c in branch.points if c.stable), key=lambda c: abs(c.speed_kmh - v))
        p = model.parameter_vector(speed_kmh=v)
        start = poincare_section(model.field, 1.01 * near.orbit.state, p, component=1, crossings=1, transient=40.0,
                                 upward=False)[0]
        return lyapunov_exponents(model.flow, start, p, time=time, interval=0.5)
    return dict(zip(speeds, forked_map(spectrum, speeds, workers=2)))


def settled_steps(speeds, located, below=np.inf) -> np.ndarray:
    """Which steps have settled: farther than ``NEAR_SPECIAL_KMH`` from every located speed, and below ``below``."""
    return np.array([min(abs(v - s) for s in located) >= NEAR_SPECIAL_KMH and v < below for v in speeds])


@dataclass(frozen=True)
class Reached:
    """Which stable cycles of the continuation the settled steps of an orbit diagram are."""

    references: dict
    """speed → the curve name of each stable cycle found there (a mirror image counts as one more)."""
    hits: dict
    """speed → the indices (into ``references[speed]``) of the cycles some settled step there is."""
    missing: list
    """The speeds of settled steps that no stable cycle of the continuation explains."""
    values: dict
    """speed → the sorted section values (mm) of each stable cycle found there, in the order of ``references``."""

    def curves_at(self, speed) -> set:
        """The names of the curves whose cycles the settled steps at ``speed`` reached."""
        return {self.references[speed][j] for j in self.hits[speed]}

    @property
    def complete(self) -> bool:
        """Whether at every speed with a settled step every stable cycle found there was reached."""
        return all(hits == set(range(len(self.references[v]))) for v, hits in self.hits.items())


def reached(model, speeds, diagram, curves: dict, settled) -> Reached:
    """Which of the continuation's ``curves`` of ``model`` (name → (branch, period, mirrored)) each settled step of
    a diagram is: a step is a cycle when its section values repeat the cycle's, corrected to exactly that speed
    (``orbit_diagram.stable_cycles_at``, ``unexplained``)."""
    named = {v: [(name, values) for name, (branch, k, mirrored) in curves.items()
                 for values in stable_cycles_at(model, branch, v, k, mirrored)]
             for v in sorted(set(speeds))}
    missing, found = unexplained(speeds, diagram, {v: [x for _, x in r] for v, r in named.items()}, settled)
    hits = {}
    for v, (j, _), ok in zip(speeds, found, settled):
        if ok and j is not None:
            hits.setdefault(v, set()).add(j)
    return Reached({v: [name for name, _ in r] for v, r in named.items()}, hits, missing,
                   {v: [x for _, x in r] for v, r in named.items()})


@lru_cache(maxsize=None)
def cascade(flips: int = 4) -> tuple:
    """The branches of type B's period-doubling cascade from the first flip of the asymmetric cycles
    (``continuation.period_doubling_cascade``); each branch's flip is its ``of_kind(Kind.PD)[0]``."""
    first = pitchforks()[0].flip
    return tuple(period_doubling_cascade(even_model(), first, speed_kmh=(150.0, 160.0), flips=flips))


def shoot_settled(model, y0: float, speed_kmh: float, returns: int, settle: float = 20.0):
    """The cycle a release from rest at ``y0`` (m) settles on, corrected by shooting: the state after ``settle``
    seconds of LSODA and the time of ``returns`` downward crossings of ẏ = 0 there (from its samples) are the
    guesses of Newton's method on (x0, T) of the compiled flow, a second method; a ``PeriodicOrbit``."""
    from ..numerics import Shooting

    p = model.parameter_vector(speed_kmh=speed_kmh)
    state = model.simulate([y0, 0.0, 0.0, 0.0], speed_kmh=speed_kmh, t_end=settle, samples=2).y[:, -1]
    run = model.simulate(state, speed_kmh=speed_kmh, t_end=4.0, samples=40001)
    velocity = run.y[1]
    down = np.flatnonzero((velocity[:-1] > 0) & (velocity[1:] <= 0))
    times = run.t[down] - velocity[down] * (run.t[down + 1] - run.t[down]) / (velocity[down + 1] - velocity[down])
    return Shooting(model.flow, segments=returns).correct(run.y[:, down[0]], times[returns] - times[0], p)


@dataclass(frozen=True)
class Window:
    """A speed where a release settles on a stable cycle of ``returns`` maxima, and the speeds passed over."""

    speed_kmh: float
    orbit: object
    """The cycle, corrected by shooting (a ``PeriodicOrbit``)."""
    refused: dict
    """Speeds whose maxima counted ``returns`` but where shooting found no stable cycle, with the reason."""


def periodic_window(model, y0: float, maxima: dict, returns: int, tolerance_mm: float = 1e-4) -> Window:
    """The first speed of ``maxima`` (speed → the maxima of y, mm, of a release from ``y0`` after its transient)
    where they count ``returns`` distinct values and shooting (``shoot_settled``) confirms a stable cycle of
    ``returns`` maxima, which are the simulation's to ``tolerance_mm``.  Eight values that count three can also
    be a chaotic transient passing near an unstable cycle, and where they do depends on rounding: the count
    proposes, shooting decides."""
    refused = {}
    for speed, values in maxima.items():
        if period(values) != returns:
            continue
        try:
            orbit = shoot_settled(model, y0, speed, returns)
        except RECOVERABLE as error:
            refused[speed] = f"shooting did not converge ({error})"
            continue
        if not orbit.stable:
            refused[speed] = "the cycle shooting found is unstable"
        elif not np.allclose(np.sort(section_values(model, orbit, returns)), np.sort(values[-returns:]),
                             atol=tolerance_mm):
            refused[speed] = "the cycle shooting found is not the simulation's"
        else:
            return Window(speed, orbit, refused)
    raise ValueError(f"no speed of {sorted(maxima)} km/h holds a stable cycle of {returns} maxima "
                     f"(refused: {refused})")


def settled_equilibrium(model, y0: float, speed_kmh: float, settle: float = 20.0):
    """The rest point a release from rest at ``y0`` (m) settles on, found again by Newton's method on f(x) = 0 from
    the state after ``settle`` seconds of LSODA (a second method): (the equilibrium, the eigenvalues of f_x there)."""
    from scipy.optimize import fsolve

    p = model.parameter_vector(speed_kmh=speed_kmh)
    state = model.simulate([y0, 0.0, 0.0, 0.0], speed_kmh=speed_kmh, t_end=settle, samples=2).y[:, -1]
    rest = fsolve(lambda x: model.field.rhs(x, p), state, fprime=lambda x: model.field.jacobian(x, p), xtol=1e-13)
    return rest, np.linalg.eigvals(model.field.jacobian(rest, p))
