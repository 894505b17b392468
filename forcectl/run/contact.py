"""The cycle's view of the tool, the surface and the contact, for the loop.

Where the surface is still (or its holding arm frozen), the tool is read in the world and
the task frame as the digest has it. Where the holding arm is in the problem, the tool is
read in the moving surface frame (``forcectl.model.relative``). The contact's force acts
on the tool and, reversed, on the arm that holds the surface (6.1).
"""

from __future__ import annotations

import numpy as np

from forcectl.constraints import JointDynamics, SurfaceMotion
from forcectl.model.dynamics import RobotDynamics, contact_torques
from forcectl.model.frames import FramePose, NormalKinematics, normal_kinematics
from forcectl.model.kinematics import ArmKinematics
from forcectl.model.relative import relative_motion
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
