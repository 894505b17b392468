"""The SVD helpers against numpy's pseudo-inverse, including the one-row closed form."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.solvers.linalg import min_norm_lstsq, null_space


def _check_basis(N: np.ndarray, M: np.ndarray, dim: int) -> None:
    assert N.shape == (M.shape[1], dim)
    assert np.allclose(N.T @ N, np.eye(dim), atol=1e-12)  # orthonormal
    assert np.allclose(M @ N, 0.0, atol=1e-12)  # in the null space


@pytest.mark.parametrize("shape", [(1, 1), (1, 2), (1, 15), (3, 15), (6, 7), (9, 4)])
def test_least_norm_solution_and_null_space_match_the_pseudo_inverse(shape: tuple[int, int]):
    rng = np.random.default_rng(sum(shape))
    for _ in range(20):
        M = rng.standard_normal(shape)
        if rng.random() < 0.3:
            M[0] = -np.abs(M[0])  # the sign branch of the Householder form
        r = rng.standard_normal(shape[0])
        d, N = min_norm_lstsq(M, r)
        assert np.allclose(d, np.linalg.pinv(M) @ r, atol=1e-10)
        rank = np.linalg.matrix_rank(M)
        _check_basis(N, M, shape[1] - rank)
        _check_basis(null_space(M), M, shape[1] - rank)


def test_a_zero_row_has_the_whole_space_as_null_space():
    M = np.zeros((1, 4))
    d, N = min_norm_lstsq(M, np.array([1.0]))
    assert np.array_equal(d, np.zeros(4))
    _check_basis(N, M, 4)
    _check_basis(null_space(M), M, 4)


def test_a_row_along_an_axis_of_either_sign():
    for sign in (1.0, -1.0):
        M = np.array([[0.0, sign * 3.0, 0.0]])
        d, N = min_norm_lstsq(M, np.array([6.0]))
        assert np.allclose(d, [0.0, sign * 2.0, 0.0])
        _check_basis(N, M, 2)
