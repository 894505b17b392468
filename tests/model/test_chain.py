"""The compiled kinematics (``forcectl.model.chain``) against Pinocchio's own answers:
``forwardKinematics(q, q̇, 0)``, ``getFrameJacobian`` and ``getFrameClassicalAcceleration``
(LOCAL_WORLD_ALIGNED), on the shipped robots and on a made-up tree with every joint kind
the kernel takes."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from forcectl.errors import SpecError
from forcectl.model.chain import joint_tree
from forcectl.model.robot import RobotModel
from tests.model.conftest import build_robot

LWA = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED


def pinocchio_tools(
    model: pin.Model, frames: list[int], q: np.ndarray, qd: np.ndarray
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]]:
    """(position, rotation, J, J̇q̇) of each frame, by Pinocchio, in its joint order."""
    data = model.createData()
    pin.forwardKinematics(model, data, q, qd, np.zeros(model.nv))
    pin.computeJointJacobians(model, data, q)
    pin.updateFramePlacements(model, data)
    return [
        (
            data.oMf[f].translation.copy(),
            data.oMf[f].rotation.copy(),
            pin.getFrameJacobian(model, data, f, LWA),
            pin.getFrameClassicalAcceleration(model, data, f, LWA).vector.copy(),
        )
        for f in frames
    ]


@pytest.mark.parametrize("name", ["panda", "baxter", "ur5"])
def test_the_shipped_robots_tools_are_pinocchios(name: str) -> None:
    robot = build_robot(name)
    rng = np.random.default_rng(7)
    for _ in range(20):
        q = rng.uniform(robot.lower, robot.upper)
        qd = rng.normal(size=robot.n)
        kin = robot.kinematics(q, qd)
        frames = [arm.tool_frame for arm in robot.arms.values()]
        expected = pinocchio_tools(robot.model, frames, robot.to_pin(q), robot.to_pin(qd))
        for arm_name, (p, R, J, bias) in zip(robot.arms, expected, strict=True):
            arm = kin.arm(arm_name)
            np.testing.assert_allclose(arm.position, p, atol=1e-12)
            np.testing.assert_allclose(arm.rotation, R, atol=1e-12)
            np.testing.assert_allclose(arm.J, robot.from_pin(J.T).T, atol=1e-12)
            np.testing.assert_allclose(arm.bias, bias, atol=1e-11)


def _placement(rng: np.random.Generator) -> pin.SE3:
    return pin.SE3(pin.exp3(rng.normal(size=3)), rng.normal(size=3) * 0.3)


def _tree(rng: np.random.Generator, kinds: list[pin.JointModel]) -> tuple[pin.Model, list[int]]:
    """A branching tree (joint k hangs on joint (k − 1) // 2) with a tool at each leaf."""
    model = pin.Model()
    for k, kind in enumerate(kinds):
        parent = 0 if k == 0 else (k - 1) // 2 + 1
        model.addJoint(parent, kind, _placement(rng), f"j{k}")
    leaves = [j for j in range(1, model.njoints) if j not in set(model.parents[1:])]
    frames = [
        model.addFrame(pin.Frame(f"tool{j}", j, 0, _placement(rng), pin.FrameType.OP_FRAME))
        for j in leaves
    ]
    return model, frames


def _unit(v: list[float]) -> np.ndarray:
    return np.array(v) / np.linalg.norm(v)


KINDS = [
    pin.JointModelRX(),
    pin.JointModelPY(),
    pin.JointModelRevoluteUnaligned(_unit([1.0, -2.0, 0.5])),
    pin.JointModelRZ(),
    pin.JointModelPrismaticUnaligned(_unit([0.3, 0.4, -1.0])),
    pin.JointModelRY(),
    pin.JointModelPX(),
]


def test_every_joint_kind_of_a_branching_tree_in_any_column_order() -> None:
    rng = np.random.default_rng(11)
    model, frames = _tree(rng, KINDS)
    n = model.nv
    columns = rng.permutation(n)  # Pinocchio's velocity index v goes to column columns[v]
    chain = joint_tree(model, frames, columns)
    block = 18 + 6 * n
    for _ in range(20):
        q, qd = rng.uniform(-2, 2, n), rng.normal(size=n)
        out = np.empty(chain.size)
        ours_q, ours_qd = np.empty(n), np.empty(n)
        ours_q[columns], ours_qd[columns] = q, qd
        chain.update(ours_q, ours_qd, out)
        for t, (p, R, J, bias) in enumerate(pinocchio_tools(model, frames, q, qd)):
            at = out[t * block : (t + 1) * block]
            np.testing.assert_allclose(at[:3], p, atol=1e-12)
            np.testing.assert_allclose(at[3:12].reshape(3, 3), R, atol=1e-12)
            J_ours = at[12 : 12 + 6 * n].reshape(6, n)
            np.testing.assert_allclose(J_ours[:, columns], J, atol=1e-12)
            np.testing.assert_allclose(at[12 + 6 * n :], bias, atol=1e-11)


@pytest.mark.parametrize(
    "kind", [pin.JointModelHZ(0.1), pin.JointModelSpherical(), pin.JointModelRUBZ()]
)
def test_a_joint_neither_revolute_nor_prismatic_is_refused(kind: pin.JointModel) -> None:
    model, frames = _tree(np.random.default_rng(3), [pin.JointModelRX(), kind])
    with pytest.raises(SpecError, match="neither revolute nor prismatic"):
        joint_tree(model, frames, np.arange(model.nv))


def test_a_snapshot_is_read_only_and_outlives_the_next_update(panda: RobotModel) -> None:
    q = np.zeros(panda.n)
    p, _ = panda.kinematics(q, q).pose("arm")
    before = p.copy()
    with pytest.raises(ValueError, match="read-only"):
        p += 1.0
    panda.update(q + 0.3, q)
    np.testing.assert_array_equal(p, before)  # its own update's, not the next one's
    assert not np.allclose(panda.tool_pose("arm")[0], before)


def test_the_kernel_refuses_arrays_of_the_wrong_size(panda: RobotModel) -> None:
    chain = panda._chain
    with pytest.raises(ValueError, match="one value per joint"):
        chain.update(np.zeros(panda.n + 1), np.zeros(panda.n), np.empty(chain.size))
    with pytest.raises(ValueError, match="size doubles"):
        chain.update(np.zeros(panda.n), np.zeros(panda.n), np.empty(chain.size - 1))
