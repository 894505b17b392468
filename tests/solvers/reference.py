"""An exact, slow, independent reference for the strict-priority HQP semantics.

The semantics (see ``forcectl.solvers.hqp_proxsuite``): level ``i`` minimises the squared
norm of its rows' violations of ``lower <= A x <= upper`` (row units, no normalisation)
over the solutions optimal for all higher levels; among the solutions optimal for every
level, the least-norm ``x``.

Why this is an independent check of ``hqp-proxsuite``:

* **Different formulation.** Every level is a QP over the *full* variable space
  ``(x, w_i)``; the higher levels enter as explicit constraints on ``x``, not through a
  basis of their null space. There is no null-space basis, no SVD, no rank decision and
  no "kept inequality" bookkeeping anywhere in this module.
* **Different solver.** The QPs are solved by Clarabel, an interior-point method, instead
  of ProxSuite's proximal augmented Lagrangian.
* **No shortcuts.** There is no equality-only fast path and no "already feasible" skip:
  every level costs one QP, and the least-norm step is one more QP.

The cascade (3.11–3.15 in its plain, full-space form). For level ``i``::

    min_{x, w_i}  ||w_i||^2
    s.t.          l_i <= A_i x - w_i <= u_i
                  l_j <= A_j x - w_j* <= u_j     for every higher level j

with ``w_j*`` fixed at level ``j``'s optimal slack. The optimal slack of a level is unique
(strictly convex in ``w``), so the second line is *exactly* the optimal set of level ``j``:
an ``x`` of the previous optimal set is optimal for ``j`` iff its violation vector equals
``w_j*``. Infinite bounds drop that side of a row.

Numerics (documented, not hidden):

* ``w_j*`` is taken as the signed violation ``A_j x_j - clip(A_j x_j, l_j, u_j)`` at the
  level-``j`` optimum ``x_j``, so ``x_j`` satisfies the fixed band exactly.
* The fixed band of level ``j`` is widened by ``band_tol * (1 + |A_j x_j|)`` on each side
  (``1e-10`` first, see ``LADDER``), and further, if needed, to contain every later level's
  optimum (an interior-point answer meets the constraints only to solver tolerance), so
  each QP of the cascade is feasible by construction. Without it, two frozen rows that are
  linearly dependent but whose
  computed targets differ in the last digits would make the next QP infeasible. This
  perturbs residuals of lower levels by ``O(band_tol)``, far below the test tolerances.
"""

from __future__ import annotations

from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

from forcectl.solvers.problem import HierarchicalProblem, Level, Matrix, Vector

_ACCEPTED = {"Solved", "AlmostSolved"}


class ReferenceFailure(RuntimeError):
    """Clarabel did not solve one of the cascade's QPs."""


@dataclass(frozen=True)
class ReferenceSolution:
    x: Vector
    """The least-norm lexicographic optimum."""
    residuals: Vector
    """``problem.residuals(x)``: norm of each level's violation at ``x``, row units."""
    level_optima: Vector
    """Norm of each level's optimal slack, measured when that level was solved."""
    settings: tuple[float, float]
    """The ``(tol, band_tol)`` of ``LADDER`` that solved it."""
    max_widen: float
    """Largest widening of any frozen band, row units (``band_tol`` scale unless covering)."""


def _settings(tol: float) -> clarabel.DefaultSettings:
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.tol_gap_abs = tol
    s.tol_gap_rel = tol
    s.tol_feas = tol
    s.tol_ktratio = 1e-9
    s.max_iter = 400
    return s


class _Constraints:
    """Rows of ``A z + s = b, s in K`` for Clarabel, zero-cone rows kept apart."""

    def __init__(self, dim: int) -> None:
        self.dim = dim
        self.eq_rows: list[Vector] = []
        self.eq_rhs: list[float] = []
        self.in_rows: list[Vector] = []
        self.in_rhs: list[float] = []

    def band(self, row: Vector, lo: float, hi: float) -> None:
        """``lo <= row . z <= hi``; an infinite side is dropped, ``lo == hi`` is an equality."""
        if np.isfinite(lo) and lo == hi:
            self.eq_rows.append(row)
            self.eq_rhs.append(lo)
            return
        if np.isfinite(hi):
            self.in_rows.append(row)
            self.in_rhs.append(hi)
        if np.isfinite(lo):
            self.in_rows.append(-row)
            self.in_rhs.append(-lo)

    def assemble(self) -> tuple[sp.csc_matrix, Vector, list[object]]:
        rows = self.eq_rows + self.in_rows
        rhs = self.eq_rhs + self.in_rhs
        A = np.array(rows) if rows else np.zeros((0, self.dim))
        cones: list[object] = []
        if self.eq_rows:
            cones.append(clarabel.ZeroConeT(len(self.eq_rows)))
        if self.in_rows:
            cones.append(clarabel.NonnegativeConeT(len(self.in_rows)))
        return sp.csc_matrix(A), np.array(rhs, dtype=float), cones


def _solve_qp(P_diag: Vector, cons: _Constraints, tol: float, what: str) -> Vector:
    P = sp.csc_matrix(sp.diags(P_diag))
    q = np.zeros(cons.dim)
    A, b, cones = cons.assemble()
    if not cones:
        # Unconstrained with P = diag(P_diag) >= 0 and q = 0: z = 0 is optimal (and least norm).
        return np.zeros(cons.dim)
    solver = clarabel.DefaultSolver(P, q, A, b, cones, _settings(tol))
    result = solver.solve()
    status = str(result.status)
    if status not in _ACCEPTED:
        raise ReferenceFailure(f"Clarabel: {status} while solving {what}")
    return np.asarray(result.x, dtype=float)


def _signed_violation(level: Level, x: Vector) -> Vector:
    y = level.A @ x
    return y - np.clip(y, level.lower, level.upper)


class _Frozen:
    """Level ``j``'s optimal set as bands ``l_j + w_j* - widen <= A_j x <= u_j + w_j* + widen``."""

    def __init__(self, level: Level, x_j: Vector, band_tol: float) -> None:
        self.level = level
        y = level.A @ x_j
        self.w_star = _signed_violation(level, x_j)
        self.widen = band_tol * (1.0 + np.abs(y))
        self._lo = level.lower + self.w_star  # ±inf sides stay infinite
        self._hi = level.upper + self.w_star

    @property
    def lo(self) -> Vector:
        return self._lo - self.widen

    @property
    def hi(self) -> Vector:
        return self._hi + self.widen

    def cover(self, x: Vector) -> None:
        """Widen rows that ``x`` (a later level's optimum) misses, so it stays feasible."""
        y = self.level.A @ x
        excess = np.maximum(self.lo - y, 0.0) + np.maximum(y - self.hi, 0.0)
        self.widen = self.widen + 2.0 * excess

    def add_to(self, cons: _Constraints) -> None:
        lo, hi = self.lo, self.hi
        for k in range(self.level.n_rows):
            row = np.zeros(cons.dim)
            row[: self.level.A.shape[1]] = self.level.A[k]
            # Equality rows become thin bands too, so dependent frozen rows stay consistent.
            cons.band(row, lo[k], hi[k])


LADDER: tuple[tuple[float, float], ...] = (
    (1e-11, 1e-10),
    (1e-10, 1e-10),
    (1e-10, 1e-9),
    (1e-9, 1e-8),
)
"""``(Clarabel tolerance, band_tol)`` pairs tried in turn until the whole cascade solves."""


def reference_solve(problem: HierarchicalProblem) -> ReferenceSolution:
    """The lexicographic least-norm optimum of ``problem`` by a full-space Clarabel cascade.

    Tries the settings of ``LADDER`` from the tightest; a Clarabel failure (it reports
    ``NumericalError`` on some thin-band problems at the tightest tolerance) moves to the next.
    """
    failures = []
    for tol, band_tol in LADDER:
        try:
            return _cascade(problem, tol, band_tol)
        except ReferenceFailure as exc:
            failures.append(f"tol={tol:g}, band_tol={band_tol:g}: {exc}")
    raise ReferenceFailure("; ".join(failures))


def _cascade(problem: HierarchicalProblem, tol: float, band_tol: float) -> ReferenceSolution:
    n = problem.n_variables
    frozen: list[_Frozen] = []
    optima = []
    for i, level in enumerate(problem.levels):
        m = level.n_rows
        if m == 0:
            optima.append(0.0)
            continue
        cons = _Constraints(n + m)
        for k in range(m):
            row = np.zeros(n + m)
            row[:n] = level.A[k]
            row[n + k] = -1.0
            cons.band(row, level.lower[k], level.upper[k])
        for f in frozen:
            f.add_to(cons)
        z = _solve_qp(np.concatenate([np.zeros(n), np.ones(m)]), cons, tol, f"level {i}")
        x_i = z[:n]
        # Interior-point answers meet the higher bands only to solver tolerance: widen those
        # bands to take x_i in, so the next QP is feasible by construction.
        for f in frozen:
            f.cover(x_i)
        new = _Frozen(level, x_i, band_tol)
        optima.append(float(np.linalg.norm(new.w_star)))
        frozen.append(new)
    cons = _Constraints(n)
    for f in frozen:
        f.add_to(cons)
    x = _solve_qp(np.ones(n), cons, tol, "the least-norm step")
    max_widen = max((float(np.max(f.widen)) for f in frozen if f.widen.size), default=0.0)
    return ReferenceSolution(
        x=x,
        residuals=problem.residuals(x),
        level_optima=np.array(optima),
        settings=(tol, band_tol),
        max_widen=max_widen,
    )


# --- closed forms used to check the reference (and the backends) -------------------------


def _pinv_abs(M: Matrix, atol: float) -> Matrix:
    """Pseudo-inverse keeping singular values above an *absolute* threshold."""
    if M.size == 0:
        return np.zeros((M.shape[1], M.shape[0]))
    U, s, Vt = np.linalg.svd(M, full_matrices=False)
    keep = s > atol
    return (Vt[keep].T / s[keep]) @ U[:, keep].T


def nested_pinv_solution(levels: list[tuple[Matrix, Vector]], n: int) -> Vector:
    """Least-norm strict-priority solution of an equality-only stack (closed form).

    ``x_k = x_{k-1} + (A_k N_{k-1})^+ (b_k - A_k x_{k-1})``,
    ``N_k = N_{k-1} - (A_k N_{k-1})^+ (A_k N_{k-1})`` with ``x_0 = 0, N_0 = I``
    (Siciliano–Slotine). Singular values below ``1e-9 * max(1, ||A_k||)`` count as zero,
    relative to the *unprojected* level so that a level lying wholly in fixed directions
    projects to (numerical) zero and is left alone.
    """
    x = np.zeros(n)
    N = np.eye(n)
    for A, b in levels:
        if A.shape[0] == 0:
            continue
        atol = 1e-9 * max(1.0, float(np.linalg.norm(A, 2)))
        AN = A @ N
        pinv = _pinv_abs(AN, atol)
        x = x + pinv @ (b - A @ x)
        N = N - pinv @ AN
    return x


def assert_same_hierarchy(got: Vector, expected: Vector, tol: float, context: str = "") -> None:
    """Lexicographic comparison of per-level residual norms, highest priority first.

    At the first level where they differ by more than ``tol``: ``got`` worse means the
    backend broke priority or optimality; ``got`` better means the expected values were not
    optimal (reference broken) or the backend bought it by a difference at a higher level
    (already excluded, since the walk stops at the first difference).
    """
    for k, (g, e) in enumerate(zip(got, expected, strict=True)):
        if g > e + tol:
            raise AssertionError(
                f"{context}level {k}: residual {g:.3e} worse than reference {e:.3e} "
                f"(all higher levels equal within {tol:g}); got {got}, expected {expected}"
            )
        if g < e - tol:
            raise AssertionError(
                f"{context}level {k}: residual {g:.3e} *better* than reference {e:.3e} "
                f"with higher levels equal: reference not optimal? got {got}, "
                f"expected {expected}"
            )
