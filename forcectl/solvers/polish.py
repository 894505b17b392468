"""Active-set polishing of a QP solution: from an approximate answer to an exact, verified one.

For ``min ½ yᵀHy + gᵀy  s.t.  lo <= C y <= hi`` (H positive semi-definite), start from an
iterative solver's nearly optimal, nearly feasible point and run a primal active-set
method (Nocedal & Wright, Alg. 16.3): equality-constrained steps on a working set of rows
held at a bound, a ratio test that stops at the first row the step would cross (and adds
it), and release of the row whose multiplier has the wrong sign. The answer is accepted
only if it passes the optimality conditions (primal feasibility, stationarity, multiplier
signs); ``None`` otherwise, and the caller decides.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from forcectl.solvers.linalg import independent_rows, null_space
from forcectl.solvers.problem import Matrix, Vector

_TOL = 1e-9
_KKT_TOL = 1e-8
"""Optimality conditions met this well by the solver's own answer need no polish (the
level slack is then exact far below the 1e-6 freezing threshold)."""
_MAX_ITER = 100
_STEP_TOL = 1e-9
"""A step this small (relative) is the numerical zero of the KKT solve: check optimality."""


class QP(NamedTuple):
    """``min ½ yᵀHy + gᵀy  s.t.  lo <= C y <= hi`` (H positive semi-definite)."""

    H: Matrix
    g: Vector
    C: Matrix
    lo: Vector
    hi: Vector


def _kkt_step(H: Matrix, g: Vector, Cw: Matrix, y: Vector) -> tuple[Vector, Vector]:
    """Step p and multipliers of ``min q(y + p)`` s.t. ``Cw p = 0``, from the full KKT system."""
    n = H.shape[0]
    k = Cw.shape[0]
    K = np.zeros((n + k, n + k))
    K[:n, :n] = H
    K[:n, n:] = Cw.T
    K[n:, :n] = Cw
    rhs = np.concatenate([-(H @ y + g), np.zeros(k)])
    sol = np.linalg.lstsq(K, rhs, rcond=1e-10)[0]
    return sol[:n], sol[n:]


def _null_space_step(H: Matrix, g: Vector, Cw: Matrix, y: Vector) -> tuple[Vector, Vector]:
    """Step p and multipliers of ``min q(y + p)`` s.t. ``Cw p = 0``, by the null-space method.

    ``p = N q`` with ``N`` an orthonormal basis of ``null(Cw)`` and the reduced Hessian
    ``Nᵀ H N`` solved in the least-squares sense (flat directions get no step); then
    ``Cwᵀ λ = −(H (y + p) + g)`` in the least-squares sense.
    """
    N = null_space(Cw) if Cw.shape[0] else np.eye(H.shape[0])
    grad = H @ y + g
    if N.shape[1]:
        q = np.linalg.lstsq(N.T @ H @ N, -(N.T @ grad), rcond=1e-12)[0]
        p = N @ q
    else:
        p = np.zeros(H.shape[0])
    grad_next = H @ (y + p) + g
    lam = np.linalg.lstsq(Cw.T, -grad_next, rcond=None)[0] if Cw.shape[0] else np.zeros(0)
    return np.asarray(p, dtype=float), np.asarray(lam, dtype=float)


def polish(qp: QP, y: Vector, z: Vector, feasible: Vector | None = None) -> Vector | None:
    """An exact optimum of ``qp`` near ``y`` (``z``: the solver's multipliers of C y), or None.

    Two numerically different solves of the equality-constrained steps are tried (the
    null-space method, then the full KKT system); the first answer that verifies wins.
    ``feasible``, a point known to meet every row, is the start of last resort when the
    solver's answer is not feasible enough to start from.
    """
    if _kkt_holds(qp, y, z):
        return y
    starts = [(y, z)] if feasible is None else [(y, z), (feasible, np.zeros_like(z))]
    for y0, z0 in starts:
        for step in (_null_space_step, _kkt_step):
            out = _active_set(qp, y0, z0, step)
            if out is not None:
                return out
    return None


def _active_set(
    qp: QP,
    y: Vector,
    z: Vector,
    step: Callable[[Matrix, Vector, Matrix, Vector], tuple[Vector, Vector]],
) -> Vector | None:
    H, g, C, lo, hi = qp
    m = C.shape[0]
    eq = lo == hi
    Cy = C @ y
    tol = 1e-7 * (1.0 + np.abs(Cy))
    if (Cy < lo - tol).any() or (Cy > hi + tol).any():
        return None  # not a usable starting point
    # snap the start onto the bounds it sits on: the working set, sides from the position
    at_hi = np.isfinite(hi) & (np.abs(hi - Cy) <= tol)
    at_lo = np.isfinite(lo) & (np.abs(Cy - lo) <= tol) & ~at_hi
    working = eq | at_hi | at_lo
    upper = eq | at_hi
    z_scale = 1e-9 * (1.0 + np.abs(z).max(initial=0.0))
    # rows at a bound with a clearly zero multiplier start outside the working set
    if z.any():
        working &= eq | (np.abs(z) > z_scale) | ~np.isfinite(z)
    # a degenerate point (more rows on bounds than it has dimensions) gives non-unique
    # multipliers: keep a linearly independent working set, equalities first
    order = np.concatenate([np.flatnonzero(working & eq), np.flatnonzero(working & ~eq)])
    working = np.zeros_like(working)
    working[order[independent_rows(C[order])]] = True
    y = _project(y, C, np.where(upper, hi, lo), working)
    for _ in range(_MAX_ITER):
        Cw = C[working]
        p, lam = step(H, g, Cw, y)
        if np.linalg.norm(p) <= _STEP_TOL * (1.0 + np.linalg.norm(y)):
            lam_full = np.zeros(m)
            lam_full[working] = lam
            lam_tol = _TOL * (1.0 + np.abs(lam).max(initial=0.0))
            wrong = working & ~eq & np.where(upper, lam_full < -lam_tol, lam_full > lam_tol)
            if not wrong.any():
                return y if _optimal(qp, y, lam, working) else None
            working[int(np.argmax(np.where(wrong, np.abs(lam_full), -1.0)))] = False
            continue
        # ratio test over the rows outside the working set
        Cp = C @ p
        Cy = C @ y
        with np.errstate(divide="ignore", invalid="ignore"):
            to_hi = np.where(~working & (Cp > 1e-14) & np.isfinite(hi), (hi - Cy) / Cp, np.inf)
            to_lo = np.where(~working & (Cp < -1e-14) & np.isfinite(lo), (lo - Cy) / Cp, np.inf)
        steps = np.minimum(to_hi, to_lo)
        i = int(np.argmin(steps))
        alpha = min(1.0, max(float(steps[i]), 0.0))
        y = y + alpha * p
        if alpha < 1.0:
            working[i] = True
            upper[i] = bool(to_hi[i] <= to_lo[i])
    return None


def _feasible_and_stationary(qp: QP, y: Vector, Ct_lam: Vector, tol: float) -> bool:
    """``lo <= C y <= hi`` and ``H y + g + Cᵀλ = 0``, both to a relative ``tol``."""
    H, g, C, lo, hi = qp
    Cy = C @ y
    band = tol * (1.0 + np.abs(Cy))
    if (Cy < lo - band).any() or (Cy > hi + band).any():
        return False
    grad = H @ y + g
    scale = 1.0 + max(np.abs(grad).max(initial=0.0), np.abs(Ct_lam).max(initial=0.0))
    return bool(np.abs(grad + Ct_lam).max(initial=0.0) <= tol * scale)


def _kkt_holds(qp: QP, y: Vector, z: Vector) -> bool:
    """The optimality conditions at ``(y, z)`` as given: nothing to polish."""
    _, _, C, lo, hi = qp
    if not _feasible_and_stationary(qp, y, C.T @ z, _KKT_TOL):
        return False
    # complementarity: a multiplier only on a bound the row sits on
    Cy = C @ y
    band = _KKT_TOL * (1.0 + np.abs(Cy))
    z_tol = _KKT_TOL * (1.0 + np.abs(z).max(initial=0.0))
    on_hi = np.abs(hi - Cy) <= band
    on_lo = np.abs(Cy - lo) <= band
    return bool((((z <= z_tol) | on_hi) & ((z >= -z_tol) | on_lo)).all())


def _project(y: Vector, C: Matrix, bound: Vector, working: np.ndarray) -> Vector:
    """Least correction of ``y`` that puts the working rows exactly on their bounds."""
    if not working.any():
        return y
    Cw = C[working]
    r = bound[working] - Cw @ y
    return y + np.linalg.lstsq(Cw, r, rcond=1e-10)[0]


def _optimal(qp: QP, y: Vector, lam: Vector, working: np.ndarray) -> bool:
    """Primal feasibility and stationarity to tolerance (signs were checked by the caller)."""
    return _feasible_and_stationary(qp, y, qp.C[working].T @ lam, 10 * _TOL)
