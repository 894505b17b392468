"""Joint-velocity minimisation as the lowest level: ``Ts qdd = −q̇`` (4.71–4.72)."""

from __future__ import annotations

from typing import Literal

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Rows,
    identity_rows,
    register,
)


class MinJointVelocitySpec(ConstraintSpec):
    """Lowest level: ``Ts qdd = -qd`` (4.71–4.72)."""

    type: Literal["min_joint_velocity"] = "min_joint_velocity"


@register
class MinJointVelocity(Constraint):
    name = "min_joint_velocity"
    Spec = MinJointVelocitySpec

    def rows(self, ctx: CycleContext) -> Rows:
        return Rows.equality(identity_rows(ctx.n_joints, ctx.n_paths, ctx.Ts), -ctx.qd)
