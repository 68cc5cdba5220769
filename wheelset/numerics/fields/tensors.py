"""Symmetric derivative tensors of a vector field and their multilinear forms.

A tensor ``D^k f(x)`` has shape ``(n,) + (n,)*k`` and is symmetric in its last
k indices, so only the entries with sorted index tuples are distinct
(``derivative_keys``); each is differentiated once
(``SymbolicVectorField.derivative_expressions``) and scattered to the rest
(``scatter_indices``).  The multilinear forms of the
paper's eqs.(11)–(12) are contractions, ``B(u, v) = D²f(x)[u, v]``.
"""
from __future__ import annotations

import itertools
import string

import numpy as np

__all__ = ["contract", "derivative_keys", "scatter_indices"]


def contract(tensor: np.ndarray, *vectors: np.ndarray) -> np.ndarray:
    """Evaluate the multilinear form ``tensor[i, j, k, ...] u_j v_k ...``.

    Works for real and complex vectors (the normal-form formulas need both).
    """
    order = tensor.ndim - 1
    if len(vectors) != order:
        raise ValueError(f"a tensor of order {order} needs {order} vectors, got {len(vectors)}")
    letters = string.ascii_lowercase[1:order + 1]
    spec = "a" + letters + "," + ",".join(letters) + "->a"
    return np.einsum(spec, tensor, *vectors)


def derivative_keys(n: int, order: int) -> list[tuple[int, ...]]:
    """The sorted index tuples of the distinct entries of a symmetric tensor of that order on ℝⁿ."""
    return list(itertools.combinations_with_replacement(range(n), order))


def scatter_indices(n: int, order: int, keys) -> list[tuple[tuple[int, ...], int]]:
    """For every index tuple of a symmetric tensor, the position of its sorted tuple in ``keys``."""
    position = {key: k for k, key in enumerate(keys)}
    return [(idx, position[tuple(sorted(idx))]) for idx in itertools.product(range(n), repeat=order)]

