"""Every backend on problems recorded from a short run of a shipped task.

The problems are what the controller really asks (joint moves, approach, wipe, retract of
``wipe_circle``), recorded bit-exact by ``run(..., record_problems=True)``. Strict backends
must match the independent Clarabel reference; the others keep their documented contract.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load, run
from forcectl.solvers import (
    HierarchicalProblem,
    SolveStatus,
    available_solvers,
    backend_info,
    get_solver,
)
from tests.solvers.problems import expected_problem
from tests.solvers.reference import assert_matches_reference, reference_solve

TASK = Path(__file__).resolve().parents[2] / "tasks" / "wipe_circle.yaml"
SAMPLES = 36
"""Recorded problems checked, evenly spread over the run (every phase is represented)."""


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> list[tuple[str, HierarchicalProblem]]:
    task = load(TASK, ["phases.wipe.path.circle.turns=0.02"])
    # recorded under hqp-proxsuite, the run these problems and the reference's measured
    # accuracy on them were chosen from (the task's default is hqp, whose run differs in
    # the last digits, and with it the problems)
    result = run(
        task,
        results=tmp_path_factory.mktemp("recorded"),
        record_problems=True,
        solver="hqp-proxsuite",
    )
    problems = result.log.problems()
    keep = np.linspace(0, len(problems) - 1, SAMPLES).astype(int)
    sample = [(problems[i][1], problems[i][2]) for i in keep]
    assert {phase for phase, _ in sample} == {"home", "approach", "wipe", "retract"}
    return sample


@pytest.mark.parametrize(
    "name", [n for n in ("hqp-proxsuite", "hqp", "hqp-daqp") if n in available_solvers()]
)
def test_dedicated_hqps_match_the_reference(name: str, recorded):
    """``hqp-daqp`` is checked on the row-normalised problem, the one it answers."""
    solver = get_solver(name)
    for k, (phase, problem) in enumerate(recorded):
        sol = solver.solve(problem)
        expected = expected_problem(name, problem)
        if name != "hqp-daqp":
            assert sol.status is SolveStatus.OPTIMAL, f"{phase} #{k}"
        else:  # DAQP says OPTIMAL exactly where every level is met
            met = bool((expected.residuals(reference_solve(expected).x) <= 1e-8).all())
            assert (sol.status is SolveStatus.OPTIMAL) == met, f"{phase} #{k}: {sol.status}"
        assert_matches_reference(
            expected, sol.x, reference_solve(expected), f"{name} {phase} #{k}: "
        )


def test_cascade_matches_the_reference_to_osqp_accuracy(recorded):
    """ADMM with polishing: residuals within the registry's ``agreement_tol`` (1e-5 row
    units, ~10× its worst on the random stacks) of the reference's."""
    solver = get_solver("cascade-osqp")
    tol = backend_info("cascade-osqp").agreement_tol
    for k, (phase, problem) in enumerate(recorded):
        sol = solver.solve(problem)
        assert sol.ok, f"{phase} #{k}"
        ref = reference_solve(problem)
        excess = sol.residuals - ref.residuals
        first = np.flatnonzero(np.abs(excess) > tol * (1.0 + ref.residuals))
        assert first.size == 0 or excess[first[0]] < 0, f"{phase} #{k}: excess {excess}"


def test_nullspace_is_exact_when_it_says_optimal(recorded):
    solver = get_solver("nullspace")
    statuses = set()
    for k, (phase, problem) in enumerate(recorded):
        sol = solver.solve(problem)
        statuses.add(sol.status)
        assert sol.ok and np.isfinite(sol.x).all()
        if sol.status is SolveStatus.OPTIMAL:
            assert sol.stats.extras["saturations"] == 0
            assert_matches_reference(problem, sol.x, reference_solve(problem), f"{phase} #{k}: ")
        else:
            extras = sol.stats.extras
            assert extras["saturations"] > 0 or extras["violated_rows"] > 0
    assert SolveStatus.OPTIMAL in statuses  # free-space joint moves need no saturation


def test_weighted_never_claims_priority_on_a_stack(recorded):
    solver = get_solver("weighted")
    for k, (phase, problem) in enumerate(recorded):
        sol = solver.solve(problem)
        assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED, f"{phase} #{k}"
        assert np.array_equal(sol.residuals, problem.residuals(sol.x))
        assert problem.residuals(sol.x)[0] <= 1e-7  # joint limits held as hard constraints
