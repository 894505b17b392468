"""The motor torques a cycle's log carries on ``/joint_state`` (6.1):
τ = B(q) q̈ + C(q, q̇) q̇ + g(q) − J_cᵀ f, with the contact force f on the tool and, reversed,
on the arm that holds the surface.

One function fills them into a cycle's row (``forcectl.recording.cycle_row``) from its
q, q̇, q̈ and contact force. A run that writes its own log calls it with the cycle's
kinematics. With a log process, the run leaves the row's τ to it: the log's process builds
the same robot model from ``MotorTorques.recipe()`` and calls it there, on its own core
(work the run's cycle does not do). The same arithmetic on the same values: the
log is the same either way, to the bit (``tests/recording/test_cycle_row.py``).
"""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from forcectl.model.contact import contact_external
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.kinematics import Kinematics
from forcectl.model.robot import RobotModel
from forcectl.recording.cycle_row import SCALARS, CycleRow

TRUE_FORCE = SCALARS.index("true")
"""Where a row has the contact force's size [N] (0: no contact)."""


@dataclass(frozen=True)
class MotorTorques:
    """τ of (6.1) for the log, of one robot whose ``arm`` holds the tool and ``holder``
    (None: a fixed surface) the surface."""

    dynamics: RobotDynamics
    arm: str
    holder: str | None

    def fill(self, row: CycleRow, kin: Kinematics) -> None:
        """The row's τ, given the kinematics at its (q, q̇)."""
        magnitude = float(row.data[TRUE_FORCE])
        external = contact_external(
            kin, kin.arm(self.arm), self.holder, magnitude, row.contact_force
        )
        tau = self.dynamics.inverse_dynamics(row.position, row.velocity, row.acceleration)
        np.subtract(tau, external, out=row.torque)

    def fill_alone(self, row: CycleRow) -> None:
        """The row's τ, its kinematics computed here (the log's process)."""
        self.fill(row, self.dynamics.robot.kinematics(row.position, row.velocity))

    def recipe(self) -> bytes:
        """What ``from_recipe`` builds the same from, in another process."""
        robot = self.dynamics.robot
        return pickle.dumps((robot.spec, str(robot.robot_path), self.arm, self.holder))

    @classmethod
    def from_recipe(cls, recipe: bytes) -> MotorTorques:
        spec, robot_path, arm, holder = pickle.loads(recipe)
        return cls(RobotDynamics(RobotModel(spec, Path(robot_path))), arm, holder)
