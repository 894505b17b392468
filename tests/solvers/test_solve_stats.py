"""``Solution.stats``: typed, per backend, and counting what each backend's docstring says."""

from __future__ import annotations

import dataclasses
import functools

import numpy as np
import pytest

from forcectl.solvers import hqp_proxsuite
from forcectl.solvers.problem import (
    HierarchicalProblem,
    Level,
    Solution,
    SolveStats,
    SolveStatus,
)
from forcectl.solvers.registry import available_solvers, get_solver, known_solvers
from tests.solvers.problems import random_mixed_problem, robot_like_problem

BACKENDS = available_solvers()

OWN_FIELDS: dict[str, set[str]] = {
    "hqp-proxsuite": {"qp_solves", "unverified_qps"},
    "cascade-osqp": {"qp_solves", "inaccurate_qps"},
    "nullspace": {"saturations", "violated_rows"},
    "weighted": {"first_level_relaxed"},
    "hqp-daqp": {"exit_flag", "iterations"},
    "hqp": {"levels_solved"},
}
"""The fields each shipped backend reports (``SolveStats``' docstrings); the others keep their
defaults. A backend not listed has its stats' types checked, not which fields it fills."""


@functools.cache
def _stats(name: str) -> tuple[SolveStats, ...]:
    """``name``'s stats on seeds 0-4 of two generators."""
    return tuple(
        get_solver(name).solve(make(np.random.default_rng(seed))).stats
        for seed in range(5)
        for make in (robot_like_problem, random_mixed_problem)
    )


def test_own_fields_are_of_known_backends_and_cover_every_field():
    """No entry outlives a backend's name, and every field of ``SolveStats`` is some backend's:
    a listed one's, or one that an installed backend not listed fills in ``_stats``."""
    assert set(OWN_FIELDS) <= set(known_solvers())
    every = {f.name for f in dataclasses.fields(SolveStats)}
    unlisted = {
        field
        for name in BACKENDS
        if name not in OWN_FIELDS
        for stats in _stats(name)
        for field in every
        if getattr(stats, field) != getattr(SolveStats(), field)
    }
    assert set().union(*OWN_FIELDS.values()) | unlisted == every


def test_a_solution_without_stats_has_the_defaults():
    problem = HierarchicalProblem([Level(np.eye(2), np.zeros(2), np.zeros(2))])
    sol = Solution(np.zeros(2), SolveStatus.OPTIMAL, problem.residuals(np.zeros(2)), 1e-6)
    assert sol.stats == SolveStats()
    assert SolveStats() == SolveStats(0, 0, 0, 0, 0, False, None, 0, 0)


def test_a_failed_solution_carries_the_stats_it_is_given():
    problem = HierarchicalProblem([Level(np.eye(2), np.ones(2), np.ones(2))])
    assert Solution.failed(problem, 1e-6).stats == SolveStats()
    failed = Solution.failed(problem, 1e-6, SolveStats(qp_solves=3))
    assert failed.stats == SolveStats(qp_solves=3)
    np.testing.assert_array_equal(failed.x, np.zeros(2))


def test_stats_are_frozen():
    with pytest.raises(dataclasses.FrozenInstanceError):
        SolveStats().qp_solves = 1  # type: ignore[misc]


@pytest.mark.parametrize("name", BACKENDS)
def test_stats_are_typed(name):
    for stats in _stats(name):
        for field in dataclasses.fields(SolveStats):
            value = getattr(stats, field.name)
            if field.name == "first_level_relaxed":
                assert type(value) is bool, field.name
            elif field.name == "exit_flag":
                assert value is None or type(value) is int, field.name
            else:
                assert type(value) is int and value >= 0, f"{field.name} = {value!r}"


@pytest.mark.parametrize("name", BACKENDS)
def test_a_backend_fills_only_its_own_fields(name):
    if name not in OWN_FIELDS:
        pytest.skip(f"{name} has no OWN_FIELDS entry: which fields it fills is not pinned")
    defaults = SolveStats()
    for stats in _stats(name):
        for field in dataclasses.fields(SolveStats):
            if field.name not in OWN_FIELDS[name]:
                value = getattr(stats, field.name)
                assert value == getattr(defaults, field.name), f"{field.name} = {value!r} filled"


@pytest.mark.skipif("cascade-osqp" not in BACKENDS, reason="needs osqp")
def test_cascade_counts_its_inaccurate_qps_where_its_status_says_so():
    """The docstring: a QP that stopped inaccurate gives HIERARCHY_NOT_HONOURED; counted."""
    solver = get_solver("cascade-osqp")
    seen = 0
    for seed in range(40):
        sol = solver.solve(random_mixed_problem(np.random.default_rng(seed)))
        assert sol.ok
        inaccurate = sol.stats.inaccurate_qps > 0
        assert inaccurate == (sol.status is SolveStatus.HIERARCHY_NOT_HONOURED), seed
        assert sol.stats.qp_solves >= sol.stats.inaccurate_qps
        seen += inaccurate
    assert seen >= 1  # seeds 24 and 29 (tests/solvers/test_backends.py: ~3 in 40)


@pytest.mark.skipif("cascade-osqp" not in BACKENDS, reason="needs osqp")
def test_cascade_failure_reports_the_qps_that_succeeded():
    sol = get_solver("cascade-osqp", max_iter=1).solve(robot_like_problem(np.random.default_rng(0)))
    assert sol.status is SolveStatus.FAILED
    assert sol.stats == SolveStats(qp_solves=sol.stats.qp_solves)


@pytest.mark.skipif("hqp-proxsuite" not in BACKENDS, reason="needs proxsuite")
def test_proxsuite_counts_every_qp_no_polish_verified(monkeypatch):
    """With the polish refusing every answer, each QP is ProxSuite's own: all unverified."""
    problem = random_mixed_problem(np.random.default_rng(0))
    verified = get_solver("hqp-proxsuite").solve(problem)
    assert verified.stats.qp_solves > 0 and verified.stats.unverified_qps == 0
    monkeypatch.setattr(hqp_proxsuite, "polish", lambda *args, **kwargs: None)
    sol = get_solver("hqp-proxsuite").solve(problem)
    assert sol.status is SolveStatus.OPTIMAL
    assert sol.stats.unverified_qps == sol.stats.qp_solves == verified.stats.qp_solves


@pytest.mark.skipif("hqp-daqp" not in BACKENDS, reason="needs daqp")
def test_daqp_reports_its_exit_flag_and_iterations():
    daqp = get_solver("hqp-daqp")
    sol = daqp.solve(robot_like_problem(np.random.default_rng(0)))
    assert sol.stats.exit_flag in (1, 2)  # optimal, soft optimal
    assert (sol.stats.exit_flag == 2) == (sol.status is SolveStatus.HIERARCHY_NOT_HONOURED)
    assert sol.stats.iterations > 0
    nothing = HierarchicalProblem([Level(np.zeros((0, 3)), np.zeros(0), np.zeros(0))])
    assert daqp.solve(nothing).stats == SolveStats()  # DAQP not called


@pytest.mark.skipif("weighted" not in BACKENDS, reason="needs proxsuite")
def test_weighted_says_when_its_first_level_was_relaxed():
    """``x <= -1`` and ``x >= 1`` cannot be held hard: relaxed; ``|x| <= 1`` can."""
    inf = np.inf
    below = Level(np.array([[1.0]]), np.array([3.0]), np.array([3.0]))
    infeasible = Level(np.array([[1.0], [1.0]]), np.array([-inf, 1.0]), np.array([-1.0, inf]))
    box = Level(np.array([[1.0]]), np.array([-1.0]), np.array([1.0]))
    weighted = get_solver("weighted")
    assert weighted.solve(HierarchicalProblem([infeasible, below])).stats.first_level_relaxed
    assert not weighted.solve(HierarchicalProblem([box, below])).stats.first_level_relaxed


@pytest.mark.skipif("nullspace" not in BACKENDS, reason="needs scipy")
def test_nullspace_counts_saturations_and_violated_rows():
    """``|x1| <= 1, |x2| <= 1`` above ``x = (2, 0.5)``: one saturation, nothing broken."""
    box = Level(np.eye(2), -np.ones(2), np.ones(2))
    target = Level(np.eye(2), np.array([2.0, 0.5]), np.array([2.0, 0.5]))
    sol = get_solver("nullspace").solve(HierarchicalProblem([box, target]))
    assert sol.stats == SolveStats(saturations=1, violated_rows=0)
