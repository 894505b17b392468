"""``hqp-daqp``: DAQP's native hierarchical mode, a dual active-set solver written in C.

The whole stack goes to DAQP in one call: the rows of every level stacked, with
``break_points`` marking where each level ends. DAQP then solves the levels in strict
priority with inequalities at every level (the dedicated-HQP family of §3.3) and returns
the least-norm point of the last level's optimal set.

**Semantic difference from ``hqp-proxsuite`` (not hidden).** DAQP measures the slack of
each row *after normalising the row* to unit norm. Where a level cannot be met, its
optimal point therefore minimises ``sum_i (w_i / ||a_i||)^2`` rather than ``sum_i w_i^2``:
weights put inside a level by scaling rows with ``sqrt(Q)`` (7.14) have no effect, and
rows of unequal norm are traded differently. Levels that can be met, and the hierarchy
between levels, are the same. ``forcectl compare solvers`` shows what this changes on a
task's tracking level.

Exit flags: 1 is optimal; 2 ("soft optimal", lower levels relaxed) is the normal case for
conflicting levels; negative flags are failures.
"""

from __future__ import annotations

import time

import daqp
import numpy as np

from forcectl.solvers.problem import HierarchicalProblem, Solution, SolveStatus, Vector

_DAQP_INF = 1e30
"""DAQP's own bound for "no bound"."""


class DaqpHQP:
    """Strict hierarchical QP on DAQP (rows normalised inside each level, see module)."""

    name = "hqp-daqp"

    def __init__(self, primal_tol: float = 1e-9, iter_limit: int = 1000) -> None:
        self.primal_tol = primal_tol
        self.iter_limit = int(iter_limit)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem`` in one DAQP call; ``warm_start`` seeds DAQP's primal iterate."""
        start = time.perf_counter()
        levels = [level for level in problem.levels if level.n_rows]
        if not levels:
            x = np.zeros(problem.n_variables)
            return Solution(
                x, SolveStatus.OPTIMAL, problem.residuals(x), time.perf_counter() - start
            )
        # DAQP holds its first level as hard constraints (an unsatisfiable top level is an
        # error there, exit flag -6); a free row on top makes every real level soft.
        A = np.vstack([np.zeros((1, problem.n_variables))] + [level.A for level in levels])
        upper = np.concatenate([[np.inf]] + [level.upper for level in levels])
        lower = np.concatenate([[-np.inf]] + [level.lower for level in levels])
        # DAQP normalises rows itself but takes a row whose squared norm is below its
        # zero_tol (1e-11) for a zero row; the position row of (7.14) has norm ~1e-6.
        # Normalising here is the same problem for DAQP, without that trap.
        norm = np.linalg.norm(A, axis=1)
        scale = np.where(norm > 0.0, 1.0 / np.where(norm > 0.0, norm, 1.0), 1.0)
        A = A * scale[:, None]
        upper = np.minimum(upper * scale, _DAQP_INF)
        lower = np.maximum(lower * scale, -_DAQP_INF)
        sense = np.zeros(A.shape[0], dtype=np.intc)
        break_points = np.cumsum([1] + [level.n_rows for level in levels]).astype(np.intc)
        x, _, exitflag, info = daqp.solve(
            None,
            None,
            A,
            upper,
            lower,
            sense,
            break_points=break_points,
            primal_tol=self.primal_tol,
            iter_limit=self.iter_limit,
            primal_start=warm_start,
        )
        x = np.asarray(x, dtype=float)
        extras = {"exitflag": float(exitflag), "iterations": float(info.get("iterations", 0))}
        if exitflag < 1 or not np.isfinite(x).all():
            return Solution.failed(problem, time.perf_counter() - start, extras)
        return Solution(
            x, SolveStatus.OPTIMAL, problem.residuals(x), time.perf_counter() - start, extras
        )
