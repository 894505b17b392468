"""Joint torque limits: ``−τ_max ≤ B(q) q̈ + C(q, q̇) q̇ + g(q) − J_toolᵀ f ≤ τ_max`` (6.1).

Over the active joints of the phase, with the measured (or estimated) contact force f on
the tool, and τ_max from the robot file (``torque_limits``) or else the URDF's effort
limits. The rows are ``B_a q̈_a`` between ``∓τ_max − h + τ_ext``; as a limit of the motors
they belong on the first level, where a cycle that cannot meet them stops the run as a
fault (``Constraint.fault``).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import numpy as np
from pydantic import Field

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Needs,
    RowBlock,
    register,
)
from forcectl.types import Vector


class TorqueLimitsSpec(ConstraintSpec):
    """Joint torque limits (6.1), with the contact force, on the active joints."""

    type: Literal["torque_limits"] = "torque_limits"
    fraction: float = Field(1.0, gt=0.0, le=1.0)
    """The share of τ_max the rows allow (a margin for what the model does not know)."""


@register
class TorqueLimits(Constraint):
    name = "torque_limits"
    Spec = TorqueLimitsSpec
    needs = frozenset({Needs.DYNAMICS})

    def __init__(self, fraction: float = 1.0) -> None:
        self.fraction = fraction

    def row_count(self, ctx: CycleContext) -> int:
        return ctx.n_joints

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        dyn = ctx.dynamics
        assert dyn is not None, "the loop computes the dynamics for a phase that needs them"
        limit = self.fraction * dyn.tau_max
        offset = dyn.external - dyn.bias  # τ = B q̈ − offset
        out.set(dyn.B, -limit + offset, limit + offset)

    def fault(self, ctx: CycleContext, u: Vector, joints: Sequence[str]) -> str | None:
        dyn = ctx.dynamics
        assert dyn is not None
        ratio = np.abs(dyn.torques(u[: ctx.n_joints])) / dyn.tau_max
        worst = int(np.argmax(ratio))
        if ratio[worst] <= self.fraction * (1.0 + 1e-6):
            return None
        return f"the torque limits cannot be met; {joints[worst]} needs {ratio[worst]:.2f} τ_max"

    def describe(self) -> str:
        return self.name if self.fraction == 1.0 else f"{self.name}({self.fraction:g} τ_max)"
