"""``weighted``: one QP with a weight per level (3.16), the way pink/mink-style IK works.

::

    min_{x, w}  ½ Σ_k  ratio^(p-1-k) ||w_k||²  +  ½ damping ||x||²
    s.t.        lower_k <= A_k x - w_k <= upper_k          for every soft level k
                lower_0 <= A_0 x <= upper_0                 if ``hard_first`` (limits as
                                                            hard constraints, as pink does)

Of the ``p`` soft levels, the lowest weighs 1 and each level above it ``ratio`` times more
(the scale matters numerically, not in principle: with the top level at 1, the lower
levels' gradients fall below the QP solver's absolute tolerance and they stop moving at
all). ``damping`` is relative to the lowest level. There is no strict hierarchy:
a lower level can buy a large gain with a small loss at a higher one, and the damping
trades a little of every level for a smaller ``x``. So the status of a solve with more
than one non-empty level is ``HIERARCHY_NOT_HONOURED`` by construction; ``compare`` shows
what it costs (force error, path error) against the strict backends. If ``hard_first``
makes the QP infeasible (the top level cannot be met), the top level is solved as a soft
level instead and ``extras["hard_first_relaxed"]`` is 1.

Solved by ProxSuite's dense QP (the product's QP engine), with its slack variables. The
weights span ``ratio^(p-1)``; past about 1e12 (five soft levels at the default ratio) the
QP is too ill-conditioned to converge and the solve fails — the numerical face of the
method's lack of a strict hierarchy (``forcectl bench`` shows where).
"""

from __future__ import annotations

import time

import numpy as np
import proxsuite

from forcectl.solvers.problem import HierarchicalProblem, Solution, SolveStatus, Vector

_FREE = 1e20
"""ProxSuite treats ±1e20 as no bound."""


class WeightedQP:
    """A single weighted QP over every level (3.16)."""

    name = "weighted"

    def __init__(
        self,
        ratio: float = 1e3,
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
        """Solve ``problem``; ``warm_start`` seeds ProxSuite's primal iterate (``x`` part)."""
        start = time.perf_counter()
        non_empty = sum(1 for level in problem.levels if level.n_rows)
        relaxed = 0.0
        hard = self.hard_first and problem.levels[0].n_rows > 0 and non_empty > 1
        x = self._qp(problem, hard) if hard else None
        if x is None:
            relaxed = float(hard)
            x = self._qp(problem, False)
        extras = {"hard_first_relaxed": relaxed}
        if x is None:
            return Solution.failed(problem, time.perf_counter() - start, extras)
        status = SolveStatus.OPTIMAL if non_empty <= 1 else SolveStatus.HIERARCHY_NOT_HONOURED
        return Solution(x, status, problem.residuals(x), time.perf_counter() - start, extras)

    def _qp(self, problem: HierarchicalProblem, hard_first: bool) -> Vector | None:
        n = problem.n_variables
        A, lower, upper, index = problem.stacked()
        soft = index > 0 if hard_first else np.ones(index.shape, dtype=bool)
        m = int(np.count_nonzero(soft))
        # the lowest soft level weighs 1, each level above ``ratio`` times more: ProxSuite's
        # absolute tolerances then resolve the lowest level (weights ratio^-k with the top
        # at 1 leave the lower levels' gradients below eps_abs: they would not move at all)
        rank = index[soft] - (1 if hard_first else 0)
        weights = self.ratio ** (float(rank.max()) - rank.astype(float)) if m else np.zeros(0)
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
            np.where(np.isfinite(lower), lower, -_FREE),
            np.where(np.isfinite(upper), upper, _FREE),
            eps_abs=self.eps_abs,
            eps_rel=0.0,
            max_iter=self.max_iter,
        )
        x = np.asarray(result.x, dtype=float)[:n]
        solved = result.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        if not solved or not np.isfinite(x).all():
            return None
        return x
