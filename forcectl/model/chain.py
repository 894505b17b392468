"""The robot's joint tree as the compiled kinematics reads it (``forcectl._kernels.Chain``).

Pinocchio builds the reduced model from the URDF once; its joints' placements, axes and
parents, and the tools' frames, go to the kernel, which then gives every arm's tool pose,
world-aligned Jacobian (5.2) and J̇ q̇ in one call a cycle: what ``forwardKinematics``,
``computeJointJacobians``, ``updateFramePlacements`` and a ``getFrame…`` call per arm and
quantity gave, at a fraction of their cost (each Python call into Pinocchio costs about
a microsecond; ``benchmarks/NOTES.md``). ``tests/model/test_chain.py`` holds it to
Pinocchio's own answers.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin
from numpy.typing import NDArray

from forcectl import _kernels
from forcectl.errors import SpecError


def joint_tree(
    model: pin.Model, tool_frames: Sequence[int], columns: NDArray[np.int64]
) -> _kernels.Chain:
    """The kernel's tree of ``model``'s joints (each revolute or prismatic, one DoF) with
    ``tool_frames`` (Pinocchio frame ids) as its tools; ``columns[v]``: where Pinocchio's
    velocity index v goes in the robot file's joint order."""
    data = model.createData()
    pin.forwardKinematics(model, data, pin.neutral(model))  # the joints' motion subspaces
    joints = range(1, model.njoints)
    R = np.array([model.jointPlacements[j].rotation for j in joints]).reshape(-1, 3, 3)
    p = np.array([model.jointPlacements[j].translation for j in joints]).reshape(-1, 3)
    axes, revolute = np.zeros((len(joints), 3)), np.zeros(len(joints), dtype=np.int64)
    for i, j in enumerate(joints):
        S = np.asarray(data.joints[j].S)  # [linear; angular], in the joint's frame
        one_dof = S.size == 6 and model.joints[j].nq == 1  # not a continuous (cos, sin)
        linear, angular = (S.reshape(6)[:3], S.reshape(6)[3:]) if one_dof else (S, S)
        if not one_dof or np.any(angular) == np.any(linear):
            raise SpecError(
                f"joint {model.names[j]!r} is neither revolute nor prismatic with one "
                f"coordinate ({model.joints[j].shortname()})",
                ("arms",),
            )
        revolute[i] = bool(np.any(angular))
        axes[i] = angular if revolute[i] else linear
    frames = [model.frames[f] for f in tool_frames]
    return _kernels.Chain(
        parents=np.array([model.parents[j] - 1 for j in joints], dtype=np.int64),
        R=np.ascontiguousarray(R),
        p=p,
        axes=axes,
        revolute=revolute,
        columns=np.array([columns[model.joints[j].idx_v] for j in joints], dtype=np.int64),
        tool_joints=np.array([f.parentJoint - 1 for f in frames], dtype=np.int64),
        tool_R=np.array([f.placement.rotation for f in frames]).reshape(-1, 3, 3),
        tool_p=np.array([f.placement.translation for f in frames]).reshape(-1, 3),
        n=model.nv,
    )
