"""Path-abscissa limits ``0 <= ṡ[k+1] <= ṡ_max``, ``|s̈| <= s̈_max`` (4.59–4.60, 4.67–4.70)."""

from __future__ import annotations

from typing import Literal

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


class PathLimitsSpec(ConstraintSpec):
    """Path-abscissa limits ``0 <= sd <= sd_max``, ``|sdd| <= sdd_max`` (4.67–4.70)."""

    type: Literal["path_limits"] = "path_limits"
    sd_max: Positive = 0.1
    """[unit of s per s]: m/s on segments, rad/s on circles."""
    sdd_max: Positive = 0.5
    """[unit of s per s²]: m/s² on segments, rad/s² on circles."""


@register
class PathLimits(Constraint):
    """``max(lb, −s̈_max) <= s̈ <= min(ub, s̈_max)`` (4.70); also the path planner's limits."""

    name = "path_limits"
    Spec = PathLimitsSpec
    needs = frozenset({Needs.PATH})

    def __init__(self, sd_max: float, sdd_max: float) -> None:
        if not (sd_max > 0 and sdd_max > 0):
            raise ValueError(
                f"PathLimits: sd_max and sdd_max must be positive, got {sd_max}, {sdd_max}"
            )
        self.sd_max = sd_max
        self.sdd_max = sdd_max

    def row_count(self, ctx: CycleContext) -> int:
        return 1

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        path = require_path(ctx, self.name)
        lb3 = -path.sd / ctx.Ts  # (4.67)
        ub3 = (self.sd_max - path.sd) / ctx.Ts
        lo = max(lb3, -self.sdd_max)  # (4.70)
        hi = min(ub3, self.sdd_max)
        if lo > hi:  # ṡ outside [0, ṡ_max] by more than a cycle: the nearest allowed s̈
            lo = hi = self.sdd_max if path.sd < 0.0 else -self.sdd_max
        out.A[0, ctx.n_joints] = 1.0  # s̈ of the first path
        out.lower[0] = lo
        out.upper[0] = hi

    def path_speed_limits(self) -> tuple[float, float]:
        return self.sd_max, self.sdd_max
