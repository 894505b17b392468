"""The tool's motion in the surface frame the other arm holds, by finite differences.

Positions and rotations come from forward kinematics alone (``RobotModel.kinematics``);
every Jacobian and J̇q̇ term of ``forcectl.model.relative`` is compared with central
differences of them over random states of both of Baxter's arms.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.model.euler import rpy_matrix
from forcectl.model.relative import offset_frame, relative_motion
from forcectl.model.robot import RobotModel
from tests.model.fdhelp import central_diff, line_derivatives, rotation_diff

OFFSET = np.array([0.05, -0.02, 0.1])
"""The surface origin in the holding tool's axes [m] (as ``scene.surface.offset``)."""
ROTATION = rpy_matrix(np.radians([10.0, -20.0, 30.0]))


def _state(robot: RobotModel, seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    margin = 0.1 * (robot.upper - robot.lower)
    q = rng.uniform(robot.lower + margin, robot.upper - margin)
    qd = rng.uniform(-robot.vel_max, robot.vel_max)
    return q, qd


def _frames(robot: RobotModel, q: np.ndarray, qd: np.ndarray):
    kin = robot.kinematics(q, qd)
    tool = kin.arm("left")
    surface = offset_frame(kin.arm("right"), OFFSET, ROTATION, qd)
    return tool, surface


def _relative(robot: RobotModel, q: np.ndarray, qd: np.ndarray):
    tool, surface = _frames(robot, q, qd)
    return relative_motion(tool, surface, qd)


@pytest.mark.parametrize("seed", range(6))
def test_the_surface_frame_on_the_holding_tool(baxter: RobotModel, seed: int):
    q, qd = _state(baxter, seed)
    surface = _frames(baxter, q, qd)[1]
    position = central_diff(lambda x: _frames(baxter, x, qd)[1].position, q)
    rotation = rotation_diff(lambda x: _frames(baxter, x, qd)[1].rotation, q)
    np.testing.assert_allclose(surface.J[:3], position, atol=1e-7)
    np.testing.assert_allclose(surface.J[3:], rotation, atol=1e-7)
    # q̈ = 0 along q + t q̇: the second derivative of the position is J̇q̇
    _, acceleration = line_derivatives(lambda t: _frames(baxter, q + t * qd, qd)[1].position)
    np.testing.assert_allclose(surface.bias[:3], acceleration, atol=1e-5)


@pytest.mark.parametrize("seed", range(6))
def test_the_relative_jacobian_over_both_arms(baxter: RobotModel, seed: int):
    q, qd = _state(baxter, seed)
    rel = _relative(baxter, q, qd)
    position = central_diff(lambda x: _relative(baxter, x, qd).position, q)
    rotation = rotation_diff(lambda x: _relative(baxter, x, qd).rotation, q)
    np.testing.assert_allclose(rel.J[:3], position, atol=1e-7)
    np.testing.assert_allclose(rel.J[3:], rotation, atol=1e-7)  # ω in the frame's axes
    right = np.array(baxter.arms["right"].joint_indices)
    assert np.abs(rel.J[:, right]).max() > 0.1  # the holding arm moves the tool in the frame


@pytest.mark.parametrize("seed", range(6))
def test_the_relative_jdot_qdot_with_both_arms_moving(baxter: RobotModel, seed: int):
    """Along q(t) = q + t q̇ (q̈ = 0): r̈(0) and the derivative of ω_r are the bias."""
    q, qd = _state(baxter, seed)
    rel = _relative(baxter, q, qd)
    _, r_dd = line_derivatives(lambda t: _relative(baxter, q + t * qd, qd).position)
    np.testing.assert_allclose(rel.bias[:3], r_dd, atol=2e-5)
    w_d, _ = line_derivatives(lambda t: _relative(baxter, q + t * qd, qd).J[3:] @ qd)
    np.testing.assert_allclose(rel.bias[3:], w_d, atol=2e-5)
    # the frame's motion matters: the still-frame bias R_sᵀ b_t is far from it
    tool, surface = _frames(baxter, q, qd)
    still = surface.rotation.T @ tool.bias[:3]
    assert np.linalg.norm(still - rel.bias[:3]) > 1e-2


def test_a_still_holding_arm_gives_the_still_frame_terms(baxter: RobotModel):
    """q̇ = 0 on the holding arm: on the task arm's columns the relative Jacobian is
    R_sᵀ J_t, and the bias R_sᵀ b_t: the digest's (4.7, 5.13)."""
    q, qd = _state(baxter, 7)
    qd[np.array(baxter.arms["right"].joint_indices)] = 0.0
    tool, surface = _frames(baxter, q, qd)
    rel = relative_motion(tool, surface, qd)
    left = np.array(baxter.arms["left"].joint_indices)
    Rt = surface.rotation.T
    np.testing.assert_allclose(rel.J[:3, left], Rt @ tool.J[:3, left], atol=1e-12)
    np.testing.assert_allclose(rel.J[3:, left], Rt @ tool.J[3:, left], atol=1e-12)
    np.testing.assert_allclose(
        rel.bias, np.concatenate([Rt @ tool.bias[:3], Rt @ tool.bias[3:]]), atol=1e-12
    )
