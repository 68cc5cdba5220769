"""Time simulation of a field, by an integrator independent of the shooting's own: ODEPACK's LSODA.

``simulate`` integrates ``x' = f(x, p)`` from a state, with the field's exact Jacobian, and can stop where
one component first reaches a bound.  ``poincare_section`` records where a trajectory crosses a hyperplane
``x_c = level`` in one direction: the iterates of a Poincaré map, or, over a range of a parameter, an orbit
diagram.  ``stepped_ramp`` does what a test rig does whose speed is stepped:
it holds each value of one parameter for a settling time, starting where the last run ended, and reports
the amplitude reached over the last ``tail`` of each; stepped up and then down it exposes hysteresis where
two attractors coexist.  (A continuous ramp would delay each jump, by the slow passage through the
bifurcation; stepping and settling measures the attractor at each value.)  Given ``crossings``, it also
records the section values after each settling time: an orbit diagram swept up or down, from a start that owes
nothing to a continuation.  ``period_on_section`` reads a period off such values: the number of distinct ones.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import odeint, solve_ivp
from scipy.optimize import OptimizeResult

from ..core.checks import index, positive, vector, whole
from ..core.errors import IntegrationError

__all__ = ["IMPLEMENTATION", "Ramp", "period_on_section", "poincare_section", "simulate", "stepped_ramp"]


MAX_STEPS_BETWEEN_SAMPLES = 10_000_000
"""LSODA's step limit between two output times (ODEPACK's default, 500, is too few for sparse samples)."""

CHUNK_SAMPLES = 256
"""With a bound, the run is integrated this many samples at a time, so that it can stop where the bound is met."""

SECTION_RTOL, SECTION_ATOL = 1e-10, 1e-12
"""LSODA's tolerances where a crossing of a section is located."""

GUARD = 0.02
"""A chunk whose motion comes within this fraction of the bound (between samples, by cubic Hermite interpolation
of the samples and their derivatives) is integrated again with the exact terminal event."""


def simulate(field, x0, parameters, t_end: float, *, samples: int = 2000, rtol: float = 1e-9, atol: float = 1e-12,
             bound: tuple[int, float] | None = None):
    """Integrate from ``x0`` for ``t_end`` > 0 at ``parameters`` with LSODA (ODEPACK's, through
    ``scipy.integrate.odeint``, which runs its steps in Fortran) and the field's exact Jacobian.

    Returns a result with scipy's names: ``.t`` and ``.y`` sample ``samples`` times; ``.status`` is 0, or 1
    where ``bound = (component, value)`` stopped the run at the first time ``|x_component|`` reached ``value``
    (then ``.t_events[0]`` and ``.y_events[0]`` hold that time and state, located by scipy's ``solve_ivp`` event on the chunk where it
    happens, and ``.t``, ``.y`` end before it); ``.nfev`` counts evaluations.  Raises ``IntegrationError``
    if LSODA fails."""
    x0 = vector(x0, field.dim, "x0")
    t_end = positive(t_end, "t_end", "seconds")
    samples = whole(samples, "samples", minimum=2)
    p = np.asarray(parameters, dtype=float)
    reached = None if bound is None else _reaching(field, bound)
    rhs, jacobian = field.evaluators(p)
    times = np.linspace(0.0, t_end, samples)
    states, nfev, start = [x0[None, :]], 0, 0
    while start < samples - 1:
        stop = samples - 1 if reached is None else min(start + CHUNK_SAMPLES, samples - 1)
        chunk = times[start:stop + 1]
        y, info = odeint(lambda x, t: rhs(x), states[-1][-1], chunk, Dfun=lambda x, t: jacobian(x),
                         rtol=rtol, atol=atol, full_output=True, mxstep=MAX_STEPS_BETWEEN_SAMPLES)
        if info["message"] != "Integration successful.":
            raise IntegrationError(f"time integration failed near t = {chunk[-1]:g} at parameters {p}: {info['message']}")
        nfev += int(info["nfe"][-1])
        if reached is not None and _comes_near(field, p, chunk, y, reached):
            exact = solve_ivp(lambda t, x: rhs(x), (chunk[0], chunk[-1]), y[0], method="LSODA",
                              jac=lambda t, x: jacobian(x), events=reached, t_eval=chunk, rtol=rtol, atol=atol)
            if exact.status < 0:
                raise IntegrationError(f"time integration failed at parameters {p}: {exact.message}")
            nfev += exact.nfev
            if exact.status == 1:
                states.append(exact.y.T[1:])
                return _result(times, np.concatenate(states), 1, exact.t_events, exact.y_events, nfev)
        states.append(y[1:])
        start = stop
    none = None if reached is None else [np.empty(0)]
    return _result(times, np.concatenate(states), 0, none, None if reached is None else [np.empty((0, field.dim))],
                   nfev)


def _result(times, states, status, t_events, y_events, nfev):
    message = ("A termination event occurred." if status == 1
               else "The solver successfully reached the end of the integration interval.")
    return OptimizeResult(t=times[:len(states)], y=states.T, status=status, t_events=t_events, y_events=y_events,
                          nfev=nfev, message=message, success=True)


def _comes_near(field, p, times, states, reached) -> bool:
    """Whether the motion between the samples (cubic Hermite) comes within ``GUARD`` of the bound."""
    component, value = reached.bound
    slopes = np.array([field.rhs(x, p)[component] for x in states])
    h = np.diff(times)
    s = np.linspace(0.0, 1.0, 9)[:, None]
    y0, y1, d0, d1 = states[:-1, component], states[1:, component], slopes[:-1] * h, slopes[1:] * h
    between = ((2 * s**3 - 3 * s**2 + 1) * y0 + (s**3 - 2 * s**2 + s) * d0 + (-2 * s**3 + 3 * s**2) * y1
               + (s**3 - s**2) * d1)
    return bool(np.abs(between).max() >= (1 - GUARD) * value)


def _reaching(field, bound):
    """The terminal event of ``|x_component|`` reaching ``value``, for ``bound = (component, value)``."""
    component, value = index(bound[0], field.dim, "the bound's component"), positive(bound[1], "the bound's value")

    def reached(t, x):
        return abs(x[component]) - value
    reached.terminal = True
    reached.bound = (component, value)
    return reached


IMPLEMENTATION = (simulate, _reaching, _comes_near, _result)
"""The functions a ``simulate`` result depends on: what a stored result keyed by its code hashes."""


class Ramp:
    """The outcome of a stepped ramp: the amplitude reached at each value, the state it ended in and, where the
    ramp recorded a section, the section values (``sections``: one row per value, NaN where fewer crossings
    happened, as at an equilibrium)."""

    def __init__(self, values, amplitudes, final_states, sections=None):
        self.values = np.asarray(values, dtype=float)
        self.amplitudes = np.asarray(amplitudes, dtype=float)
        """max ``|x_component|`` over the last ``tail`` seconds at each value."""
        self.final_states = np.asarray(final_states, dtype=float)
        self.sections = None if sections is None else np.asarray(sections, dtype=float)
        """``x_component`` where the trajectory crossed the section, after the settling time, at each value."""

    def __repr__(self) -> str:
        return f"Ramp({len(self.values)} values from {self.values[0]:.6g} to {self.values[-1]:.6g})"


def stepped_ramp(field, x0, parameters, parameter_index: int, values, *, settle: float, tail: float,
                 component: int = 0, samples_per_second: float = 200.0, crossings: int = 0,
                 section_component: int | None = None, upward: bool = True) -> Ramp:
    """Hold the parameter at each of ``values`` in turn for ``settle`` seconds, starting where the last run ended.

    With ``crossings`` > 0, each run goes on until the trajectory has crossed ``x_section_component = 0``
    (upward, or downward) that many times, or for another ``settle`` seconds, and ``Ramp.sections`` records
    ``x_component`` at those crossings; the next value starts from the last state reached."""
    settle, tail = positive(settle, "settle", "seconds"), positive(tail, "tail", "seconds")
    if tail > settle:
        raise ValueError(f"tail ({tail:g} s) must not be longer than settle ({settle:g} s)")
    parameter_index = index(parameter_index, len(parameters), "parameter_index")
    if np.ndim(values) != 1 or len(values) == 0:
        raise ValueError(f"values must be a non-empty sequence of the parameter's values, got {values!r}")
    component = index(component, field.dim, "component")
    crossings = whole(crossings, "crossings", minimum=0)
    if crossings and section_component is None:
        raise ValueError("crossings > 0 needs section_component, the component whose zero is the section")
    if not crossings and section_component is not None:
        raise ValueError(f"section_component = {section_component!r} records nothing without crossings > 0")
    if crossings:
        section_component = index(section_component, field.dim, "section_component")
    x = vector(x0, field.dim, "x0")
    amplitudes, finals, sections = [], [], []
    p = np.array(parameters, dtype=float)
    for value in values:
        p[parameter_index] = value
        run = simulate(field, x, p, settle, samples=int(samples_per_second * settle) + 1)
        amplitudes.append(float(np.abs(run.y[component, run.t >= settle - tail]).max()))
        x = run.y[:, -1]
        if crossings:
            found, x = _crossings(field, x, p, section_component, 0.0, crossings, upward, settle, SECTION_RTOL,
                                  SECTION_ATOL)
            row = np.full(crossings, np.nan)
            row[:len(found)] = [state[component] for state in found]
            sections.append(row)
        finals.append(x)
    return Ramp(values, amplitudes, finals, sections if crossings else None)


def period_on_section(values, tolerance: float) -> int:
    """The number of distinct values among successive section values of a settled orbit, values closer than
    ``tolerance`` counted as one: its period in returns to the section (1 for a cycle that crosses once, 2 after
    a flip, …; as many as the values for chaos or a slow transient).  NaN values are not counted."""
    tolerance = positive(tolerance, "tolerance", "the values' unit")
    distinct: list[float] = []
    for value in np.asarray(values, dtype=float).ravel():
        if np.isfinite(value) and all(abs(value - other) > tolerance for other in distinct):
            distinct.append(value)
    return len(distinct)


def poincare_section(field, x0, parameters, *, component: int, level: float = 0.0, crossings: int,
                     transient: float = 0.0, upward: bool = True, max_time: float | None = None,
                     rtol: float = SECTION_RTOL, atol: float = SECTION_ATOL) -> np.ndarray:
    """The states where the trajectory from ``x0`` crosses ``x_component = level`` (upward, or downward), after
    ``transient`` seconds: ``crossings`` rows, the iterates of the Poincaré map of that section.

    Each crossing is located by LSODA's event finder to its tolerances.  Raises ``IntegrationError`` if fewer
    crossings happen before ``max_time`` (default: no limit but LSODA's own).
    """
    component = index(component, field.dim, "component")
    crossings = whole(crossings, "crossings", minimum=1)
    p = np.asarray(parameters, dtype=float)
    x = vector(x0, field.dim, "x0")
    if transient > 0:
        x = simulate(field, x, p, positive(transient, "transient", "seconds"), samples=2, rtol=rtol,
                     atol=atol).y[:, -1]
    limit = np.inf if max_time is None else positive(max_time, "max_time", "seconds")
    found, _ = _crossings(field, x, p, component, level, crossings, upward, limit, rtol, atol)
    if len(found) < crossings:
        raise IntegrationError(f"only {len(found)} of {crossings} crossings of x[{component}] = {level:g} "
                               f"in {limit:g} s at parameters {p}")
    return np.array(found)


SECTION_SAMPLES = 256
"""Samples per span in which ``_crossings`` looks for sign changes (each span at most ``SECTION_SPAN`` long)."""
SECTION_SPAN = 4.0
"""The longest span, in time units of the field, that ``_crossings`` samples at once: samples at most 1/64 apart."""


def _hermite_roots(g0, g1, d0, d1, upward: bool) -> list[float]:
    """Where in (0, 1] the cubic Hermite interpolant of g (values g0, g1, slopes d0, d1 scaled to the interval)
    crosses 0 in the section's direction: the candidates, in order, that a located event refines."""
    # p(s) = a s³ + b s² + c s + g0
    a, b, c = 2 * g0 + d0 - 2 * g1 + d1, -3 * g0 - 2 * d0 + 3 * g1 - d1, d0
    roots = np.roots([a, b, c, g0]) if abs(a) > 1e-300 else np.roots([b, c, g0])
    found = []
    for r in sorted(r.real for r in np.atleast_1d(roots) if abs(r.imag) < 1e-9 and 0.0 < r.real <= 1.0):
        slope = 3 * a * r * r + 2 * b * r + c
        if (slope > 0) == upward and slope != 0:
            found.append(r)
    return found


def _crossings(field, x, p, component, level, crossings, upward, limit, rtol, atol):
    """Up to ``crossings`` states where the trajectory from ``x`` crosses the section within ``limit`` seconds,
    and the state where it stopped.

    The trajectory is sampled by LSODA's compiled loop (``odeint``), ``SECTION_SAMPLES`` points per span; a
    crossing is sought between samples by the cubic Hermite interpolant of ``x_c − level`` (values and slopes), which
    also sees two crossings between the same two samples, and is then located by LSODA's event finder
    (``solve_ivp``) on that interval alone, from the sample before it: exact to the tolerances, at the cost of a
    few steps per crossing rather than a Python step over the whole trajectory."""
    def section(t, state):
        return state[component] - level
    section.direction = 1.0 if upward else -1.0
    rhs, jacobian = field.evaluators(p)
    found, clock, span = [], 0.0, 1.0
    while len(found) < crossings and clock < limit:
        span = min(span, limit - clock, SECTION_SPAN)
        times = np.linspace(0.0, span, SECTION_SAMPLES + 1)
        states, info = odeint(lambda state, t: rhs(state), x, times, Dfun=lambda state, t: jacobian(state),
                              rtol=rtol, atol=atol, full_output=True, mxstep=MAX_STEPS_BETWEEN_SAMPLES)
        if info["message"] != "Integration successful.":
            raise IntegrationError(f"time integration failed at parameters {p}: {info['message']}")
        g = states[:, component] - level
        slopes = np.array([rhs(state)[component] for state in states]) * (times[1] - times[0])
        for k in range(SECTION_SAMPLES):
            if len(found) >= crossings:
                break
            if not _hermite_roots(g[k], g[k + 1], slopes[k], slopes[k + 1], upward):
                continue
            located = solve_ivp(lambda t, s: rhs(s), (times[k], times[k + 1]), states[k], method="LSODA",
                                jac=lambda t, s: jacobian(s), events=section, rtol=rtol, atol=atol)
            if located.status < 0:
                raise IntegrationError(f"time integration failed at parameters {p}: {located.message}")
            # A start on the section is not a crossing.
            found.extend(y for t, y in zip(located.t_events[0], located.y_events[0]) if clock + t > 0)
        x, clock, span = states[-1], clock + span, 2 * span
    found = found[:crossings]
    return found, (found[-1] if len(found) >= crossings else x)
