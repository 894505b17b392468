"""``HierarchicalProblem`` from levels and from one stacked block: the same problem either way."""

from __future__ import annotations

import subprocess
import sys
import warnings

import numpy as np
import pytest

from forcectl.solvers import HierarchicalProblem, InvalidLevel, Level
from tests.solvers.problems import robot_like_problem


def _stacked_twin(problem: HierarchicalProblem) -> HierarchicalProblem:
    A, lower, upper, _ = problem.stacked()
    names = [level.name for level in problem.levels]
    return HierarchicalProblem.from_stacked(A, lower, upper, problem.level_ends, names)


@pytest.mark.parametrize("seed", range(3))
def test_from_stacked_is_the_problem_of_its_levels(seed: int):
    problem = robot_like_problem(np.random.default_rng(seed))
    twin = _stacked_twin(problem)
    assert len(twin.levels) == len(problem.levels)
    assert twin.n_variables == problem.n_variables
    assert twin.level_ends == problem.level_ends
    for ours, theirs in zip(twin.levels, problem.levels, strict=True):
        assert ours.name == theirs.name and ours.n_rows == theirs.n_rows
        for a, b in ((ours.A, theirs.A), (ours.lower, theirs.lower), (ours.upper, theirs.upper)):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_array_equal(ours.is_equality, theirs.is_equality)
    x = np.random.default_rng(seed).standard_normal(problem.n_variables)
    np.testing.assert_array_equal(twin.residuals(x), problem.residuals(x))
    assert [lv.name for lv in twin.levels[1:]] == [lv.name for lv in problem.levels[1:]]


def test_a_stacked_problem_s_levels_are_views_of_its_block_made_once():
    problem = _stacked_twin(robot_like_problem(np.random.default_rng(0)))
    A, lower, _, _ = problem.stacked()
    first = problem.levels[0]
    assert np.shares_memory(first.A, A) and np.shares_memory(first.lower, lower)
    assert problem.levels[0] is first
    assert HierarchicalProblem(problem.levels).stacked()[0] is A


def test_levels_and_problems_are_read_only():
    level = Level(np.eye(2), np.zeros(2), np.ones(2), "box")
    with pytest.raises(AttributeError):
        level.A = np.eye(2)  # type: ignore[misc]
    problem = HierarchicalProblem([level])
    with pytest.raises(AttributeError):
        problem.levels = ()  # type: ignore[misc]


@pytest.mark.parametrize(
    ("lower", "upper", "message"),
    [
        (np.inf, np.inf, "lower = +inf"),
        (-np.inf, -np.inf, "upper = -inf"),
        (np.nan, 1.0, "lower is NaN"),
        (2.0, 1.0, "lower 2 > upper 1"),
    ],
)
def test_a_bad_row_of_a_block_names_its_level_and_row_without_a_warning(lower, upper, message):
    A = np.ones((3, 2))
    lo, up = np.zeros(3), np.ones(3)
    lo[2], up[2] = lower, upper
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no floating-point warning on the way
        with pytest.raises(InvalidLevel) as in_block:
            HierarchicalProblem.from_stacked(A, lo, up, [1, 3], ["first", "second"])
        with pytest.raises(InvalidLevel) as alone:
            Level(A, lo, up)
    assert str(in_block.value).startswith(f"level 'second', row 1: {message}")
    assert str(alone.value).startswith(f"level, row 2: {message}")


def test_a_non_finite_entry_of_a_block_is_named():
    A = np.ones((2, 2))
    A[1, 0] = np.inf
    with pytest.raises(InvalidLevel, match=r"level 'b', row 0: A\[0, 0\] = inf"):
        HierarchicalProblem.from_stacked(A, np.zeros(2), np.ones(2), [1, 2], ["a", "b"])


def test_the_neutral_module_does_not_load_a_compiled_backend():
    """``problem`` is what every backend speaks: it must import where ``hqp``'s compiled
    core is not built."""
    code = (
        "import sys, forcectl.solvers.problem, forcectl.solvers.registry; "
        "print(sorted(m for m in sys.modules if m.startswith('forcectl.solvers.')))"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True
    ).stdout
    assert "_lexqp" not in out and "forcectl.solvers.hqp'" not in out, out
