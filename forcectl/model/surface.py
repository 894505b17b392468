"""Where the contact surface is: held by an arm's tool (Fig. 5.1) or fixed in the world."""

from __future__ import annotations

from typing import Protocol

import numpy as np

from forcectl.model.euler import rpy_matrix
from forcectl.model.frames import FramePose
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.model.relative import offset_frame
from forcectl.spec.base import Vec3


class WorldPose(Protocol):
    """A pose fixed in the world: ``position`` [m], ``rpy_deg`` roll, pitch, yaw [deg]."""

    @property
    def position(self) -> Vec3: ...

    @property
    def rpy_deg(self) -> Vec3: ...


class SurfacePlacement(Protocol):
    """Where the task file puts the surface (its ``scene.surface``, ``SurfaceSpec``): held
    by an arm's tool with an ``offset`` [m] and ``rpy_deg`` [deg] in that tool's frame, or
    at a fixed world ``pose``. The model reads only these fields, so it needs nothing of
    the task file's models (which sit above the constraints, and these above the model)."""

    @property
    def held_by(self) -> str | None: ...

    @property
    def offset(self) -> Vec3: ...

    @property
    def rpy_deg(self) -> Vec3: ...

    @property
    def pose(self) -> WorldPose | None: ...


class Surface:
    """The surface frame: origin on the surface, x axis the normal pointing into it."""

    def __init__(self, spec: SurfacePlacement) -> None:
        self.spec = spec
        if spec.pose is not None:
            self._fixed: FramePose | None = FramePose(
                np.array(spec.pose.position), rpy_matrix(np.radians(spec.pose.rpy_deg))
            )
        else:
            self._fixed = None
        self._offset = np.array(spec.offset)
        self._offset_rot = rpy_matrix(np.radians(spec.rpy_deg))
        self._at_tool = not self._offset.any() and not any(spec.rpy_deg)
        """The frame is the holding arm's tool frame itself (no offset, the default)."""

    def motion(self, kin: Kinematics) -> ArmKinematics:
        """The frame's pose, Jacobian (all joints) and J̇q̇, from its holding arm's tool
        (an arm must hold it)."""
        assert self.spec.held_by is not None
        return offset_frame(kin.arm(self.spec.held_by), self._offset, self._offset_rot, kin.qd)

    def pose(self, kin: Kinematics) -> FramePose:
        """Current pose, from this cycle's kinematics when an arm holds the surface."""
        if self._fixed is not None:
            return self._fixed
        assert self.spec.held_by is not None
        p, R = kin.pose(self.spec.held_by)
        if self._at_tool:
            return FramePose(p, R)
        return FramePose(p + R @ self._offset, R @ self._offset_rot)
