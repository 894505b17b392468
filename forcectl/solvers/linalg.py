"""Small dense linear-algebra helpers shared by the backends.

These run several times per control cycle on matrices of a few rows, where numpy's
per-call overhead costs as much as the arithmetic: the SVD calls LAPACK's ``dgesdd``
directly, and a single row has a closed form (a Householder reflection).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray
from scipy.linalg import lapack

from forcectl.solvers.problem import Matrix, Vector

RANK_RTOL = 1e-9
"""Singular values below ``RANK_RTOL * max(1, sigma_max)`` count as zero."""


def rank_split(M: Matrix) -> tuple[int, Matrix, Vector, Matrix]:
    """SVD of ``M`` with its numerical rank: ``(rank, U, s, Vt)`` (full ``Vt``)."""
    if M.size == 0:
        return 0, np.zeros((M.shape[0], 0)), np.zeros(0), np.eye(M.shape[1])
    U, s, Vt, info = lapack.dgesdd(M, compute_uv=1, full_matrices=1)
    if info != 0:  # dgesdd did not converge: numpy's driver raises LinAlgError instead
        U, s, Vt = np.linalg.svd(M, full_matrices=True)
    tol = RANK_RTOL * max(1.0, float(s[0]) if s.size else 0.0)
    rank = int(np.count_nonzero(s > tol))
    return rank, U, s, Vt


def _row_complement(a: Vector) -> Matrix:
    """Orthonormal basis of the vectors orthogonal to the non-zero row ``a``.

    The Householder reflection that maps ``a / |a|`` to ``±e_1`` is orthogonal and
    symmetric; its columns 2…n are orthonormal and orthogonal to ``a``.
    """
    u = a / np.linalg.norm(a)
    v = u.copy()
    v[0] += 1.0 if u[0] >= 0.0 else -1.0  # the sign that avoids cancellation
    H = np.eye(a.size) - np.outer(v, v) / (v @ v) * 2.0
    return H[:, 1:]


def min_norm_lstsq(M: Matrix, r: Vector) -> tuple[Vector, Matrix]:
    """Least-norm least-squares ``argmin ||M d - r||`` and an orthonormal basis of ``null(M)``.

    One SVD gives both (a complete orthogonal decomposition).
    """
    if M.shape[0] == 1:
        a = M[0]
        norm2 = float(a @ a)
        if norm2 > (RANK_RTOL * max(1.0, np.sqrt(norm2))) ** 2:
            return a * (float(r[0]) / norm2), _row_complement(a)
    rank, U, s, Vt = rank_split(M)
    d = Vt[:rank].T @ ((U[:, :rank].T @ r) / s[:rank])
    return d, Vt[rank:].T


def null_space(M: Matrix) -> Matrix:
    """Orthonormal basis of ``null(M)`` (columns)."""
    if M.shape[0] == 1:
        a = M[0]
        norm = float(np.linalg.norm(a))
        if norm > RANK_RTOL * max(1.0, norm):
            return _row_complement(a)
    rank, _, _, Vt = rank_split(M)
    return Vt[rank:].T


def independent_rows(M: Matrix, prior: Matrix | None = None) -> NDArray[np.intp]:
    """Indices of the rows of ``M``, taken in order, that are linearly independent of the
    rows of ``prior`` and of the rows kept before them.

    Gram–Schmidt: a row is kept when its part off the span so far has a norm above
    ``RANK_RTOL * (1 + ||row||)``. ``prior`` (rows already chosen) spans the start.
    """
    basis = np.zeros((0, M.shape[1]))
    if prior is not None:
        for row in prior:
            basis, _ = _extend(basis, row)
    keep: list[int] = []
    for i, row in enumerate(M):
        basis, added = _extend(basis, row)
        if added:
            keep.append(i)
    return np.array(keep, dtype=np.intp)


def _extend(basis: Matrix, row: Vector) -> tuple[Matrix, bool]:
    """``basis`` (orthonormal rows) with ``row``'s part off its span, if that part counts."""
    residual = row - basis.T @ (basis @ row) if basis.shape[0] else row
    norm = float(np.linalg.norm(residual))
    if norm > RANK_RTOL * (1.0 + float(np.linalg.norm(row))):
        return np.vstack([basis, residual / norm]), True
    return basis, False
