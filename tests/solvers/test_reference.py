"""Sanity checks of the Clarabel reference itself, against answers worked out by hand or by
closed forms computed with numpy directly. No backend is involved here."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.solvers.problem import HierarchicalProblem, Level
from tests.solvers.problems import equality_stack, equality_stack_as_pairs, random_mixed_problem
from tests.solvers.reference import (
    assert_same_hierarchy,
    nested_pinv_solution,
    reference_solve,
    weighted_lstsq_under_equalities,
)

INF = np.inf
TOL = 1e-6


def L(A, lower, upper) -> Level:
    return Level(
        np.array(A, dtype=float), np.array(lower, dtype=float), np.array(upper, dtype=float)
    )


def solve(*levels: Level):
    return reference_solve(HierarchicalProblem(list(levels)))


# --- one dimension, by hand ---------------------------------------------------------------


def test_1d_box_least_norm_point_is_nearest_bound():
    r = solve(L([[1]], [1], [2]))
    np.testing.assert_allclose(r.x, [1.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0], atol=TOL)


def test_1d_box_containing_zero_gives_zero():
    r = solve(L([[1]], [-1], [2]))
    np.testing.assert_allclose(r.x, [0.0], atol=TOL)


def test_1d_higher_level_wins():
    # x >= 3 first, then x <= 1: x = 3, the lower level is violated by 2.
    r = solve(L([[1]], [3], [INF]), L([[1]], [-INF], [1]))
    np.testing.assert_allclose(r.x, [3.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, 2.0], atol=TOL)


def test_1d_conflict_inside_a_level_is_a_compromise():
    # x <= -1 and x >= 1: (x+1)^2 + (1-x)^2 on [-1, 1] is least at 0, residual sqrt(2).
    r = solve(L([[1], [1]], [-INF, 1], [-1, INF]))
    np.testing.assert_allclose(r.x, [0.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [np.sqrt(2.0)], atol=TOL)


@pytest.mark.parametrize("q", [0.25, 1.0, 4.0, 100.0])
def test_1d_weighted_conflicting_bounds(q):
    # x >= 1 (weight 1) and sqrt(q) x <= 0 (weight q): (1-x)^2 + q x^2 -> x = 1 / (1 + q).
    r = solve(L([[1], [np.sqrt(q)]], [1, -INF], [INF, 0]))
    np.testing.assert_allclose(r.x, [1.0 / (1.0 + q)], atol=TOL)


def test_1d_lower_level_inside_higher_band():
    # 0 <= x <= 4, then x = 3 and x = 5 (conflict): x = 4 (band), residual of L1 = sqrt(1+1).
    r = solve(L([[1]], [0], [4]), L([[1], [1]], [3, 5], [3, 5]))
    np.testing.assert_allclose(r.x, [4.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, np.sqrt(2.0)], atol=TOL)


# --- two or three dimensions, by hand ------------------------------------------------------


def test_2d_halfplane_least_norm():
    r = solve(L([[1, 1]], [2], [INF]))
    np.testing.assert_allclose(r.x, [1.0, 1.0], atol=TOL)


def test_2d_halfplane_then_origin():
    r = solve(L([[1, 1]], [2], [INF]), L(np.eye(2), [0, 0], [0, 0]))
    np.testing.assert_allclose(r.x, [1.0, 1.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, np.sqrt(2.0)], atol=TOL)


def test_2d_bound_then_targets():
    r = solve(L([[1, 0]], [-INF], [5]), L(np.eye(2), [7, 1], [7, 1]))
    np.testing.assert_allclose(r.x, [5.0, 1.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, 2.0], atol=TOL)


def test_2d_conflicting_equalities_freeze_their_compromise():
    # x1 = 1 and x1 = 3 -> x1 = 2 (frozen); then x = (0, 1) can only move x2.
    r = solve(L([[1, 0], [1, 0]], [1, 3], [1, 3]), L(np.eye(2), [0, 1], [0, 1]))
    np.testing.assert_allclose(r.x, [2.0, 1.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [np.sqrt(2.0), 2.0], atol=TOL)


def test_free_rows_and_empty_levels_change_nothing():
    empty = Level(np.zeros((0, 2)), np.zeros(0), np.zeros(0))
    r = solve(empty, L([[3, -1]], [-INF], [INF]), L([[1, 1]], [2], [INF]), empty)
    np.testing.assert_allclose(r.x, [1.0, 1.0], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, 0.0, 0.0, 0.0], atol=TOL)


def test_3d_least_norm_with_an_active_bound():
    # L2 leaves the line x(t) = (9.5 - 1.5 t, t, 20/3 - 3 t); ||x||^2 has derivative
    # 24.5 t - 68.5 < 0 on [-0.9, 0.9], so the L1 bound t <= 0.9 is active; L0 holds
    # there (-4.95 + 2.35 t <= -2.1). x = (8.15, 0.9, 3.9666...).
    r = solve(
        L([[-0.1, 0.4, -0.6]], [-INF], [-2.1]),
        L([[0.0, 1.0, 0.0]], [-0.9], [0.9]),
        L([[0.6, 0.9, 0.0], [1.6, 0.6, -0.6]], [5.7, 11.2], [5.7, 11.2]),
    )
    np.testing.assert_allclose(r.x, [8.15, 0.9, 2.38 / 0.6], atol=TOL)
    np.testing.assert_allclose(r.residuals, [0.0, 0.0, 0.0], atol=TOL)


@pytest.mark.parametrize("b", [1.0, 5.0, 13.0])
def test_single_one_sided_row(b):
    a = np.array([-2.0, -1.0])
    r = solve(L([a], [b], [INF]))
    np.testing.assert_allclose(r.x, b * a / (a @ a), atol=TOL)


# --- closed forms --------------------------------------------------------------------------


@pytest.mark.parametrize("seed", range(6))
def test_single_equality_level_is_the_pseudo_inverse(seed):
    rng = np.random.default_rng(1000 + seed)
    m, n = [(3, 5), (5, 5), (8, 5), (4, 6), (7, 3), (2, 8)][seed]
    A = rng.standard_normal((m, n))
    b = rng.normal(0.0, 2.0, m)
    r = solve(Level(A, b, b))
    x = np.linalg.pinv(A) @ b
    np.testing.assert_allclose(r.x, x, atol=1e-6 * (1 + np.linalg.norm(x)))
    np.testing.assert_allclose(r.residuals, [np.linalg.norm(A @ x - b)], atol=1e-6)


@pytest.mark.parametrize("seed", range(20))
def test_equality_stacks_match_nested_pseudo_inverse(seed):
    problem = equality_stack(np.random.default_rng(seed))
    r = reference_solve(problem)
    x = nested_pinv_solution(equality_stack_as_pairs(problem), problem.n_variables)
    np.testing.assert_allclose(r.x, x, atol=1e-5 * (1 + np.linalg.norm(x)))
    assert_same_hierarchy(r.residuals, problem.residuals(x), 1e-5 * (1 + problem.residuals(x)))


def test_weighted_least_squares_under_a_higher_equality():
    rng = np.random.default_rng(7)
    n = 4
    C = rng.standard_normal((2, n))
    d = rng.standard_normal(2)
    A = rng.standard_normal((6, n))
    b = rng.normal(0.0, 2.0, 6)
    q = np.array([0.1, 10.0, 1.0, 3.0, 0.5, 50.0])
    Aw, bw = np.sqrt(q)[:, None] * A, np.sqrt(q) * b
    r = solve(Level(C, d, d), Level(Aw, bw, bw))
    x = weighted_lstsq_under_equalities(C, d, A, b, q)
    np.testing.assert_allclose(r.x, x, atol=1e-6 * (1 + np.linalg.norm(x)))


# --- the reference's own bookkeeping ---------------------------------------------------------


@pytest.mark.parametrize("seed", range(10))
def test_level_optima_are_the_final_residuals(seed):
    """Later levels and the least-norm step must not degrade an earlier level."""
    problem = random_mixed_problem(np.random.default_rng(seed))
    r = reference_solve(problem)
    np.testing.assert_allclose(r.residuals, r.level_optima, atol=1e-5, rtol=1e-6)
    assert np.all(np.isfinite(r.x))
    assert r.x_uncertainty < 1e-4 * (1 + np.linalg.norm(r.x))


def test_assert_same_hierarchy_is_lexicographic():
    assert_same_hierarchy([0.0, 1.0, 5.0], [0.0, 1.0, 5.0], 1e-9)
    with pytest.raises(AssertionError, match=r"level 1: .* worse"):
        assert_same_hierarchy([0.0, 1.1, 0.0], [0.0, 1.0, 5.0], 1e-6)
    with pytest.raises(AssertionError, match=r"level 0: .* \*better\*"):
        assert_same_hierarchy([0.0, 9.0], [0.5, 1.0], 1e-6)
