"""wheelset: the model, normal forms and bifurcations of Li, Huang, Zeng & Cao (Nonlinear Dyn. 2022).

Three layers: ``wheelset.numerics`` (generic: vector fields, compiled flows,
shooting, continuation, normal forms; nothing of railways), the wheelset
itself (``parameters``, ``conicity``, ``model``, ``linear``, ``continuation``,
``codim2``; km/h and MN at these edges only), and ``wheelset.reproduction``
(the registry of the paper's numbers, the reconstruction of Table 1, the
report and the figures the book calls).
"""
from . import environment  # noqa: F401  (first: it configures the generic layer from the environment)
from .conicity import GaussianSum, type_a, type_b, type_b_extended
from .model import HopfPoint, WheelsetModel
from .parameters import Parameters

__all__ = ["GaussianSum", "HopfPoint", "Parameters", "WheelsetModel", "type_a", "type_b", "type_b_extended"]
