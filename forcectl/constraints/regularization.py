"""Joint-velocity minimisation as the lowest level: ``Ts qdd = −q̇`` (4.71–4.72)."""

from __future__ import annotations

import numpy as np

from forcectl.constraints.base import Constraint, CycleContext, Rows, joint_rows


class MinJointVelocity(Constraint):
    name = "min_joint_velocity"

    def rows(self, ctx: CycleContext) -> Rows:
        return Rows.equality(joint_rows(ctx, ctx.Ts * np.eye(ctx.n_joints)), -ctx.qd)
