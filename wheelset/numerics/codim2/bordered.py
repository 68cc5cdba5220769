"""Bordered linear systems: the singularity of a matrix as one smooth scalar equation (Govaerts, *Numerical
Methods for Bifurcations of Dynamical Equilibria*, SIAM 2000, ch. 3).

With bordering vectors ``b, c`` close to the right and left null vectors of ``A``,

    [A  b] [v]   [0]          [Aᵀ c] [w]   [0]
    [cᵀ 0] [σ] = [1],         [bᵀ 0] [σ] = [1],

σ vanishes exactly where ``A`` is singular, ``v`` and ``w`` approximate its
null vectors, and ``σ_u = −wᵀ A_u v``.  With ``k`` borders (matrices ``b, c``)
σ is a k × k matrix, for a kernel of dimension ``k``.
"""
from __future__ import annotations

import numpy as np

__all__ = ["bordered_solve", "null_vectors"]


def bordered_solve(A: np.ndarray, b: np.ndarray, c: np.ndarray):
    """``(v, σ, w)`` of the bordered systems above; ``b, c`` may be matrices (several borders)."""
    b2, c2 = np.atleast_2d(b.T).T, np.atleast_2d(c.T).T
    k = b2.shape[1]
    size = A.shape[0]
    bordered = np.zeros((size + k, size + k))
    bordered[:size, :size] = A
    bordered[:size, size:] = b2
    bordered[size:, :size] = c2.T
    rhs = np.zeros((size + k, k))
    rhs[size:] = np.eye(k)
    right = np.linalg.solve(bordered, rhs)
    left = np.linalg.solve(bordered.T, rhs)
    if k == 1:
        return right[:size, 0], float(right[size, 0]), left[:size, 0]
    return right[:size], right[size:], left[:size]


def null_vectors(A: np.ndarray, count: int = 1):
    """Right and left singular vectors of the ``count`` smallest singular values (initial borders)."""
    U, _, Vh = np.linalg.svd(A)
    return Vh[-count:].T.squeeze(), U[:, -count:].squeeze()
