"""Generic numerics: vector fields, compiled flows, shooting, continuation, normal forms (no railways).

Seven groups (subpackages), each importing only from those before it: ``core``, ``fields``, ``dynamics``,
``continuation``, ``equilibria``, ``periodic``, ``codim2``.  The public names most scripts need, by group
(each module's docstring says the equation or method it implements):

* ``core``: errors, ``NumericsError`` and its subclasses (``errors``); the kinds of special point, ``Kind`` and
  ``UserKind`` (``kinds``); ``ProgressBar`` (``progress``);
* ``fields``: ``SymbolicVectorField``, ``VectorField`` (``field``), ``Flow`` (``flow``), the disk cache (``cache``);
* ``dynamics``: time simulation by an independent integrator, ``simulate``, ``stepped_ramp``,
  ``poincare_section``, ``period_on_section`` (``simulation``); Lyapunov exponents by Benettin's method on the
  flow's variational equations, and the largest by the separation of two trajectories: ``lyapunov_exponents``,
  ``separation_exponent``, ``LyapunovSpectrum`` (``lyapunov``); the evidence for chaos, criterion by criterion:
  ``chaos_evidence``, ``ChaosEvidence`` (``chaos``); parameter sweeps in this process, on a forked pool or on a
  Dask cluster, resumable: ``sweep``, ``Grid``, ``PointStatus``, ``SweepResult`` (``sweeps``);
* ``continuation``: one loop, ``continuation`` (``palc``), its ``ContinuationSettings`` and ``Predictor``
  (``settings``), the contract of a problem (``ContinuationProblem``, ``Evaluation``, ``State``: ``problem``) and
  of an event (``Event``, ``ParameterValue``: ``events``), their results (``Branch``, ``Counts``, ``Status``:
  ``results``);
* ``equilibria``: branches of equilibria through the one loop, with their folds, Hopf points and branch
  points: ``from_equilibrium``, ``EquilibriumProblem``, ``EquilibriumPoint``, ``SpecialEquilibrium``
  (``branch``); ``follow_equilibrium``, ``locate_hopf``, ``hopf_point_at``, ``HopfPoint`` (``hopf``), with the
  normal form there (``normal_form``);
* ``periodic``: ``Shooting``, ``PeriodicOrbit`` (``shooting``), symmetric cycles included; branches of cycles,
  ``PeriodicOrbitProblem``, ``Scales``, ``from_hopf``, ``from_orbits``, ``cycle_at`` (``cycles``), their points
  (``CyclePoint``, ``SpecialCycle``, ``CurvePoint``, ``SpecialCurvePoint``: ``cycle_points``) and events
  (``cycle_events``); branch switching at flips and pitchforks (``switching``); their normal forms
  (``periodic_normal_form``);
* ``codim2``: curves of folds and Hopf points of equilibria, with their Bogdanov–Takens, cusp, fold–Hopf,
  generalised Hopf and double Hopf points: ``equilibrium_curve``, ``FoldCurveOfEquilibria``,
  ``HopfCurveOfEquilibria``, ``EquilibriumCurvePoint``, ``SpecialEquilibriumCurvePoint``
  (``equilibrium_curves``); curves of bifurcations of cycles, ``FoldCurveProblem``, ``FlipCurveProblem``, ``CurveScales``
  (``curves``), ``TorusCurveProblem`` (``torus``), ``track`` (``tracking``); restarts from a branch's special
  point, reusing what the branch knows: ``branch_from``, ``curve_from`` (``restart``).
"""
from .codim2.curves import CurveScales, FlipCurveProblem, FoldCurveProblem
from .codim2.equilibrium_curves import (EquilibriumCurvePoint, FoldCurveOfEquilibria, HopfCurveOfEquilibria,
                                         SpecialEquilibriumCurvePoint, equilibrium_curve)
from .codim2.restart import branch_from, curve_from
from .codim2.torus import TorusCurveProblem
from .codim2.tracking import track
from .continuation.events import Event, ParameterValue
from .continuation.palc import continuation
from .continuation.problem import ContinuationProblem, Evaluation, State
from .continuation.results import Branch, Counts, Status
from .continuation.settings import ContinuationSettings, Predictor
from .core.errors import (ContractError, ConvergenceError, CorrectorFailure, IntegrationError, NormalFormError,
                          NotSimpleHopfError, NumericsError, ShootingError, StartError, TurnedBack,
                          UnsafeCacheError)
from .core.kinds import Kind, UserKind
from .core.progress import ProgressBar
from .dynamics.chaos import ChaosEvidence, chaos_evidence
from .dynamics.lyapunov import LyapunovSpectrum, lyapunov_exponents, separation_exponent
from .dynamics.simulation import Ramp, period_on_section, poincare_section, simulate, stepped_ramp
from .dynamics.sweeps import Grid, PointStatus, SweepResult, sweep
from .equilibria.branch import EquilibriumPoint, EquilibriumProblem, SpecialEquilibrium, from_equilibrium
from .equilibria.hopf import HopfPoint, follow_equilibrium, hopf_point_at, locate_hopf
from .fields.field import SymbolicVectorField, VectorField
from .fields.flow import Flow
from .periodic.cycle_events import PeriodValue
from .periodic.cycle_points import CurvePoint, CyclePoint, SpecialCurvePoint, SpecialCycle
from .periodic.cycles import PeriodicOrbitProblem, Scales, cycle_at, from_hopf, from_orbits
from .periodic.shooting import PeriodicOrbit, Shooting
from .periodic.switching import switch_at_flip, switch_at_symmetry_breaking

__all__ = ["EquilibriumCurvePoint", "FoldCurveOfEquilibria", "HopfCurveOfEquilibria", "SpecialEquilibriumCurvePoint",
           "equilibrium_curve", "EquilibriumPoint", "EquilibriumProblem", "SpecialEquilibrium", "from_equilibrium", "Branch", "ChaosEvidence", "ContinuationProblem", "ContinuationSettings", "ContractError",
           "ConvergenceError", "CorrectorFailure", "Counts", "CurvePoint", "CurveScales", "CyclePoint",
           "Evaluation", "Event", "FlipCurveProblem", "Flow", "FoldCurveProblem", "Grid", "HopfPoint",
           "IntegrationError", "Kind", "LyapunovSpectrum", "NormalFormError", "NotSimpleHopfError", "NumericsError",
           "ParameterValue", "PeriodValue", "PeriodicOrbit", "PeriodicOrbitProblem", "PointStatus", "Predictor", "ProgressBar",
           "Ramp", "Scales", "Shooting", "ShootingError", "SpecialCurvePoint", "SpecialCycle", "StartError",
           "State", "Status", "SweepResult", "SymbolicVectorField", "TorusCurveProblem", "TurnedBack", "UnsafeCacheError",
           "UserKind", "VectorField", "branch_from", "chaos_evidence", "continuation", "curve_from", "cycle_at",
           "follow_equilibrium", "from_hopf", "from_orbits", "hopf_point_at", "locate_hopf", "lyapunov_exponents",
           "period_on_section", "poincare_section", "separation_exponent", "simulate", "stepped_ramp", "sweep",
           "switch_at_flip", "switch_at_symmetry_breaking", "track"]
