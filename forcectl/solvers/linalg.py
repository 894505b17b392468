"""Small dense linear-algebra helpers shared by the backends."""

from __future__ import annotations

import numpy as np

from forcectl.solvers.problem import Matrix, Vector

RANK_RTOL = 1e-9
"""Singular values below ``RANK_RTOL * max(1, sigma_max)`` count as zero."""


def rank_split(M: Matrix) -> tuple[int, Matrix, Vector, Matrix]:
    """SVD of ``M`` with its numerical rank: ``(rank, U, s, Vt)`` (full ``Vt``)."""
    if M.size == 0:
        return 0, np.zeros((M.shape[0], 0)), np.zeros(0), np.eye(M.shape[1])
    U, s, Vt = np.linalg.svd(M, full_matrices=True)
    tol = RANK_RTOL * max(1.0, float(s[0]) if s.size else 0.0)
    rank = int(np.count_nonzero(s > tol))
    return rank, U, s, Vt


def min_norm_lstsq(M: Matrix, r: Vector) -> tuple[Vector, Matrix]:
    """Least-norm least-squares ``argmin ||M d - r||`` and an orthonormal basis of ``null(M)``.

    One SVD gives both (a complete orthogonal decomposition).
    """
    rank, U, s, Vt = rank_split(M)
    d = Vt[:rank].T @ ((U[:, :rank].T @ r) / s[:rank])
    return d, Vt[rank:].T


def null_space(M: Matrix) -> Matrix:
    """Orthonormal basis of ``null(M)`` (columns)."""
    rank, _, _, Vt = rank_split(M)
    return Vt[rank:].T
