"""``hqp-proxsuite``: a strict hierarchical QP solved level by level in shrinking null spaces.

Semantics (the product's reference):

* **Strict priority.** Level ``i`` minimises the squared norm of its rows' violations
  ``w`` of ``lower <= A x <= upper``, measured in row units (rows are not normalised, so a
  row scaled by ``sqrt(Q)`` is weighted, as 7.14 needs), over the set of solutions that are
  optimal for every level above it.
* **Least norm.** Among the solutions optimal for every level, the one of least ``||x||``.
* Equality rows have ``lower == upper``; ``±inf`` makes a row one-sided; inequalities are
  allowed at every level (the dedicated HQP of §3.3, Escande–Mansard–Wieber).

How (cost does not grow like a full re-solve per level, unlike the cascade 3.11–3.15):

1. The solution so far is ``x + Z dz`` with ``Z`` an orthonormal basis of the null space of
   every row frozen as an equality, so each level works in ``dim Z`` variables only.
2. A level whose rows are all equalities is solved by one SVD (least-norm least squares in
   ``range Z``); no QP, unless that point breaks an inequality kept from above.
3. A level whose rows already hold at the current point needs nothing: its equality rows
   are frozen, its inequalities kept.
4. Otherwise one ProxSuite QP over ``[dz; w]``:
   ``min ½||w||²`` s.t. ``lower - A x <= A Z dz - w <= upper - A x`` and the kept
   inequalities. ProxSuite gets a damping ``1e-8·||dz||²`` to keep the flat directions
   bounded; its answer is then *polished* (``forcectl.solvers.polish``: a primal
   active-set method on the undamped QP, accepted only if it passes the optimality
   conditions), so neither the damping nor ProxSuite's tolerances bias the slack. If no
   polish verifies, ProxSuite's own answer is used, counted, and the solution says so
   (``caveat``). Rows with non-zero slack and equality rows are then
   frozen at their optimal values (3.14); inequality rows with zero slack are kept as
   inequalities for the levels below (3.15). The slack is unique, so this describes
   exactly the level's optimal set.
5. A final step projects to the least-norm point of that set (a QP only if a kept
   inequality would break).

Rank decisions use ``forcectl.solvers.linalg.RANK_RTOL``.

Statistics: ``stats.qp_solves``, the ProxSuite QPs solved; ``stats.extras``:

* ``unverified_qps``: those whose answer no polish verified, used within ProxSuite's
  tolerances (when there is one, ``Solution.caveat`` says so).
"""

from __future__ import annotations

import time

import numpy as np
import proxsuite

from forcectl.solvers.levelwise import QPTally, RowStack
from forcectl.solvers.linalg import min_norm_lstsq, null_space
from forcectl.solvers.polish import QP, polish
from forcectl.solvers.problem import HierarchicalProblem, Level, QPFailure, Solution, SolveStatus
from forcectl.types import Matrix, Vector

_UNVERIFIED = "answer not verified optimal (used within ProxSuite's tolerances)"
"""``Solution.caveat`` of a solve with an unverified QP."""

_DAMPING = 1e-8
_SLACK_TOL = 1e-6
_FEAS_TOL = 1e-8


_WELL_SCALED = (1e-6, 1e6)
"""A level whose largest row's 1-norm is in this range is solved as it is; beyond it, in
units of that row (where the QP tolerances would otherwise mean nothing)."""


class _Kept(RowStack):
    """Inequality rows carried down from higher levels (full-space rows)."""

    def in_null_space(self, x: Vector, Z: Matrix) -> tuple[Matrix, Vector, Vector]:
        """Kept rows as constraints on ``dz`` in ``x + Z dz``: ``(C Z, lower, upper)``.

        Rows that no longer vary in ``range Z`` are dropped (their value is fixed and met).
        Bounds are widened to contain ``dz = 0``: ``x`` meets the kept rows up to the
        solver's tolerance, and widening by that residue keeps the QP feasible.
        """
        CZ = self.C @ Z
        live = np.linalg.norm(CZ, axis=1) > 1e-12 * (1.0 + np.linalg.norm(self.C, axis=1))
        Cx = self.C[live] @ x
        lo = np.minimum(self.lower[live] - Cx, 0.0)
        hi = np.maximum(self.upper[live] - Cx, 0.0)
        return CZ[live], lo, hi

    def holds(self, x: Vector) -> bool:
        if not self.C.shape[0]:
            return True
        y = self.C @ x
        excess = np.maximum(self.lower - y, y - self.upper)  # > 0 only where a row is broken
        return bool((excess <= _FEAS_TOL * (1.0 + np.abs(y))).all())


class ProxsuiteHQP:
    """Strict hierarchical QP on ProxSuite (see the module docstring for the semantics)."""

    name = "hqp-proxsuite"

    def __init__(self, eps_abs: float = 1e-8, max_iter: int = 200) -> None:
        self.eps_abs = eps_abs
        self.max_iter = int(max_iter)

    def solve(self, problem: HierarchicalProblem, warm_start: Vector | None = None) -> Solution:
        """Solve ``problem``; ``warm_start`` is part of the common backend signature and is
        not used here (each level starts from the higher levels' solution)."""
        start = time.perf_counter()
        n = problem.n_variables
        x = np.zeros(n)
        Z = np.eye(n)
        kept = _Kept(n)
        tally = QPTally()  # inexact: the QPs no polish verified
        try:
            for level in problem.levels:
                if Z.shape[1] == 0:
                    break
                x, Z = self._level(level, x, Z, kept, tally)
            x = self._least_norm(x, Z, kept, tally)
        except QPFailure:
            return tally.failed(problem, start)
        if not np.isfinite(x).all():
            return tally.failed(problem, start)
        return Solution(
            x=x,
            status=SolveStatus.OPTIMAL,
            residuals=problem.residuals(x),
            solve_time=time.perf_counter() - start,
            stats=tally.stats("unverified_qps"),
            caveat=_UNVERIFIED if tally.inexact else None,
        )

    def _level(
        self, level: Level, x: Vector, Z: Matrix, kept: _Kept, tally: QPTally
    ) -> tuple[Vector, Matrix]:
        if level.n_rows == 0:
            return x, Z
        # a badly scaled level in units of its largest row (one factor for all its rows:
        # the same argmin of its slack in row units, 3.12), so that the tolerances mean on
        # rows of norm 1e12 what they mean on rows of norm 1; other levels as they are
        largest = float(np.abs(level.A).sum(axis=1).max())
        scale = (
            1.0 / largest
            if largest > 0.0 and not _WELL_SCALED[0] <= largest <= _WELL_SCALED[1]
            else 1.0
        )
        A, lower, upper = level.A * scale, level.lower * scale, level.upper * scale
        eq = level.is_equality
        AZ = A @ Z
        if eq.all():
            dz, null_AZ = min_norm_lstsq(AZ, lower - A @ x)
            x_try = x + Z @ dz
            if kept.holds(x_try):
                return x_try, Z @ null_AZ
        else:
            found = self._satisfying_point(A, lower, upper, eq, x, Z, AZ, kept)
            if found is not None:
                # every row holds: zero slack is optimal; equalities freeze, inequalities stay
                x_ok, null_eq = found
                if null_eq is None:
                    null_eq = null_space(AZ[eq]) if eq.any() else None
                Z_new = Z @ null_eq if null_eq is not None else Z
                kept.add(A[~eq], lower[~eq], upper[~eq])
                return x_ok, Z_new
        dz, w = self._slack_qp(AZ, lower - A @ x, upper - A @ x, x, Z, kept, tally)
        x_new = x + Z @ dz
        frozen = eq | (np.abs(w) > _SLACK_TOL)
        Z_new = Z @ null_space(AZ[frozen]) if frozen.any() else Z
        kept.add(A[~frozen], lower[~frozen], upper[~frozen])
        return x_new, Z_new

    def _satisfying_point(
        self,
        A: Matrix,
        lower: Vector,
        upper: Vector,
        eq: np.ndarray,
        x: Vector,
        Z: Matrix,
        AZ: Matrix,
        kept: _Kept,
    ) -> tuple[Vector, Matrix | None] | None:
        """A point in ``x + range Z`` where every row of the level (``A``, its bounds, its
        equality rows ``eq``) and every kept row holds.

        Guess the active set: the equality rows plus the inequality rows violated so far,
        pinned to their nearest bound; solve that least-norm system (three guesses at most).
        Returns the point and, when the pinned rows were exactly the equality rows, the
        null space of ``AZ[eq]`` that came with it (else ``None``: to be computed).
        ``None`` when no guess works: the QP decides.
        """
        pinned = eq.copy()
        target = np.where(eq, lower, 0.0)
        x_try = x
        null_eq: Matrix | None = None
        for _ in range(3):
            y = A @ x_try
            tol = _FEAS_TOL * (1.0 + np.abs(y))
            low = y < lower - tol
            high = y > upper + tol
            if not (low | high).any():
                return (x_try, null_eq) if kept.holds(x_try) else None
            new = (low | high) & ~pinned
            if not new.any() and (pinned & ~eq & (low | high)).any():
                return None  # the pinned system itself cannot be met
            pinned |= low | high
            target = np.where(low & ~eq, lower, np.where(high & ~eq, upper, target))
            dz, null_pinned = min_norm_lstsq(AZ[pinned], target[pinned] - A[pinned] @ x)
            null_eq = null_pinned if (pinned == eq).all() else None
            x_try = x + Z @ dz
        return None

    def _slack_qp(
        self,
        AZ: Matrix,
        lo: Vector,
        hi: Vector,
        x: Vector,
        Z: Matrix,
        kept: _Kept,
        tally: QPTally,
    ) -> tuple[Vector, Vector]:
        m, r = AZ.shape
        H = np.zeros((r + m, r + m))
        H[r:, r:] = np.eye(m)
        C = np.hstack([AZ, -np.eye(m)])
        lo_all, hi_all = lo, hi
        if kept.C.shape[0]:
            CZ, k_lo, k_hi = kept.in_null_space(x, Z)
            C = np.vstack([C, np.hstack([CZ, np.zeros((CZ.shape[0], m))])])
            lo_all = np.concatenate([lo, k_lo])
            hi_all = np.concatenate([hi, k_hi])
        # dz = 0 with the slack taking up the level is feasible: the polish's last resort
        start = np.concatenate([np.zeros(r), -np.clip(0.0, lo, hi)])
        y = self._qp(H, np.zeros(r + m), C, lo_all, hi_all, tally, damp=r, feasible=start)
        return y[:r], y[r:]

    def _least_norm(self, x: Vector, Z: Matrix, kept: _Kept, tally: QPTally) -> Vector:
        if Z.shape[1] == 0:
            return x
        dz = -Z.T @ x
        x_ln = x + Z @ dz
        if kept.holds(x_ln):
            return x_ln
        r = Z.shape[1]
        CZ, k_lo, k_hi = kept.in_null_space(x, Z)
        return x + Z @ self._qp(np.eye(r), Z.T @ x, CZ, k_lo, k_hi, tally, feasible=np.zeros(r))

    def _proxqp(
        self, H: Matrix, g: Vector, C: Matrix, lo: Vector, hi: Vector, closest: bool
    ) -> proxsuite.proxqp.Results:
        return proxsuite.proxqp.dense.solve(
            H,
            g,
            None,
            None,
            C,
            lo,
            hi,
            eps_abs=self.eps_abs,
            eps_rel=0.0,
            max_iter=self.max_iter,
            primal_infeasibility_solving=closest,
        )

    def _qp(
        self,
        H: Matrix,
        g: Vector,
        C: Matrix,
        lo: Vector,
        hi: Vector,
        tally: QPTally,
        damp: int = 0,
        feasible: Vector | None = None,
    ) -> Vector:
        """Solve with ProxSuite, then polish to an exact, verified optimum (``polish``).

        Counted in ``tally`` once it succeeds (an unverified answer also as such); raises
        ``QPFailure`` when ProxSuite gives nothing usable.

        The first ``damp`` variables (dz, flat directions of ``H``) get the damping
        ``_DAMPING`` in ProxSuite's problem only, to keep them bounded and its iterations
        short; the polish then solves the undamped KKT system, so no bias remains.

        ProxSuite alone can stop at small residuals with a sub-optimal objective, and a
        frozen sub-optimal slack would corrupt every lower level; its duality-gap test is
        unusable here because free sides of rows are ±1e20. Every QP here is feasible by
        construction (dz = 0 meets the kept rows, the slack absorbs the level), so a
        "primal infeasible" answer is retried in ProxSuite's closest-feasible mode.
        """
        lo_f = np.where(np.isfinite(lo), lo, -1e20)  # ProxSuite treats ±1e20 as free
        hi_f = np.where(np.isfinite(hi), hi, 1e20)
        H_damped = H.copy()
        H_damped[:damp, :damp] += _DAMPING * np.eye(damp)  # bounded free directions
        solved = proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
        fallback = None
        for closest in (False, True):
            result = self._proxqp(H_damped, g, C, lo_f, hi_f, closest)
            y = np.asarray(result.x, dtype=float)
            if not np.isfinite(y).all():
                continue
            z = np.asarray(result.z, dtype=float)
            exact = polish(QP(H, g, C, lo, hi), y, z, feasible)
            if exact is not None:
                tally.qps += 1
                return exact
            if fallback is None and (result.info.status == solved or result.info.pri_res <= 1e-7):
                fallback = y  # feasible, and as optimal as ProxSuite got it
        if fallback is not None:
            # ProxSuite's own answer, optimal to its tolerances but not verified exactly
            tally.qps += 1
            tally.inexact += 1
            return fallback
        raise QPFailure(str(result.info.status))
