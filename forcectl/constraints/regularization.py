"""The lowest levels: joint-velocity minimisation ``Ts qdd = −q̇`` (4.71–4.72), or the same
with a pull back to the phase's starting posture."""

from __future__ import annotations

from typing import Literal

from forcectl._kernels import RowProgram
from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    RowBlock,
    identity,
    register,
)
from forcectl.constraints.compiled import CompiledRows
from forcectl.spec.base import Positive


class MinJointVelocitySpec(ConstraintSpec):
    """Lowest level: ``Ts qdd = -qd`` (4.71–4.72)."""

    type: Literal["min_joint_velocity"] = "min_joint_velocity"


@register
class MinJointVelocity(CompiledRows):
    name = "min_joint_velocity"
    Spec = MinJointVelocitySpec

    def row_count(self, ctx: CycleContext) -> int:
        return ctx.n_joints

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        program.add_min_joint_velocity(row, ctx.n_joints)  # Ts q̈ = −q̇


class JointPostureSpec(ConstraintSpec):
    """Lowest level for a redundant problem: ``q̇[k+1] = −gain (q − q_start)``."""

    type: Literal["joint_posture"] = "joint_posture"
    gain: Positive = 1.0
    """[1/s]: the joint velocity asked per radian away from the phase's starting posture."""


@register
class JointPosture(Constraint):
    """``Ts q̈ = −gain (q − q_start) − q̇``: (4.71–4.72) with a target velocity that pulls the
    joints back to where the phase started. Where the levels above leave a self-motion (an
    arm of 7 joints under 6 rows, the holding arm under ``present``), velocity minimisation
    alone lets it drift from cycle to cycle, on Baxter into the elbow's limit; this keeps
    the posture instead."""

    name = "joint_posture"
    Spec = JointPostureSpec

    def __init__(self, gain: float = 1.0) -> None:
        self.gain = gain

    def row_count(self, ctx: CycleContext) -> int:
        return ctx.n_joints

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        assert ctx.posture is not None
        target = -self.gain * (ctx.q - ctx.posture)
        out.equal(identity(ctx.n_joints, ctx.Ts), target - ctx.qd)
