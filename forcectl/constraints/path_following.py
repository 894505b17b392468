"""Closed-loop inverse kinematics on the path (4.52–4.56) and the normal position reference."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar, Literal

import numpy as np
from pydantic import field_validator

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Needs,
    Rows,
    register,
    require_path,
)
from forcectl.model.euler import wrap_angle
from forcectl.spec.base import Positive
from forcectl.types import Vector

ROW_INDEX = {"x": 0, "y": 1, "z": 2, "rx": 3, "ry": 4, "rz": 5}

Row = Literal["x", "y", "z", "rx", "ry", "rz"]
"""Task-space rows of the path frame: position x y z, then the XZX Euler angles (5.3)."""


class ClikSpec(ConstraintSpec):
    """Second-order closed-loop IK on the path (4.52–4.56) for the chosen rows."""

    type: Literal["clik"] = "clik"
    rows: list[Row] = ["x", "y", "z", "rx", "ry", "rz"]  # noqa: RUF012  (pydantic copies it)
    """Path-frame rows to hold: position x y z [m], orientation rx ry rz (XZX angles, rad)."""
    kp: Positive = 50.0
    """Kp [1/s²] of ë + Kd ė + Kp e = 0 (4.53)."""
    kd: Positive = 50.0
    """Kd [1/s] of ë + Kd ė + Kp e = 0 (4.53)."""

    @field_validator("rows")
    @classmethod
    def _unique(cls, rows: list[str]) -> list[str]:
        if not rows:
            raise ValueError("rows must name at least one of x, y, z, rx, ry, rz")
        if len(set(rows)) != len(rows):
            raise ValueError(f"rows repeats a name: {rows}")
        return rows


class NormalPositionSpec(ConstraintSpec):
    """Position reference along the force direction (level 4 of 5.18): CLIK on row x."""

    type: Literal["normal_position"] = "normal_position"
    kp: Positive = 50.0
    """Kp [1/s²] of the CLIK on row x (4.53)."""
    kd: Positive = 50.0
    """Kd [1/s] of the CLIK on row x (4.53)."""
    depth: float = 0.0
    """Reference penetration along the surface normal [m]; 0 is the nominal surface."""


def path_reference(ctx: CycleContext) -> tuple[Vector, Vector, Vector]:
    """x_ref = g(s) with the constant orientation; G (6) and Ġ ṡ = ∂G/∂s ṡ² (6) (4.49–4.51)."""
    path = require_path(ctx, "path reference")
    x_ref = np.concatenate([path.path.g(path.s), path.orientation_ref])
    G = np.concatenate([path.path.G(path.s), np.zeros(3)])
    dG_sd = np.concatenate([path.path.dG(path.s) * path.sd**2, np.zeros(3)])
    return x_ref, G, dG_sd


def task_error(x_ref: Vector, x: Vector) -> Vector:
    """e = x_ref − x, orientation components wrapped to (−π, π]."""
    e = x_ref - x
    e[3:] = wrap_angle(e[3:])
    return e


@register
class ClosedLoopIK(Constraint):
    """``[J_A  −G] u = Ġṡ − J̇_A q̇ + Kd (G ṡ − J_A q̇) + Kp e`` on the chosen rows (4.55–4.56).

    Rows are task-frame axes: x y z (position [m]) and rx ry rz, the XZX Euler angles (5.3).
    """

    name = "clik"
    Spec: ClassVar[type[Any]] = ClikSpec
    needs = frozenset({Needs.PATH})

    def __init__(self, rows: Sequence[str], kp: float = 50.0, kd: float = 50.0) -> None:
        who = type(self).__name__
        unknown = [r for r in rows if r not in ROW_INDEX]
        if unknown or not rows:
            raise ValueError(f"{who}: rows must be among {list(ROW_INDEX)}, got {list(rows)}")
        if not (kp > 0 and kd > 0):
            raise ValueError(f"{who}: kp and kd must be positive, got kp={kp}, kd={kd}")
        self.row_names = tuple(rows)
        self.index = np.array([ROW_INDEX[r] for r in rows])
        self.kp = kp
        self.kd = kd

    def reference(self, ctx: CycleContext) -> tuple[Vector, Vector, Vector]:
        return path_reference(ctx)

    def rows(self, ctx: CycleContext) -> Rows:
        path = require_path(ctx, self.name)
        tool = ctx.tool
        assert tool is not None
        x_ref, G, dG_sd = self.reference(ctx)
        e = task_error(x_ref, tool.x)
        b = dG_sd - tool.bias + self.kd * (G * path.sd - tool.xd) + self.kp * e  # (4.56)
        A = np.hstack([tool.J, -G[:, None]])  # (4.55)
        if ctx.n_paths != 1:
            raise ValueError("ClosedLoopIK needs exactly one path variable")
        i = self.index
        return Rows.equality(A[i], b[i])

    def describe(self) -> str:
        return f"{self.name}({','.join(self.row_names)})"

    def tracked_position_rows(self) -> tuple[int, ...]:
        return tuple(int(i) for i in self.index if i < 3)

    def held_path_rows(self) -> tuple[int, ...]:
        return tuple(int(i) for i in self.index)


@register
class NormalPosition(ClosedLoopIK):
    """Position reference along the force direction, row x of the CLIK (level 4 of 5.18).

    The reference is the path's own x plus ``depth`` [m] (0: the nominal surface plane).
    """

    name = "normal_position"
    Spec = NormalPositionSpec

    def __init__(self, kp: float = 50.0, kd: float = 50.0, depth: float = 0.0) -> None:
        super().__init__(["x"], kp, kd)
        self.depth = depth

    def reference(self, ctx: CycleContext) -> tuple[Vector, Vector, Vector]:
        x_ref, G, dG_sd = path_reference(ctx)
        x_ref = x_ref.copy()
        x_ref[0] += self.depth
        return x_ref, G, dG_sd

    def describe(self) -> str:
        return self.name

    def tracked_position_rows(self) -> tuple[int, ...]:
        return ()  # the normal is force-controlled or held at a depth, not on the path
