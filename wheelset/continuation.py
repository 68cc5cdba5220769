"""Branches of cycles of the wheelset in the speed, with km/h at the edge (§5.1, Fig.5).

``continue_cycles(model, hopf, speed_kmh=(lo, hi))`` continues the cycles
born at a Hopf point by shooting (``numerics.periodic.cycles`` over the loop of
``numerics.continuation.palc``).  The result is a ``numerics.Branch`` of ``Cycle`` points
(``.speed_kmh``, ``.speed`` in m/s, ``.f11_mn``, ``.period`` (s),
``.amplitude`` (max ``|y|``, m), ``.multipliers``, ``.stable``, ``.orbit``) and
``SpecialCycle`` points (also ``.kind``, a ``Kind``; ``.coefficient`` in
MATCONT's convention, see ``numerics.periodic.periodic_normal_form``;
``.coefficient_invariant``; ``.converged``; ``.bracket_kmh``; ``.index``),
with ``.status``, ``.message``, ``.settings`` and ``.counts``.

A progress bar (tqdm) shows the speed and the special points found, unless
``progress=False`` (default: on, unless ``WHEELSET_PROGRESS=0``).
"""
from __future__ import annotations

from dataclasses import dataclass

from . import environment
from .model import SPEED, HopfPoint, SpeedAndCreep, WheelsetModel
from .numerics.periodic import cycles, switching
from .numerics.core.checks import positive, whole
from .numerics.core.kinds import Kind
from .numerics.continuation.palc import continuation
from .numerics.core.progress import ProgressBar
from .numerics.periodic.cycle_points import CyclePoint, SpecialCycle as GenericSpecialCycle
from .numerics.continuation.results import Branch, recast
from .numerics.continuation.settings import ContinuationSettings
from .numerics.periodic.shooting import Shooting
from .units import keywords_only, m_to_mm, ms_to_kmh, speed_from, speed_range

FIRST_AMPLITUDE_M = 1e-5
"""The lateral displacement of the first cycle from a Hopf point, 0.01 mm: the wheelset's equilibrium is the
centred run (the origin), so the generic default (relative to the equilibrium's size) would say 1 mm."""

__all__ = ["Cycle", "SpecialCycle", "continue_cycles", "cycle_at", "period_doubling_cascade",
           "switch_at_period_doubling", "switch_at_symmetry_breaking"]


@dataclass(frozen=True, repr=False)
class Cycle(SpeedAndCreep, CyclePoint):
    """A cycle of the wheelset on a branch in the speed."""


@dataclass(frozen=True, repr=False)
class SpecialCycle(SpeedAndCreep, GenericSpecialCycle):
    """A located bifurcation of the wheelset's cycles (LPC, PD, NS, BP, SBP)."""

    @property
    def bracket_kmh(self) -> tuple[float, float]:
        """The speeds (km/h) at the two ends of the location's final bracket."""
        return tuple(ms_to_kmh(v) for v in self.bracket)


def wheelset_branch(branch: Branch) -> Branch:
    """The generic branch with its points in the wheelset's types (km/h and MN properties)."""
    branch.points = [recast(p, Cycle) for p in branch.points]
    branch.special = [recast(s, SpecialCycle) for s in branch.special]
    return branch


def describe_speed(u) -> str:
    return f"v = {ms_to_kmh(u[-1]):.4f} km/h"


def progress_bar(enabled, total: int, describe, description: str):
    """A progress bar if ``enabled`` (None: as the environment says), else None."""
    enabled = environment.progress_enabled() if enabled is None else enabled
    return ProgressBar(total, describe, description) if enabled else None


def _check(model, hopf_point):
    if not isinstance(model, WheelsetModel):
        raise TypeError(f"model must be a WheelsetModel, got {type(model).__name__}")
    if not isinstance(hopf_point, HopfPoint):
        raise TypeError(f"hopf_point must be the HopfPoint of model.hopf(), got {type(hopf_point).__name__}")


def amplitude_stop(max_amplitude):
    """The stop condition of a largest amplitude (m), or None."""
    if max_amplitude is None:
        return None
    limit = positive(max_amplitude, "max_amplitude", "m")

    def stop(point, points):
        if point.amplitude > limit:
            return (f"amplitude {m_to_mm(point.amplitude):.4g} mm exceeded {m_to_mm(limit):g} mm at "
                    f"{ms_to_kmh(point.parameter):.6g} km/h")
        return None
    return stop


@keywords_only("speed_kmh", keep=2)
def continue_cycles(model: WheelsetModel, hopf_point: HopfPoint, *, speed_kmh, settings=None,
                    max_amplitude: float | None = None, coefficients: bool = True, segments: int = 1,
                    symmetric: bool | None = None, progress: bool | None = None, callback=None) -> Branch:
    """Continue the cycles of ``model``'s Hopf point over ``speed_kmh = (low, high)`` (km/h).

    ``settings`` (``numerics.ContinuationSettings``) hold the steps (weighted arclength), the point limit and
    ``stop_after`` (end after that many special points, as MATCONT stops at a bifurcation); their bounds are
    set from ``speed_kmh``.  The branch also ends once the amplitude exceeds ``max_amplitude`` (m, e.g. the
    range in which a fitted conicity is valid).  ``symmetric`` (default: whenever the model is odd,
    ``model.symmetry``) continues symmetric cycles over half a period, where folds and symmetry-breaking
    pitchforks (``Kind.SBP``) are told apart by construction (``numerics.periodic.shooting``).  ``callback(point)``
    sees each point as it is accepted.
    """
    _check(model, hopf_point)
    lo, hi = speed_range(speed_kmh)
    if not lo <= hopf_point.speed <= hi:
        raise ValueError(f"the Hopf point at {hopf_point.speed_kmh:.6g} km/h lies outside speed_kmh = "
                         f"[{ms_to_kmh(lo):g}, {ms_to_kmh(hi):g}] km/h")
    odd = model.symmetry_at(hopf_point.parameters)
    if symmetric and odd is None:
        raise ValueError("symmetric=True needs odd equations (an even conicity and no radius difference): "
                         "this model has none at the Hopf point's parameters")
    symmetry = odd if symmetric is None or symmetric else None
    settings = (settings or ContinuationSettings()).replace(bounds=((lo, hi),))
    problem = cycles.PeriodicOrbitProblem.for_hopf(Shooting(model.flow, segments, symmetry=symmetry), hopf_point,
                                                   initial_amplitude=FIRST_AMPLITUDE_M, coefficients=coefficients,
                                                   label=describe_speed)
    branch = cycles.from_hopf(problem, hopf_point, settings, stop=amplitude_stop(max_amplitude), callback=callback,
                              progress=progress_bar(progress, settings.max_points, describe_speed, "cycles"))
    return wheelset_branch(branch)


@keywords_only("speed_kmh", "speed", keep=2)
def cycle_at(model: WheelsetModel, near, *, speed_kmh=None, speed=None, other=None) -> Cycle:
    """The cycle at exactly ``speed_kmh`` (or ``speed`` in m/s), corrected by shooting from a nearby cycle ``near``
    of a branch (or from the interpolation between ``near`` and its neighbour ``other`` across that speed)."""
    point = cycles.cycle_at(model.flow, near, speed_from(speed_kmh, speed), SPEED, other=other)
    return recast(point, Cycle)


def _scales(point):
    return cycles.Scales(abs(point.orbit.state).max(), point.period, point.speed)


@keywords_only("speed_kmh", keep=2)
def switch_at_period_doubling(model: WheelsetModel, pd: SpecialCycle, *, speed_kmh, amplitude: float = 2e-4,
                              settings=None, coefficients: bool = False, progress: bool | None = False) -> Branch:
    """The period-2 branch born at the flip ``pd``, over ``speed_kmh = (low, high)``; ``amplitude`` (m) is the
    size of the first step along the flip eigenfunction."""
    if pd.kind is not Kind.PD:
        raise ValueError(f"switching to period 2 needs a PD point, got {pd.kind}")
    lo, hi = speed_range(speed_kmh)
    settings = (settings or ContinuationSettings(max_points=100)).replace(bounds=((lo, hi),))
    problem, first, second = switching.switch_at_flip(model.flow, pd, SPEED, _scales(pd), amplitude,
                                                   coefficients=coefficients, label=describe_speed)
    branch = continuation(problem, first, second, settings, start_is_special=True,
                          progress=progress_bar(progress, settings.max_points, describe_speed, "period 2"))
    return wheelset_branch(branch)


POINTS_PER_LEVEL = 20
"""At least how many cycles ``period_doubling_cascade`` places on each branch before its flip: enough to see the
branch stable between its birth and its own flip."""

FEIGENBAUM = 4.669201609
"""Feigenbaum's δ: the limit of the ratio of successive intervals between the flips of a period-doubling cascade."""
FEIGENBAUM_ALPHA = 2.502907875
"""Feigenbaum's α: the limit of the ratio by which the doubled cycles' splitting shrinks from one flip to the next."""


def _scaled(scale: float) -> ContinuationSettings:
    default = ContinuationSettings()
    return ContinuationSettings(max_points=20 * POINTS_PER_LEVEL, stop_after=1, step=scale * default.step,
                                max_step=scale * default.max_step, min_step=scale * default.min_step)


@keywords_only("speed_kmh", keep=2)
def period_doubling_cascade(model: WheelsetModel, pd: SpecialCycle, *, speed_kmh, flips: int,
                            amplitude: float = 2e-4) -> list[Branch]:
    """The branches of a period-doubling cascade from the flip ``pd``: each period-doubled branch switched onto
    at the last flip found and followed to its own first special point, ``flips`` times (or until a branch ends
    without a flip), over ``speed_kmh = (low, high)``.

    The intervals between the flips shrink (by Feigenbaum's ratio, 4.669, far down a cascade), and a branch
    followed with the default steps would cross its flip in a step or two: a branch that reaches its flip with
    fewer than ``POINTS_PER_LEVEL`` cycles is followed again with steps shortened in proportion, and the next
    starts with its steps shortened by Feigenbaum's δ and its first step (``amplitude``, m, along the flip's
    eigenfunction) by his α, as the doubled cycles split less at each flip.  Returns the branches; each one's
    flip is its ``of_kind(Kind.PD)[0]``.
    """
    flips = whole(flips, "flips", minimum=1)
    amplitude = positive(amplitude, "amplitude", "m")
    found, branches, scale = pd, [], 1.0
    for level in range(flips):
        while True:
            born = switch_at_period_doubling(model, found, speed_kmh=speed_kmh,
                                             amplitude=amplitude / FEIGENBAUM_ALPHA ** level,
                                             settings=_scaled(scale))
            before = len(born.points) if not born.special else born.special[0].index
            if before >= POINTS_PER_LEVEL or not born.of_kind(Kind.PD):
                break
            scale *= max(before, 1) / (2 * POINTS_PER_LEVEL)
        branches.append(born)
        if not born.of_kind(Kind.PD):
            break
        found, scale = born.of_kind(Kind.PD)[0], scale / FEIGENBAUM
    return branches


@keywords_only("speed_kmh", keep=2)
def switch_at_symmetry_breaking(model: WheelsetModel, sbp: SpecialCycle, *, speed_kmh, amplitude: float = 2e-4,
                                settings=None, coefficients: bool = True, max_amplitude: float | None = None,
                                progress: bool | None = None, segments: int = 1) -> Branch:
    """The branch of asymmetric cycles born at the pitchfork ``sbp`` of the symmetric ones, over ``speed_kmh``;
    ``amplitude`` (m) is the size of the first step along the symmetry-breaking eigenfunction; ``segments`` > 1
    shoots over that many parts of a period (multiple shooting: shorter integrations, for strongly unstable
    cycles)."""
    if sbp.kind is not Kind.SBP:
        raise ValueError(f"switching onto the asymmetric cycles needs an SBP point, got {sbp.kind}")
    lo, hi = speed_range(speed_kmh)
    settings = (settings or ContinuationSettings()).replace(bounds=((lo, hi),))
    problem, first, second = switching.switch_at_symmetry_breaking(model.flow, sbp, SPEED, _scales(sbp), amplitude,
                                                                segments=segments, coefficients=coefficients,
                                                                label=describe_speed)
    branch = continuation(problem, first, second, settings, stop=amplitude_stop(max_amplitude),
                          start_is_special=True,
                          progress=progress_bar(progress, settings.max_points, describe_speed, "asymmetric"))
    return wheelset_branch(branch)
