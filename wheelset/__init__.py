"""wheelset: the model, normal forms and bifurcations of Li, Huang, Zeng & Cao (Nonlinear Dyn. 2022).

Three layers: ``wheelset.numerics`` (generic: vector fields, compiled flows,
shooting, continuation, normal forms; nothing of railways), the wheelset
itself (``parameters``, ``conicity``, ``model``, ``linear``, ``continuation``,
``codim2``; km/h and MN at these edges only), and ``wheelset.reproduction``
(the registry of the paper's numbers, the reconstruction of Table 1, the
report and the figures the book calls).

The names below are imported when first used (PEP 562), so that ``import wheelset.numerics`` imports nothing of
the railway.
"""
import importlib
import importlib.util

from . import environment  # noqa: F401  (first: it tells the generic layer where its cache lives)

_HOME = {"GaussianSum": "conicity", "type_a": "conicity", "type_b": "conicity", "type_b_extended": "conicity",
         "HopfPoint": "model", "WheelsetModel": "model", "Parameters": "parameters"}

__all__ = sorted(_HOME)


def __getattr__(name):
    if name in _HOME:
        return getattr(importlib.import_module(f".{_HOME[name]}", __name__), name)
    if importlib.util.find_spec(f"{__name__}.{name}") is not None:  # ``wheelset.conicity`` without importing it
        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(_HOME))
