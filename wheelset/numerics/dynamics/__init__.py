"""Time simulation, by an integrator independent of the flow's (``simulation``), Lyapunov exponents
(``lyapunov``), the evidence for chaos (``chaos``) and parameter sweeps (``sweeps``).

Group 3 of the generic layer's 7: it may import from ``core``, ``fields`` (``tests/test_layers.py`` checks that
imports run only downward).
"""
