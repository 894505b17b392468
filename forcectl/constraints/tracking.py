"""Reference tracking in one level with √Q row weights (7.13–7.14), for paths and joint moves."""

from __future__ import annotations

from typing import Literal

import numpy as np

from forcectl._kernels import RowProgram, TrackingParams
from forcectl.constraints.base import (
    ConstraintSpec,
    ContextError,
    CycleContext,
    Needs,
    register,
    require_path,
)
from forcectl.constraints.compiled import CompiledRows, Param
from forcectl.spec.base import Positive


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


class _Tracking(CompiledRows):
    """``√Qv ẋ[k+1] = √Qv ẋ_ref`` and ``√Qp x[k+1] = √Qp x_ref`` with x[k+1] from (4.34–4.35).

    The row weights ``wp = √Qp``, ``wv = √Qv`` live in a ``TrackingParams`` that the rows'
    kernel reads every cycle (``compiled.Param``)."""

    params: TrackingParams
    wp = Param(positive=True)
    wv = Param(positive=True)

    def __init__(self, qp: float, qv: float) -> None:
        if not (qp > 0 and qv > 0):
            raise ValueError(f"{type(self).__name__}: qp and qv must be positive, got {qp}, {qv}")
        self.params = TrackingParams()
        self.wp = float(np.sqrt(qp))
        self.wv = float(np.sqrt(qv))


@register
class PathTracking(_Tracking):
    """Track the planner's s[k+1], ṡ[k+1] (7.14); ``qp = Qp``, ``qv = Qv``."""

    name = "path_tracking"
    Spec = PathTrackingSpec
    needs = frozenset({Needs.PATH})
    follows_planner = True

    def row_count(self, ctx: CycleContext) -> int:
        return 2

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        require_path(ctx, self.name)
        program.add_path_tracking(row, self.params)  # on s̈ of the first path


@register
class JointReference(_Tracking):
    """Track the joint-space planner's q[k+1], q̇[k+1] for every active joint (joint moves)."""

    name = "joint_reference"
    Spec = JointReferenceSpec
    needs = frozenset({Needs.JOINT_TARGET})

    def row_count(self, ctx: CycleContext) -> int:
        return 2 * ctx.n_joints

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        if ctx.joint_target is None:
            raise ContextError("joint_reference needs a joint move")
        program.add_joint_tracking(row, ctx.n_joints, self.params)
