"""A task's surface placed for a static press: its home posture's tool a given depth into
it, perpendicular to it, at the surface frame's origin (both plants' tests)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from forcectl.api import load
from forcectl.spec.scene import SurfaceSpec
from tests.locations import TASKS

TOOL_Z_TO_NORMAL = np.array([[0.0, 0.0, -1.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]])
"""R_tool @ this: a frame whose x axis is the tool's z (and y the tool's y)."""

CASES = {"panda": "wipe_circle_panda", "baxter": "wipe_circle"}
"""A surface fixed in the world (Panda) and one carried by the other arm (Baxter)."""


def pressing(task_name: str, stiffness: float, depth: float) -> SurfaceSpec:
    """The task's surface moved so that its home posture's tool is ``depth`` [m] into it,
    perpendicular to it."""
    task = load(TASKS / f"{task_name}.yaml")
    model, spec = task.model, task.task.spec
    q = task.phases[0].joint_target
    model.update(q, np.zeros(model.n))
    p, R = model.tool_pose(spec.task_arm)
    R_s = R @ TOOL_Z_TO_NORMAL
    origin = p - depth * R_s[:, 0]
    held = spec.scene.surface.held_by
    if held is None:
        rpy = np.degrees(pin.rpy.matrixToRpy(R_s))
        return SurfaceSpec(pose={"position": origin, "rpy_deg": rpy}, stiffness=stiffness)
    p_h, R_h = model.tool_pose(held)
    offset = R_h.T @ (origin - p_h)
    rpy = np.degrees(pin.rpy.matrixToRpy(R_h.T @ R_s))
    return SurfaceSpec(held_by=held, offset=offset, rpy_deg=rpy, stiffness=stiffness)
