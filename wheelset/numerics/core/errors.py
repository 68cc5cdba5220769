"""The exceptions of the generic layer, in one hierarchy, so that a caller catches what it means::

    NumericsError
    ├── ConvergenceError        an iteration did not converge
    │   ├── CorrectorFailure    Newton did not reach the curve from a predicted point
    │   ├── ShootingError       Newton did not find a periodic orbit
    │   └── NormalFormError     a normal-form coefficient could not be computed
    ├── IntegrationError        the integrator gave up (step limit, step-size underflow)
    ├── StartError              a continuation or a curve could not start
    ├── TurnedBack              the continuation turned back on itself (an event refused a turn of the tangent)
    ├── NotSimpleHopfError      not the linearisation of a simple Hopf point (also a ValueError)
    ├── NoCrossingError         no eigenvalue crosses the imaginary axis in a bracket (also a ValueError)
    └── CacheError
        └── UnsafeCacheError    the cache of compiled code could be written by someone else

Bad arguments raise ``ValueError`` or ``TypeError`` (``checks``), naming the
argument, its value and its unit.  The continuation loop shortens a step only
for the failures in ``RECOVERABLE``; anything else, a bug or an unsafe cache,
propagates unchanged.
"""
from __future__ import annotations

import numpy as np

__all__ = ["CacheError", "ContractError", "ConvergenceError", "CorrectorFailure", "IntegrationError",
           "NoCrossingError", "NormalFormError", "NotSimpleHopfError", "NumericsError", "RECOVERABLE",
           "ShootingError", "StartError", "TurnedBack", "UnsafeCacheError"]


class NumericsError(Exception):
    """Base class of every error the generic layer raises on purpose."""


class ConvergenceError(NumericsError):
    """An iteration (Newton, a return time, a location) did not converge; the message says what it reached."""


class CorrectorFailure(ConvergenceError):
    """Newton's method did not converge onto the curve from a predicted point."""


class TurnedBack(NumericsError):
    """The tangent's orientation flipped without a bifurcation that explains it (an event's ``confirm`` says
    why): the curve would be followed back the way it came, so the loop ends the side there."""


class ShootingError(ConvergenceError):
    """Newton's method for a periodic orbit did not converge."""


class NormalFormError(ConvergenceError):
    """A normal-form coefficient could not be computed (e.g. the return time did not converge)."""


class IntegrationError(NumericsError):
    """The compiled integrator gave up (too many steps, or the step size underflowed)."""


class StartError(NumericsError):
    """A continuation or a curve could not start: says where, and what was tried."""


class NotSimpleHopfError(NumericsError, ValueError):
    """The linearisation is not that of a simple Hopf point."""


class NoCrossingError(NumericsError, ValueError):
    """No eigenvalue crosses the imaginary axis in the bracket; ``values`` are the leading real parts at its ends."""

    def __init__(self, message: str, values):
        super().__init__(message)
        self.values = values


class ContractError(NumericsError, TypeError):
    """A problem or an event that breaks a numbered rule of its contract (``problem.ContinuationProblem``,
    ``events.Event``); the message names the rule."""


class CacheError(NumericsError):
    """The disk cache of compiled code cannot be used."""


class UnsafeCacheError(CacheError):
    """The cache directory could be written by someone else, so its code must not be imported."""


RECOVERABLE = (ConvergenceError, IntegrationError, np.linalg.LinAlgError, FloatingPointError, OverflowError)
"""Failures after which the continuation loop retries a shorter step, and a location a nearer trial point."""
