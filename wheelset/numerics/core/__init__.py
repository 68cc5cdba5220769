"""The ground every other group stands on: the errors (one hierarchy), argument checks, the kinds of special
point and the progress bar.

Group 1 of the generic layer's 7: it may import from nothing else of the layer (``tests/test_layers.py`` checks
that imports run only downward).
"""
