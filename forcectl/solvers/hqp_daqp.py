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

**Known limitation (DAQP 0.11).** A row of a lower level that is a linear combination of
several rows of the levels above (not merely a repeat of one), with a value those rows do
not allow, can make DAQP lose the priority or the least-norm choice of the levels below it;
DAQP still reports success. ``tests/solvers`` pins two such cases; on the recorded problems
of the shipped tasks ``compare`` finds no instance.

Status. When every row is met (within ``_MET_TOL`` of the normalised row), the status is
``OPTIMAL``: the hierarchy then holds trivially (the least-norm choice can still differ in
the degenerate case above). When a level had to be relaxed (the normal case for
conflicting levels; DAQP's exit flag 2, "soft optimal", which it also reports for slacks
of 1e-11) the status is ``HIERARCHY_NOT_HONOURED``: the compromise is DAQP's, with rows
normalised, and cannot be guaranteed to be the strict one of ``hqp-proxsuite``. Negative
exit flags are failures.

Statistics (``stats.extras``, when DAQP was called: a problem whose rows are all zero is
answered without it, with none):

* ``exit_flag``: DAQP's exit flag;
* ``iterations``: DAQP's iterations.
"""

from __future__ import annotations

import time

import daqp
import numpy as np

from forcectl.solvers.problem import HierarchicalProblem, Solution, SolveStats, SolveStatus, Vector

_DAQP_INF = 1e30
"""DAQP's own bound for "no bound"."""

_MET_TOL = 1e-7
"""A normalised row violated by less than this [row units] counts as met."""


class DaqpHQP:
    """Strict hierarchical QP on DAQP (rows normalised inside each level, see module)."""

    name = "hqp-daqp"

    def __init__(self, primal_tol: float = 1e-9, iter_limit: int = 1000) -> None:
        self.primal_tol = primal_tol
        self.iter_limit = int(iter_limit)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem`` in one DAQP call; ``warm_start`` seeds DAQP's primal iterate."""
        start = time.perf_counter()
        # Rows of zero norm are left out: their violation does not depend on x (DAQP
        # reports an unmet one as infeasible, exit flag -1); the residuals below still
        # count them. Rows are normalised here: DAQP does that itself but takes a row whose
        # squared norm is below its zero_tol (1e-11) for a zero row, and the position row
        # of (7.14) has a norm of ~1e-6.
        A_all, lower_all, upper_all, index = problem.stacked()
        norm = np.sqrt(np.einsum("ij,ij->i", A_all, A_all))
        keep = norm > 0.0
        if not keep.any():
            x = np.zeros(problem.n_variables)
            return Solution(
                x, SolveStatus.OPTIMAL, problem.residuals(x), time.perf_counter() - start
            )
        scale = 1.0 / norm[keep]
        counts = np.bincount(index[keep], minlength=len(problem.levels))
        # DAQP holds its first level as hard constraints (an unsatisfiable top level is an
        # error there, exit flag -6); a free row on top makes every real level soft.
        n = problem.n_variables
        A = np.concatenate([np.zeros((1, n)), A_all[keep] * scale[:, None]])
        lower = np.concatenate([[-_DAQP_INF], np.maximum(lower_all[keep] * scale, -_DAQP_INF)])
        upper = np.concatenate([[_DAQP_INF], np.minimum(upper_all[keep] * scale, _DAQP_INF)])
        sense = np.zeros(A.shape[0], dtype=np.intc)
        break_points = (1 + np.cumsum(counts[counts > 0])).astype(np.intc)
        break_points = np.concatenate([[1], break_points]).astype(np.intc)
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
        stats = SolveStats(
            extras={"exit_flag": int(exitflag), "iterations": int(info.get("iterations", 0))}
        )
        if exitflag < 1 or not np.isfinite(x).all():
            return Solution.failed(problem, time.perf_counter() - start, stats)
        # every (normalised) row met: the hierarchy holds trivially; otherwise levels were
        # relaxed, and DAQP's compromise (normalised rows, the limitation above) is not
        # the product's strict one in general
        y = A @ x
        met = bool((np.maximum(lower - y, y - upper) <= _MET_TOL).all())
        status = SolveStatus.OPTIMAL if met else SolveStatus.HIERARCHY_NOT_HONOURED
        return Solution(x, status, problem.residuals(x), time.perf_counter() - start, stats)
