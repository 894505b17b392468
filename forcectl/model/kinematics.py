"""One cycle's kinematics: each arm's tool pose, Jacobian and J̇q̇, read from Pinocchio once.

Frames, constraints, sensing and recording all read this snapshot instead of asking the
model again. It is valid until the model is next updated.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

from forcectl.types import Matrix, Vector

if TYPE_CHECKING:
    from forcectl.model.robot import RobotModel


@dataclass(frozen=True)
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


class Kinematics:
    """The snapshot of one ``RobotModel.update(q, qd)``; each arm is read on first use."""

    def __init__(self, model: RobotModel, q: Vector, qd: Vector) -> None:
        self.model = model
        self.q = q
        self.qd = qd
        self._generation = model.generation
        self._arms: dict[str, ArmKinematics] = {}

    def arm(self, name: str) -> ArmKinematics:
        cached = self._arms.get(name)
        if cached is None:
            model = self.model
            if model.generation != self._generation:
                raise RuntimeError("kinematics snapshot read after the model was updated again")
            position, rotation = model.tool_pose(name)
            cached = ArmKinematics(
                position, rotation, model.tool_jacobian(name), model.tool_bias_acceleration(name)
            )
            self._arms[name] = cached
        return cached
