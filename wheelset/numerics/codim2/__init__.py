"""Curves in two parameters: of folds and Hopf points of equilibria (``equilibrium_curves``, with their
codimension-2 points in ``equilibrium_events``), and of the bifurcations of cycles: the bordered systems
(``bordered``), fold and flip curves (``curves``), torus curves (``torus``), their codimension-2 points
(``codim2_events``), the loop over both sides (``tracking``) and restarts from a branch's special point
(``restart``).

Group 7 of the generic layer's 7: it may import from ``core``, ``fields``, ``dynamics``, ``continuation``,
``equilibria``, ``periodic`` (``tests/test_layers.py`` checks that imports run only downward).
"""
