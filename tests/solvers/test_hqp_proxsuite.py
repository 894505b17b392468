"""``hqp-proxsuite`` (and any other strict-HQP backend in ``conftest.STRICT_HQP_BACKENDS``)
against the Clarabel reference and closed forms.

Expected values come only from ``reference.reference_solve`` or from formulas worked out
here; nothing is pasted from a backend's output.
"""

from __future__ import annotations

import math
import time

import numpy as np
import pytest

from forcectl.errors import SolverUnavailable
from forcectl.solvers.problem import HierarchicalProblem, Level, SolveStatus
from forcectl.solvers.registry import available_solvers, get_solver
from tests.solvers.problems import (
    equality_stack,
    equality_stack_as_pairs,
    random_mixed_problem,
    robot_like_problem,
    unsatisfiable_problem,
)
from tests.solvers.reference import (
    assert_matches_reference,
    nested_pinv_solution,
    reference_solve,
    weighted_lstsq_under_equalities,
)

INF = np.inf


def L(A, lower, upper, name: str = "") -> Level:
    return Level(
        np.array(A, dtype=float), np.array(lower, dtype=float), np.array(upper, dtype=float), name
    )


def solve_ok(backend, problem: HierarchicalProblem):
    """Solve and check the parts of the contract every answer must meet: OPTIMAL, ``x``
    finite, and the solve's time within the wall time measured around the call."""
    start = time.perf_counter()
    sol = backend.solve(problem)
    wall = time.perf_counter() - start
    assert math.isfinite(sol.solve_time) and 0.0 < sol.solve_time <= wall, (sol.solve_time, wall)
    assert sol.status is SolveStatus.OPTIMAL, (
        f"{backend.name}: status {sol.status.name} (stats {sol.stats}) on a problem that has "
        f"a solution"
    )
    assert sol.x.shape == (problem.n_variables,)
    assert np.all(np.isfinite(sol.x))
    return sol


def check_against_reference(backend, problem: HierarchicalProblem, label: str) -> None:
    ref = reference_solve(problem)
    sol = solve_ok(backend, problem)
    assert_matches_reference(problem, sol.x, ref, context=f"{backend.name} {label}: ")


# --- random problems against the reference --------------------------------------------------


@pytest.mark.parametrize("seed", range(30))
def test_equality_stacks_match_nested_pseudo_inverse(backend, seed):
    problem = equality_stack(np.random.default_rng(seed))
    x = nested_pinv_solution(equality_stack_as_pairs(problem), problem.n_variables)
    sol = solve_ok(backend, problem)
    np.testing.assert_allclose(sol.x, x, atol=1e-7 * (1 + np.linalg.norm(x)))
    np.testing.assert_allclose(problem.residuals(sol.x), problem.residuals(x), atol=1e-7, rtol=1e-8)


@pytest.mark.parametrize("seed", range(120))
def test_random_mixed_problems_match_reference(backend, seed):
    problem = random_mixed_problem(np.random.default_rng(seed))
    check_against_reference(backend, problem, f"random_mixed_problem(seed={seed})")


@pytest.mark.parametrize("seed", range(25))
def test_robot_like_problems_match_reference(backend, seed):
    problem = robot_like_problem(np.random.default_rng(seed))
    check_against_reference(backend, problem, f"robot_like_problem(seed={seed})")


@pytest.mark.parametrize("seed", range(10))
def test_unsatisfiable_levels_match_reference(backend, seed):
    problem = unsatisfiable_problem(np.random.default_rng(seed))
    check_against_reference(backend, problem, f"unsatisfiable_problem(seed={seed})")


# Seeds of random_mixed_problem beyond the range above, picked by a 500-seed scan because they
# are hard (a badly conditioned level, a kept row pinned from both sides). The expected
# values still come from the reference, solved here; only the choice of seeds is curated.
HARD_MIXED_SEEDS = (143, 213, 279, 305, 405, 422)


@pytest.mark.parametrize("seed", HARD_MIXED_SEEDS)
def test_hard_random_mixed_problems_match_reference(backend, seed):
    problem = random_mixed_problem(np.random.default_rng(seed))
    check_against_reference(backend, problem, f"random_mixed_problem(seed={seed})")


# --- small problems with closed-form answers --------------------------------------------------


def test_higher_level_wins_1d(backend):
    p = HierarchicalProblem([L([[1]], [3], [INF]), L([[1]], [-INF], [1])])
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, [3.0], atol=1e-7)
    np.testing.assert_allclose(p.residuals(sol.x), [0.0, 2.0], atol=1e-7)


def test_conflict_inside_a_level_is_a_compromise(backend):
    p = HierarchicalProblem([L([[1], [1]], [-INF, 1], [-1, INF])])
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, [0.0], atol=1e-7)
    np.testing.assert_allclose(p.residuals(sol.x), [np.sqrt(2.0)], atol=1e-7)


def test_conflicting_equalities_freeze_their_compromise(backend):
    p = HierarchicalProblem([L([[1, 0], [1, 0]], [1, 3], [1, 3]), L(np.eye(2), [0, 1], [0, 1])])
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, [2.0, 1.0], atol=1e-7)


@pytest.mark.parametrize("b", [1.0, 2.0, 5.0, 13.0])
def test_single_one_sided_row(backend, b):
    """One feasible row ``-2 x1 - x2 >= b``: ``x = b a / |a|^2``."""
    a = np.array([-2.0, -1.0])
    p = HierarchicalProblem([L([a], [b], [INF])])
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, b * a / (a @ a), atol=1e-7 * (1 + b))


def test_least_norm_with_an_active_lower_priority_bound(backend):
    """Every level satisfiable; L1's bound ``x2 <= 0.9`` is active at the least-norm point.

    L2 leaves the line ``x(t) = (9.5 - 1.5 t, t, 20/3 - 3 t)``; ``d||x||^2/dt = 24.5 t - 68.5``
    is negative on ``[-0.9, 0.9]`` so ``t = 0.9``; L0 holds there. ``x = (8.15, 0.9, 3.966..)``.
    """
    p = HierarchicalProblem(
        [
            L([[-0.1, 0.4, -0.6]], [-INF], [-2.1]),
            L([[0.0, 1.0, 0.0]], [-0.9], [0.9]),
            L([[0.6, 0.9, 0.0], [1.6, 0.6, -0.6]], [5.7, 11.2], [5.7, 11.2]),
        ]
    )
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, [8.15, 0.9, 2.38 / 0.6], atol=1e-6)
    np.testing.assert_allclose(p.residuals(sol.x), [0.0, 0.0, 0.0], atol=1e-8)


def test_empty_and_free_levels_change_nothing(backend):
    rng = np.random.default_rng(3)
    base = random_mixed_problem(rng)
    n = base.n_variables
    empty = Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), name="empty")
    free = Level(rng.standard_normal((2, n)), np.full(2, -INF), np.full(2, INF), name="free")
    padded = HierarchicalProblem([empty, *base.levels[:2], free, *base.levels[2:], empty])
    x_base = solve_ok(backend, base).x
    x_padded = solve_ok(backend, padded).x
    np.testing.assert_allclose(x_padded, x_base, atol=1e-7 * (1 + np.linalg.norm(x_base)))


# --- weights: rows scaled by sqrt(Q) inside a level (7.14) --------------------------------------


@pytest.mark.parametrize("q", [0.25, 1.0, 4.0, 100.0])
def test_weighted_conflicting_bounds_1d(backend, q):
    """``x >= 1`` (weight 1) against ``sqrt(q) x <= 0`` (weight q): ``x = 1/(1+q)``."""
    p = HierarchicalProblem([L([[1.0], [np.sqrt(q)]], [1.0, -INF], [INF, 0.0])])
    sol = solve_ok(backend, p)
    np.testing.assert_allclose(sol.x, [1.0 / (1.0 + q)], atol=1e-7)


@pytest.mark.parametrize("seed", range(5))
def test_weights_move_the_compromise_like_weighted_least_squares(backend, seed):
    rng = np.random.default_rng(500 + seed)
    n = 5
    C = rng.standard_normal((2, n))
    d = rng.standard_normal(2)
    A = rng.standard_normal((7, n))
    b = rng.normal(0.0, 2.0, 7)
    q = rng.choice([0.01, 0.1, 1.0, 10.0, 100.0], size=7)
    sq = np.sqrt(q)
    weighted = HierarchicalProblem([Level(C, d, d), Level(sq[:, None] * A, sq * b, sq * b)])
    plain = HierarchicalProblem([Level(C, d, d), Level(A, b, b)])
    x_w = weighted_lstsq_under_equalities(C, d, A, b, q)
    x_1 = weighted_lstsq_under_equalities(C, d, A, b, np.ones(7))
    assert np.linalg.norm(x_w - x_1) > 1e-2  # the weights do matter for this data
    np.testing.assert_allclose(solve_ok(backend, weighted).x, x_w, atol=1e-7 * (1 + n))
    np.testing.assert_allclose(solve_ok(backend, plain).x, x_1, atol=1e-7 * (1 + n))


# --- the Solution contract ---------------------------------------------------------------------


@pytest.mark.parametrize(
    "make",
    [
        lambda: robot_like_problem(np.random.default_rng(1)),
        lambda: equality_stack(np.random.default_rng(2)),
        lambda: HierarchicalProblem([L([[1.0]], [1.0], [2.0])]),
    ],
    ids=["robot", "equalities", "1d-box"],
)
def test_solution_contract(backend, make):
    problem = make()
    sol = solve_ok(backend, problem)
    assert sol.ok
    assert sol.residuals.shape == (len(problem.levels),)
    # the problem's own measure at x, to rounding (hqp computes it in its compiled core)
    np.testing.assert_allclose(sol.residuals, problem.residuals(sol.x), rtol=1e-12, atol=1e-12)


def test_backend_name_matches_registry(backend):
    assert backend.name in available_solvers()


# --- data-structure validation and the registry --------------------------------------------------


def test_level_rejects_mismatched_lower():
    with pytest.raises(ValueError, match="3 rows"):
        Level(np.ones((3, 2)), np.zeros(2), np.zeros(3))


def test_level_rejects_mismatched_upper():
    with pytest.raises(ValueError, match="3 rows"):
        Level(np.ones((3, 2)), np.zeros(3), np.zeros(4))


def test_problem_rejects_mismatched_columns():
    with pytest.raises(ValueError, match="columns"):
        HierarchicalProblem(
            [Level(np.ones((1, 3)), [0.0], [0.0]), Level(np.ones((1, 4)), [0.0], [0.0])]
        )


def test_problem_rejects_no_levels():
    with pytest.raises(ValueError):
        HierarchicalProblem([])


def test_unknown_solver_is_unavailable_and_lists_known_ones():
    with pytest.raises(SolverUnavailable) as info:
        get_solver("nope")
    message = str(info.value)
    assert "nope" in message
    assert "hqp-proxsuite" in message


def test_hqp_proxsuite_is_available():
    assert "hqp-proxsuite" in available_solvers()
    assert get_solver("hqp-proxsuite").name == "hqp-proxsuite"


def test_a_badly_scaled_level_keeps_the_strict_answer() -> None:
    """Rows of norm 1e12 (a box 1e12 x within ±1e12, x0 pinned at 1e12): the lower level
    x0 + x1 = 5 is best met at x = (1, 1), residual 3 (by hand: x1 ≤ 1 under the box).
    Solved in units of the level's largest row; it answered (1, 0.0008), residual 4.0,
    and called it optimal."""
    problem = HierarchicalProblem(
        [
            Level(1e12 * np.eye(2), [1e12, -1e12], [1e12, 1e12]),
            Level(np.ones((1, 2)), [5.0], [5.0]),
        ]
    )
    sol = get_solver("hqp-proxsuite").solve(problem)
    np.testing.assert_allclose(sol.x, [1.0, 1.0], atol=1e-8)
    assert sol.residuals[1] == pytest.approx(3.0, abs=1e-8)
    assert sol.residuals[0] <= 1e-8 * 1e12  # the feasibility tolerance, in row units
