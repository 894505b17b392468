"""``hqp``: the compiled core is the one in use, and its warm start changes the time only.

The semantics are checked with every other strict backend (``conftest.STRICT_HQP_BACKENDS``:
the reference, the fixtures, the recorded problems); here what is its own: the compiled
extension, and the working sets it remembers from one solve to the next.
"""

from __future__ import annotations

import importlib.machinery
from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load, run
from forcectl.solvers import HierarchicalProblem, Level, SolveStatus, _lexqp, get_solver
from forcectl.solvers.hqp import StrictHQP
from tests.solvers.problems import random_mixed_problem, robot_like_problem
from tests.solvers.reference import assert_matches_reference, reference_solve

TASK = Path(__file__).resolve().parents[2] / "tasks" / "wipe_circle.yaml"


def _core_solve(core: _lexqp.LexQP, problem: HierarchicalProblem) -> tuple[np.ndarray, tuple]:
    A, lower, upper, _ = problem.stacked()
    ends = np.cumsum([level.n_rows for level in problem.levels]).tolist()
    x = np.zeros(problem.n_variables)
    counters = core.solve(A, lower, upper, ends, x)
    return x, counters


def _close(a: np.ndarray, b: np.ndarray, tol: float = 1e-9) -> bool:
    return float(np.linalg.norm(a - b)) <= tol * (1.0 + float(np.linalg.norm(b)))


def test_the_installed_package_uses_the_compiled_core():
    """No silent fallback: ``hqp`` is the C++ extension built by ``pip install``."""
    suffixes = tuple(importlib.machinery.EXTENSION_SUFFIXES)
    assert _lexqp.__file__ is not None and _lexqp.__file__.endswith(suffixes), _lexqp.__file__
    solver = get_solver("hqp")
    assert isinstance(solver, StrictHQP)
    assert type(solver._core) is _lexqp.LexQP
    assert _lexqp.RANK_RTOL == 1e-9  # the rank rule of forcectl.solvers.linalg


@pytest.fixture(scope="module")
def cycles(tmp_path_factory: pytest.TempPathFactory) -> list[HierarchicalProblem]:
    """Consecutive problems of a short wipe (every cycle, in order), as a run asks them."""
    task = load(TASK, ["phases.wipe.path.circle.turns=0.02"])
    result = run(task, results=tmp_path_factory.mktemp("hqp"), record_problems=True)
    return [problem for _, _, problem in result.log.problems()]


WARM_X_TOL = 1e-7
"""``||x_warm - x_cold||`` relative to ``1 + ||x_cold||``. Both points pass the same
optimality conditions, whose feasibility test allows a row 1e-9 (1 + |value|) outside its
band (the rule of every strict backend here); on rows of small norm (the path rows of
7.14 are weighted ~1e-3) that leaves x free by more. Measured on the 2107 cycles: 6.4e-9
worst, residuals 3.7e-11 apart at worst; the reference itself is 4e-5 away on some."""


def test_warm_starts_on_consecutive_cycles_give_the_cold_answers(cycles):
    warm, cold = _lexqp.LexQP(), _lexqp.LexQP()
    cold.warm_start = False
    accepted = solved = 0
    for k, problem in enumerate(cycles):
        x_warm, (status, levels, _, hits, _) = _core_solve(warm, problem)
        x_cold, (status_cold, _, _, cold_hits, _) = _core_solve(cold, problem)
        assert status == status_cold == 0, k
        assert cold_hits == 0
        assert _close(x_warm, x_cold, WARM_X_TOL), (
            f"cycle {k}: {np.linalg.norm(x_warm - x_cold):.2e}"
        )
        r_warm, r_cold = problem.residuals(x_warm), problem.residuals(x_cold)
        np.testing.assert_allclose(r_warm, r_cold, rtol=0, atol=1e-9 * (1 + r_cold.max()))
        accepted += hits
        solved += levels
    # the point of it: most levels of a cycle are solved by the last cycle's working set
    assert accepted >= 0.5 * solved, (accepted, solved)


@pytest.mark.parametrize("seed", range(40))
def test_a_warm_start_from_another_problem_of_the_same_shape_changes_nothing(seed: int):
    """The remembered working set belongs to a different problem (same shape, other
    numbers): it fails its optimality check or is right; either way the reference answer."""
    rng = np.random.default_rng(seed)
    first = robot_like_problem(rng)
    levels = []
    for level in first.levels:
        shift = rng.normal(size=(2, level.n_rows))
        lower, upper = level.lower + shift[0], level.upper + shift[1]  # ±inf stay ±inf
        lower, upper = np.minimum(lower, upper), np.maximum(lower, upper)  # non-empty bands
        upper = np.where(level.is_equality, lower, upper)  # equalities stay equalities
        A = level.A + 0.3 * rng.standard_normal(level.A.shape)
        levels.append(Level(A, lower, upper, level.name))
    other = HierarchicalProblem(levels)
    solver = StrictHQP()
    solver.solve(first)
    warm = solver.solve(other)
    cold = StrictHQP(warm_start=False).solve(other)
    assert warm.status is cold.status is SolveStatus.OPTIMAL
    assert _close(warm.x, cold.x, WARM_X_TOL)
    assert_matches_reference(other, warm.x, reference_solve(other), f"seed {seed}: ")


def test_a_problem_of_another_shape_drops_the_memory():
    """Shapes alternate: every answer is the one a fresh instance gives."""
    problems = [random_mixed_problem(np.random.default_rng(s)) for s in (3, 4, 3, 5, 4, 3)]
    solver = StrictHQP()
    for problem in problems:
        got = solver.solve(problem)
        fresh = StrictHQP().solve(problem)
        assert got.status is fresh.status
        assert _close(got.x, fresh.x, WARM_X_TOL)


def test_the_same_problem_twice_gives_the_same_bits():
    """The second solve is warm (its working set is the first's) and computes the point
    from that working set alone, as the cold method's last step did."""
    problem = robot_like_problem(np.random.default_rng(11))
    solver = StrictHQP()
    first, second = solver.solve(problem), solver.solve(problem)
    assert first.x.tobytes() == second.x.tobytes()
