"""Joint position, velocity and acceleration limits, with braking (4.31–4.48)."""

from __future__ import annotations

from typing import Literal

import numpy as np

from forcectl._kernels import RowProgram
from forcectl.constraints.base import (
    ConstraintSpec,
    CycleContext,
    register,
)
from forcectl.constraints.compiled import CompiledRows
from forcectl.types import Vector


def braking_bounds(
    q: Vector, qd: Vector, lower: Vector, upper: Vector, v_max: Vector, a_max: Vector, Ts: float
) -> tuple[Vector, Vector]:
    """Bounds on qdd from (4.43)–(4.47), combined by (4.48), one pair per joint.

    The bounds of ``JointLimits``' rows, from the same compiled entry a run uses
    (``cpp/kernels/braking.hpp``; as scalar Python on an arm's 7 joints it was a large share
    of the cycle). For each joint:

    - (4.43): the largest qdd keeping ``q[k+1] + max(qd[k+1], 0)² / (2 a) <= q_sup`` (4.38).
      The braking parabola (4.36) matters only when moving towards the limit, so it is
      applied to the positive part of qd[k+1]; the left side is increasing in qdd, so the
      bound is the larger root of (4.43) while ``qd[k+1] = 0`` is still admissible
      (``q + Ts qd / 2 <= q_sup``), else the linear bound ``q[k+1] <= q_sup``. The smaller
      root of the symmetric (4.43) would forbid moving *away* from the limit quickly, which
      is not meant. Past the parabola, the acceleration bound (4.47) then brakes fully.
    - (4.44): the same, mirrored, at q_inf; (4.45)–(4.46) the velocity limit; (4.47) ±a.
    - Where the position/velocity band and the acceleration bound do not overlap (a state
      that cannot be saved in one cycle), the acceleration bound wins and the row is pinned
      to the admissible acceleration nearest to the position/velocity band.
    """
    n = len(q)
    program = RowProgram()
    program.add_joint_limits(0, n)
    program.set_joints(Ts, q, qd, lower, upper, v_max, a_max)
    lo, hi = np.empty(n), np.empty(n)
    program.run(np.zeros((n, n)), lo, hi)
    return lo, hi


class JointLimitsSpec(ConstraintSpec):
    """Joint position (with braking), velocity and acceleration limits (4.31–4.48)."""

    type: Literal["joint_limits"] = "joint_limits"


@register
class JointLimits(CompiledRows):
    """``max_i lb_i <= qdd <= min_i ub_i`` (4.48) for every active joint."""

    name = "joint_limits"
    Spec = JointLimitsSpec

    def row_count(self, ctx: CycleContext) -> int:
        return ctx.n_joints

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        program.add_joint_limits(row, ctx.n_joints)  # braking_bounds, as rows on q̈
