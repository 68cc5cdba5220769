"""The one continuation loop and its contract, for any problem: the contract (``problem``) and its checks
(``contract``), the settings (``settings``), Newton's corrector (``corrector``), the location of special
points (``locate``), the loop (``palc``), the events any curve has (``events``) and the results (``results``).

Group 4 of the generic layer's 7: it may import from ``core``, ``fields``, ``dynamics`` (``tests/test_layers.py``
checks that imports run only downward).
"""
