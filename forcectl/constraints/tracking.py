"""Reference tracking in one level with √Q row weights (7.13–7.14), for paths and joint moves."""

from __future__ import annotations

from typing import Literal

import numpy as np

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    ContextError,
    CycleContext,
    Needs,
    RowBlock,
    identity,
    register,
    require_path,
)
from forcectl.spec.base import Positive

_ONE = np.ones((1, 1))
"""The map of the path's s̈ onto itself, for the tracking rows' ``A``."""


class JointReferenceSpec(ConstraintSpec):
    """Track the joint-space trajectory generator's next state (joint moves), as (7.14)."""

    type: Literal["joint_reference"] = "joint_reference"
    qp: Positive = 0.01
    """Qp: weight of the position rows, squared (7.14) [dimensionless]."""
    qv: Positive = 1.0
    """Qv: weight of the velocity rows, squared (7.14) [dimensionless]."""


class PathTrackingSpec(ConstraintSpec):
    """Track the planner's next ``s`` and ``sd`` with weights sqrt(Qp), sqrt(Qv) (7.13–7.14)."""

    type: Literal["path_tracking"] = "path_tracking"
    qp: Positive = 0.01
    """Qp: weight of the s row, squared (7.14); 0.01 in the experiments [dimensionless]."""
    qv: Positive = 1.0
    """Qv: weight of the ṡ row, squared (7.14); 1 in the experiments [dimensionless]."""


class _Tracking(Constraint):
    """``√Qv ẋ[k+1] = √Qv ẋ_ref`` and ``√Qp x[k+1] = √Qp x_ref`` with x[k+1] from (4.34–4.35)."""

    def __init__(self, qp: float, qv: float) -> None:
        if not (qp > 0 and qv > 0):
            raise ValueError(f"{type(self).__name__}: qp and qv must be positive, got {qp}, {qv}")
        self.wp = float(np.sqrt(qp))
        self.wv = float(np.sqrt(qv))

    def _write(
        self,
        out: RowBlock,
        Ts: float,
        columns: slice,
        A: np.ndarray,
        x: np.ndarray | float,
        xd: np.ndarray | float,
        x_ref: np.ndarray | float,
        xd_ref: np.ndarray | float,
    ) -> None:
        """The velocity rows, then the position rows, of ``ẍ = A u[columns]``."""
        # ẋ[k+1] = ẋ + Ts ẍ ;  x[k+1] = x + Ts ẋ + Ts²/2 ẍ
        k = A.shape[0]
        out.A[:k, columns] = self.wv * Ts * A
        out.A[k:, columns] = self.wp * 0.5 * Ts**2 * A
        out.lower[:k] = self.wv * (xd_ref - xd)
        out.lower[k:] = self.wp * (x_ref - x - Ts * xd)
        out.upper[:] = out.lower


@register
class PathTracking(_Tracking):
    """Track the planner's s[k+1], ṡ[k+1] (7.14); ``qp = Qp``, ``qv = Qv``."""

    name = "path_tracking"
    Spec = PathTrackingSpec
    needs = frozenset({Needs.PATH})
    follows_planner = True

    def row_count(self, ctx: CycleContext) -> int:
        return 2

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        path = require_path(ctx, self.name)
        n = ctx.n_joints  # s̈ of the first path
        self._write(out, ctx.Ts, slice(n, n + 1), _ONE, path.s, path.sd, path.s_ref, path.sd_ref)


@register
class JointReference(_Tracking):
    """Track the joint-space planner's q[k+1], q̇[k+1] for every active joint (joint moves)."""

    name = "joint_reference"
    Spec = JointReferenceSpec
    needs = frozenset({Needs.JOINT_TARGET})

    def row_count(self, ctx: CycleContext) -> int:
        return 2 * ctx.n_joints

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        target = ctx.joint_target
        if target is None:
            raise ContextError("joint_reference needs a joint move")
        n = ctx.n_joints
        self._write(
            out, ctx.Ts, slice(0, n), identity(n), ctx.q, ctx.qd, target.q_ref, target.qd_ref
        )
