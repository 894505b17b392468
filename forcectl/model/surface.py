"""Where the contact surface is: held by an arm's tool (Fig. 5.1) or fixed in the world."""

from __future__ import annotations

import numpy as np

from forcectl.model.euler import rpy_matrix
from forcectl.model.frames import FramePose
from forcectl.model.kinematics import Kinematics
from forcectl.spec.task import SurfaceSpec


class Surface:
    """The surface frame: origin on the surface, x axis the normal pointing into it."""

    def __init__(self, spec: SurfaceSpec) -> None:
        self.spec = spec
        if spec.pose is not None:
            self._fixed: FramePose | None = FramePose(
                np.array(spec.pose.position), rpy_matrix(np.radians(spec.pose.rpy_deg))
            )
        else:
            self._fixed = None
        self._offset = np.array(spec.offset)
        self._offset_rot = rpy_matrix(np.radians(spec.rpy_deg))

    def pose(self, kin: Kinematics) -> FramePose:
        """Current pose, from this cycle's kinematics when an arm holds the surface."""
        if self._fixed is not None:
            return self._fixed
        assert self.spec.held_by is not None
        p, R = kin.pose(self.spec.held_by)
        return FramePose(p + R @ self._offset, R @ self._offset_rot)
