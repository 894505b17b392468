"""``Solution.stats``: typed, per backend, and counting what each backend's docstring says."""

from __future__ import annotations

import dataclasses
import functools
import importlib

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
from forcectl.solvers.registry import available_solvers, backend_info, get_solver, known_solvers
from tests.solvers.problems import random_mixed_problem, robot_like_problem

BACKENDS = available_solvers()

OWN_EXTRAS: dict[str, set[str]] = {
    "hqp-proxsuite": {"unverified_qps"},
    "cascade-osqp": {"inaccurate_qps"},
    "nullspace": {"saturations", "violated_rows"},
    "weighted": {"first_level_relaxed"},
    "hqp-daqp": {"exit_flag", "iterations"},
    "hqp": {"levels_solved"},
}
"""The ``extras`` each shipped backend reports (its module's docstring lists them). A backend
not listed has its extras' types and documentation checked, not their names."""

QP_COUNTERS = {"hqp-proxsuite", "cascade-osqp"}
"""The backends that count their QPs in ``qp_solves``; the others leave it at 0."""


@functools.cache
def _stats(name: str) -> tuple[SolveStats, ...]:
    """``name``'s stats on seeds 0-4 of two generators."""
    return tuple(
        get_solver(name).solve(make(np.random.default_rng(seed))).stats
        for seed in range(5)
        for make in (robot_like_problem, random_mixed_problem)
    )


def test_own_extras_are_of_known_backends():
    assert set(OWN_EXTRAS) <= set(known_solvers())
    assert set(OWN_EXTRAS) >= QP_COUNTERS


def test_a_solution_without_stats_has_the_defaults():
    problem = HierarchicalProblem([Level(np.eye(2), np.zeros(2), np.zeros(2))])
    sol = Solution(np.zeros(2), SolveStatus.OPTIMAL, problem.residuals(np.zeros(2)), 1e-6)
    assert sol.stats == SolveStats() == SolveStats(0, {})
    assert sol.stats.extras == {}
    assert sol.caveat is None


def test_a_failed_solution_carries_the_stats_it_is_given():
    problem = HierarchicalProblem([Level(np.eye(2), np.ones(2), np.ones(2))])
    assert Solution.failed(problem, 1e-6).stats == SolveStats()
    failed = Solution.failed(problem, 1e-6, SolveStats(qp_solves=3))
    assert failed.stats == SolveStats(qp_solves=3)
    assert failed.caveat is None
    np.testing.assert_array_equal(failed.x, np.zeros(2))


def test_stats_are_frozen_and_their_extras_read_only():
    given = {"saturations": 1}
    stats = SolveStats(extras=given)
    with pytest.raises(dataclasses.FrozenInstanceError):
        stats.qp_solves = 1  # type: ignore[misc]
    with pytest.raises(TypeError):
        stats.extras["saturations"] = 2  # type: ignore[index]
    given["saturations"] = 2  # the caller's dict was copied
    assert stats.extras == {"saturations": 1}


@pytest.mark.parametrize("name", BACKENDS)
def test_stats_are_typed(name):
    for stats in _stats(name):
        assert type(stats.qp_solves) is int and stats.qp_solves >= 0
        if name not in QP_COUNTERS:
            assert stats.qp_solves == 0
        for key, value in stats.extras.items():
            assert type(value) in (int, float, bool), f"{key} = {value!r}"
            if type(value) is int and key != "exit_flag":
                assert value >= 0, f"{key} = {value!r}"


@pytest.mark.parametrize("name", BACKENDS)
def test_a_backend_reports_the_extras_its_docstring_lists(name):
    """Every key a backend reports is named in its module's docstring (``key``), and a
    listed backend reports exactly its own keys."""
    doc = importlib.import_module(backend_info(name).module).__doc__ or ""
    for stats in _stats(name):
        for key in stats.extras:
            assert f"``{key}``" in doc, f"{name} reports {key!r}, which its docstring omits"
        if name in OWN_EXTRAS:
            assert set(stats.extras) == OWN_EXTRAS[name]


@pytest.mark.skipif("cascade-osqp" not in BACKENDS, reason="needs osqp")
def test_cascade_counts_its_inaccurate_qps_where_its_status_says_so():
    """The docstring: a QP that stopped inaccurate gives HIERARCHY_NOT_HONOURED; counted."""
    solver = get_solver("cascade-osqp")
    seen = 0
    for seed in range(40):
        sol = solver.solve(random_mixed_problem(np.random.default_rng(seed)))
        assert sol.ok
        inaccurate = sol.stats.extras["inaccurate_qps"] > 0
        assert inaccurate == (sol.status is SolveStatus.HIERARCHY_NOT_HONOURED), seed
        assert sol.stats.qp_solves >= sol.stats.extras["inaccurate_qps"]
        seen += inaccurate
    assert seen >= 1  # seeds 24 and 29 (tests/solvers/test_backends.py: ~3 in 40)


@pytest.mark.skipif("cascade-osqp" not in BACKENDS, reason="needs osqp")
def test_cascade_failure_reports_the_qps_that_succeeded():
    sol = get_solver("cascade-osqp", max_iter=1).solve(robot_like_problem(np.random.default_rng(0)))
    assert sol.status is SolveStatus.FAILED
    assert sol.stats == SolveStats(qp_solves=sol.stats.qp_solves)


@pytest.mark.skipif("hqp-proxsuite" not in BACKENDS, reason="needs proxsuite")
def test_proxsuite_counts_every_qp_no_polish_verified(monkeypatch):
    """With the polish refusing every answer, each QP is ProxSuite's own: all unverified,
    and the solution's caveat says so."""
    problem = random_mixed_problem(np.random.default_rng(0))
    verified = get_solver("hqp-proxsuite").solve(problem)
    assert verified.stats.qp_solves > 0 and verified.stats.extras["unverified_qps"] == 0
    assert verified.caveat is None
    monkeypatch.setattr(hqp_proxsuite, "polish", lambda *args, **kwargs: None)
    sol = get_solver("hqp-proxsuite").solve(problem)
    assert sol.status is SolveStatus.OPTIMAL
    unverified = sol.stats.extras["unverified_qps"]
    assert unverified == sol.stats.qp_solves == verified.stats.qp_solves
    assert sol.caveat == "answer not verified optimal (used within ProxSuite's tolerances)"


@pytest.mark.skipif("hqp-daqp" not in BACKENDS, reason="needs daqp")
def test_daqp_reports_its_exit_flag_and_iterations():
    daqp = get_solver("hqp-daqp")
    sol = daqp.solve(robot_like_problem(np.random.default_rng(0)))
    assert sol.stats.extras["exit_flag"] in (1, 2)  # optimal, soft optimal
    soft = sol.stats.extras["exit_flag"] == 2
    assert soft == (sol.status is SolveStatus.HIERARCHY_NOT_HONOURED)
    assert sol.stats.extras["iterations"] > 0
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
    relaxed = weighted.solve(HierarchicalProblem([infeasible, below])).stats.extras
    assert relaxed["first_level_relaxed"] is True
    held = weighted.solve(HierarchicalProblem([box, below])).stats.extras
    assert held["first_level_relaxed"] is False


@pytest.mark.skipif("nullspace" not in BACKENDS, reason="needs scipy")
def test_nullspace_counts_saturations_and_violated_rows():
    """``|x1| <= 1, |x2| <= 1`` above ``x = (2, 0.5)``: one saturation, nothing broken."""
    box = Level(np.eye(2), -np.ones(2), np.ones(2))
    target = Level(np.eye(2), np.array([2.0, 0.5]), np.array([2.0, 0.5]))
    sol = get_solver("nullspace").solve(HierarchicalProblem([box, target]))
    assert sol.stats == SolveStats(extras={"saturations": 1, "violated_rows": 0})
