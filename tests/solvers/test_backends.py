"""Every installed backend on the shared problems, checked against what its module docstring says.

Expected values come only from ``reference.reference_solve`` (on the row-normalised problem for
``hqp-daqp``, whose documented semantics normalise rows inside each level), from
``reference.nested_pinv_solution``, or from closed forms worked out in the docstrings here.
Nothing is pasted from a backend's output.

Random problems are checked per (backend, generator) over a range of seeds, and every seed
that fails is listed in the one assertion message.
"""

from __future__ import annotations

import functools
import itertools
import math
import time
import warnings
from collections.abc import Callable, Iterable
from dataclasses import dataclass

import numpy as np
import pytest

from forcectl.solvers.problem import (
    HierarchicalProblem,
    Level,
    Solution,
    SolveStats,
    SolveStatus,
    Vector,
)
from forcectl.solvers.registry import (
    Backend,
    available_solvers,
    backend_info,
    get_solver,
    known_solvers,
    strict_solvers,
)
from tests.solvers.problems import (
    equality_stack,
    equality_stack_as_pairs,
    expected_problem,
    random_mixed_problem,
    robot_like_problem,
    row_normalised,
    unsatisfiable_problem,
)
from tests.solvers.reference import (
    X_RTOL,
    ReferenceSolution,
    assert_same_hierarchy,
    nested_pinv_solution,
    reference_solve,
    weighted_lstsq_under_equalities,
)

INF = np.inf
BACKENDS = available_solvers()
STRICT = [name for name in strict_solvers() if name in BACKENDS]


@dataclass(frozen=True)
class Tolerance:
    """How close a backend must come to an exact answer, and how often it must be OPTIMAL.

    Against the Clarabel reference the bounds are the registry's: each level's residual
    within ``backend_info(name).agreement_tol`` relative to ``1 + residual``, ``x`` within
    ``reference.X_RTOL`` relative to ``1 + ||x_ref||``, both plus 10x the reference's own
    uncertainty (as in ``reference.assert_matches_reference``).
    """

    closed_form: float
    """On ``||x - x_expected||`` relative to ``1 + ||x_expected||``, against an exact answer
    (nested pseudo-inverse, a hand-solved case, the same backend cold-started)."""
    min_optimal: float = 1.0
    """Fraction of a generator's problems that must come back ``OPTIMAL``."""


# Bounds leave >= 10x over the worst value measured on the seeds used below (in comments;
# the measurements against the reference are with the registry's agreement_tol). Against
# the reference, x agrees within 3.7e-7 (hqp-proxsuite), 2.9e-7 (cascade-osqp, OPTIMAL
# answers) and 4.8e-6 (hqp-daqp, normalised robot_like seed 14, inside the allowance).
TOLERANCES: dict[str, Tolerance] = {
    # closed forms 2.1e-14 on equality stacks (one SVD per level), 2.4e-9 where polished QPs
    # are involved (padded robot_like seed 2).
    "hqp-proxsuite": Tolerance(closed_form=1e-7),
    # closed forms 2.4e-8 (a fully determined satisfiable stack, seed 29), normalised equality
    # stacks 5.1e-10. Its status is OPTIMAL only where every row is met (checked on its
    # own), so no minimum share of OPTIMAL answers applies.
    "hqp-daqp": Tolerance(closed_form=1e-6, min_optimal=0.0),
    # ADMM with polishing ("exact to a few 1e-8"): closed forms 4.1e-8.
    # HIERARCHY_NOT_HONOURED on 2/40 equality stacks, 2/40 mixed, 1/40 robot-like problems
    # (the docstring says ~3 in 40): at least 90 % OPTIMAL.
    "cascade-osqp": Tolerance(closed_form=1e-6, min_optimal=0.9),
    # closed forms 2.1e-14; compared with the reference only when OPTIMAL (no saturation).
    "nullspace": Tolerance(closed_form=1e-9, min_optimal=0.0),
    # not strict, never compared with the reference: closed forms only where one point
    # meets every level, 1.2e-8 off it (the damping) on the hand-made stack.
    "weighted": Tolerance(closed_form=1e-6, min_optimal=0.0),
}
"""What was measured on the shipped backends; ``tolerance`` also answers for the others."""


def tolerance(name: str) -> Tolerance:
    """``name``'s measured bounds; for a backend not measured here, what its registry entry
    promises: ``x`` within ``X_RTOL`` (the bound every strict backend meets against the
    reference) and, if it is strict, OPTIMAL every time."""
    default = Tolerance(closed_form=X_RTOL, min_optimal=1.0 if backend_info(name).strict else 0.0)
    return TOLERANCES.get(name, default)


WEIGHTED_TOP_LEVEL_EXCESS = 1e-5
"""Level-0 residual of ``weighted`` (defaults) above the strict one on equality stacks; the
damping makes it non-zero: measured 1.1e-6 worst (a single 3-row level, seed 21)."""

WEIGHTED_OBJECTIVE_GAP = 1e-10
"""``weighted``'s objective (3.16) above the closed-form optimum, relative to ``1 + f*``;
measured 1.0e-12 worst at ratio 10 (ProxSuite at eps_abs 1e-9)."""

WEIGHTED_SPAN_LIMIT = 1e6
"""Up to this span of the soft weights the tests require ``weighted`` to solve (the docstring:
it fails "past about 1e12"). Measured on the generators (~3000 solves): no failure up to 1e3,
1-2 % at 1e4-1e6, 23 % at 1e8, 80 % at 1e9; the equality stacks at the default ratio all
solve up to 1e6. The failures below 1e12 are a reported product issue (one pinned below)."""

WEIGHTED_RATIO_NOISE = 1e-9
"""ProxSuite's noise on a level-0 residual of ``weighted`` that is already at its strict
optimum (measured: it grows by 4.4e-16 at most from ratio 1e2 to 1e4)."""


# --- shared problems and cached solves ---------------------------------------------------------

FAMILIES: dict[str, Callable[[np.random.Generator], HierarchicalProblem]] = {
    "equality_stack": equality_stack,
    "random_mixed": random_mixed_problem,
    "robot_like": robot_like_problem,
    "unsatisfiable": unsatisfiable_problem,
}
SEEDS = range(40)
"""Seeds per generator for the comparisons with the reference (cascade-osqp ~10 ms each)."""
CONTRACT_SEEDS = range(20)


@functools.cache
def make(family: str, seed: int) -> HierarchicalProblem:
    return FAMILIES[family](np.random.default_rng(seed))


def timed_solve(
    solver: Backend, problem: HierarchicalProblem, warm_start: Vector | None = None
) -> tuple[Solution, float]:
    """``solver.solve(problem)`` and the wall time [s] measured around the call."""
    start = time.perf_counter()
    sol = solver.solve(problem, warm_start=warm_start)
    return sol, time.perf_counter() - start


@functools.cache
def timed_solved(name: str, family: str, seed: int) -> tuple[Solution, float]:
    """One solve per (backend, problem), shared by the tests that look at it, and its wall
    time (``timed_solve``)."""
    return timed_solve(get_solver(name), make(family, seed))


def solved(name: str, family: str, seed: int) -> Solution:
    return timed_solved(name, family, seed)[0]


@functools.cache
def reference(family: str, seed: int, normalised: bool = False) -> ReferenceSolution:
    problem = make(family, seed)
    return reference_solve(row_normalised(problem) if normalised else problem)


def L(A, lower, upper, name: str = "") -> Level:
    return Level(
        np.array(A, dtype=float), np.array(lower, dtype=float), np.array(upper, dtype=float), name
    )


def empty(n: int) -> Level:
    return Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), name="empty")


def promised(name: str, sol: Solution) -> bool:
    """Whether ``sol`` carries the backend's documented answer: an OPTIMAL one, or any
    answer of ``hqp-daqp`` (its status only says whether a level had to be relaxed, where
    its normalised compromise may differ from the product's)."""
    if sol.status is SolveStatus.OPTIMAL:
        return True
    return name == "hqp-daqp" and sol.status is SolveStatus.HIERARCHY_NOT_HONOURED


def every_row_met(problem: HierarchicalProblem, x: Vector, tol: float = 1e-7) -> bool:
    """Whether every level of ``problem`` is met at ``x`` (per-level residual <= tol)."""
    return bool((problem.residuals(x) <= tol).all())


def relative_error(x: Vector, expected: Vector) -> float:
    return float(np.linalg.norm(x - expected) / (1.0 + np.linalg.norm(expected)))


def assert_matches(
    problem: HierarchicalProblem, x: Vector, ref: ReferenceSolution, name: str, context: str
) -> None:
    """``x`` has the reference's per-level residuals (lexicographically, within backend
    ``name``'s ``agreement_tol``) and is close to it."""
    res_rtol = backend_info(name).agreement_tol
    res_tol = res_rtol * (1.0 + ref.residuals) + 10.0 * ref.residual_uncertainty
    assert_same_hierarchy(problem.residuals(x), ref.residuals, res_tol, context)
    x_tol = X_RTOL * (1.0 + float(np.linalg.norm(ref.x))) + 10.0 * ref.x_uncertainty
    dx = float(np.linalg.norm(x - ref.x))
    assert dx <= x_tol, f"{context}||x - x_ref|| = {dx:.2e} > {x_tol:.1e}"


def check_all(seeds: Iterable[int], check: Callable[[int], None]) -> None:
    """Run ``check`` for every seed and report every failing one together."""
    failures = []
    for seed in seeds:
        try:
            check(seed)
        except AssertionError as exc:
            failures.append(f"seed {seed}: {exc}")
    assert not failures, f"{len(failures)} seed(s) failed:\n" + "\n".join(failures)


def assert_contract(
    problem: HierarchicalProblem, sol: Solution, wall: float, context: str = ""
) -> None:
    """What every answer of every backend must meet (``Solution``'s docstring); ``wall``:
    the wall time [s] measured around the call, which holds the solve's own."""
    assert isinstance(sol.status, SolveStatus), context
    assert sol.x.shape == (problem.n_variables,), context
    assert np.isfinite(sol.x).all(), f"{context}x is not finite: {sol.x}"
    assert math.isfinite(sol.solve_time), context
    assert 0.0 < sol.solve_time <= wall, f"{context}solve_time {sol.solve_time} s, wall {wall} s"
    # the problem's own measure at x, to rounding (hqp computes it in its compiled core)
    np.testing.assert_allclose(
        sol.residuals, problem.residuals(sol.x), rtol=1e-12, atol=1e-12, err_msg=context
    )
    if sol.status is SolveStatus.FAILED:
        np.testing.assert_array_equal(sol.x, np.zeros(problem.n_variables), err_msg=context)


def test_measured_tolerances_are_of_known_backends():
    """No entry outlives a backend's name (a renamed backend would lose its bounds)."""
    assert set(TOLERANCES) <= set(known_solvers())


# --- 1. equality-only stacks -------------------------------------------------------------------


@pytest.mark.parametrize("name", [n for n in BACKENDS if n != "weighted"])
def test_equality_stacks_match_nested_pseudo_inverse(name):
    """Strict backends and ``nullspace`` (equalities only: no saturation) give the closed
    form; for ``hqp-daqp`` the closed form of the row-normalised stack."""
    tol = tolerance(name)
    statuses = []

    def check(seed: int) -> None:
        problem = make("equality_stack", seed)
        pairs = equality_stack_as_pairs(expected_problem(name, problem))
        x_star = nested_pinv_solution(pairs, problem.n_variables)
        sol = solved(name, "equality_stack", seed)
        statuses.append(sol.status)
        assert sol.status is not SolveStatus.FAILED
        if name == "nullspace":
            assert sol.status is SolveStatus.OPTIMAL, "no inequality, so no saturation"
        if promised(name, sol):
            err = relative_error(sol.x, x_star)
            assert err <= tol.closed_form, f"relative x error {err:.2e} > {tol.closed_form:.0e}"

    check_all(SEEDS, check)
    optimal = statuses.count(SolveStatus.OPTIMAL) / len(statuses)
    assert optimal >= tol.min_optimal, f"only {optimal:.0%} OPTIMAL"


def satisfiable(problem: HierarchicalProblem, x0: Vector) -> HierarchicalProblem:
    """``problem``'s rows with targets ``A_k x0``: every level can be met, all at once."""
    return HierarchicalProblem(
        [Level(lv.A, lv.A @ x0, lv.A @ x0, lv.name) for lv in problem.levels]
    )


@pytest.mark.parametrize("seed", range(30))
def test_daqp_equals_strict_answer_where_every_level_is_met(seed):
    """Normalising rows changes nothing when every level can be met: the raw closed form."""
    base = make("equality_stack", seed)
    x0 = np.random.default_rng(seed).standard_normal(base.n_variables)
    problem = satisfiable(base, x0)
    x_star = nested_pinv_solution(equality_stack_as_pairs(problem), problem.n_variables)
    np.testing.assert_allclose(problem.residuals(x_star), 0.0, atol=1e-8)
    sol = get_solver("hqp-daqp").solve(problem)
    assert sol.status is SolveStatus.OPTIMAL
    assert relative_error(sol.x, x_star) <= tolerance("hqp-daqp").closed_form


NORMALISATION_CASE = HierarchicalProblem(
    [L([[1, 1]], [1], [1]), L([[1, 0], [0, 3]], [2, 6], [2, 6])]
)
"""``x1 + x2 = 1``, then ``x1 = 2`` and ``3 x2 = 6``. Strict: minimise
``(x1 - 2)^2 + (3 x2 - 6)^2`` on ``x2 = 1 - x1``: ``2 (x1 - 2) + 18 (x1 + 1) = 0``, so
``x = (-0.7, 1.7)``. Rows normalised (``x2 = 2``): ``(x1 - 2)^2 + (x2 - 2)^2`` gives
``x = (0.5, 0.5)``."""
STRICT_NORMALISATION_ANSWER = np.array([-0.7, 1.7])
NORMALISED_NORMALISATION_ANSWER = np.array([0.5, 0.5])


def test_reference_agrees_with_the_hand_solved_normalisation_case():
    np.testing.assert_allclose(
        reference_solve(NORMALISATION_CASE).x, STRICT_NORMALISATION_ANSWER, atol=1e-6
    )
    np.testing.assert_allclose(
        reference_solve(row_normalised(NORMALISATION_CASE)).x,
        NORMALISED_NORMALISATION_ANSWER,
        atol=1e-6,
    )


@pytest.mark.parametrize("name", [n for n in BACKENDS if n != "weighted"])
def test_rows_of_unequal_norm_in_a_conflicting_level(name):
    """Every strict backend and ``nullspace`` weigh rows in row units; ``hqp-daqp`` does not
    (its documented difference), so it gives the normalised answer and misses the strict one."""
    sol = get_solver(name).solve(NORMALISATION_CASE)
    # level 1 conflicts: DAQP relaxes it and says so
    expected_status = (
        SolveStatus.HIERARCHY_NOT_HONOURED if name == "hqp-daqp" else SolveStatus.OPTIMAL
    )
    assert sol.status is expected_status
    expected = (
        NORMALISED_NORMALISATION_ANSWER if name == "hqp-daqp" else STRICT_NORMALISATION_ANSWER
    )
    assert relative_error(sol.x, expected) <= tolerance(name).closed_form
    if name == "hqp-daqp":
        assert np.linalg.norm(sol.x - STRICT_NORMALISATION_ANSWER) > 1.0


@pytest.mark.parametrize("name", BACKENDS)
def test_satisfiable_stack_with_rows_of_unequal_norm(name):
    """``2 x1 = 2``; ``x1 + 3 x2 = 7``; ``5 x3 = 5``: one point meets all, ``x = (1, 2, 1)``.
    Normalisation cannot matter, and ``weighted`` only carries its damping bias."""
    p = HierarchicalProblem(
        [L([[2, 0, 0]], [2], [2]), L([[1, 3, 0]], [7], [7]), L([[0, 0, 5]], [5], [5])]
    )
    sol = get_solver(name).solve(p)
    assert sol.status is not SolveStatus.FAILED
    assert relative_error(sol.x, np.array([1.0, 2.0, 1.0])) <= tolerance(name).closed_form


@pytest.mark.parametrize("seed", range(5))
def test_daqp_ignores_row_scaling_inside_a_level(seed):
    """Documented: weights put inside a level by scaling rows (7.14) have no effect on DAQP,
    while the strict answer moves (checked on the reference)."""
    rng = np.random.default_rng(900 + seed)
    problem = robot_like_problem(rng)
    task = problem.levels[2]
    q = rng.uniform(0.2, 5.0, task.n_rows)
    scaled_task = Level(q[:, None] * task.A, q * task.lower, q * task.upper, task.name)
    scaled = HierarchicalProblem([*problem.levels[:2], scaled_task, *problem.levels[3:]])
    assert np.linalg.norm(reference_solve(scaled).x - reference_solve(problem).x) > 1e-3
    daqp = get_solver("hqp-daqp")
    x, x_scaled = daqp.solve(problem).x, daqp.solve(scaled).x
    assert relative_error(x_scaled, x) <= tolerance("hqp-daqp").closed_form


# --- 2. inequalities and conflicts: strict backends against the reference -----------------------


@pytest.mark.parametrize("family", ["random_mixed", "robot_like", "unsatisfiable"])
@pytest.mark.parametrize("name", [n for n in STRICT if n != "hqp-daqp"])
def test_strict_backends_match_reference(name, family):
    """Lexicographically equal per-level residuals and the same least-norm ``x``.

    ``cascade-osqp`` may say ``HIERARCHY_NOT_HONOURED`` (an ADMM QP stopped inaccurate): that
    answer carries no promise, so only the contract is checked for it, and at least
    ``min_optimal`` of the problems must be OPTIMAL. Never FAILED on these generators.
    ``hqp-daqp`` answers the row-normalised problem: its own test follows.
    """
    tol = tolerance(name)
    statuses = []

    def check(seed: int) -> None:
        problem, sol = make(family, seed), solved(name, family, seed)
        statuses.append(sol.status)
        assert sol.status is not SolveStatus.FAILED, f"FAILED, stats {sol.stats}"
        if sol.status is SolveStatus.OPTIMAL:
            assert_matches(problem, sol.x, reference(family, seed), name, f"{name} {family}: ")

    check_all(SEEDS, check)
    optimal = statuses.count(SolveStatus.OPTIMAL) / len(statuses)
    assert optimal >= tol.min_optimal, f"only {optimal:.0%} OPTIMAL"


@pytest.mark.parametrize("family", ["robot_like", "unsatisfiable"])
def test_daqp_matches_reference_on_the_row_normalised_problem(family):
    def check(seed: int) -> None:
        problem, sol = make(family, seed), solved("hqp-daqp", family, seed)
        ref = reference(family, seed, normalised=True)
        met = every_row_met(row_normalised(problem), ref.x, 1e-8)
        expected = SolveStatus.OPTIMAL if met else SolveStatus.HIERARCHY_NOT_HONOURED
        assert sol.status is expected, f"{sol.status.name}, stats {sol.stats}"
        assert_matches(row_normalised(problem), sol.x, ref, "hqp-daqp", "hqp-daqp: ")

    check_all(SEEDS, check)


@pytest.mark.parametrize("name", STRICT)
@pytest.mark.parametrize("seed", range(5))
def test_warm_start_does_not_change_the_strict_answer(name, seed):
    """``warm_start`` only seeds the solver: the optimum is unique."""
    problem = make("robot_like", seed)
    x0 = 3.0 * np.random.default_rng(seed).standard_normal(problem.n_variables)
    cold = solved(name, "robot_like", seed)
    warm, wall = timed_solve(get_solver(name), problem, warm_start=x0)
    assert_contract(problem, warm, wall)
    if promised(name, cold) and promised(name, warm):
        assert relative_error(warm.x, cold.x) <= tolerance(name).closed_form
    else:
        assert name == "cascade-osqp", "only cascade-osqp may be inaccurate"


def test_daqp_level_below_a_conflicting_repeated_row_is_still_solved():
    """``x1 + x2 = 0``; ``x1 + x2 = 2`` (cannot move); ``x1 - x2 = 2``: ``x = (1, -1, 0)``."""
    p = HierarchicalProblem(
        [L([[1, 1, 0]], [0], [0]), L([[1, 1, 0]], [2], [2]), L([[1, -1, 0]], [2], [2])]
    )
    sol = get_solver("hqp-daqp").solve(p)
    np.testing.assert_allclose(sol.x, [1.0, -1.0, 0.0], atol=1e-6)


def test_daqp_least_norm_with_a_repeated_row():
    """``x1 + x2 = 1`` twice, then ``x1 + x3 = 2``; with ``x1 = t``: ``||x||^2 =
    t^2 + (1 - t)^2 + (2 - t)^2``, least at ``t = 1``: ``x = (1, 0, 1)``."""
    p = HierarchicalProblem(
        [L([[1, 1, 0]], [1], [1]), L([[1, 1, 0]], [1], [1]), L([[1, 0, 1]], [2], [2])]
    )
    sol = get_solver("hqp-daqp").solve(p)
    np.testing.assert_allclose(sol.x, [1.0, 0.0, 1.0], atol=1e-6)


# Known limitation of hqp-daqp (DAQP 0.11, documented): a row that is a combination of
# several rows of the levels above (not merely a repeat of one) breaks the levels below.
# The expected answers are worked out by hand and are the same for the raw and the
# row-normalised problem.
DAQP_DEPENDENT_ROW_BUG = (
    "known DAQP 0.11 limitation, documented in hqp_daqp.py: a level whose row is a linear "
    "combination of rows of the levels above loses priority or least norm below it"
)


@pytest.mark.xfail(strict=True, reason=DAQP_DEPENDENT_ROW_BUG)
def test_daqp_level_below_a_conflicting_dependent_row_is_still_solved():
    """L0: ``x1 + x2 = 1, x2 - x3 = 0``; L1: their sum ``x1 + 2 x2 - x3 = 3`` is fixed at 1
    by L0; L2: ``x1 - x2 = 2``. On L0's line ``x = (1 - s, s, s)``, L2 gives ``s = -0.5``:
    ``x = (1.5, -0.5, -0.5)``, L2 met exactly."""
    p = HierarchicalProblem(
        [
            L([[1, 1, 0], [0, 1, -1]], [1, 0], [1, 0]),
            L([[1, 2, -1]], [3], [3]),
            L([[1, -1, 0]], [2], [2]),
        ]
    )
    sol = get_solver("hqp-daqp").solve(p)
    np.testing.assert_allclose(sol.x, [1.5, -0.5, -0.5], atol=1e-6)


@pytest.mark.xfail(strict=True, reason=DAQP_DEPENDENT_ROW_BUG)
def test_daqp_least_norm_with_a_dependent_row():
    """L0: ``x1 + x2 = 1, x2 - x4 = 0``; L1: their sum (met); L2: ``x1 + x3 = 2``. With
    ``x2 = x4 = s``: ``x = (1 - s, s, 1 + s, s)``, ``||x||^2 = 2 + 4 s^2``: ``x = (1, 0, 1, 0)``."""
    p = HierarchicalProblem(
        [
            L([[1, 1, 0, 0], [0, 1, 0, -1]], [1, 0], [1, 0]),
            L([[1, 2, 0, -1]], [1], [1]),
            L([[1, 0, 1, 0]], [2], [2]),
        ]
    )
    sol = get_solver("hqp-daqp").solve(p)
    np.testing.assert_allclose(sol.x, [1.0, 0.0, 1.0, 0.0], atol=1e-6)


# --- 2b. nullspace: saturation and what its status says ----------------------------------------


def _violated_inequality_rows(problem: HierarchicalProblem, x: Vector, rtol: float) -> int:
    count = 0
    for level in problem.levels:
        y = level.A @ x
        v = level.violation(x)
        count += int(np.count_nonzero((v > rtol * (1.0 + np.abs(y))) & ~level.is_equality))
    return count


@pytest.mark.parametrize("family", list(FAMILIES))
def test_nullspace_status_says_when_the_answer_is_exact(family):
    """OPTIMAL exactly when no row was saturated and every inequality holds, and then it is
    the strict optimum; ``violated_rows`` counts the inequality rows broken at the answer."""

    def check(seed: int) -> None:
        problem, sol = make(family, seed), solved("nullspace", family, seed)
        saturations = sol.stats.extras["saturations"]
        violated = sol.stats.extras["violated_rows"]
        # its tolerance is 1e-8 (1 + |a x|): bracket the count between a looser and a tighter one
        assert _violated_inequality_rows(problem, sol.x, 1e-6) <= violated
        assert violated <= _violated_inequality_rows(problem, sol.x, 1e-10)
        exact = saturations == 0 and violated == 0
        assert (sol.status is SolveStatus.OPTIMAL) == exact, (
            f"{sol.status.name} with {saturations} saturations, {violated} violated rows"
        )
        if exact:
            assert_matches(problem, sol.x, reference(family, seed), "nullspace", "nullspace: ")

    check_all(SEEDS, check)


def test_nullspace_saturation_misses_the_strict_optimum():
    """``2 x1 - x2 <= 2`` and ``x1 <= 2`` above ``x = (3.5, 3)``.

    Strict: ``x = (2, 3)`` (only ``x1 <= 2`` active; ``x - t = (-1.5, 0) = -1.5 (1, 0)``,
    multiplier >= 0), level-1 residual 1.5. Saturation: at ``t`` the first row is the most
    violated (2 vs 1.5) and is pinned; the projection onto it, ``(2.7, 3.4)``, breaks
    ``x1 <= 2``, which is pinned too: ``x = (2, 2)``, residual ``sqrt(3.25)``.
    """
    p = HierarchicalProblem(
        [L([[2, -1], [1, 0]], [-INF, -INF], [2, 2]), L(np.eye(2), [3.5, 3], [3.5, 3])]
    )
    ref = reference_solve(p)
    np.testing.assert_allclose(ref.x, [2.0, 3.0], atol=1e-6)
    sol = get_solver("nullspace").solve(p)
    assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED
    assert sol.stats.extras["saturations"] == 2
    np.testing.assert_allclose(sol.x, [2.0, 2.0], atol=1e-9)
    excess = p.residuals(sol.x) - ref.residuals
    assert excess[0] == pytest.approx(0.0, abs=1e-8)
    assert excess[1] == pytest.approx(np.sqrt(3.25) - 1.5, abs=1e-6)
    assert excess[1] > 0.3


def test_nullspace_single_saturated_joint_limit_is_the_strict_answer():
    """``|x1| <= 1, |x2| <= 1`` above ``x = (2, 0.5)``: pinning ``x1 = 1`` gives
    ``(1, 0.5)``, the projection onto the box, i.e. the strict answer. A saturation
    happened, so the status does not claim optimality."""
    p = HierarchicalProblem([L(np.eye(2), [-1, -1], [1, 1]), L(np.eye(2), [2, 0.5], [2, 0.5])])
    sol = get_solver("nullspace").solve(p)
    np.testing.assert_allclose(sol.x, [1.0, 0.5], atol=1e-12)
    assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED
    assert sol.stats == SolveStats(extras={"saturations": 1, "violated_rows": 0})


def test_nullspace_inactive_inequalities_give_an_optimal_answer():
    """``|x_i| <= 5`` never binds for ``x = (2, 0.5)``: no saturation, OPTIMAL."""
    p = HierarchicalProblem([L(np.eye(2), [-5, -5], [5, 5]), L(np.eye(2), [2, 0.5], [2, 0.5])])
    sol = get_solver("nullspace").solve(p)
    assert sol.status is SolveStatus.OPTIMAL
    np.testing.assert_allclose(sol.x, [2.0, 0.5], atol=1e-12)


# --- 2c. weighted: one QP with a weight per level (3.16) ----------------------------------------
#
# Documented weights: of the soft levels, the lowest weighs 1 and each level above it ``ratio``
# times more; ``damping`` is relative to the lowest level. Level 0 is hard if ``hard_first``.

WEIGHTED_DAMPING = 1e-6
"""``WeightedQP``'s default damping, passed explicitly where a closed form uses it."""


def top_index(problem: HierarchicalProblem) -> int:
    """Index of the top non-empty level (the one ``hard_first`` holds hard)."""
    return next((k for k, lv in enumerate(problem.levels) if lv.n_rows), 0)


def soft_weights(problem: HierarchicalProblem, ratio: float, hard_first: bool) -> list[float]:
    """Per level: 0 for the hard level and empty levels, ``ratio^(K - j)`` for the soft level
    at position ``j`` among the non-empty levels, ``K`` the lowest one's position."""
    position = {k: j for j, k in enumerate(k for k, lv in enumerate(problem.levels) if lv.n_rows)}
    hard = top_index(problem) if hard_first else None
    soft = {k: j for k, j in position.items() if k != hard}
    lowest = max(soft.values(), default=0)
    return [ratio ** (lowest - soft[k]) if k in soft else 0.0 for k in range(len(problem.levels))]


def weighted_objective(problem: HierarchicalProblem, x: Vector, weights: list[float]) -> float:
    """``½ Σ_k weight_k ||A_k x - b_k||² + ½ damping ||x||²`` for equality levels."""
    f = 0.5 * WEIGHTED_DAMPING * float(x @ x)
    for w, level in zip(weights, problem.levels, strict=True):
        r = level.A @ x - level.lower
        f += 0.5 * w * float(r @ r)
    return f


def weighted_optimum(
    problem: HierarchicalProblem, weights: list[float], hard: Level | None
) -> Vector:
    """Closed form of (3.16) for equality levels, ``hard`` (consistent) as a constraint.

    Least squares on the stacked ``sqrt(w_k) A_k`` and ``sqrt(damping) I`` (square roots keep
    the weights' spread out of the conditioning), in the null space of ``hard``.
    """
    n = problem.n_variables
    M = np.vstack(
        [np.sqrt(w) * lv.A for w, lv in zip(weights, problem.levels, strict=True)]
        + [np.sqrt(WEIGHTED_DAMPING) * np.eye(n)]
    )
    y = np.concatenate(
        [np.sqrt(w) * lv.lower for w, lv in zip(weights, problem.levels, strict=True)]
        + [np.zeros(n)]
    )
    if hard is None:
        return np.linalg.lstsq(M, y, rcond=None)[0]
    x0 = np.linalg.lstsq(hard.A, hard.lower, rcond=None)[0]
    _, sv, Vt = np.linalg.svd(hard.A)
    Z = Vt[int(np.count_nonzero(sv > 1e-9 * sv[0])) :].T
    return x0 + Z @ np.linalg.lstsq(M @ Z, y - M @ x0, rcond=None)[0]


def strict_residuals(problem: HierarchicalProblem) -> Vector:
    x = nested_pinv_solution(equality_stack_as_pairs(problem), problem.n_variables)
    return problem.residuals(x)


def non_empty(problem: HierarchicalProblem) -> list[Level]:
    return [level for level in problem.levels if level.n_rows]


def weight_span(problem: HierarchicalProblem, ratio: float, hard_first: bool) -> float:
    """Largest over smallest soft weight: what the docstring says decides convergence."""
    weights = [w for w in soft_weights(problem, ratio, hard_first) if w > 0.0]
    return max(weights) / min(weights) if weights else 1.0


def holds_level_0_hard(problem: HierarchicalProblem) -> bool:
    """Whether ``hard_first`` applies and the top non-empty level can be met."""
    return len(non_empty(problem)) >= 2 and strict_residuals(problem)[top_index(problem)] <= 1e-9


def test_weighted_equality_stacks_keep_the_top_level():
    """Defaults: an equality stack whose weights span at most ``WEIGHTED_SPAN_LIMIT`` is
    solved, the top level comes out (nearly) at its strict optimum, and the status never
    claims priority for > 1 non-empty level. Wider spans may fail (documented); for them
    only the ``Solution`` contract holds, checked elsewhere."""
    checked = []

    def check(seed: int) -> None:
        problem, sol = make("equality_stack", seed), solved("weighted", "equality_stack", seed)
        ratio = get_solver("weighted").ratio  # the default
        if weight_span(problem, ratio, holds_level_0_hard(problem)) > WEIGHTED_SPAN_LIMIT:
            return
        checked.append(seed)
        assert sol.ok, f"FAILED on an equality stack of {[lv.n_rows for lv in problem.levels]}"
        excess = problem.residuals(sol.x)[0] - strict_residuals(problem)[0]
        assert excess <= WEIGHTED_TOP_LEVEL_EXCESS, f"level-0 excess {excess:.2e}"
        # the damping biases even a single level: never claimed exact, unless nothing was
        # left to solve (every level empty or free)
        bounded = [
            lv for lv in problem.levels if (np.isfinite(lv.lower) | np.isfinite(lv.upper)).any()
        ]
        expected = SolveStatus.HIERARCHY_NOT_HONOURED if bounded else SolveStatus.OPTIMAL
        assert sol.status is expected

    check_all(SEEDS, check)
    assert len(checked) >= 25, f"only {len(checked)} stacks within the span limit"


def test_weighted_top_level_approaches_strict_as_ratio_grows():
    """The first two levels of each equality stack, both soft: at ratio 1e4 the top level
    trades less with the other than at 1e2 (within ``WEIGHTED_RATIO_NOISE``)."""
    closer = []

    def check(seed: int) -> None:
        problem = HierarchicalProblem(non_empty(make("equality_stack", seed))[:2])
        strict = strict_residuals(problem)[0]
        excess = []
        for ratio in (1e2, 1e4):
            sol = get_solver("weighted", ratio=ratio, hard_first=False).solve(problem)
            assert sol.ok, f"FAILED at ratio {ratio:g}"
            excess.append(problem.residuals(sol.x)[0] - strict)
        assert excess[1] <= excess[0] + WEIGHTED_RATIO_NOISE, f"level-0 excess {excess}"
        closer.append(excess[1] < excess[0] / 10)

    check_all([s for s in SEEDS if len(non_empty(make("equality_stack", s))) >= 2], check)
    assert sum(closer) >= len(closer) // 2, f"only {sum(closer)} of {len(closer)} got closer"


@pytest.mark.xfail(
    strict=True,
    reason="known limit, documented in weighted.py: a few solves fail to converge at weight "
    "spans of 1e4–1e6 (here two levels, span 1e6)",
)
def test_weighted_solves_two_levels_at_ratio_1e6():
    """The first two levels of equality_stack(seed 17): 4 rows that cannot all hold, then 2
    rows; soft, at ratio 1e6 the weights span 1e6."""
    problem = HierarchicalProblem(non_empty(make("equality_stack", 17))[:2])
    assert weight_span(problem, 1e6, hard_first=False) == 1e6
    assert get_solver("weighted", ratio=1e6, hard_first=False).solve(problem).ok


@pytest.mark.parametrize("seed", range(6))
def test_weighted_approaches_the_strict_answer_as_ratio_grows(seed):
    """Two soft levels: 2 equalities over 8 variables, then 10 rows that cannot all hold.

    The strict answer is the least-squares fit of level 1 under level 0; the weighted one is
    off by O(1/ratio) (level 1 weighs 1, the damping 1e-6 is far below it)."""
    rng = np.random.default_rng(700 + seed)
    C, d = rng.standard_normal((2, 8)), rng.standard_normal(2)
    A, b = rng.standard_normal((10, 8)), rng.normal(0.0, 2.0, 10)
    p = HierarchicalProblem([Level(C, d, d), Level(A, b, b)])
    strict = weighted_lstsq_under_equalities(C, d, A, b, np.ones(10))
    errors = []
    for ratio in (1e1, 1e2, 1e4, 1e6):
        sol = get_solver("weighted", ratio=ratio, hard_first=False).solve(p)
        assert sol.ok
        errors.append(float(np.linalg.norm(sol.x - strict)))
    # 10x per decade in theory; measured 8.3x at least per step
    for coarse, fine in itertools.pairwise(errors):
        assert fine < coarse / 3, errors


@pytest.mark.parametrize("ratio", [1e1, 1e2, 1e4, 1e6])
def test_weighted_two_soft_levels_1d(ratio):
    """``x = 1`` over ``x = 3``, both soft: minimise ``½ r (x-1)² + ½ (x-3)² + ½ d x²``, so
    ``x = (r + 3) / (r + 1 + d)``, which tends to the strict ``x = 1`` as ``r`` grows."""
    p = HierarchicalProblem([L([[1]], [1], [1]), L([[1]], [3], [3])])
    sol = get_solver("weighted", ratio=ratio, damping=WEIGHTED_DAMPING, hard_first=False).solve(p)
    assert sol.x[0] == pytest.approx((ratio + 3.0) / (ratio + 1.0 + WEIGHTED_DAMPING), abs=1e-8)
    assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED


@pytest.mark.parametrize("hard_first", [False, True])
def test_weighted_objective_is_the_documented_one(hard_first):
    """The answer minimises (3.16) with the documented weights: its objective is the closed
    form's. Level 0 hard when ``hard_first`` and it can be met (and then it holds); if it
    cannot, ``first_level_relaxed`` is set (``stats.extras``) and every level is soft. Ratio
    10 keeps every stack's span within ``WEIGHTED_SPAN_LIMIT`` (the default ratio: the
    top-level test above)."""
    ratio = 10.0
    seen = {"hard": 0, "relaxed": 0}

    def check(seed: int) -> None:
        problem = make("equality_stack", seed)
        top = problem.levels[top_index(problem)]
        solver = get_solver(
            "weighted", ratio=ratio, damping=WEIGHTED_DAMPING, hard_first=hard_first
        )
        sol = solver.solve(problem)
        assert sol.ok
        applies = hard_first and len(non_empty(problem)) >= 2
        hard = applies and holds_level_0_hard(problem)
        if hard:
            seen["hard"] += 1
            assert not sol.stats.extras["first_level_relaxed"]
            assert problem.residuals(sol.x)[top_index(problem)] <= 1e-8 * (
                1 + np.abs(top.lower).max()
            )
        elif applies:
            seen["relaxed"] += 1
            assert sol.stats.extras["first_level_relaxed"]
        weights = soft_weights(problem, ratio, hard)
        optimum = weighted_optimum(problem, weights, top if hard else None)
        f_star = weighted_objective(problem, optimum, weights)
        gap = weighted_objective(problem, sol.x, weights) - f_star
        assert gap <= WEIGHTED_OBJECTIVE_GAP * (1 + f_star), f"objective gap {gap:.2e}"

    check_all(SEEDS, check)
    if hard_first:
        assert seen["hard"] >= 20 and seen["relaxed"] >= 3, seen


def test_weighted_hard_first_holds_the_limits():
    """``x <= 1`` hard above ``x = 3``: exactly ``x = 1``; soft, the limit gives way."""
    p = HierarchicalProblem([L([[1]], [-INF], [1]), L([[1]], [3], [3])])
    hard = get_solver("weighted", hard_first=True).solve(p)
    soft = get_solver("weighted", hard_first=False).solve(p)
    assert not hard.stats.extras["first_level_relaxed"]
    assert hard.x[0] == pytest.approx(1.0, abs=1e-8)
    assert soft.x[0] > 1.0 + 1e-4


def test_weighted_hard_first_holds_robot_limits():
    """Level 0 of robot_like_problem (a box and ``sdd >= 0``, met by ``x = 0``) is held hard,
    never relaxed, and the solve succeeds. Ratio 10: its 5 soft levels (the empty one counts)
    span 1e4, within ``WEIGHTED_SPAN_LIMIT``; at the default ratio they span 1e12."""

    def check(seed: int) -> None:
        problem = make("robot_like", seed)
        sol = get_solver("weighted", ratio=10.0).solve(problem)
        assert not sol.stats.extras["first_level_relaxed"], "relaxed a level 0 that can be met"
        assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED
        assert problem.residuals(sol.x)[0] <= 1e-8

    check_all(SEEDS, check)


def test_weighted_relaxes_only_a_level_0_that_cannot_be_met():
    """At the default ratio robot_like_problem's weights span 1e12 and the solve may fail
    (documented), but ``x = 0`` meets level 0, so it must not be reported as relaxed."""
    problem = make("robot_like", 0)
    assert problem.residuals(np.zeros(problem.n_variables))[0] == 0.0
    sol = get_solver("weighted").solve(problem)
    assert not sol.stats.extras["first_level_relaxed"]


@pytest.mark.parametrize("ratio", [1e2, 1e3, 1e5])
def test_weighted_hard_first_relaxes_an_infeasible_top_level(ratio):
    """``x <= -1`` and ``x >= 1`` cannot be held hard: solved soft instead. On ``[-1, 1]``
    the objective is ``½ r ((x+1)² + (1-x)²) + ½ (x-3)² + ½ d x²``, least at
    ``x = 3 / (2 r + 1 + d)``."""
    p = HierarchicalProblem([L([[1], [1]], [-INF, 1], [-1, INF]), L([[1]], [3], [3])])
    sol = get_solver("weighted", ratio=ratio, damping=WEIGHTED_DAMPING, hard_first=True).solve(p)
    assert sol.status is SolveStatus.HIERARCHY_NOT_HONOURED
    assert sol.stats.extras["first_level_relaxed"]
    assert sol.x[0] == pytest.approx(3.0 / (2.0 * ratio + 1.0 + WEIGHTED_DAMPING), abs=1e-8)


# --- 3. edge cases: unsatisfiable, rank-deficient, empty, infinite bounds ----------------------

EDGE_CASES: dict[str, HierarchicalProblem] = {
    "empty-first": HierarchicalProblem(
        [empty(3), L([[1, 1, 0]], [1], [1]), L([[0, 0, 1]], [2], [2])]
    ),
    "empty-last": HierarchicalProblem(
        [L([[1, 1, 0]], [1], [1]), L([[0, 0, 1]], [2], [INF]), empty(3)]
    ),
    "empty-between": HierarchicalProblem(
        [L(np.eye(3), [-1] * 3, [1] * 3), empty(3), L(np.eye(3), [2, 0, -2], [2, 0, -2])]
    ),
    "single-empty": HierarchicalProblem([empty(3)]),
    "all-empty": HierarchicalProblem([empty(3), empty(3), empty(3)]),
    "rank-deficient-met": HierarchicalProblem(
        [
            L([[1, 1, 0], [2, 2, 0]], [1, 2], [1, 2]),
            L([[1, -1, 0]], [3], [3]),
            L([[0, 0, 1]], [1], [1]),
        ]
    ),
    "rank-deficient-unmet": HierarchicalProblem(
        [L([[1, 1, 0], [2, 2, 0]], [1, 4], [1, 4]), L([[0, 0, 1]], [1], [1])]
    ),
    "rank-deficient-band": HierarchicalProblem(
        [L([[1, 0, 1], [2, 0, 2]], [-INF, 3], [0.5, INF]), L([[0, 1, 0]], [1], [1])]
    ),
    "one-sided": HierarchicalProblem(
        [L([[1, 0, 0]], [1], [INF]), L([[0, 1, 0]], [-INF], [-1]), L(np.eye(3), [0] * 3, [0] * 3)]
    ),
    "free-rows": HierarchicalProblem(
        [
            L([[1, 2, 3]], [-INF], [INF]),
            L([[1, 0, 0], [0, 1, 1]], [1, -INF], [1, INF]),
            L([[1, 1, 1], [0, 1, 0]], [-INF, -INF], [INF, INF]),
        ]
    ),
    "zero-row-met": HierarchicalProblem(
        [L([[0, 0, 0], [1, 0, 0]], [-1, 1], [1, 1]), L([[0, 1, 0]], [2], [2])]
    ),
    "zero-row-unmet": HierarchicalProblem(
        [L([[0, 0, 0], [1, 0, 0]], [1, 1], [1, 1]), L([[0, 1, 0]], [2], [2])]
    ),
}
"""Small problems at the edges; the expected answers come from the reference."""


def _edge_params(names: Iterable[str]) -> list[object]:
    return [pytest.param(name, case, id=f"{name}-{case}") for name in names for case in EDGE_CASES]


@pytest.mark.parametrize(("name", "case"), _edge_params(BACKENDS))
def test_edge_cases_keep_the_contract(name, case):
    """Finite ``x``, residuals of that ``x``; the dedicated HQPs never fail on these."""
    problem = EDGE_CASES[case]
    sol, wall = timed_solve(get_solver(name), problem)
    assert_contract(problem, sol, wall)
    if name == "hqp-proxsuite":
        assert sol.status is SolveStatus.OPTIMAL
    if name == "hqp-daqp":
        assert promised(name, sol)


@pytest.mark.parametrize(("name", "case"), _edge_params(STRICT))
def test_edge_cases_match_reference(name, case):
    problem = EDGE_CASES[case]
    sol = get_solver(name).solve(problem)
    assert promised(name, sol)
    expected = expected_problem(name, problem)
    assert_matches(expected, sol.x, reference_solve(expected), name, f"{name}: ")


@pytest.mark.parametrize("case", ["single-empty", "all-empty"])
def test_nothing_to_solve_gives_zero(backend_name, case):
    """No rows at all: the least-norm point of everything is ``x = 0``."""
    problem = EDGE_CASES[case]
    sol = get_solver(backend_name).solve(problem)
    assert sol.status is SolveStatus.OPTIMAL
    np.testing.assert_array_equal(sol.x, np.zeros(problem.n_variables))


@pytest.mark.parametrize("name", BACKENDS)
@pytest.mark.parametrize("seed", range(3))
def test_empty_and_free_levels_change_nothing(name, seed):
    """Empty levels first, in between and last, and a level of free rows, leave ``x`` as it was.

    The base is robot_like_problem's limits, force and task levels (every backend solves it)."""
    base = HierarchicalProblem(make("robot_like", seed).levels[:3])
    n = base.n_variables
    free = Level(np.ones((2, n)), np.full(2, -INF), np.full(2, INF), name="free")
    padded = HierarchicalProblem([empty(n), *base.levels[:2], free, *base.levels[2:], empty(n)])
    sol_base, sol_padded = get_solver(name).solve(base), get_solver(name).solve(padded)
    assert sol_base.ok and sol_padded.ok
    assert relative_error(sol_padded.x, sol_base.x) <= tolerance(name).closed_form


# --- 4. the Solution contract on every generator ------------------------------------------------


@pytest.mark.parametrize("family", list(FAMILIES))
def test_solution_contract_on_generated_problems(backend_name, family):
    def check(seed: int) -> None:
        assert_contract(make(family, seed), *timed_solved(backend_name, family, seed))

    check_all(CONTRACT_SEEDS, check)


FORCED_FAILURES = {"weighted": {"max_iter": 1}, "cascade-osqp": {"max_iter": 1}}
"""Options under which a backend cannot solve robot_like_problem(seed 0): one iteration."""


@pytest.mark.parametrize("name", [n for n in FORCED_FAILURES if n in BACKENDS])
def test_a_failed_solve_returns_zeros(name):
    """FAILED comes with ``x = 0`` and the residuals of ``x = 0``."""
    problem = make("robot_like", 0)
    sol, wall = timed_solve(get_solver(name, **FORCED_FAILURES[name]), problem)
    assert sol.status is SolveStatus.FAILED
    assert not sol.ok
    assert_contract(problem, sol, wall)


EXTREME = {
    "equality-at-1e300": lambda: HierarchicalProblem([L(np.eye(2), [1e300, 0], [1e300, 0])]),
    "band-past-1e30": lambda: HierarchicalProblem(
        [L(np.eye(2), [-1e31, -1], [1e31, 1]), L([[1.0, 1.0]], [5], [5])]
    ),
    "no-variables": lambda: HierarchicalProblem([Level(np.zeros((1, 0)), [0.0], [1.0])]),
    "no-variables-unmet": lambda: HierarchicalProblem([Level(np.zeros((1, 0)), [1.0], [2.0])]),
    "nothing-at-all": lambda: HierarchicalProblem([Level(np.zeros((0, 0)), [], [])]),
}
"""Magnitudes past what a QP solver represents (OSQP's 1e30), and problems with no
variables: a backend answers with a ``Solution`` (failed, if it must) or refuses the
problem with a ``ValueError``, never another exception or a C++ source location."""


@pytest.mark.parametrize("case", list(EXTREME))
@pytest.mark.parametrize("name", BACKENDS)
def test_extreme_problems_get_a_solution_or_a_value_error(name: str, case: str) -> None:
    problem = EXTREME[case]()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # 1e300 squared in a residual
        try:
            sol = get_solver(name).solve(problem)
        except ValueError as exc:
            assert "From file" not in str(exc) and ".hpp" not in str(exc), str(exc)
            return
    assert isinstance(sol, Solution) and sol.x.shape == (problem.n_variables,)
    assert np.isfinite(sol.x).all()
    if problem.n_variables == 0:  # nothing to choose: the rows are met or not, at x = []
        assert sol.status is not SolveStatus.FAILED
        np.testing.assert_array_equal(sol.residuals, problem.residuals(np.zeros(0)))
