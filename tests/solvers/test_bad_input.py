"""Bad input through the public ``forcectl.solvers`` API: refused when the level is built.

Every backend then sees only levels that it can take, so no backend answers ``optimal`` to a
NaN bound or an empty band, and nothing reaches compiled code (``hqp``, DAQP, OSQP,
ProxSuite) that could crash it. The message names the level, the row and the values.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.solvers import (
    HierarchicalProblem,
    InvalidLevel,
    Level,
    available_solvers,
    get_solver,
)

INF = np.inf
NAN = np.nan

CASES = {
    "NaN lower": (np.eye(2), [0.0, NAN], [1.0, 1.0], ("row 1", "lower is NaN")),
    "NaN upper": (np.eye(2), [0.0, 0.0], [NAN, 1.0], ("row 0", "upper is NaN")),
    "lower above upper": (np.eye(2), [0.0, 2.0], [1.0, 1.0], ("row 1", "lower 2 > upper 1")),
    "+inf lower": (np.eye(2), [INF, 0.0], [INF, 1.0], ("row 0", "lower = +inf")),
    "-inf upper": (np.eye(2), [-INF, 0.0], [-INF, 1.0], ("row 0", "upper = -inf")),
    "NaN in A": (np.array([[1.0, 0.0], [0.0, NAN]]), [0, 0], [1, 1], ("row 1", "A[1, 1] = nan")),
    "inf in A": (np.array([[1.0, -INF], [0.0, 1.0]]), [0, 0], [1, 1], ("row 0", "A[0, 1] = -inf")),
    "short lower": (np.eye(3), [0.0, 0.0], [1.0, 1.0, 1.0], ("3 rows", "lower has 2 values")),
    "short upper": (np.eye(3), [0.0, 0.0, 0.0], [1.0], ("3 rows", "upper has 1 values")),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_bad_level_is_refused_with_the_level_row_and_values(case: str):
    A, lower, upper, expected = CASES[case]
    with pytest.raises(InvalidLevel) as info:
        Level(np.asarray(A, dtype=float), lower, upper, name="tracking")
    message = str(info.value)
    assert "'tracking'" in message
    for part in expected:
        assert part in message, message
    assert isinstance(info.value, ValueError)  # what callers of the API catch


def test_levels_over_different_variables_are_refused():
    with pytest.raises(InvalidLevel, match="'second' has 3 columns, but the first level has 2"):
        HierarchicalProblem(
            [Level(np.eye(2), [0, 0], [1, 1]), Level(np.eye(3), [0] * 3, [1] * 3, "second")]
        )


def test_an_empty_stack_is_refused():
    with pytest.raises(ValueError, match="at least one level"):
        HierarchicalProblem([])


@pytest.mark.parametrize(
    "lower, upper",
    [([-INF, 0.0], [INF, 0.0]), ([0.0], [0.0]), ([-1.0], [INF]), ([-INF], [1.0])],
)
def test_valid_bands_are_accepted(lower, upper):
    level = Level(np.ones((len(lower), 2)), lower, upper)
    assert level.n_rows == len(lower)


def test_an_overflowing_sum_of_finite_entries_is_not_taken_for_a_bad_level():
    """The cheap test sums ``A``; a sum that overflows is checked entry by entry."""
    big = np.full((2, 2), 1e308)
    assert Level(big, [0, 0], [1, 1]).n_rows == 2


@pytest.mark.parametrize("name", available_solvers())
def test_an_unsatisfiable_top_level_is_minimised_by_every_backend(name: str):
    """x = 1 and x = 3 on top: every backend answers (none fails); the strict ones at the
    least-squares compromise x = 2, residual sqrt(2)."""
    problem = HierarchicalProblem([Level(np.array([[1.0], [1.0]]), [1.0, 3.0], [1.0, 3.0])])
    solution = get_solver(name).solve(problem)
    assert solution.ok
    if name in {"hqp", "hqp-proxsuite", "cascade-osqp"}:
        np.testing.assert_allclose(solution.x, [2.0], atol=1e-5)
        np.testing.assert_allclose(solution.residuals, [np.sqrt(2.0)], atol=1e-5)
