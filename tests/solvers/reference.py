"""An exact, slow, independent reference for the strict-priority HQP semantics.

The semantics (see ``forcectl.solvers.hqp_proxsuite``): level ``i`` minimises the squared
norm of its rows' violations of ``lower <= A x <= upper`` (row units, no normalisation)
over the solutions optimal for all higher levels; among the solutions optimal for every
level, the least-norm ``x``.

Why this is an independent check of ``hqp-proxsuite``:

* **Different formulation.** Every level is a QP over the *full* variable space
  ``(x, w_i)``; the higher levels enter as explicit constraints on ``x``, not through a
  basis of their null space. There is no null-space basis, no SVD, no rank decision and
  no "frozen vs kept" classification of rows anywhere in this module.
* **Different solver.** The QPs are solved by Clarabel, an interior-point method, instead
  of ProxSuite's proximal augmented Lagrangian.
* **No shortcuts.** There is no equality-only fast path and no "already feasible" skip:
  every non-empty level costs one QP, and the least-norm step is one more QP.

The cascade (3.11–3.15 in its plain, full-space form). For level ``i``::

    min_{x, w_i}  ||w_i||^2
    s.t.          l_i <= A_i x - w_i <= u_i
                  l_j <= A_j x - w_j* <= u_j     for every higher level j

with ``w_j*`` fixed at level ``j``'s optimal slack. The optimal slack of a level is unique
(the objective is strictly convex in ``w``), so the second line is *exactly* the optimal
set of level ``j``: an ``x`` of the previous optimal set is optimal for ``j`` iff its
violation vector equals ``w_j*``. Infinite bounds drop that side of a row. Finally
``min ||x||^2`` over all the levels' optimal sets.

Numerics (documented, not hidden):

* ``w_j*`` is taken as the signed violation ``A_j x_j - clip(A_j x_j, l_j, u_j)`` at the
  level-``j`` optimum ``x_j``, so ``x_j`` satisfies its own fixed band exactly.
* The fixed band of level ``j`` is widened by ``band_tol * (1 + |A_j x_j|)`` on each side
  (``1e-10`` first, see ``LADDER``), and further, if needed, to contain every later level's
  optimum (an interior-point answer meets constraints only to solver tolerance), so each
  QP of the cascade is feasible by construction. Without the widening, two frozen rows that
  are linearly dependent but whose computed targets differ in the last digits would make
  the next QP infeasible. This perturbs lower levels by ``O(band_tol)``.
* A QP that Clarabel reports ``AlmostSolved`` is solved once more without Clarabel's
  equilibration, and the answer of the lower objective is kept: on thin bands the
  equilibrated solve can stop orders of magnitude short of the optimum.
* Every problem is solved twice, at two different settings; their difference is reported
  as the reference's uncertainty. On the random problems of ``problems.py`` the reference
  agrees with a high-accuracy solve to ~1e-9 typically and ~5e-6 (row units) at worst.
"""

from __future__ import annotations

from dataclasses import dataclass

import clarabel
import numpy as np
import scipy.sparse as sp

from forcectl.solvers.problem import HierarchicalProblem, Level, Matrix, Vector

_ACCEPTED = {"Solved", "AlmostSolved"}

LADDER: tuple[tuple[float, float], ...] = (
    (1e-11, 1e-10),
    (1e-10, 1e-10),
    (1e-10, 1e-9),
    (1e-9, 1e-8),
)
"""``(Clarabel tolerance, band_tol)`` pairs tried in turn until the whole cascade solves."""

CHECK_LADDER: tuple[tuple[float, float], ...] = ((1e-10, 1e-8), (1e-9, 1e-8), (1e-9, 1e-7))
"""Settings of the second, cross-checking cascade (a 100x wider band than the first)."""


class ReferenceFailure(RuntimeError):
    """Clarabel did not solve one of the cascade's QPs at any of the settings tried."""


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
    """Largest widening of any frozen band, row units."""
    residual_uncertainty: Vector
    """Per level, ``|residuals - residuals'|`` against the cross-checking cascade
    (``CHECK_LADDER``): an a-posteriori estimate of the reference's own error."""
    x_uncertainty: float
    """``||x - x'||`` against the cross-checking cascade."""


@dataclass(frozen=True)
class _CascadeResult:
    x: Vector
    level_optima: Vector
    settings: tuple[float, float]
    max_widen: float


# --- Clarabel plumbing -------------------------------------------------------------------


def _settings(tol: float, equilibrate: bool = True) -> clarabel.DefaultSettings:
    s = clarabel.DefaultSettings()
    s.verbose = False
    s.equilibrate_enable = equilibrate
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
    """``argmin ½ zᵀ diag(P_diag) z`` subject to ``cons``."""
    A, b, cones = cons.assemble()
    if not cones:
        # Unconstrained, P >= 0 diagonal and no linear term: z = 0 is optimal.
        return np.zeros(cons.dim)
    P = sp.csc_matrix(sp.diags(P_diag))
    solver = clarabel.DefaultSolver(P, np.zeros(cons.dim), A, b, cones, _settings(tol))
    result = solver.solve()
    status = str(result.status)
    if status == "AlmostSolved":
        # stopped short, as it does on thin frozen bands (a recorded retract cycle: level
        # 3 left at 1.9e-4 where 0 is reachable); the same QP without the equilibration,
        # and the lower of the two objectives
        again = clarabel.DefaultSolver(
            P, np.zeros(cons.dim), A, b, cones, _settings(tol, equilibrate=False)
        ).solve()
        if str(again.status) in _ACCEPTED and again.obj_val < result.obj_val:
            result, status = again, str(again.status)
    if status not in _ACCEPTED:
        raise ReferenceFailure(f"Clarabel: {status} while solving {what}")
    return np.asarray(result.x, dtype=float)


# --- the cascade -------------------------------------------------------------------------


def _signed_violation(level: Level, x: Vector) -> Vector:
    y = level.A @ x
    return y - np.clip(y, level.lower, level.upper)


class _Frozen:
    """Level ``j``'s optimal set: ``l_j + w_j* - widen <= A_j x <= u_j + w_j* + widen``."""

    def __init__(self, level: Level, x_j: Vector, band_tol: float) -> None:
        self.level = level
        self.w_star = _signed_violation(level, x_j)
        self.widen = band_tol * (1.0 + np.abs(level.A @ x_j))
        self._lo = level.lower + self.w_star  # ±inf sides stay infinite
        self._hi = level.upper + self.w_star

    @property
    def lo(self) -> Vector:
        return self._lo - self.widen

    @property
    def hi(self) -> Vector:
        return self._hi + self.widen

    def cover(self, x: Vector) -> None:
        """Widen the rows that ``x`` (a later level's optimum) misses, so it stays feasible."""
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


def _cascade(problem: HierarchicalProblem, tol: float, band_tol: float) -> _CascadeResult:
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
        for f in frozen:
            f.cover(x_i)
        new = _Frozen(level, x_i, band_tol)
        optima.append(float(np.linalg.norm(new.w_star)))
        frozen.append(new)
    cons = _Constraints(n)
    for f in frozen:
        f.add_to(cons)
    x = _solve_qp(np.ones(n), cons, tol, "the least-norm step")
    max_widen = max((float(np.max(f.widen)) for f in frozen), default=0.0)
    return _CascadeResult(x, np.array(optima), (tol, band_tol), max_widen)


def _first_that_solves(
    problem: HierarchicalProblem, ladder: tuple[tuple[float, float], ...]
) -> _CascadeResult:
    failures = []
    for tol, band_tol in ladder:
        try:
            return _cascade(problem, tol, band_tol)
        except ReferenceFailure as exc:
            failures.append(f"tol={tol:g}, band_tol={band_tol:g}: {exc}")
    raise ReferenceFailure("; ".join(failures))


def reference_solve(problem: HierarchicalProblem) -> ReferenceSolution:
    """The lexicographic least-norm optimum of ``problem`` by a full-space Clarabel cascade.

    The cascade runs at the first settings of ``LADDER`` that solve every QP (Clarabel
    reports ``NumericalError``/``PrimalInfeasible`` on a few thin-band problems at the
    tightest ones), then once more at ``CHECK_LADDER`` settings; the difference between the
    two is returned as the reference's uncertainty, so that a test can widen its tolerance
    on the rare ill-conditioned problem instead of blaming a backend for the reference's
    own error.
    """
    main = _first_that_solves(problem, LADDER)
    check = _first_that_solves(problem, CHECK_LADDER)
    residuals = problem.residuals(main.x)
    return ReferenceSolution(
        x=main.x,
        residuals=residuals,
        level_optima=main.level_optima,
        settings=main.settings,
        max_widen=main.max_widen,
        residual_uncertainty=np.abs(residuals - problem.residuals(check.x)),
        x_uncertainty=float(np.linalg.norm(main.x - check.x)),
    )


# --- comparing a backend with the reference ----------------------------------------------

RES_RTOL = 1e-6
"""Per-level residual tolerance ``RES_RTOL * (1 + residual)`` (row units) ..."""
X_RTOL = 1e-5
"""... and ``X_RTOL * (1 + ||x||)`` on ``x``; both plus 10x the reference's uncertainty."""


def assert_same_hierarchy(
    got: Vector, expected: Vector, tol: Vector | float, context: str = ""
) -> None:
    """Lexicographic comparison of per-level residual norms, highest priority first.

    At the first level where they differ by more than ``tol``: ``got`` worse means the
    backend broke priority or optimality; ``got`` better, with every higher level equal,
    means the expected values were not optimal (or the backend is not feasible for the
    higher levels' optimal sets in some way the residual norms do not show).
    """
    tols = np.broadcast_to(np.asarray(tol, dtype=float), np.shape(expected))
    for k, (g, e, t) in enumerate(zip(got, expected, tols, strict=True)):
        if g > e + t:
            raise AssertionError(
                f"{context}level {k}: residual {g:.9g} worse than expected {e:.9g} by "
                f"{g - e:.2e} > tol {t:.1e} (higher levels equal within tolerance)\n"
                f"  got      {np.array2string(np.asarray(got), precision=9)}\n"
                f"  expected {np.array2string(np.asarray(expected), precision=9)}"
            )
        if g < e - t:
            raise AssertionError(
                f"{context}level {k}: residual {g:.9g} *better* than expected {e:.9g} by "
                f"{e - g:.2e} > tol {t:.1e} with every higher level equal: the expected "
                f"values are not the optimum, or a higher level's optimal set was left\n"
                f"  got      {np.array2string(np.asarray(got), precision=9)}\n"
                f"  expected {np.array2string(np.asarray(expected), precision=9)}"
            )


def assert_matches_reference(
    problem: HierarchicalProblem, x: Vector, ref: ReferenceSolution, context: str = ""
) -> None:
    """``x`` has the reference's per-level residuals (lexicographically) and is close to it."""
    res_tol = RES_RTOL * (1.0 + ref.residuals) + 10.0 * ref.residual_uncertainty
    assert_same_hierarchy(problem.residuals(x), ref.residuals, res_tol, context)
    x_tol = X_RTOL * (1.0 + float(np.linalg.norm(ref.x))) + 10.0 * ref.x_uncertainty
    dx = float(np.linalg.norm(x - ref.x))
    assert dx <= x_tol, (
        f"{context}residuals match but ||x - x_ref|| = {dx:.2e} > tol {x_tol:.1e} "
        f"(not the least-norm point of the optimal set?)\n"
        f"  x     {np.array2string(x, precision=9)}\n"
        f"  x_ref {np.array2string(ref.x, precision=9)}\n"
        f"  ||x|| = {np.linalg.norm(x):.9g}, ||x_ref|| = {np.linalg.norm(ref.x):.9g}"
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
    relative to the *unprojected* level, so that a level lying wholly in directions fixed
    above projects to (numerical) zero and is left alone.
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


def weighted_lstsq_under_equalities(
    C: Matrix, d: Vector, A: Matrix, b: Vector, q: Vector
) -> Vector:
    """``argmin sum_k q_k (A_k x - b_k)^2`` s.t. ``C x = d`` via the KKT system (unique case)."""
    n, p = A.shape[1], C.shape[0]
    K = np.block([[A.T @ (q[:, None] * A), C.T], [C, np.zeros((p, p))]])
    rhs = np.concatenate([A.T @ (q * b), d])
    return np.linalg.solve(K, rhs)[:n]
