"""Tool linear velocity and acceleration limits per task-frame axis (4.57–4.58, 4.65–4.66)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Needs,
    RowBlock,
    register,
    require_path,
)
from forcectl.spec.base import Positive


class CartesianLimitsSpec(ConstraintSpec):
    """Tool linear velocity and acceleration limits per axis of the path frame (4.65–4.66)."""

    type: Literal["cartesian_limits"] = "cartesian_limits"
    v_max: Positive = 0.25
    """[m/s]"""
    a_max: Positive = 2.0
    """[m/s²]"""


@register
class CartesianLimits(Constraint):
    """``max(lb1, lb2) <= J qdd <= min(ub1, ub2)`` on the tool's linear motion (4.69)."""

    name = "cartesian_limits"
    Spec = CartesianLimitsSpec
    needs = frozenset({Needs.PATH})

    def __init__(self, v_max: float, a_max: float) -> None:
        if not (v_max > 0 and a_max > 0):
            raise ValueError(
                f"CartesianLimits: v_max and a_max must be positive, got {v_max}, {a_max}"
            )
        self.v_max = v_max
        self.a_max = a_max

    def row_count(self, ctx: CycleContext) -> int:
        return 3

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        require_path(ctx, self.name)
        tool = ctx.tool
        assert tool is not None
        J = tool.J[:3]
        xd = tool.xd[:3]
        bias = tool.bias[:3]
        Ts = ctx.Ts
        lb1 = (-self.v_max - xd - Ts * bias) / Ts  # (4.65)
        ub1 = (self.v_max - xd - Ts * bias) / Ts
        lb2 = -self.a_max - bias  # (4.66)
        ub2 = self.a_max - bias
        lo = np.maximum(lb1, lb2)  # (4.69)
        hi = np.minimum(ub1, ub2)
        # |ẋ| already so far above ẋ_max that one cycle at ẍ_max cannot bring it back:
        # decelerate as hard as allowed (the acceleration band), as JointLimits does
        empty = lo > hi
        if empty.any():
            brake = np.where(xd > 0.0, lb2, ub2)
            lo = np.where(empty, brake, lo)
            hi = np.where(empty, brake, hi)
        out.set(J, lo, hi)
