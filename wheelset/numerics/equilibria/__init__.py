"""Equilibria: their branches in one parameter through the one loop, with folds, Hopf and branch points
(``branch``), their Hopf points located along a parameter (``hopf``), with the normal forms there
(``normal_form``: first and second Lyapunov coefficients).

Group 5 of the generic layer's 7: it may import from ``core``, ``fields``, ``dynamics``, ``continuation``
(``tests/test_layers.py`` checks that imports run only downward).
"""
