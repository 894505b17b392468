"""``cascade-osqp``: the thesis' sequence of QPs (3.11–3.15), each solved by OSQP.

Level ``i`` is one QP over the *full* decision vector and the level's slack::

    min_{x, w}  ½ ||w||² + ½ ε ||x||²
    s.t.        lower_i <= A_i x - w <= upper_i                  (3.11–3.13)
                every higher level's rows, as that level left them:
                  rows with non-zero slack, and equality rows, frozen at their values
                  c_j x = c_j x_j                                  (3.14)
                  rows with zero slack kept as inequalities         (3.15)

and a last QP ``min ||x||²`` over all of it gives the least-norm tie-break. Faithful to the
method, including its cost: ``p`` levels are ``p + 1`` QPs that each re-solve every
variable under every constraint of the levels above, so the cost grows with ``p``.

Numerics (documented, not hidden):

* OSQP is a first-order method (ADMM); its answers are *polished* (OSQP's own active-set
  refinement), so a converged QP is usually exact to a few 1e-8. Where the polish fails
  (about half of the QPs of the test stacks: their active sets are degenerate) the ADMM
  answer stays, accurate to ``eps_abs`` (1e-6), a tenth of the slack that freezes a row
  (``_SLACK_TOL``; a tighter ``eps_abs`` makes ADMM hit its iteration limit more often).
  OSQP's C code reports polishing on the terminal even with ``verbose`` off, so its solve
  runs with the process' standard output silenced (for as long as any thread is in one).
* Only frozen rows that are linearly independent of the rows frozen so far are added
  (3.14 for the others is implied; ``forcectl.solvers.linalg.independent_rows``): two
  dependent equalities whose values differ in the last digits would make the next QP
  infeasible.
* OSQP's infeasibility detection is switched off: every QP here is feasible by
  construction (the previous level's ``x`` meets every constraint, the slack absorbs the
  level), and OSQP's certificate test misfires on nearly degenerate frozen sets.
* ``ε`` (``regularization``, default 1e-9) keeps the free directions of ``x`` bounded.

Status: ``OPTIMAL`` when every QP reached ``solved`` (strict to the accuracy above). A QP
that stopped at ``solved inaccurate``, or at the iteration limit with a primal residual
below ``1e3·eps_abs``, gives ``HIERARCHY_NOT_HONOURED`` (the frozen values may be off by
more than the tolerance) and is counted; any other outcome is a failure. On hard random
stacks ADMM does hit the iteration limit now and then (about 3 in 40 of the test
generators' problems).

Statistics: ``stats.qp_solves``, the OSQP QPs solved; ``stats.extras``:

* ``inaccurate_qps``: those that stopped ``solved inaccurate`` or at the iteration limit.
"""

from __future__ import annotations

import contextlib
import os
import sys
import threading
import time
from collections.abc import Iterator

import numpy as np
import osqp
import scipy.sparse as sp

from forcectl.solvers.levelwise import QPTally, RowStack
from forcectl.solvers.linalg import independent_rows
from forcectl.solvers.problem import HierarchicalProblem, Level, QPFailure, Solution, SolveStatus
from forcectl.types import Vector

_OSQP_INF = 1e30
"""OSQP's "no bound"; a finite bound beyond it is one in effect."""

_SLACK_TOL = 1e-5
"""Slack above this (row units) freezes a row as an equality (3.14): ten times the default
``eps_abs``, so that an unpolished answer does not freeze a row by its noise."""


class _Silencer:
    """File descriptor 1 pointed at ``/dev/null`` while at least one thread is inside.

    The descriptor is the process', so concurrent solves share one silencing: the first to
    enter saves the real descriptor, the last to leave restores it.
    """

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._inside = 0
        self._saved = -1

    @contextlib.contextmanager
    def __call__(self) -> Iterator[None]:
        with self._lock:
            if self._inside == 0:
                sys.stdout.flush()
                self._saved = os.dup(1)
                null = os.open(os.devnull, os.O_WRONLY)
                os.dup2(null, 1)
                os.close(null)
            self._inside += 1
        try:
            yield
        finally:
            with self._lock:
                self._inside -= 1
                if self._inside == 0:
                    os.dup2(self._saved, 1)
                    os.close(self._saved)
                    self._saved = -1


_quiet_stdout = _Silencer()
"""Silence OSQP's C-level ``printf`` (its polishing reports even with verbose off)."""


class _Rows(RowStack):
    """The constraints the higher levels leave for the lower ones (full-space rows), and
    the rows frozen among them (3.14)."""

    def __init__(self, n: int) -> None:
        super().__init__(n)
        self.frozen = np.zeros((0, n))


class CascadeOSQP:
    """A cascade of full-space QPs, one per level (3.11–3.15), on OSQP."""

    name = "cascade-osqp"

    def __init__(
        self,
        eps_abs: float = 1e-6,
        max_iter: int = 20000,
        regularization: float = 1e-9,
        polishing: bool = True,
    ) -> None:
        self.polishing = bool(polishing)
        self.eps_abs = eps_abs
        self.max_iter = int(max_iter)
        self.regularization = regularization

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem`` level by level; ``warm_start`` seeds the first QP's primal."""
        start = time.perf_counter()
        n = problem.n_variables
        if n == 0:  # nothing to choose: OSQP takes no empty problem
            x = np.zeros(0)
            elapsed = time.perf_counter() - start
            stats = QPTally().stats("inaccurate_qps")
            return Solution(x, SolveStatus.OPTIMAL, problem.residuals(x), elapsed, stats)
        above = _Rows(n)
        x = np.zeros(n) if warm_start is None else np.asarray(warm_start, dtype=float)
        tally = QPTally()  # inexact: the QPs that stopped inaccurate
        try:
            for level in problem.levels:
                if level.n_rows == 0:
                    continue
                x = self._level(level, above, x, tally)
                tally.qps += 1
            x = self._least_norm(above, x, n, tally)
            tally.qps += 1
        except QPFailure:
            return tally.failed(problem, start)
        exact = tally.inexact == 0
        return Solution(
            x,
            SolveStatus.OPTIMAL if exact else SolveStatus.HIERARCHY_NOT_HONOURED,
            problem.residuals(x),
            time.perf_counter() - start,
            tally.stats("inaccurate_qps"),
        )

    def _level(self, level: Level, above: _Rows, x0: Vector, tally: QPTally) -> Vector:
        n, m, k = above.C.shape[1], level.n_rows, above.C.shape[0]
        P = sp.block_diag([self.regularization * sp.eye(n), sp.eye(m)], format="csc")
        C = sp.vstack(
            [
                sp.hstack([sp.csc_matrix(level.A), -sp.eye(m)]),  # (3.12–3.13)
                sp.hstack([sp.csc_matrix(above.C), sp.csc_matrix((k, m))]),
            ],
            format="csc",
        )
        lower = np.concatenate([level.lower, above.lower])
        upper = np.concatenate([level.upper, above.upper])
        start = np.concatenate([x0, level.A @ x0 - np.clip(level.A @ x0, level.lower, level.upper)])
        z = self._qp(P, np.zeros(n + m), C, lower, upper, start, tally)
        x, w = z[:n], z[n:]
        y = level.A @ x
        frozen = level.is_equality | (np.abs(w) > _SLACK_TOL)
        rows = independent_rows(level.A[frozen], above.frozen)
        above.add(level.A[frozen][rows], y[frozen][rows], y[frozen][rows])  # (3.14)
        above.frozen = np.vstack([above.frozen, level.A[frozen][rows]])
        above.add(level.A[~frozen], level.lower[~frozen], level.upper[~frozen])  # (3.15)
        return x

    def _least_norm(self, above: _Rows, x0: Vector, n: int, tally: QPTally) -> Vector:
        if above.C.shape[0] == 0:
            return np.zeros(n)
        return self._qp(
            sp.eye(n, format="csc"),
            np.zeros(n),
            sp.csc_matrix(above.C),
            above.lower,
            above.upper,
            x0,
            tally,
        )

    def _qp(
        self,
        P: sp.csc_matrix,
        q: Vector,
        C: sp.csc_matrix,
        lo: Vector,
        hi: Vector,
        x0: Vector,
        tally: QPTally,
    ) -> Vector:
        """One OSQP solve; an inaccurate but usable answer is counted in ``tally``."""
        solver = osqp.OSQP()
        try:
            with _quiet_stdout():  # OSQP's C code prints its data check's refusal
                solver.setup(
                    sp.triu(P, format="csc"),
                    q,
                    C,
                    np.where(lo > -_OSQP_INF, lo, -np.inf),  # OSQP takes ±inf, not > 1e30
                    np.where(hi < _OSQP_INF, hi, np.inf),
                    verbose=False,
                    eps_abs=self.eps_abs,
                    eps_rel=0.0,
                    max_iter=self.max_iter,
                    polishing=self.polishing,
                    eps_prim_inf=1e-15,
                    eps_dual_inf=1e-15,
                )
        except (osqp.OSQPException, ValueError) as exc:
            # a bound past OSQP's 1e30 that is not ±inf (an equality at 1e300): beyond
            # what the QP can represent, so the level fails instead of raising
            raise QPFailure(f"OSQP refused the QP's data ({exc})") from None
        solver.warm_start(x=x0)
        with _quiet_stdout():
            result = solver.solve(raise_error=False)
        status = result.info.status_val
        z = np.asarray(result.x, dtype=float)
        if not np.isfinite(z).all():
            raise QPFailure(result.info.status)
        if status == osqp.SolverStatus.OSQP_SOLVED:
            return z
        close = status == osqp.SolverStatus.OSQP_MAX_ITER_REACHED and (
            result.info.prim_res <= 1e3 * self.eps_abs
        )
        if (
            status in (osqp.SolverStatus.OSQP_SOLVED, osqp.SolverStatus.OSQP_SOLVED_INACCURATE)
            or close
        ):
            tally.inexact += 1
            return z
        raise QPFailure(result.info.status)
