"""One cycle's kinematics: each arm's tool pose, Jacobian and J̇q̇, read from Pinocchio once.

Frames, constraints, sensing and recording all read this snapshot instead of asking the
model again. It is valid until the model is next updated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

from forcectl.types import Matrix, Vector


@dataclass(frozen=True, slots=True)
class ArmKinematics:
    """An arm's tool frame at this cycle's (q, q̇), world-aligned."""

    position: Vector
    """Tool position [m]."""
    rotation: Matrix
    """Tool rotation."""
    J: Matrix
    """Geometric Jacobian (6 × n, robot-file column order) (5.2)."""
    bias: Vector
    """J̇ q̇ (6): the tool's classical acceleration with q̈ = 0."""


class ToolFrames(Protocol):
    """What a snapshot reads its arms from (``RobotModel``, after its ``update``)."""

    generation: int
    """Counts updates: a snapshot of an earlier one is stale."""

    def tool_pose(self, arm: str) -> tuple[Vector, Matrix]: ...

    def tool_jacobian(self, arm: str) -> Matrix: ...

    def tool_bias_acceleration(self, arm: str) -> Vector: ...


class Kinematics:
    """The snapshot of one ``RobotModel.update(q, qd)``; each arm is read on first use:
    ``pose`` alone (an arm that only holds the surface), or everything with ``arm``."""

    def __init__(self, model: ToolFrames, q: Vector, qd: Vector) -> None:
        """Made by ``RobotModel.kinematics(q, qd)`` right after its update; ``q`` and ``qd``
        [rad, rad/s] are kept by reference (the plant's arrays: read them this cycle)."""
        self.model = model
        self.q = q
        self.qd = qd
        self._generation = model.generation
        self._poses: dict[str, tuple[Vector, Matrix]] = {}
        self._arms: dict[str, ArmKinematics] = {}
        self._jacobians: dict[str, Matrix] = {}

    def _current(self) -> ToolFrames:
        if self.model.generation != self._generation:
            raise RuntimeError("kinematics snapshot read after the model was updated again")
        return self.model

    def pose(self, name: str) -> tuple[Vector, Matrix]:
        """The arm's tool position [m] and rotation."""
        pose = self._poses.get(name)
        if pose is None:
            pose = self._poses[name] = self._current().tool_pose(name)
        return pose

    def jacobian(self, name: str) -> Matrix:
        """The arm's tool Jacobian (6 × n, world-aligned), without its J̇q̇."""
        J = self._jacobians.get(name)
        if J is None:
            J = self._jacobians[name] = self._current().tool_jacobian(name)
        return J

    def arm(self, name: str) -> ArmKinematics:
        """The arm's tool pose, Jacobian and J̇q̇."""
        arm = self._arms.get(name)
        if arm is None:
            position, rotation = self.pose(name)
            J = self.jacobian(name)
            bias = self._current().tool_bias_acceleration(name)
            arm = self._arms[name] = ArmKinematics(position, rotation, J, bias)
        return arm
