"""Evidence that a bounded motion is chaotic, to the standard a referee of the field applies.

``chaos_evidence`` computes, for a trajectory of a field at fixed parameters, what each criterion needs and
``ChaosEvidence.criteria`` says which hold:

1. **converged**: the largest Lyapunov exponent by Benettin's method (``lyapunov.lyapunov_exponents``), from
   each of at least two starts, moved over the second half of its run (``LyapunovSpectrum.drift``) by less than
   ``DRIFT_FRACTION`` of its value, so that it is positive with a margin ten times its own uncertainty;
2. **reproducible**: the starts' largest exponents agree within ``AGREEMENT`` combined standard errors
   (``LyapunovSpectrum.standard_error``, by batch means: the drift, about one standard error, is too small a
   yardstick for two independent estimates, which differ by more than the sum of their drifts about one time in
   ten);
3. **a second method** that shares no code with the first: the separation of two nearby trajectories
   integrated by scipy's LSODA (``lyapunov.separation_exponent``) agrees with Benettin's in the same way;
4. **not a long period**: at least ``MIN_CROSSINGS`` successive values s_i on a Poincaré section, and no period
   k up to half their number that they repeat with: for every such k some return differs,
   ``max_i |s_(i+k) − s_i|`` > ``RETURN_TOLERANCE`` times their size (the larger of their spread and their largest
   magnitude), where a settled cycle of period k repeats to the integration's accuracy (eight values cannot tell
   period 16 from chaos; two hundred can);
5. **bounded**: every run stays below ``bound`` in the tracked component;
6. **Liouville's identity**, a check of the integration rather than of chaos: the exponents sum to the mean
   divergence of the field along the trajectory, given in closed form by the caller where it is known
   (``divergence``), to ``LIOUVILLE_TOLERANCE`` relative.

A finite run cannot exclude a chaotic transient (a chaotic saddle that the motion leaves after a long time):
``ChaosEvidence`` states the run lengths, so that a verdict can say for how long the motion was seen.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core.checks import index, positive, whole
from .lyapunov import LyapunovSpectrum, lyapunov_exponents, separation_exponent
from .simulation import poincare_section
from .sweeps import forked_map

__all__ = ["AGREEMENT", "ChaosEvidence", "Criterion", "DRIFT_FRACTION", "LIOUVILLE_TOLERANCE", "MIN_CROSSINGS", "RETURN_TOLERANCE", "chaos_evidence"]

DRIFT_FRACTION = 0.1
"""Largest allowed drift of the largest exponent over the second half of a run, as a fraction of its value."""
MIN_CROSSINGS = 200
"""Fewest section values that can tell chaos from a cycle of long period."""
AGREEMENT = 4.0
"""Two estimates of one exponent agree if they differ by less than this many combined standard errors (a
normal deviate beyond 4 has odds of 6e-5)."""
RETURN_TOLERANCE = 1e-3
"""A period k fits the section values if every return differs by less than this fraction of their size (a
settled cycle repeats to about 1e-8 of it; chaotic returns differ by a good part of their spread)."""
LIOUVILLE_TOLERANCE = 1e-3
"""Relative tolerance of the sum of the exponents against the divergence."""


@dataclass(frozen=True)
class Criterion:
    """One test of the evidence: its name, whether it holds and the numbers that decide it."""

    name: str
    holds: bool
    detail: str


@dataclass(frozen=True)
class ChaosEvidence:
    """What ``chaos_evidence`` computed, with the criteria (module docstring) it decides."""

    spectra: tuple[LyapunovSpectrum, ...]
    """Benettin's spectrum from each start."""
    separation: LyapunovSpectrum
    """The largest exponent by the separation of two trajectories, from the first start."""
    section: np.ndarray
    """The tracked component at successive crossings of the section, from the first start."""
    bound: float | None
    divergence: float | None
    """The mean divergence the exponents must sum to, where the caller knows it."""

    @property
    def largest(self) -> np.ndarray:
        """The largest exponent from each start."""
        return np.array([s.exponents[0] for s in self.spectra])

    @property
    def drifts(self) -> np.ndarray:
        """Each start's drift of the largest exponent over the second half of its run."""
        return np.array([s.drift[0] for s in self.spectra])

    @property
    def errors(self) -> np.ndarray:
        """Each start's standard error of the largest exponent (batch means)."""
        return np.array([s.standard_error[0] for s in self.spectra])

    @property
    def closest_return(self) -> tuple[int, float]:
        """The period k ≤ N/2 that the section values come nearest to repeating with, and how near:
        ``max_i |s_(i+k) − s_i|`` over their size, ``max(spread, max |s|)``."""
        s = self.section
        size = max(float(np.ptp(s)), float(np.abs(s).max())) or 1.0
        misfits = [np.abs(s[k:] - s[:-k]).max() / size for k in range(1, s.size // 2 + 1)]
        k = int(np.argmin(misfits))
        return k + 1, float(misfits[k])

    @property
    def criteria(self) -> tuple[Criterion, ...]:
        largest, drifts = self.largest, self.drifts
        period, misfit = self.closest_return
        errors = self.errors
        agreement = AGREEMENT * np.sqrt(np.sort(errors)[-2:] @ np.sort(errors)[-2:])
        second = self.separation.exponents[0]
        apart = AGREEMENT * np.hypot(self.separation.standard_error[0], errors[0])
        found = [Criterion("converged", bool(np.all(largest > 0) and np.all(drifts < DRIFT_FRACTION * largest)),
                           "λ1 = " + ", ".join(f"{v:.3f} (drift {d:.1e})" for v, d in zip(largest, drifts))
                           + f" over {self.spectra[0].time:g} time units"),
                 Criterion("reproducible", bool(len(largest) >= 2 and np.ptp(largest) <= agreement),
                           f"{len(largest)} starts, spread {np.ptp(largest):.1e} within {agreement:.1e} "
                           f"({AGREEMENT:g} combined standard errors)"),
                 Criterion("second method", bool(abs(second - largest[0]) <= apart),
                           f"separation of two trajectories over {self.separation.time:g} time units: "
                           f"λ1 = {second:.3f}, {abs(second - largest[0]):.1e} from Benettin's, within {apart:.1e}"),
                 Criterion("not a long period", bool(self.section.size >= MIN_CROSSINGS and misfit > RETURN_TOLERANCE),
                           f"{self.section.size} section values; the nearest to a period (k = {period}) "
                           f"misses by {misfit:.2g} of their size")]
        if self.bound is not None:
            peak = max(s.peak for s in self.spectra)
            found.append(Criterion("bounded", bool(peak < self.bound), f"largest |x| {peak:.4g} (bound {self.bound:g})"))
        if self.divergence is not None:
            error = max(abs(s.exponents.sum() / self.divergence - 1) for s in self.spectra)
            found.append(Criterion("Liouville", bool(error < LIOUVILLE_TOLERANCE),
                                   f"Σλ against the divergence {self.divergence:.6g}: {error:.1e} relative"))
        return tuple(found)

    @property
    def chaotic(self) -> bool:
        """Whether every criterion holds."""
        return all(c.holds for c in self.criteria)

    def __repr__(self) -> str:
        failed = [c.name for c in self.criteria if not c.holds]
        return (f"ChaosEvidence({'chaotic' if self.chaotic else 'not shown chaotic: ' + ', '.join(failed)}; "
                f"λ1 {', '.join(f'{v:.3f}' for v in self.largest)})")


def chaos_evidence(flow, starts, parameters, *, time: float, separation_time: float, component: int,
                   section_component: int, interval: float = 0.5, transient: float = 0.0,
                   crossings: int = MIN_CROSSINGS, upward: bool = False, bound: float | None = None,
                   divergence: float | None = None, workers: int = 1) -> ChaosEvidence:
    """The evidence (module docstring) for the trajectories of ``flow`` from ``starts`` at ``parameters``.

    Each start runs for ``transient``, then Benettin's method averages over ``time``; the separation method runs
    over ``separation_time`` from the first start.  The section is ``x_section_component = 0`` crossed downward
    (``upward=False``: maxima of ``x_component`` when ``section_component`` is its velocity), ``crossings``
    times; ``component`` is also the one whose size ``bound`` limits.  The runs are independent, and with
    ``workers`` > 1 go to that many forked processes (``sweeps.forked_map``).
    """
    starts = [np.asarray(s, dtype=float) for s in starts]
    if len(starts) < 2:
        raise ValueError(f"chaos_evidence needs at least two starts, got {len(starts)}")
    component = index(component, flow.dim, "component")
    section_component = index(section_component, flow.dim, "section_component")
    crossings = whole(crossings, "crossings", minimum=1)
    separation_time = positive(separation_time, "separation_time", "time units of the field")
    if bound is not None:
        bound = positive(bound, "bound", "the state's units")
    p = np.asarray(parameters, dtype=float)

    def run(task):
        kind, x0 = task
        if kind == "benettin":
            return lyapunov_exponents(flow, x0, p, time=time, interval=interval, transient=transient, track=component)
        if kind == "separation":
            return separation_exponent(flow.field, x0, p, time=separation_time, interval=interval,
                                       transient=transient)
        return poincare_section(flow.field, x0, p, component=section_component, crossings=crossings,
                                transient=transient, upward=upward)[:, component]

    # the slowest first, so that the pool's workers finish together
    tasks = [("section", starts[0]), ("separation", starts[0])] + [("benettin", x0) for x0 in starts]
    section, separation, *spectra = forked_map(run, tasks, workers)
    return ChaosEvidence(tuple(spectra), separation, section, bound, divergence)
