"""Closed-loop inverse kinematics on the path (4.52–4.56) and the normal position reference."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, ClassVar, Literal

import numpy as np
from numpy.typing import NDArray
from pydantic import field_validator

from forcectl._kernels import ClikParams, RowProgram
from forcectl.constraints.base import (
    ConstraintSpec,
    CycleContext,
    Needs,
    register,
    require_path,
)
from forcectl.constraints.compiled import CompiledRows, Param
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


def task_error(x_ref: Vector, x: Vector) -> Vector:
    """e = x_ref − x, orientation components wrapped to (−π, π]."""
    e = x_ref - x
    e[3:] = wrap_angle(e[3:])
    return e


@register
class ClosedLoopIK(CompiledRows):
    """``[J_A  −G] u = Ġṡ − J̇_A q̇ + Kd (G ṡ − J_A q̇) + Kp e`` on the chosen rows (4.55–4.56).

    Rows are task-frame axes: x y z (position [m]) and rx ry rz, the XZX Euler angles (5.3).
    ``kp``, ``kd`` and ``depth`` live in a ``ClikParams`` that the rows' kernel reads every
    cycle (``compiled.Param``); the rows (``row_names``, ``index``) set the size of its
    block, so they are fixed (read-only).
    """

    name = "clik"
    Spec: ClassVar[type[Any]] = ClikSpec
    needs = frozenset({Needs.PATH})
    params: ClikParams
    kp = Param(positive=True)
    kd = Param(positive=True)
    depth = Param()
    """Added to the reference of row x, the normal [m] (``NormalPosition``)."""

    def __init__(self, rows: Sequence[str], kp: float = 50.0, kd: float = 50.0) -> None:
        who = type(self).__name__
        unknown = [r for r in rows if r not in ROW_INDEX]
        if unknown or not rows:
            raise ValueError(f"{who}: rows must be among {list(ROW_INDEX)}, got {list(rows)}")
        if not (kp > 0 and kd > 0):
            raise ValueError(f"{who}: kp and kd must be positive, got kp={kp}, kd={kd}")
        self._row_names = tuple(rows)
        self._index = np.array([ROW_INDEX[r] for r in rows])
        self._index.setflags(write=False)
        self.params = ClikParams()
        self.kp = kp
        self.kd = kd
        self.depth = 0.0

    @property
    def row_names(self) -> tuple[str, ...]:
        """The path-frame rows it holds, in its rows' order."""
        return self._row_names

    @property
    def index(self) -> NDArray[np.int64]:
        """``row_names`` as indices 0–5 (read-only)."""
        return self._index

    def row_count(self, ctx: CycleContext) -> int:
        return len(self.index)

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        require_path(ctx, self.name)
        if ctx.n_paths != 1:
            raise ValueError("ClosedLoopIK needs exactly one path variable")
        # x_ref = [g(s); Φ_ref], G = [∂g/∂s; 0], Ġṡ = [∂G/∂s ṡ²; 0] (4.49–4.51) and the
        # rows (4.55–4.56): cpp/kernels/clik.hpp
        program.add_clik(row, self.index, self.params)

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

    def describe(self) -> str:
        return self.name

    def tracked_position_rows(self) -> tuple[int, ...]:
        return ()  # the normal is force-controlled or held at a depth, not on the path
