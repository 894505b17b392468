"""Tool kinematics expressed in a (still) task frame: analytic Jacobian (5.15), J̇_A q̇, J_Δ (4.7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl import _kernels
from forcectl.model.kinematics import ArmKinematics
from forcectl.types import Matrix, Vector


@dataclass(frozen=True)
class FramePose:
    """A frame's world position [m] and rotation."""

    position: Vector
    rotation: Matrix

    def to_local(self, p: Vector) -> Vector:
        """World point -> this frame's coordinates (5.5)."""
        out = np.empty(3)
        _kernels.to_local(p, self.position, self.rotation, out)
        return out


# Made every cycle, so not frozen (as CycleContext, forcectl.constraints.base).
@dataclass(slots=True)
class ToolState:
    """The tool in a task frame: ``x = [p; Φ_xzx]``, ``xd = J_A qd``, J_A and J̇_A q̇.

    Columns are the active joints only. The frame is assumed still over the cycle (the
    surface arm is not moving while the task arm works, §5.1), so its motion adds no terms.
    """

    x: Vector
    xd: Vector
    J: Matrix
    bias: Vector
    rotation: Matrix
    """Tool rotation in the task frame."""


def tool_state(
    arm: ArmKinematics, active: Vector, frame: FramePose, qd_active: Vector
) -> ToolState:
    """Analytic Jacobian in ``frame`` (5.14–5.15) and its J̇_A q̇, columns ``active``.

    Compiled (``cpp/kernels/tool_state.hpp``): R_rel = R_fᵀ R, Φ = XZX(R_rel), J_A =
    [R_fᵀ J_v; T(Φ) R_fᵀ J_ω], J̇_A q̇ = [R_fᵀ a_v; T R_fᵀ a_ω + Ṫ ω] with ω = R_fᵀ J_ω q̇
    and x = [R_fᵀ (p − p_f); Φ]. In numpy these were about 40 calls on 3- to 14-element
    arrays, each mostly overhead: one compiled call instead (``benchmarks/NOTES.md``).
    """
    x, xd, bias = np.empty(6), np.empty(6), np.empty(6)
    J, rotation = np.empty((6, len(active))), np.empty((3, 3))
    _kernels.tool_state(
        arm.position, arm.rotation, arm.J, active, arm.bias, frame.position, frame.rotation,
        qd_active, x, xd, J, bias, rotation,
    )  # fmt: skip
    return ToolState(x=x, xd=xd, J=J, bias=bias, rotation=rotation)


@dataclass(slots=True)
class NormalKinematics:
    """The contact direction (x of the surface frame): penetration, J_Δ row, J̇_Δ q̇ (4.7, 5.13)."""

    depth: float
    """Tool position along the surface normal [m]; > 0 is inside the surface (5.6)."""
    J: Vector
    bias: float


def normal_kinematics(arm: ArmKinematics, active: Vector, surface: FramePose) -> NormalKinematics:
    """The tool point (the contact point, M = I by 5.11) along the surface normal."""
    J_n = np.empty(len(active))  # compiled: numpy's four products cost more in overhead
    depth, bias = _kernels.normal_kinematics(
        arm.position, surface.rotation[:, 0], surface.position, arm.J, active, arm.bias, J_n
    )
    return NormalKinematics(depth=depth, J=J_n, bias=bias)
