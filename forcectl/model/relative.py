"""The tool's motion in a moving frame: the surface that the other arm holds.

The digest's rows (4.7, 4.52–4.56, 5.13) take the surface frame as still. When the arm that
holds the surface is in the problem, the tool's position ``r = R_sᵀ (p_t − p_s)`` and its
orientation ``R_sᵀ R_t`` in the surface frame depend on both arms, and their derivatives
carry the frame's motion. With ``d = p_t − p_s`` and every vector in world coordinates
(world-aligned Jacobians ``J = [J_v; J_ω]``, classical accelerations ``b = J̇ q̇``):

* velocity ``ṙ = R_sᵀ (v_t − v_s − ω_s × d)``, so
  ``J_r = R_sᵀ (J_t,v − J_s,v + [d]× J_s,ω)``;
* angular velocity in the frame ``ω_r = R_sᵀ (ω_t − ω_s)``, ``J_ω,r = R_sᵀ (J_t,ω − J_s,ω)``;
* with ``Ṙ_sᵀ x = −R_sᵀ (ω_s × x)``, the accelerations at ``q̈ = 0`` (the J̇q̇ terms):
  ``b_r = R_sᵀ (b_t,v − b_s,v + d × b_s,ω − 2 ω_s × ḋ + ω_s × (ω_s × d))``, ``ḋ = v_t − v_s``
  (the last two: Coriolis and centripetal terms of the rotating frame), and
  ``b_ω,r = R_sᵀ (b_t,ω − b_s,ω − ω_s × (ω_t − ω_s))``.

With the holding arm still (``q̇`` and ``J`` zero on its joints) every extra term vanishes
and these are the still-frame quantities of the digest. ``tests/model/test_relative.py``
checks them by finite differences over random states of both arms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.model.kinematics import ArmKinematics
from forcectl.model.vectors import cross, skew
from forcectl.types import Matrix, Vector


def offset_frame(
    frame: ArmKinematics, offset: Vector, rotation: Matrix, qd: Vector
) -> ArmKinematics:
    """A frame rigidly attached to ``frame`` at ``offset`` [m] (in ``frame``'s axes), rotated
    by ``rotation``: the surface frame on the holding arm's tool (``scene.surface``)."""
    arm = np.asarray(frame.rotation @ offset)  # the offset in world axes
    omega = frame.J[3:] @ qd
    J = frame.J.copy()
    J[:3] = frame.J[:3] - skew(arm) @ frame.J[3:]  # v_o = v + ω × (R o)
    bias = frame.bias.copy()
    # a_o = a + α × (R o) + ω × (ω × R o), at q̈ = 0
    bias[:3] = frame.bias[:3] + cross(frame.bias[3:], arm) + cross(omega, cross(omega, arm))
    return ArmKinematics(frame.position + arm, frame.rotation @ rotation, J, bias)


def point_jacobian(position: Vector, J: Matrix, point: Vector) -> Matrix:
    """3 × n: the velocity of the world point ``point`` [m] moving with the body of the
    frame at ``position`` whose Jacobian is ``J``: ``v + ω × (p − p_frame)``."""
    return np.asarray(J[:3] - skew(point - position) @ J[3:])


@dataclass(frozen=True)
class RelativeMotion:
    """The tool in the moving surface frame, over every joint of the robot (robot order)."""

    position: Vector
    """r = R_sᵀ (p_t − p_s) [m]."""
    rotation: Matrix
    """R_sᵀ R_t."""
    J: Matrix
    """6 × n: ṙ and the angular velocity in the frame's axes, ``[J_r; J_ω,r] q̇``."""
    bias: Vector
    """6: r̈ and the angular acceleration in the frame's axes at q̈ = 0 (J̇ q̇ of the above)."""


def relative_motion(tool: ArmKinematics, surface: ArmKinematics, qd: Vector) -> RelativeMotion:
    """The tool's motion in the surface frame (module docstring for the terms)."""
    Rt = surface.rotation.T
    d = tool.position - surface.position
    v_t, w_t = tool.J[:3] @ qd, tool.J[3:] @ qd
    v_s, w_s = surface.J[:3] @ qd, surface.J[3:] @ qd
    dd = v_t - v_s
    J = np.empty_like(tool.J)
    J[:3] = Rt @ (tool.J[:3] - surface.J[:3] + skew(d) @ surface.J[3:])
    J[3:] = Rt @ (tool.J[3:] - surface.J[3:])
    b_lin = (
        tool.bias[:3]
        - surface.bias[:3]
        + cross(d, surface.bias[3:])
        - 2.0 * cross(w_s, dd)
        + cross(w_s, cross(w_s, d))
    )
    b_ang = tool.bias[3:] - surface.bias[3:] - cross(w_s, w_t - w_s)
    bias = np.concatenate([Rt @ b_lin, Rt @ b_ang])
    return RelativeMotion(Rt @ d, Rt @ tool.rotation, J, bias)
