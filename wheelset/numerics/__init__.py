"""Generic numerics: vector fields, compiled flows, shooting, continuation, normal forms (no railways).

The public names, by layer (each module's docstring says the equation or method it implements):

* fields and flows: ``SymbolicVectorField`` (``field``), ``Flow`` (``flow``), the disk cache (``cache``);
* periodic orbits: ``Shooting``, ``PeriodicOrbit`` (``shooting``), symmetric cycles included;
* continuation: one loop, ``continuation`` (``palc``), its ``ContinuationSettings`` and ``Predictor``
  (``settings``), the contract of a problem (``ContinuationProblem``, ``Evaluation``, ``State``:
  ``problem``) and of an event (``Event``: ``events``), their results (``Branch``, ``Status``, ...:
  ``results``) and the kinds of special point (``Kind``);
* branches of cycles: ``PeriodicOrbitProblem``, ``Scales``, ``from_hopf``, ``from_orbits``, ``cycle_at``
  (``cycles``), branch switching at flips and pitchforks (``switching``);
* curves of bifurcations of cycles: ``FoldCurveProblem``, ``FlipCurveProblem`` (``curves``),
  ``TorusCurveProblem`` (``torus``), ``track`` (``tracking``);
* restarts from a branch's special point, reusing what the branch knows: ``branch_from``, ``curve_from``
  (``restart``);
* equilibria: ``follow_equilibrium``, ``locate_hopf``, ``hopf_point_at``, ``HopfPoint`` (``hopf``); normal forms
  (``normal_form``, ``periodic_normal_form``);
* time simulation, by an independent integrator: ``simulate``, ``stepped_ramp``, ``poincare_section``, ``period_on_section``
  (``simulation``); Lyapunov exponents by Benettin's method on the flow's variational equations, and the largest
  by the separation of two trajectories: ``lyapunov_exponents``, ``separation_exponent``, ``LyapunovSpectrum``
  (``lyapunov``); the evidence for chaos, criterion by criterion: ``chaos_evidence``, ``ChaosEvidence``
  (``chaos``);
* parameter sweeps in this process, on a forked pool or on a Dask cluster, resumable: ``sweep``, ``Grid``,
  ``PointStatus``, ``SweepResult`` (``sweeps``);
* errors: ``NumericsError`` and its subclasses (``errors``).
"""
from .curves import CurveScales, FlipCurveProblem, FoldCurveProblem
from .cycles import PeriodicOrbitProblem, Scales, cycle_at, from_hopf, from_orbits
from .switching import switch_at_flip, switch_at_symmetry_breaking
from .errors import (ContractError, ConvergenceError, CorrectorFailure, IntegrationError, NormalFormError, NotSimpleHopfError,
                     NumericsError, ShootingError, StartError, UnsafeCacheError)
from .events import Event, ParameterValue
from .field import SymbolicVectorField, VectorField
from .flow import Flow
from .hopf import HopfPoint, follow_equilibrium, hopf_point_at, locate_hopf
from .kinds import Kind, UserKind
from .chaos import ChaosEvidence, chaos_evidence
from .lyapunov import LyapunovSpectrum, lyapunov_exponents, separation_exponent
from .palc import continuation
from .problem import ContinuationProblem, Evaluation, State
from .progress import ProgressBar
from .restart import branch_from, curve_from
from .results import Branch, Counts, CurvePoint, CyclePoint, SpecialCurvePoint, SpecialCycle, Status
from .settings import ContinuationSettings, Predictor
from .shooting import PeriodicOrbit, Shooting
from .simulation import Ramp, period_on_section, poincare_section, simulate, stepped_ramp
from .sweeps import Grid, PointStatus, SweepResult, sweep
from .torus import TorusCurveProblem
from .tracking import track

__all__ = ["Branch", "ChaosEvidence", "ContinuationProblem", "ContinuationSettings", "ContractError", "ConvergenceError", "CorrectorFailure", "Counts",
           "CurvePoint", "CurveScales", "CyclePoint", "Evaluation", "Event", "FlipCurveProblem", "Flow",
           "FoldCurveProblem", "Grid", "HopfPoint", "IntegrationError", "Kind", "LyapunovSpectrum", "NormalFormError", "NotSimpleHopfError",
           "NumericsError", "ParameterValue", "PeriodicOrbit", "PeriodicOrbitProblem", "PointStatus", "Predictor", "ProgressBar",
           "Ramp", "Scales", "Shooting", "ShootingError", "SpecialCurvePoint", "SpecialCycle", "StartError", "State",
           "Status", "SweepResult", "SymbolicVectorField", "TorusCurveProblem", "UnsafeCacheError", "UserKind", "VectorField", "continuation",
           "branch_from", "chaos_evidence", "curve_from", "cycle_at", "follow_equilibrium", "from_hopf", "from_orbits", "hopf_point_at", "locate_hopf", "lyapunov_exponents",
           "period_on_section", "poincare_section", "separation_exponent", "simulate", "stepped_ramp", "sweep", "switch_at_flip", "switch_at_symmetry_breaking", "track"]
