"""Branches of cycles of the wheelset in the speed, with km/h at the edge (§5.1, Fig.5).

``continue_cycles(model, hopf, speed_kmh=(lo, hi))`` continues the cycles
born at a Hopf point by shooting (``numerics.cycles`` over the loop of
``numerics.palc``).  The result is a ``Branch`` with ``.points``,
``.special``, ``.status`` and ``.message``; each point has ``.speed_kmh``
and ``.parameter`` (m/s), ``.period`` (s), ``.amplitude`` (max |y|, m),
``.multipliers``, ``.stable`` and ``.orbit``; a special point adds
``.kind`` ("LPC", "PD", "NS", "BP"), ``.coefficient`` (MATCONT's convention,
see ``numerics.periodic_normal_form``), ``.coefficient_invariant``,
``.converged`` and ``.bracket`` / ``.bracket_kmh``.

A progress bar (tqdm) shows the speed and the special points found; pass
``progress=False`` to switch it off.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields

import numpy as np

from .model import SPEED, HopfPoint, WheelsetModel, check_speed_range
from .numerics import cycles, results
from .numerics.palc import ContinuationSettings, ProgressBar
from .units import kmh_to_ms, ms_to_kmh


class SpeedMixin:
    @property
    def speed_kmh(self) -> float:
        """Speed of the cycle, km/h."""
        return ms_to_kmh(self.parameter)


@dataclass(frozen=True)
class Cycle(SpeedMixin, results.CyclePoint):
    """A cycle of the wheelset on a branch in the speed."""


@dataclass(frozen=True)
class SpecialCycle(SpeedMixin, results.SpecialCycle):
    """A located bifurcation of the wheelset's cycles (LPC, PD, NS, BP)."""

    @property
    def bracket_kmh(self) -> tuple[float, float]:
        return tuple(ms_to_kmh(v) for v in self.bracket)


def _as(kind, point):
    return kind(**{f.name: getattr(point, f.name) for f in fields(point)})


def wheelset_branch(branch: results.Branch) -> results.Branch:
    """The generic branch with its points in the wheelset's types (km/h properties)."""
    return results.Branch([_as(Cycle, p) for p in branch.points], [_as(SpecialCycle, s) for s in branch.special],
                          branch.status, branch.message)


def describe_speed(u) -> str:
    return f"v = {ms_to_kmh(u[-1]):.4f} km/h"


def _check_model(model, hopf_point):
    if not isinstance(model, WheelsetModel):
        raise TypeError(f"model must be a WheelsetModel, got {type(model).__name__}")
    if not isinstance(hopf_point, HopfPoint):
        raise TypeError(f"hopf_point must be the HopfPoint of model.hopf(), got {type(hopf_point).__name__}")


def _options(step, min_step, max_step, max_points, max_amplitude, stop_after, progress):
    settings = ContinuationSettings(step=step, min_step=min_step, max_step=max_step, max_points=max_points)
    if max_amplitude is not None and (not isinstance(max_amplitude, (int, float)) or not math.isfinite(max_amplitude)
                                      or max_amplitude <= 0):
        raise ValueError(f"max_amplitude must be a positive number of m, got {max_amplitude!r}")
    if stop_after is not None and (int(stop_after) != stop_after or stop_after < 1):
        raise ValueError(f"stop_after must be a whole number ≥ 1, got {stop_after!r}")

    def stop(point):
        if max_amplitude is not None and point.amplitude > max_amplitude:
            return (f"amplitude {1e3 * point.amplitude:.4g} mm exceeded {1e3 * max_amplitude:g} mm at "
                    f"{point.speed_kmh if hasattr(point, 'speed_kmh') else ms_to_kmh(point.parameter):.6g} km/h")
        return None

    bar = (lambda problem: ProgressBar(max_points, describe_speed, "cycles")) if progress else None
    return settings, stop, bar


def continue_cycles(model: WheelsetModel, hopf_point: HopfPoint, speed_kmh, *, step: float = 0.02,
                    min_step: float = 1e-5, max_step: float = 0.3, max_points: int = 400, coefficients: bool = True,
                    max_amplitude: float | None = None, stop_after: int | None = None, segments: int = 1,
                    initial_amplitude: float = 1e-5, callback=None, progress: bool = True,
                    symmetric: bool | None = None) -> results.Branch:
    """Continue the cycles of ``model``'s Hopf point over ``speed_kmh = (low, high)`` (km/h).

    ``step``, ``min_step`` and ``max_step`` are arclength steps in the
    weighted norm (``numerics.palc``); the branch ends after ``max_points``
    points, once the amplitude exceeds ``max_amplitude`` (m, e.g. the range
    in which a fitted conicity is valid), or after ``stop_after`` special
    points (as MATCONT stops at a bifurcation).  ``callback(point)`` sees
    each point as it is accepted.  ``symmetric`` (default: whenever the
    model is odd, ``model.symmetry``) continues symmetric cycles over half a
    period, where folds and symmetry-breaking pitchforks (kind "SBP") are told
    apart by construction (``numerics.shooting``).
    """
    _check_model(model, hopf_point)
    lo, hi = check_speed_range(speed_kmh)
    if not lo <= hopf_point.speed_kmh <= hi:
        raise ValueError(f"the Hopf point at {hopf_point.speed_kmh:.6g} km/h lies outside speed_kmh = "
                         f"[{lo:g}, {hi:g}] km/h")
    settings, stop, bar = _options(step, min_step, max_step, max_points, max_amplitude, stop_after, progress)
    if symmetric and model.symmetry is None:
        raise ValueError("symmetric=True needs odd equations (an even conicity): this model has none")
    symmetry = model.symmetry if symmetric is None or symmetric else None
    branch = cycles.from_hopf(model.flow, hopf_point, (kmh_to_ms(lo), kmh_to_ms(hi)), segments=segments,
                              symmetry=symmetry,
                              initial_amplitude=initial_amplitude, settings=settings, coefficients=coefficients,
                              stop=stop, stop_after=stop_after, callback=callback, progress=bar,
                              label=describe_speed)
    return wheelset_branch(branch)


def cycle_at(model: WheelsetModel, near, speed_kmh: float, other=None) -> Cycle:
    """The cycle at exactly ``speed_kmh``, corrected by shooting from a nearby cycle ``near`` of a branch
    (or from the interpolation between ``near`` and its neighbour ``other`` across ``speed_kmh``)."""
    lo, _ = check_speed_range((speed_kmh, speed_kmh + 1.0))
    return _as(Cycle, cycles.cycle_at(model.flow, near, kmh_to_ms(lo), SPEED, other=other))


def switch_at_period_doubling(model: WheelsetModel, pd: SpecialCycle, speed_kmh, *, amplitude: float = 2e-4,
                              coefficients: bool = False, max_points: int = 100, progress: bool = False,
                              **options) -> results.Branch:
    """The period-2 branch born at the flip ``pd``, over ``speed_kmh = (low, high)``.

    ``amplitude`` (m) is the size of the first step along the flip
    eigenfunction.
    """
    lo, hi = check_speed_range(speed_kmh)
    if pd.kind != "PD":
        raise ValueError(f"switching to period 2 needs a PD point, got {pd.kind}")
    settings, stop, bar = _options(options.pop("step", 0.02), options.pop("min_step", 1e-5),
                                   options.pop("max_step", 0.3), max_points, None, None, progress)
    branch = cycles.from_period_doubling(model.flow, pd, SPEED, (kmh_to_ms(lo), kmh_to_ms(hi)),
                                         state_scale=np.abs(pd.orbit.state).max(), parameter_scale=pd.parameter,
                                         amplitude=amplitude, settings=settings, coefficients=coefficients,
                                         progress=bar, label=describe_speed, **options)
    return wheelset_branch(branch)
