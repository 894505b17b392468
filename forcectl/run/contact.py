"""The cycle's view of the tool, the surface and the contact, for the loop.

Where the surface is still (or its holding arm frozen), the tool is read in the world and
the task frame as the digest has it. Where the holding arm is in the problem, the tool is
read in the moving surface frame (``forcectl.model.relative``). The contact's force acts
on the tool and, reversed, on the arm that holds the surface (6.1).
"""

from __future__ import annotations

import numpy as np

from forcectl import _kernels
from forcectl.constraints import JointDynamics, SurfaceMotion
from forcectl.model.dynamics import RobotDynamics, contact_torques
from forcectl.model.frames import FramePose, NormalKinematics, normal_kinematics
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.model.relative import point_jacobian, relative_motion
from forcectl.types import Matrix, Vector

WORLD = FramePose(np.zeros(3), np.eye(3))


def tracked_tool(
    tool: ArmKinematics,
    surface: FramePose,
    frame_motion: ArmKinematics | None,
    relative_terms: bool,
    active: np.ndarray,
    qd: Vector,
) -> tuple[NormalKinematics, tuple[ArmKinematics, FramePose] | None]:
    """The contact direction (4.7, 5.13) and, in a moving surface frame, the tool as the
    path rows read it with the frame they read it in (None: the tool in the world).

    ``frame_motion`` is the surface frame's motion when its holding arm is in the problem;
    without ``relative_terms`` the frame is taken as still at its current pose."""
    if frame_motion is None:
        return normal_kinematics(tool, active, surface), None
    seen = frame_motion
    if not relative_terms:
        seen = ArmKinematics(seen.position, seen.rotation, np.zeros_like(seen.J), np.zeros(6))
    rel = relative_motion(tool, seen, qd)
    normal = NormalKinematics(float(rel.position[0]), rel.J[0, active], float(rel.bias[0]))
    return normal, (ArmKinematics(rel.position, rel.rotation, rel.J, rel.bias), WORLD)


def contact_jacobian(kin: Kinematics, tool: ArmKinematics, holder: str | None) -> Matrix:
    """3 × n: the tool point's velocity relative to the surface point it touches. Its
    transpose maps the surface's force f on the tool to the contact's joint torques on both
    arms, ``τ_ext = J_cᵀ f``: the arm that holds the surface feels −f there."""
    if holder is None:
        return tool.J[:3]
    # the holder's Jacobian alone: its J̇q̇ (kin.arm) is not needed here
    return tool.J[:3] - point_jacobian(kin.pose(holder)[0], kin.jacobian(holder), tool.position)


def contact_external(
    kin: Kinematics, tool: ArmKinematics, holder: str | None, magnitude: float, force: Vector
) -> Vector:
    """τ_ext = J_cᵀ f (``contact_jacobian``) of the surface's force ``f`` [N] on the tool
    and, reversed, on the arm that holds the surface, for the log's τ (6.1), by a kernel
    that does not form J_c; ``magnitude``: the force's size [N], 0 without contact."""
    if not magnitude:  # no contact (numpy's any() on the vector: 1.5 µs)
        return np.zeros(tool.J.shape[1])
    if holder is None:
        return contact_torques(tool.J, force)
    out = np.empty(tool.J.shape[1])
    _kernels.held_contact_torques(
        tool.J, kin.jacobian(holder), tool.position, kin.pose(holder)[0], force, out
    )
    return out


def joint_dynamics(
    dynamics: RobotDynamics,
    q: Vector,
    qd: Vector,
    active: np.ndarray,
    contact_J: Matrix,
    force: Vector,
    tau_max: Vector,
) -> JointDynamics:
    """(6.1) over the active joints with the contact force ``force`` [N] on the tool."""
    return JointDynamics(
        B=dynamics.mass_matrix(q)[np.ix_(active, active)],
        bias=dynamics.bias(q, qd)[active],
        external=contact_torques(contact_J, force)[active],
        tau_max=tau_max[active],
    )


def surface_motion(
    frame_motion: ArmKinematics, active: np.ndarray, qd: Vector, start: FramePose, t: float
) -> SurfaceMotion:
    """The surface frame's motion over the active joints, for ``hold`` and ``present``."""
    J = frame_motion.J[:, active]
    return SurfaceMotion(
        frame_motion.position, frame_motion.rotation, J, frame_motion.bias, J @ qd[active], start, t
    )
