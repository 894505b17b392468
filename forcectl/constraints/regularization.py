"""Joint-velocity minimisation as the lowest level: ``Ts qdd = −q̇`` (4.71–4.72)."""

from __future__ import annotations

from forcectl.constraints.base import Constraint, CycleContext, Rows, identity_rows


class MinJointVelocity(Constraint):
    name = "min_joint_velocity"

    def rows(self, ctx: CycleContext) -> Rows:
        return Rows.equality(identity_rows(ctx.n_joints, ctx.n_paths, ctx.Ts), -ctx.qd)
