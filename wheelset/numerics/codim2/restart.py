"""Restarts from a computed branch (AUTO's ``IRS``, BifurcationKit's ``continuation(br, ind)``): the branch keeps
the problem it continued (``Branch.source``), so a new branch or curve from one of its special points needs only
what is new.

* ``branch_from(branch, point)``: at a Hopf point (H) of equilibria the cycles born there (``cycles.from_hopf``,
  with the branch's field, free parameter and settings, scaled by the Hopf point), at a flip (PD) the period-2
  cycles, at a symmetry-breaking pitchfork (SBP) the asymmetric ones (``switching``, with the branch's flow,
  free parameter, scales, segments and settings);
* ``curve_from(branch, point, free, bounds)``: the curve of the point's kind in two parameters: of an LPC, PD or
  NS point of cycles (``tracking.track``), of an LP or H point of a branch of equilibria
  (``equilibrium_curves.equilibrium_curve``).
"""
from __future__ import annotations

import numpy as np

from ..continuation.palc import continuation
from ..continuation.results import Branch
from ..core.checks import positive
from ..core.kinds import Kind
from ..equilibria.branch import EquilibriumProblem
from ..equilibria.hopf import hopf_point_at
from ..fields.flow import Flow
from ..periodic.cycles import PeriodicOrbitProblem, from_hopf
from ..periodic.shooting import Shooting
from ..periodic.switching import switch_at_flip, switch_at_symmetry_breaking
from .curves import FlipCurveProblem, FoldCurveProblem
from .equilibrium_curves import equilibrium_curve
from .torus import TorusCurveProblem
from .tracking import track

__all__ = ["CURVES", "SWITCH_FRACTION", "branch_from", "curve_from"]

CURVES = {Kind.LPC: FoldCurveProblem, Kind.PD: FlipCurveProblem, Kind.NS: TorusCurveProblem}
"""The curve problem of each kind of special point of cycles."""

SWITCH_FRACTION = 0.1
"""The default first step onto a new branch: this fraction of the state's scale in the branch's metric (ten
times a first cycle from a Hopf point at the default scales)."""


def _source(branch: Branch, point, kinds: tuple):
    problem = branch.source
    if not isinstance(problem, kinds):
        names = " or ".join(kind.__name__ for kind in kinds)
        raise TypeError(f"a restart needs a branch continued by this library (its source a {names}), got one of "
                        f"{type(problem).__name__}")
    if not any(point is s for s in branch.special):
        raise ValueError(f"the point {point!r:.80} is not a special point of this branch")
    return problem


def branch_from(branch: Branch, point, settings=None, amplitude: float | None = None,
                segments: int | None = None, **loop) -> Branch:
    """The branch born at ``point`` of ``branch``: the cycles at an H of a branch of equilibria, the period-2
    cycles at a PD, the asymmetric cycles at an SBP.

    ``amplitude`` is the first step's size in the state's units (at an H the first cycle's amplitude, default
    ``cycles.RELATIVE_AMPLITUDE`` of the equilibrium's size; at a PD or an SBP default ``SWITCH_FRACTION`` of the
    branch's state scale); ``settings`` and ``segments`` default to the branch's (at an H: its settings, single
    shooting); ``loop`` goes to ``palc.continuation``.
    """
    problem = _source(branch, point, (PeriodicOrbitProblem, EquilibriumProblem))
    if isinstance(problem, EquilibriumProblem):
        return _cycles_at_hopf(problem, point, branch.settings if settings is None else settings, amplitude,
                               segments, loop)
    switches = {Kind.PD: switch_at_flip, Kind.SBP: switch_at_symmetry_breaking}
    if point.kind not in switches:
        raise ValueError(f"a new branch of cycles starts at a PD or an SBP point, not at {point.kind}; "
                         f"curve_from follows the curve of an LPC, PD or NS point")
    amplitude = SWITCH_FRACTION * float(np.max(problem.state_scale)) if amplitude is None else amplitude
    segments = problem.shooting.segments if segments is None else segments
    new, first, second = switches[point.kind](
        problem.flow, point, problem.parameter_index, problem.scales, amplitude, segments,
        amplitude_component=problem.amplitude_component, coefficients=problem.coefficients, label=problem.label)
    return continuation(new, first, second, branch.settings if settings is None else settings,
                        **{"start_is_special": True, **loop})


def _cycles_at_hopf(problem: EquilibriumProblem, point, settings, amplitude, segments, loop) -> Branch:
    if point.kind is not Kind.H:
        raise ValueError(f"on a branch of equilibria a branch of cycles starts at a Hopf point (H), not at "
                         f"{point.kind}; curve_from follows the curve of an LP or H point")
    hopf = hopf_point_at(problem.field, point.state, point.parameters, problem.parameter_index)
    shooting = Shooting(Flow(problem.field), 1 if segments is None else segments)
    amplitude = None if amplitude is None else positive(amplitude, "amplitude")
    return from_hopf(PeriodicOrbitProblem.for_hopf(shooting, hopf, amplitude), hopf, settings, **loop)


def curve_from(branch: Branch, point, free, bounds, **options) -> Branch:
    """The curve of ``point``'s kind in the parameters ``free`` (names or indices) within ``bounds``: of an LPC,
    PD or NS point by ``tracking.track`` with the branch's segments, of an LP or H point of equilibria by
    ``equilibrium_curve`` (``options`` go there)."""
    problem = _source(branch, point, (PeriodicOrbitProblem, EquilibriumProblem))
    if isinstance(problem, EquilibriumProblem):
        return equilibrium_curve(problem.field, point, free, bounds, **options)
    if point.kind not in CURVES:
        raise ValueError(f"curves are followed from LPC, PD and NS points, not from {point.kind}")
    options.setdefault("amplitude_component", problem.amplitude_component)
    return track(CURVES[point.kind], problem.flow, point.orbit, free, bounds, **options)
