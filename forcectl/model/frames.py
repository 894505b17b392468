"""Tool kinematics expressed in a (still) task frame: analytic Jacobian (5.15), J̇_A q̇, J_Δ (4.7)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.model.euler import analytic_map, analytic_map_rate, xzx_from_matrix
from forcectl.model.kinematics import ArmKinematics
from forcectl.types import Matrix, Vector


@dataclass(frozen=True)
class FramePose:
    """A frame's world position [m] and rotation."""

    position: Vector
    rotation: Matrix

    def to_local(self, p: Vector) -> Vector:
        """World point -> this frame's coordinates (5.5)."""
        return np.asarray(self.rotation.T @ (p - self.position))


@dataclass(frozen=True)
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
    """Analytic Jacobian in ``frame`` (5.14–5.15) and its J̇_A q̇, columns ``active``."""
    p, R = arm.position, arm.rotation
    J = arm.J[:, active]
    a = arm.bias
    Rf = frame.rotation.T
    R_rel = Rf @ R  # (5.14)
    phi = xzx_from_matrix(R_rel)
    T = analytic_map(phi)
    Jv = Rf @ J[:3]
    Jw = Rf @ J[3:]
    omega = Jw @ qd_active
    phi_dot = T @ omega
    J_A = np.vstack([Jv, T @ Jw])  # (5.4), (5.15)
    T_dot = analytic_map_rate(phi, phi_dot, T)
    bias = np.concatenate([Rf @ a[:3], T @ (Rf @ a[3:]) + T_dot @ omega])
    x = np.concatenate([frame.to_local(p), phi])
    return ToolState(x=x, xd=J_A @ qd_active, J=J_A, bias=bias, rotation=R_rel)


@dataclass(frozen=True)
class NormalKinematics:
    """The contact direction (x of the surface frame): penetration, J_Δ row, J̇_Δ q̇ (4.7, 5.13)."""

    depth: float
    """Tool position along the surface normal [m]; > 0 is inside the surface (5.6)."""
    J: Vector
    bias: float


def normal_kinematics(arm: ArmKinematics, active: Vector, surface: FramePose) -> NormalKinematics:
    """The tool point (the contact point, M = I by 5.11) along the surface normal."""
    p = arm.position
    n = surface.rotation[:, 0]
    J = arm.J[:3, active]
    a = arm.bias[:3]
    return NormalKinematics(depth=float(n @ (p - surface.position)), J=n @ J, bias=float(n @ a))
