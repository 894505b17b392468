"""Joint position, velocity and acceleration limits, with braking (4.31–4.48)."""

from __future__ import annotations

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


def position_upper_bound(q: Vector, qd: Vector, q_sup: Vector, a: Vector, Ts: float) -> Vector:
    """Largest qdd keeping ``q[k+1] + max(qd[k+1], 0)² / (2 a) <= q_sup`` (4.38, 4.43).

    The braking parabola (4.36) matters only when moving towards the limit, so it is applied
    to the positive part of qd[k+1]. The left side is increasing in qdd, so the bound is:
    the larger root of (4.43) when ``qd[k+1] = 0`` is still admissible
    (``q + Ts qd / 2 <= q_sup``), else the linear bound ``q[k+1] <= q_sup``. The smaller
    root of the symmetric (4.43) would forbid moving *away* from the limit quickly, which
    is not meant. Past the parabola, the acceleration bound (4.47) then brakes fully.
    """
    A2 = Ts**2 / (2.0 * a)
    B = Ts * qd / a + Ts**2 / 2.0
    C = q - q_sup + Ts * qd + qd**2 / (2.0 * a)
    disc = np.maximum(B**2 - 4.0 * A2 * C, 0.0)
    sq = np.sqrt(disc)
    # the larger root, in the form without cancellation for either sign of B
    root = np.where(B >= 0.0, -2.0 * C / np.maximum(B + sq, 1e-300), (-B + sq) / (2.0 * A2))
    linear = 2.0 * (q_sup - q - Ts * qd) / Ts**2
    return np.where(q + 0.5 * Ts * qd <= q_sup, root, linear)


def braking_bounds(
    q: Vector, qd: Vector, lower: Vector, upper: Vector, v_max: Vector, a_max: Vector, Ts: float
) -> tuple[Vector, Vector]:
    """Bounds on qdd from (4.43)–(4.47), combined by (4.48).

    Where position/velocity bounds and the acceleration bound do not overlap (a state
    that cannot be saved in one cycle), the acceleration bound wins and the row is pinned
    to the admissible acceleration nearest to the position/velocity interval.
    """
    n = q.shape[0]
    # (4.43) for the upper limit and, mirrored, (4.44) for the lower one, in one pass
    both = position_upper_bound(
        np.concatenate([q, -q]),
        np.concatenate([qd, -qd]),
        np.concatenate([upper, -lower]),
        np.concatenate([a_max, a_max]),
        Ts,
    )
    ub1, lb2 = both[:n], -both[n:]
    ub3 = (v_max - qd) / Ts  # (4.45)
    lb3 = -(v_max + qd) / Ts  # (4.46)
    lo_pv = np.maximum(lb2, lb3)
    hi_pv = np.minimum(ub1, ub3)
    lo = np.maximum(lo_pv, -a_max)  # (4.48)
    hi = np.minimum(hi_pv, a_max)
    empty = lo > hi
    if np.any(empty):
        target = np.where(
            hi_pv < lo_pv, 0.5 * (lo_pv + hi_pv), np.where(lo_pv > a_max, lo_pv, hi_pv)
        )
        pinned = np.clip(target, -a_max, a_max)
        lo = np.where(empty, pinned, lo)
        hi = np.where(empty, pinned, hi)
    return lo, hi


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
