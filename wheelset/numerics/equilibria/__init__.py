"""Equilibria and their Hopf points (``hopf``), with the normal forms there (``normal_form``: first and second
Lyapunov coefficients).

Group 5 of the generic layer's 7: it may import from ``core``, ``fields``, ``dynamics``, ``continuation``
(``tests/test_layers.py`` checks that imports run only downward).
"""
