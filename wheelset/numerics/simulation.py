"""Time simulation of a field, by an integrator independent of the shooting's own: scipy's LSODA.

``simulate`` integrates ``x' = f(x, p)`` from a state, with the field's exact Jacobian, and can stop where
one component first reaches a bound.  ``stepped_ramp`` does what a test rig does whose speed is stepped:
it holds each value of one parameter for a settling time, starting where the last run ended, and reports
the amplitude reached over the last ``tail`` of each; stepped up and then down it exposes hysteresis where
two attractors coexist.  (A continuous ramp would delay each jump, by the slow passage through the
bifurcation; stepping and settling measures the attractor at each value.)
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from .checks import index, positive, vector, whole
from .errors import IntegrationError

__all__ = ["Ramp", "simulate", "stepped_ramp"]


def simulate(field, x0, parameters, t_end: float, *, samples: int = 2000, rtol: float = 1e-9, atol: float = 1e-12,
             bound: tuple[int, float] | None = None):
    """Integrate from ``x0`` for ``t_end`` > 0 at ``parameters``; scipy's solution object (``.t``, ``.y``
    sample ``samples`` times).  With ``bound = (component, value)`` the run stops where |x_component| first
    reaches ``value``: ``.status`` is then 1 and ``.t_events[0]`` holds the time.  Raises ``IntegrationError``
    if LSODA fails."""
    x0 = vector(x0, field.dim, "x0")
    t_end = positive(t_end, "t_end", "seconds")
    samples = whole(samples, "samples", minimum=2)
    p = np.asarray(parameters, dtype=float)
    result = solve_ivp(lambda t, x: field.rhs(x, p), (0.0, t_end), x0, method="LSODA",
                       jac=lambda t, x: field.jacobian(x, p), events=None if bound is None else _reaching(field, bound),
                       t_eval=np.linspace(0.0, t_end, samples), rtol=rtol, atol=atol)
    if result.status < 0:
        raise IntegrationError(f"time integration failed at parameters {p}: {result.message}")
    return result


def _reaching(field, bound):
    """The terminal event of |x_component| reaching ``value``, for ``bound = (component, value)``."""
    component, value = index(bound[0], field.dim, "the bound's component"), positive(bound[1], "the bound's value")

    def reached(t, x):
        return abs(x[component]) - value
    reached.terminal = True
    return reached


class Ramp:
    """The outcome of a stepped ramp: the amplitude reached at each value, and the state it ended in."""

    def __init__(self, values, amplitudes, final_states):
        self.values = np.asarray(values, dtype=float)
        self.amplitudes = np.asarray(amplitudes, dtype=float)
        """max |x_component| over the last ``tail`` seconds at each value."""
        self.final_states = np.asarray(final_states, dtype=float)

    def __repr__(self) -> str:
        return f"Ramp({len(self.values)} values from {self.values[0]:.6g} to {self.values[-1]:.6g})"


def stepped_ramp(field, x0, parameters, parameter_index: int, values, *, settle: float, tail: float,
                 component: int = 0, samples_per_second: float = 200.0) -> Ramp:
    """Hold the parameter at each of ``values`` in turn for ``settle`` seconds, starting where the last run ended."""
    settle, tail = positive(settle, "settle", "seconds"), positive(tail, "tail", "seconds")
    if tail > settle:
        raise ValueError(f"tail ({tail:g} s) must not be longer than settle ({settle:g} s)")
    parameter_index = index(parameter_index, len(parameters), "parameter_index")
    x = vector(x0, field.dim, "x0")
    amplitudes, finals = [], []
    p = np.array(parameters, dtype=float)
    for value in values:
        p[parameter_index] = value
        run = simulate(field, x, p, settle, samples=int(samples_per_second * settle) + 1)
        amplitudes.append(float(np.abs(run.y[component, run.t >= settle - tail]).max()))
        x = run.y[:, -1]
        finals.append(x)
    return Ramp(values, amplitudes, finals)
