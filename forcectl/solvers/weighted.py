"""``weighted``: one QP with a weight per level (3.16), the way pink/mink-style IK works.

::

    min_{x, w}  ½ Σ_k  ratio^(p-1-k) ||w_k||²  +  ½ damping ||x||²
    s.t.        lower_k <= A_k x - w_k <= upper_k     for the soft levels k = 0 … p-1
                lower_h <= A_h x <= upper_h            the hard level h, if ``hard_first``

Levels are counted among the non-empty ones (rows free on both sides do not count, so
empty and free levels change nothing). With
``hard_first`` (limits as hard constraints, as pink does) the top non-empty level is hard
and the ``p`` levels below it are soft; without it every level is soft. The lowest soft
level weighs 1 and each level above it ``ratio`` times more (the scale matters
numerically, not in principle: with the top level at 1, the lower levels' gradients fall
below the QP solver's absolute tolerance and they stop moving at all); ``damping`` is
relative to the lowest level.

There is no strict hierarchy: a lower level can buy a large gain with a small loss at a
higher one, and the damping trades a little of every level for a smaller ``x``. So the
status of a solve with more than one non-empty level is ``HIERARCHY_NOT_HONOURED`` by
construction (with one level too: the damping biases its slack); ``compare`` shows what
it costs (force error, path error) against the strict
backends. If the hard level cannot be met (the QP is infeasible, or it does not converge
and the hard level alone has a non-zero least slack), it is solved as a soft level instead
(``first_level_relaxed``, below); a QP that does not converge otherwise is a
failure, not a relaxation.

Solved by ProxSuite's dense QP (the product's QP engine), with its slack variables. The
weights span ``ratio^(p-1)``, and the QP's conditioning with them: on random stacks
(``tests/solvers``) about 1–2 % of solves fail to converge at spans of 1e4–1e6, a quarter at
1e8, most at 1e9 — the numerical face of the method's lack of a strict hierarchy. The
default ratio, 100, puts the shipped stacks (up to five soft levels) at a span of 1e8: they
run to the end with it, while at a ratio of 10 the joint-velocity level holds the path
back enough that the approach does not reach the surface in time.

Statistics (``stats.extras``; ``qp_solves`` is not counted):

* ``first_level_relaxed``: the hard first level could not be met and was solved as a soft
  one.
"""

from __future__ import annotations

import time

import numpy as np
import proxsuite

from forcectl.solvers.problem import (
    HierarchicalProblem,
    Level,
    Solution,
    SolveStats,
    SolveStatus,
    Vector,
)

_FREE = 1e20
"""ProxSuite treats ±1e20 as no bound."""

_SOLVED, _INFEASIBLE, _FAILED = "solved", "infeasible", "failed"


def _bounded(level: Level) -> bool:
    """Whether the level has a row with a finite bound (free rows constrain nothing)."""
    return bool((np.isfinite(level.lower) | np.isfinite(level.upper)).any())


class WeightedQP:
    """A single weighted QP over every level (3.16)."""

    name = "weighted"

    def __init__(
        self,
        ratio: float = 100.0,
        damping: float = 1e-6,
        hard_first: bool = True,
        eps_abs: float = 1e-9,
        max_iter: int = 200,
    ) -> None:
        if not ratio > 0:
            raise ValueError(f"WeightedQP: ratio must be > 0, got {ratio}")
        if not damping > 0:
            raise ValueError(f"WeightedQP: damping must be > 0, got {damping}")
        self.ratio = float(ratio)
        self.damping = float(damping)
        self.hard_first = bool(hard_first)
        self.eps_abs = eps_abs
        self.max_iter = int(max_iter)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem``; ``warm_start`` is part of the common signature and not used."""
        start = time.perf_counter()
        if problem.n_variables == 0:  # nothing to choose (ProxSuite takes no empty QP)
            x = np.zeros(0)
            elapsed = time.perf_counter() - start
            return Solution(x, SolveStatus.OPTIMAL, problem.residuals(x), elapsed, SolveStats())
        non_empty = sum(1 for level in problem.levels if _bounded(level))
        hard = self.hard_first and non_empty > 1
        outcome, x = self._qp(problem, hard)
        relaxed = False
        if outcome == _FAILED and hard and not self._top_level_feasible(problem):
            outcome = _INFEASIBLE  # ProxSuite does not always detect infeasibility as such
        if outcome == _INFEASIBLE:  # the top level cannot be met: solve it as a soft one
            relaxed = True
            outcome, x = self._qp(problem, False)
        stats = SolveStats(extras={"first_level_relaxed": relaxed})
        if outcome != _SOLVED:
            return Solution.failed(problem, time.perf_counter() - start, stats)
        # the damping biases even a single level's slack: never claimed exact, except when
        # there was nothing to solve
        status = SolveStatus.OPTIMAL if non_empty == 0 else SolveStatus.HIERARCHY_NOT_HONOURED
        return Solution(x, status, problem.residuals(x), time.perf_counter() - start, stats)

    def _top_level_feasible(self, problem: HierarchicalProblem) -> bool:
        """Whether the top non-empty level can be met on its own (its least slack is 0)."""
        top = next(level for level in problem.levels if _bounded(level))
        outcome, x = self._qp(HierarchicalProblem([top]), False)
        if outcome != _SOLVED:
            return True  # undecided: report the failure rather than relax the limits
        y = top.A @ x
        return bool(top.violation(x).max() <= 1e-7 * (1.0 + np.abs(y).max()))

    def _qp(self, problem: HierarchicalProblem, hard_first: bool) -> tuple[str, Vector]:
        n = problem.n_variables
        A, lower, upper, index = problem.stacked()
        # rows free on both sides constrain nothing; levels are counted among those with a
        # bounded row, so that empty and free levels change nothing
        bounded = np.isfinite(lower) | np.isfinite(upper)
        A, lower, upper, index = A[bounded], lower[bounded], upper[bounded], index[bounded]
        sizes = np.bincount(index, minlength=len(problem.levels))
        position = np.cumsum(sizes > 0) - 1  # of each level among the non-empty ones
        rank = position[index]
        soft = rank > 0 if hard_first else np.ones(index.shape, dtype=bool)
        m = int(np.count_nonzero(soft))
        # the lowest soft level weighs 1, each level above ``ratio`` times more: ProxSuite's
        # absolute tolerances then resolve the lowest level (weights ratio^-k with the top
        # at 1 leave the lower levels' gradients below eps_abs: they would not move at all)
        soft_rank = rank[soft].astype(float)
        weights = self.ratio ** (soft_rank.max() - soft_rank) if m else np.zeros(0)
        H = np.zeros((n + m, n + m))
        H[:n, :n] = self.damping * np.eye(n)
        H[n:, n:] = np.diag(weights)
        C = np.zeros((A.shape[0], n + m))
        C[:, :n] = A
        C[np.flatnonzero(soft), n + np.arange(m)] = -1.0  # A_k x - w_k (3.16)
        result = proxsuite.proxqp.dense.solve(
            H,
            np.zeros(n + m),
            None,
            None,
            C,
            np.where(np.isfinite(lower), np.maximum(lower, -_FREE), -_FREE),
            np.where(np.isfinite(upper), np.minimum(upper, _FREE), _FREE),
            eps_abs=self.eps_abs,
            eps_rel=0.0,
            max_iter=self.max_iter,
        )
        x = np.asarray(result.x, dtype=float)[:n]
        status = result.info.status
        if status == proxsuite.proxqp.QPSolverOutput.PROXQP_PRIMAL_INFEASIBLE:
            return _INFEASIBLE, x
        if status != proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED or not np.isfinite(x).all():
            return _FAILED, x
        return _SOLVED, x
