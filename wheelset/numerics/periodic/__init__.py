"""Cycles: periodic orbits by shooting (``shooting``), their normal forms (``periodic_normal_form``;
``collocation`` and ``matcont`` for MATCONT's own formulas), branches of cycles (``cycles``) with their events
and points (``cycle_events``, ``cycle_points``), branch switching (``switching``) and the approach to a
homoclinic orbit (``homoclinic``).

Group 6 of the generic layer's 7: it may import from ``core``, ``fields``, ``dynamics``, ``continuation``,
``equilibria`` (``tests/test_layers.py`` checks that imports run only downward).
"""
