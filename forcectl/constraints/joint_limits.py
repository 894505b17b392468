"""Joint position, velocity and acceleration limits, with braking (4.31–4.48)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Rows,
    identity_rows,
    register,
)
from forcectl.types import Vector


def position_upper_bound(q: float, qd: float, q_sup: float, a: float, Ts: float) -> float:
    """Largest qdd keeping ``q[k+1] + max(qd[k+1], 0)² / (2 a) <= q_sup`` (4.38, 4.43).

    The braking parabola (4.36) matters only when moving towards the limit, so it is applied
    to the positive part of qd[k+1]. The left side is increasing in qdd, so the bound is:
    the larger root of (4.43) when ``qd[k+1] = 0`` is still admissible
    (``q + Ts qd / 2 <= q_sup``), else the linear bound ``q[k+1] <= q_sup``. The smaller
    root of the symmetric (4.43) would forbid moving *away* from the limit quickly, which
    is not meant. Past the parabola, the acceleration bound (4.47) then brakes fully.

    Scalar code: on the 7 joints of an arm, plain floats cost a third of numpy's per-call
    overhead on 7-element arrays.
    """
    if q + 0.5 * Ts * qd > q_sup:
        return 2.0 * (q_sup - q - Ts * qd) / (Ts * Ts)
    A2 = Ts * Ts / (2.0 * a)
    B = Ts * qd / a + Ts * Ts / 2.0
    C = q - q_sup + Ts * qd + qd * qd / (2.0 * a)
    sq = math.sqrt(max(B * B - 4.0 * A2 * C, 0.0))
    # the larger root, in the form without cancellation for either sign of B
    if B >= 0.0:
        return -2.0 * C / max(B + sq, 1e-300)
    return (-B + sq) / (2.0 * A2)


def braking_bounds(
    q: Vector, qd: Vector, lower: Vector, upper: Vector, v_max: Vector, a_max: Vector, Ts: float
) -> tuple[Vector, Vector]:
    """Bounds on qdd from (4.43)–(4.47), combined by (4.48).

    Where position/velocity bounds and the acceleration bound do not overlap (a state
    that cannot be saved in one cycle), the acceleration bound wins and the row is pinned
    to the admissible acceleration nearest to the position/velocity interval.
    """
    lo_out, hi_out = [], []
    for qi, qdi, q_inf, q_sup, v, a in zip(
        q.tolist(), qd.tolist(), lower.tolist(), upper.tolist(), v_max.tolist(), a_max.tolist(),
        strict=True,
    ):  # fmt: skip
        ub1 = position_upper_bound(qi, qdi, q_sup, a, Ts)  # (4.43)
        lb2 = -position_upper_bound(-qi, -qdi, -q_inf, a, Ts)  # (4.44), mirrored
        ub3 = (v - qdi) / Ts  # (4.45)
        lb3 = -(v + qdi) / Ts  # (4.46)
        lo_pv, hi_pv = max(lb2, lb3), min(ub1, ub3)
        lo, hi = max(lo_pv, -a), min(hi_pv, a)  # (4.48)
        if lo > hi:
            # pinned to the admissible acceleration nearest to the (maybe empty) interval
            nearest = lo_pv if lo_pv > a else hi_pv
            target = 0.5 * (lo_pv + hi_pv) if hi_pv < lo_pv else nearest
            lo = hi = min(max(target, -a), a)
        lo_out.append(lo)
        hi_out.append(hi)
    return np.array(lo_out), np.array(hi_out)


class JointLimitsSpec(ConstraintSpec):
    """Joint position (with braking), velocity and acceleration limits (4.31–4.48)."""

    type: Literal["joint_limits"] = "joint_limits"


@register
class JointLimits(Constraint):
    """``max_i lb_i <= qdd <= min_i ub_i`` (4.48) for every active joint."""

    name = "joint_limits"
    Spec = JointLimitsSpec

    def rows(self, ctx: CycleContext) -> Rows:
        lo, hi = braking_bounds(
            ctx.q, ctx.qd, ctx.q_lower, ctx.q_upper, ctx.qd_max, ctx.qdd_max, ctx.Ts
        )
        return Rows(identity_rows(ctx.n_joints, ctx.n_paths), lo, hi)
