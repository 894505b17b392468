"""``hqp``: the strict hierarchical QP in compiled code (``cpp/lexqp.cpp``).

Semantics: exactly those of ``hqp-proxsuite`` (strict priority, violations in row units so
that row weights inside a level count (7.14), least-norm tie-break). Method: the dedicated
HQP of §3.3, each level solved in the null space of the rows frozen above it by a dense
primal active-set method on the level's piecewise-quadratic violation, under the
inequalities kept from above (3.14–3.15), then one more level, ``x`` itself towards zero,
for the least-norm point. There is no QP package underneath and no tolerance but the
rank rule ``RANK_RTOL`` and feasibility at 1e-9 of a row's value: every level ends at a
point that passes its optimality conditions exactly (up to rounding).

Warm start: one instance remembers each level's final working set and tries it first on
the next problem of the same shape (every cycle of a run), keeping it only if it passes
the optimality conditions. The point is computed from the final working set alone, so a
warm start changes the time, never the answer.

Statistics (``stats.extras``; no QP package, so ``qp_solves`` is not counted):

* ``levels_solved``: levels (the least-norm step counted as one) not already met at the
  point from the levels above, so solved by the active-set method.
"""

from __future__ import annotations

import functools
import time

import numpy as np

from forcectl.solvers._lexqp import LexQP
from forcectl.solvers.problem import HierarchicalProblem, Solution, SolveStats, SolveStatus, Vector


@functools.lru_cache(maxsize=64)
def _stats(levels_solved: int) -> SolveStats:
    """The solve's stats, one (immutable) object per count, made once: building one is a
    noticeable share of this backend's overhead per solve."""
    return SolveStats(extras={"levels_solved": levels_solved})


class StrictHQP:
    """Strict hierarchical QP, compiled (see the module docstring)."""

    name = "hqp"

    def __init__(self, warm_start: bool = True) -> None:
        self._core = LexQP()
        self._core.warm_start = bool(warm_start)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem``; ``warm_start`` (a point) is part of the common signature and not
        used: what warm-starts this backend is the working sets of its previous solve."""
        start = time.perf_counter()
        A, lower, upper, _ = problem.stacked()
        ends = problem.level_ends
        x = np.zeros(A.shape[1])
        residuals = np.empty(len(ends))  # problem.residuals(x), in the compiled core
        code, levels_solved, _, _, _ = self._core.solve(A, lower, upper, ends, x, residuals)
        stats = _stats(levels_solved)
        if code != 0:
            return Solution.failed(problem, time.perf_counter() - start, stats)
        return Solution(x, SolveStatus.OPTIMAL, residuals, time.perf_counter() - start, stats)
