"""The kinematic world behind the seam: its samples, and its torque sensors against
Pinocchio's RNEA with the contact on both arms.

The expected torques come from ``pin.rnea(model, data, q, v, a, fext)`` with the contact
force at the tool's point as a spatial force on the tool's body and, reversed, on the body
of the arm that holds the surface, plus the true friction: a computation that shares
neither the contact Jacobian, the mass matrix nor the bias with the world's.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from forcectl.api import load
from forcectl.model.robot import RobotModel
from forcectl.recording.writer import LogWriter
from forcectl.run.loop import Runner
from forcectl.run.worlds import kinematic_world
from forcectl.solvers import get_solver
from forcectl.stack import CompiledTask
from forcectl.world.kinematic.world import KinematicWorld
from forcectl.world.seam import Command, JointState, Observation
from tests.locations import TASKS

QUIET = [  # no noise nor bias: the reading is the model's torque
    "phases.wipe.path.circle.turns=0.02",
    "sensing.torque_noise=0",
    "sensing.torque_bias=0",
]


@dataclass
class Sample:
    stamp: int
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    force: float
    normal: np.ndarray
    torques: np.ndarray


class Recording:
    """A kinematic world whose every observation is kept, with the plant's q̈."""

    def __init__(self, inner: KinematicWorld) -> None:
        self.inner = inner
        self.Ts, self.joint_names = inner.Ts, inner.joint_names
        self.samples: list[Sample] = []

    def observe(self) -> Observation:
        seen = self.inner.observe()
        assert seen.contact is not None and seen.torques is not None
        self.samples.append(
            Sample(
                seen.stamp, seen.q.copy(), seen.qd.copy(), self.inner.plant.qdd.copy(),
                seen.contact.force, seen.contact.normal.copy(), seen.torques.copy(),
            )
        )  # fmt: skip
        return seen

    def joint_state(self) -> JointState:
        return self.inner.joint_state()

    def apply(self, command: Command) -> None:
        self.inner.apply(command)


def _rnea_with_contact(robot: RobotModel, s: Sample, holder: str) -> np.ndarray:
    """τ by RNEA with the surface's force on the tool (left) at the tool's point, and its
    reaction on the holding arm's body at the same point."""
    model, data = robot.model, robot.model.createData()
    q = robot.to_pin(s.q)
    pin.forwardKinematics(model, data, q)
    pin.updateFramePlacements(model, data)
    point = data.oMf[robot.arms["left"].tool_frame].translation
    on_tool = -s.force * s.normal
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for arm, force in (("left", on_tool), (holder, -on_tool)):
        joint = model.frames[robot.arms[arm].tool_frame].parentJoint
        fext[joint] += data.oMi[joint].actInv(pin.Force(force, np.cross(point, force)))
    tau = pin.rnea(model, data, q, robot.to_pin(s.qd), robot.to_pin(s.qdd), fext)
    return robot.from_pin(np.asarray(tau))


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[CompiledTask, Recording]:
    task = load(TASKS / "wipe_circle_sensorless.yaml", QUIET)
    world = Recording(kinematic_world(task))
    log = LogWriter(Path(tmp_path_factory.mktemp("world")) / "log.mcap")
    outcome = Runner(task, log, get_solver(task.task.spec.solver), world=world).run()
    log.close()
    assert outcome.status == "completed", outcome.message
    return task, world


def test_the_sensors_are_read_once_a_sample(recorded: tuple[CompiledTask, Recording]) -> None:
    """Observed again without a command (a phase's switch), the world reports the same
    sample: its stamp and its torques; each command makes the next sample."""
    _, world = recorded
    samples = world.samples
    again = [(a, b) for a, b in itertools.pairwise(samples) if a.stamp == b.stamp]
    assert len(again) >= 3  # home -> approach -> wipe -> retract
    for a, b in again:
        np.testing.assert_array_equal(a.torques, b.torques)
    stamps = [s.stamp for s in samples]
    assert stamps[0] == 0 and all(b - a in (0, 1) for a, b in itertools.pairwise(stamps))


def test_the_torques_are_rneas_with_the_contact_on_both_arms_and_the_friction(
    recorded: tuple[CompiledTask, Recording],
) -> None:
    task, world = recorded
    robot = task.model
    assert task.sensing.true_friction is not None
    friction = task.sensing.true_friction.for_joints(robot.names)
    holder = task.surface.spec.held_by
    touching = [s for s in world.samples if s.force > 0.5]
    free = [s for s in world.samples if s.force == 0.0 and s.qd.any()]
    assert len(touching) > 100 and len(free) > 100
    for s in touching[::25] + free[::100]:
        expected = _rnea_with_contact(robot, s, holder) + friction.torque(s.qd)
        np.testing.assert_allclose(s.torques, expected, rtol=1e-9, atol=1e-9)
