"""``nullspace``: the projection method (3.1–3.10) with saturation for inequality rows.

Level ``k`` is solved in the null space of everything above it::

    x_k = x_{k-1} + Z_{k-1} (A_k Z_{k-1})^+ (b_k - A_k x_{k-1}),   Z_k = Z_{k-1} N(A_k Z_{k-1})

with one SVD per step (a complete orthogonal decomposition gives the pseudo-inverse and
the null-space basis ``N`` together), so ``x`` is the least-norm point of the last level.

The method knows only equalities (the thesis' reason to move on from it). Inequality
rows are handled the way practitioners do, by **saturation**: after each level, the
inequality rows of this level and of every level above it are checked at ``x_k``; the
most violated is added as an equality at the bound it breaks — a row of a higher level
goes in before this level's rows, so it keeps its priority — and the level is solved
again, at most ``max_saturations`` times per level.

Limits (what the status reports):

* A saturated row is never released, even when the optimum would move off its bound,
  and rows are saturated one by one in order of violation, not by an active-set search.
  So once a row has been saturated the answer is feasible for what was saturated but
  not necessarily optimal: the status is ``HIERARCHY_NOT_HONOURED``.
* If violations remain after ``max_saturations`` the status is the same. Inequality rows
  broken at the answer (of any level, including rows a level simply cannot meet) are
  counted, and so are the saturations (``stats.extras``, below).
* With no saturation and every inequality met at the answer, the answer is exactly the
  strict optimum (the equality-only optimum is feasible, hence optimal), and the status
  is ``OPTIMAL``.

Statistics (``stats.extras``; no QP is solved):

* ``saturations``: inequality rows pinned at a bound;
* ``violated_rows``: inequality rows broken at the answer.
"""

from __future__ import annotations

import time
from collections.abc import Sequence

import numpy as np

from forcectl.solvers.linalg import min_norm_lstsq
from forcectl.solvers.problem import (
    HierarchicalProblem,
    Level,
    Matrix,
    Solution,
    SolveStats,
    SolveStatus,
    Vector,
)

_FEAS_TOL = 1e-8
"""Row violations below ``_FEAS_TOL·(1 + |a x|)`` count as met."""


class _Saturated:
    """Rows pinned at a bound, in the order they were added."""

    def __init__(self, n: int) -> None:
        self.A = np.zeros((0, n))
        self.b = np.zeros(0)

    def add(self, row: Vector, target: float) -> None:
        self.A = np.vstack([self.A, row])
        self.b = np.append(self.b, target)


class NullSpaceProjection:
    """Null-space projection with saturated inequalities (see the module's limits)."""

    name = "nullspace"

    def __init__(self, max_saturations: int = 20) -> None:
        self.max_saturations = int(max_saturations)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem``; ``warm_start`` is part of the common signature and not used."""
        start = time.perf_counter()
        n = problem.n_variables
        x, Z = np.zeros(n), np.eye(n)
        saturations = 0
        for k, level in enumerate(problem.levels):
            if level.n_rows == 0 or Z.shape[1] == 0:
                continue
            higher, own = _Saturated(n), _Saturated(n)
            taken: set[tuple[int, int]] = set()
            eq = level.is_equality
            for attempt in range(self.max_saturations + 1):
                x_k, Z_k = _project(x, Z, higher.A, higher.b)  # pinned higher rows first
                A_k = np.vstack([level.A[eq], own.A])
                x_k, Z_k = _project(x_k, Z_k, A_k, np.concatenate([level.lower[eq], own.b]))
                row = _most_violated(problem.levels[: k + 1], x_k, taken)
                if row is None or attempt == self.max_saturations:
                    break
                j, i, target = row
                taken.add((j, i))
                (higher if j < k else own).add(problem.levels[j].A[i], target)
                saturations += 1
            x, Z = x_k, Z_k
        if not np.isfinite(x).all():
            return Solution.failed(problem, time.perf_counter() - start)
        violated = _count_violated(problem.levels, x)
        exact = saturations == 0 and violated == 0
        return Solution(
            x,
            SolveStatus.OPTIMAL if exact else SolveStatus.HIERARCHY_NOT_HONOURED,
            problem.residuals(x),
            time.perf_counter() - start,
            SolveStats(extras={"saturations": saturations, "violated_rows": violated}),
        )


def _project(x: Vector, Z: Matrix, A: Matrix, b: Vector) -> tuple[Vector, Matrix]:
    """One step of (3.1–3.10): least-squares on ``A x = b`` in ``x + range Z``."""
    if A.shape[0] == 0 or Z.shape[1] == 0:
        return x, Z
    d, N = min_norm_lstsq(A @ Z, b - A @ x)
    return x + Z @ d, Z @ N


def _violation(level: Level, x: Vector) -> Vector:
    """Violation of the level's inequality rows (0 for equality rows and rows met)."""
    y = level.A @ x
    tol = _FEAS_TOL * (1.0 + np.abs(y))
    v = np.maximum(level.lower - y, 0.0) + np.maximum(y - level.upper, 0.0)
    return np.where(level.is_equality | (v <= tol), 0.0, v)


def _most_violated(
    levels: Sequence[Level], x: Vector, taken: set[tuple[int, int]]
) -> tuple[int, int, float] | None:
    """``(level, row, bound)`` of the most violated inequality row not yet pinned; rows of
    the highest level with a violation come first."""
    for j, level in enumerate(levels):
        v = _violation(level, x)
        for jj, i in taken:
            if jj == j:
                v[i] = 0.0
        if (v > 0).any():
            i = int(np.argmax(v))
            y = float(level.A[i] @ x)
            return j, i, float(level.lower[i] if y < level.lower[i] else level.upper[i])
    return None


def _count_violated(levels: Sequence[Level], x: Vector) -> int:
    """Inequality rows broken at ``x`` (beyond the tolerance)."""
    return int(sum(np.count_nonzero(_violation(level, x)) for level in levels))
