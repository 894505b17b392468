"""Path-abscissa limits ``0 <= ṡ[k+1] <= ṡ_max``, ``|s̈| <= s̈_max`` (4.59–4.60, 4.67–4.70)."""

from __future__ import annotations

from typing import Literal

from forcectl._kernels import PathLimitsParams, RowProgram
from forcectl.constraints.base import (
    ConstraintSpec,
    CycleContext,
    Needs,
    register,
    require_path,
)
from forcectl.constraints.compiled import CompiledRows, Param
from forcectl.spec.base import Positive


class PathLimitsSpec(ConstraintSpec):
    """Path-abscissa limits ``0 <= sd <= sd_max``, ``|sdd| <= sdd_max`` (4.67–4.70)."""

    type: Literal["path_limits"] = "path_limits"
    sd_max: Positive = 0.1
    """[unit of s per s]: m/s on segments, rad/s on circles."""
    sdd_max: Positive = 0.5
    """[unit of s per s²]: m/s² on segments, rad/s² on circles."""


@register
class PathLimits(CompiledRows):
    """``max(lb, −s̈_max) <= s̈ <= min(ub, s̈_max)`` (4.70); also the path planner's limits
    (which the planner takes when the phase is compiled). ``sd_max``, ``sdd_max`` live in a
    ``PathLimitsParams`` that the row's kernel reads every cycle (``compiled.Param``)."""

    name = "path_limits"
    Spec = PathLimitsSpec
    needs = frozenset({Needs.PATH})
    params: PathLimitsParams
    sd_max = Param(positive=True)
    sdd_max = Param(positive=True)

    def __init__(self, sd_max: float, sdd_max: float) -> None:
        if not (sd_max > 0 and sdd_max > 0):
            raise ValueError(
                f"PathLimits: sd_max and sdd_max must be positive, got {sd_max}, {sdd_max}"
            )
        self.params = PathLimitsParams()
        self.sd_max = sd_max
        self.sdd_max = sdd_max

    def row_count(self, ctx: CycleContext) -> int:
        return 1

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        require_path(ctx, self.name)
        program.add_path_limits(row, self.params)  # (4.67–4.70) on s̈

    def path_speed_limits(self) -> tuple[float, float]:
        return self.sd_max, self.sdd_max
