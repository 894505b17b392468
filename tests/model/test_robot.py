"""RobotModel: joint order, limits, tool frame (5.1), Jacobian (5.2) and J̇q̇ (finite differences)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest
import yaml

from forcectl.model.robot import RobotModel
from forcectl.spec.load import load_robot
from tests.locations import ROBOTS
from tests.model.fdhelp import central_diff, line_derivatives, rotation_diff

PANDA_Q = np.array([-0.0044, 0.2061, 0.0042, -2.4011, -0.0017, 2.6072, 0.5347])


def postures(model: RobotModel, count: int, seed: int) -> list[np.ndarray]:
    """Random postures inside the limits, with a margin."""
    rng = np.random.default_rng(seed)
    margin = 0.1 * (model.upper - model.lower)
    return [rng.uniform(model.lower + margin, model.upper - margin) for _ in range(count)]


def pose_at(model: RobotModel, arm: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    model.update(q, np.zeros(model.n))
    return model.tool_pose(arm)


def file_joint_order(name: str) -> list[str]:
    data = yaml.safe_load((ROBOTS / f"{name}.yaml").read_text())
    return [j for arm in data["arms"].values() for j in arm["joints"]]


def test_joint_order_is_robot_file_order(robot: RobotModel) -> None:
    assert robot.names == file_joint_order(robot.name)
    assert robot.n == len(robot.names)
    start = 0
    for arm_name, arm in robot.spec.arms.items():
        indices = robot.arms[arm_name].joint_indices
        assert indices == tuple(range(start, start + len(arm.joints)))
        start += len(arm.joints)


def test_to_pin_places_each_joint_at_its_pinocchio_index(robot: RobotModel) -> None:
    for i, name in enumerate(robot.names):
        x = np.zeros(robot.n)
        x[i] = 1.0
        xp = robot.to_pin(x)
        idx = robot.model.joints[robot.model.getJointId(name)].idx_q
        assert xp[idx] == 1.0 and np.count_nonzero(xp) == 1
        np.testing.assert_array_equal(robot.from_pin(xp), x)


def test_limit_arrays(robot: RobotModel) -> None:
    for arr in (robot.lower, robot.upper, robot.vel_max, robot.acc_max):
        assert arr.shape == (robot.n,)
    assert np.all(robot.lower < robot.upper)
    acc = [a for arm in robot.spec.arms.values() for a in arm.acceleration_limits]
    np.testing.assert_array_equal(robot.acc_max, acc)
    for i, name in enumerate(robot.names):  # URDF limits, looked up by joint name
        jid = robot.model.getJointId(name)
        iq, iv = robot.model.joints[jid].idx_q, robot.model.joints[jid].idx_v
        assert robot.lower[i] == robot.model.lowerPositionLimit[iq]
        assert robot.upper[i] == robot.model.upperPositionLimit[iq]
        assert robot.vel_max[i] == robot.model.velocityLimit[iv]  # no override in the files


def test_shipped_limit_values() -> None:
    """Spot values from the URDFs / datasheet (Panda joint 4 upper −0.0698, Baxter s0 1.5 rad/s)."""
    spec, _ = load_robot(ROBOTS / "panda.yaml")
    panda = RobotModel(spec, (ROBOTS / "panda.yaml").resolve())
    assert panda.upper[3] == pytest.approx(-0.0698)
    assert panda.acc_max[1] == 7.5
    spec, _ = load_robot(ROBOTS / "baxter.yaml")
    baxter = RobotModel(spec, (ROBOTS / "baxter.yaml").resolve())
    assert baxter.n == 14
    assert baxter.vel_max[0] == pytest.approx(1.5)
    assert baxter.vel_max[6] == pytest.approx(4.0)


def test_reordered_robot_file(tmp_path: Path, baxter: RobotModel) -> None:
    """Arms and joints listed in another order: q follows the file, kinematics do not change."""
    data = yaml.safe_load((ROBOTS / "baxter.yaml").read_text())
    data["arms"] = {
        "right": {
            **data["arms"]["right"],
            "joints": data["arms"]["right"]["joints"][::-1],
            "acceleration_limits": data["arms"]["right"]["acceleration_limits"][::-1],
        },
        "left": data["arms"]["left"],
    }
    path = tmp_path / "baxter_reordered.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    spec, _ = load_robot(path)
    other = RobotModel(spec, path)
    order = [baxter.names.index(name) for name in other.names]
    assert other.names == data["arms"]["right"]["joints"] + data["arms"]["left"]["joints"]
    np.testing.assert_array_equal(other.lower, baxter.lower[order])
    np.testing.assert_array_equal(other.acc_max, baxter.acc_max[order])
    rng = np.random.default_rng(7)
    q = postures(baxter, 1, 3)[0]
    qd = rng.normal(size=14)
    baxter.update(q, qd)
    other.update(q[order], qd[order])
    for arm in ("left", "right"):
        p0, R0 = baxter.tool_pose(arm)
        p1, R1 = other.tool_pose(arm)
        np.testing.assert_allclose(p1, p0, atol=1e-12)
        np.testing.assert_allclose(R1, R0, atol=1e-12)
        np.testing.assert_allclose(
            other.tool_jacobian(arm), baxter.tool_jacobian(arm)[:, order], atol=1e-12
        )
        np.testing.assert_allclose(
            other.tool_bias_acceleration(arm), baxter.tool_bias_acceleration(arm), atol=1e-10
        )


def test_tool_is_8cm_along_flange_z(robot: RobotModel) -> None:
    data = robot.model.createData()
    for q in postures(robot, 3, 11):
        robot.update(q, np.zeros(robot.n))
        pin.framesForwardKinematics(robot.model, data, robot.to_pin(q))
        for arm_name, arm in robot.spec.arms.items():
            oMflange = data.oMf[robot.model.getFrameId(arm.flange)]
            p, R = robot.tool_pose(arm_name)
            expected = oMflange.translation + oMflange.rotation @ np.array([0.0, 0.0, 0.08])
            np.testing.assert_allclose(p, expected, atol=1e-12)
            np.testing.assert_allclose(R, oMflange.rotation, atol=1e-12)
            assert np.linalg.norm(p - oMflange.translation) == pytest.approx(0.08, abs=1e-12)


def test_tool_jacobian_by_finite_differences(robot: RobotModel) -> None:
    qs = postures(robot, 3, 21)
    if robot.name == "panda":
        qs.append(PANDA_Q)
    for q in qs:
        for arm in robot.arms:
            robot.update(q, np.zeros(robot.n))
            J = robot.tool_jacobian(arm)
            assert J.shape == (6, robot.n)
            Jv = central_diff(lambda x, arm=arm: pose_at(robot, arm, x)[0], q)
            Jw = rotation_diff(lambda x, arm=arm: pose_at(robot, arm, x)[1], q)
            np.testing.assert_allclose(J[:3], Jv, atol=1e-7)
            np.testing.assert_allclose(J[3:], Jw, atol=1e-7)
            others = [i for i in range(robot.n) if i not in robot.arms[arm].joint_indices]
            np.testing.assert_array_equal(J[:, others], 0.0)


def test_tool_bias_acceleration_by_finite_differences(robot: RobotModel) -> None:
    """J̇ q̇ = d/dt [J(q + t q̇)] q̇ at t = 0; linear part = d²p/dt² along q + t q̇."""
    rng = np.random.default_rng(31)
    qs = postures(robot, 3, 32)
    if robot.name == "panda":
        qs.append(PANDA_Q)
    h = 1e-6
    for q in qs:
        qd = rng.uniform(-1.0, 1.0, robot.n)
        for arm in robot.arms:
            robot.update(q, qd)
            bias = robot.tool_bias_acceleration(arm)

            def J_at(x: np.ndarray, arm: str = arm) -> np.ndarray:
                robot.update(x, np.zeros(robot.n))
                return robot.tool_jacobian(arm)

            fd = (J_at(q + h * qd) @ qd - J_at(q - h * qd) @ qd) / (2 * h)
            np.testing.assert_allclose(bias, fd, atol=1e-6)
            _, acc = line_derivatives(
                lambda t, arm=arm, q=q, qd=qd: pose_at(robot, arm, q + t * qd)[0]
            )
            np.testing.assert_allclose(bias[:3], acc, atol=2e-5)


def test_update_with_zero_velocity_has_no_bias(panda: RobotModel) -> None:
    panda.update(PANDA_Q, np.zeros(7))
    np.testing.assert_allclose(panda.tool_bias_acceleration("arm"), 0.0, atol=1e-14)


def test_crba_is_symmetric_positive_definite(robot: RobotModel) -> None:
    """design.md: pin 4.1's Python crba returns the full symmetric M (older ones: upper only)."""
    data = robot.model.createData()
    for q in postures(robot, 3, 41):
        M = pin.crba(robot.model, data, robot.to_pin(q))
        np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12)
        assert np.all(np.linalg.eigvalsh(M) > 0)
