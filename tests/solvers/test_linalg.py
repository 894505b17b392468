"""The SVD helpers against numpy's pseudo-inverse, including the one-row closed form, and the
independent-rows selection both the polish and ``cascade-osqp`` use."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.solvers.linalg import RANK_RTOL, independent_rows, min_norm_lstsq, null_space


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


def test_independent_rows_keeps_the_first_of_each_dependent_group_in_order():
    M = np.array(
        [
            [1.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],  # a multiple of row 0
            [0.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],  # the sum of rows 0 and 2
            [0.0, 0.0, 0.0],  # zero
            [0.0, 1.0, 1.0],
            [5.0, -1.0, 3.0],  # dependent: the space is full
        ]
    )
    np.testing.assert_array_equal(independent_rows(M), [0, 2, 5])
    assert independent_rows(M).dtype == np.intp


def test_independent_rows_of_prior_rows_are_not_kept_again():
    prior = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    M = np.array([[3.0, -2.0, 0.0], [0.0, 0.0, 4.0], [1.0, 1.0, 1.0]])
    np.testing.assert_array_equal(independent_rows(M, prior), [1])
    np.testing.assert_array_equal(independent_rows(M, np.zeros((0, 3))), [0, 1, 2])
    assert independent_rows(np.zeros((0, 3)), prior).shape == (0,)


@pytest.mark.parametrize("seed", range(10))
def test_independent_rows_span_the_row_space(seed: int):
    """Random low-rank stacks: as many rows kept as the rank, and they span every row."""
    rng = np.random.default_rng(seed)
    rank = int(rng.integers(1, 5))
    M = rng.standard_normal((8, rank)) @ rng.standard_normal((rank, 6))
    kept = independent_rows(M)
    assert kept.size == np.linalg.matrix_rank(M) == rank
    assert np.linalg.matrix_rank(np.vstack([M[kept], M])) == rank
    assert (np.diff(kept) > 0).all()


def test_independent_rows_threshold_is_relative_to_the_row():
    """A row off the span by less than ``RANK_RTOL (1 + ||row||)`` counts as dependent."""
    base = np.array([[1.0, 0.0]])
    for scale in (1.0, 1e3):
        near = np.array([[scale, 0.5 * RANK_RTOL * (1.0 + scale)]])
        far = np.array([[scale, 2.0 * RANK_RTOL * (1.0 + scale)]])
        assert independent_rows(near, base).size == 0
        np.testing.assert_array_equal(independent_rows(far, base), [0])
