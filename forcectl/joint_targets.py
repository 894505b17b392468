"""Where a joint move goes: the target of a ``joint_move`` phase, checked against the
robot's arms and limits, or the posture that puts the tool at a ``tool_pose`` (inverse
kinematics from the posture the earlier phases leave). Each failure is a ``SpecError``
naming the file, line and field (``LoadedTask.error``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from forcectl.model.ik import aligned_rotation, solve_tool_pose
from forcectl.model.robot import RobotModel
from forcectl.model.surface import Surface
from forcectl.spec import task as ts
from forcectl.spec.load import LoadedTask


def joint_move_target(
    phase: ts.PhaseSpec, loc: Any, task: LoadedTask, model: RobotModel
) -> tuple[np.ndarray, np.ndarray]:
    """Active joints and their target for a ``joint_move`` phase: every named arm known,
    one value per joint, each within its limits."""
    assert phase.joint_move is not None
    active: list[int] = []
    target: list[float] = []
    for arm, values in phase.joint_move.items():
        if arm not in model.arms:
            raise task.error(
                (*loc, "joint_move", arm), f"unknown arm {arm!r}; the robot has {list(model.arms)}"
            )
        idx = model.arms[arm].joint_indices
        if len(values) != len(idx):
            raise task.error(
                (*loc, "joint_move", arm),
                f"{len(values)} values for the {len(idx)} joints of arm {arm!r}",
            )
        for k, (i, v) in enumerate(zip(idx, values, strict=True)):
            if not model.lower[i] <= v <= model.upper[i]:
                raise task.error(
                    (*loc, "joint_move", arm, k),
                    f"{model.names[i]} target {v:g} rad is outside its limits "
                    f"[{model.lower[i]:g}, {model.upper[i]:g}] rad",
                )
        active.extend(idx)
        target.extend(values)
    return np.array(active), np.array(target)


POSE_TOL = (1e-4, np.radians(0.1))
"""A tool pose is reached when the posture found is this close [m, rad]."""


def tool_pose_target(
    phase: ts.PhaseSpec,
    loc: tuple[Any, ...],
    task: LoadedTask,
    model: RobotModel,
    surface: Surface,
    q: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, str]:
    """Active joints, their target and a note, for a ``tool_pose`` phase: the posture,
    from ``q`` (the one the earlier phases leave), that puts the tool at the pose."""
    pose = phase.tool_pose
    assert pose is not None
    arm = pose.arm or task.spec.task_arm
    if arm not in model.arms:
        raise task.error(
            (*loc, "tool_pose", "arm"), f"unknown arm {arm!r}; the robot has {list(model.arms)}"
        )
    kin = model.kinematics(q, np.zeros(model.n))
    frame = surface.pose(kin) if pose.frame == "surface" else None
    R = frame.rotation if frame is not None else np.eye(3)
    origin = frame.position if frame is not None else np.zeros(3)
    direction = np.asarray(pose.tool_z, dtype=float)
    if not np.linalg.norm(direction) > 0:
        raise task.error((*loc, "tool_pose", "tool_z"), "tool_z must be a non-zero direction")
    target_p = origin + R @ np.asarray(pose.position, dtype=float)
    target_R = aligned_rotation(kin.arm(arm).rotation, np.array([0.0, 0.0, 1.0]), R @ direction)
    found = solve_tool_pose(model, arm, q, target_p, target_R)
    if found.position_error > POSE_TOL[0] or found.angle_error > POSE_TOL[1]:
        raise task.error(
            (*loc, "tool_pose"),
            f"phase {phase.name!r}: no posture within the joint limits reaches this pose from "
            f"the one before (closest: {1000 * found.position_error:.1f} mm and "
            f"{np.degrees(found.angle_error):.1f}° away)",
        )
    active = np.array(model.arms[arm].joint_indices)
    values = ", ".join(f"{v:.4f}" for v in found.q[active])
    note = f"phase {phase.name!r}: tool pose reached by {arm}: [{values}] rad"
    return active, found.q[active], note
