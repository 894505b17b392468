"""Rigid-body terms of (6.1) on the shipped robots, checked against each other and by FD."""

from __future__ import annotations

import numpy as np

from forcectl.model.dynamics import RobotDynamics
from forcectl.model.robot import RobotModel
from tests.model.fdhelp import line_derivatives


def _state(robot: RobotModel, seed: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    q = robot.lower + (robot.upper - robot.lower) * rng.uniform(0.2, 0.8, robot.n)
    return q, rng.uniform(-1, 1, robot.n), rng.uniform(-2, 2, robot.n)


def test_mass_matrix_is_symmetric_positive_definite(robot: RobotModel):
    dyn = RobotDynamics(robot)
    for seed in range(3):
        B = dyn.mass_matrix(_state(robot, seed)[0])
        assert np.array_equal(B, B.T)  # pin 4.1 fills both triangles
        assert np.linalg.eigvalsh(B).min() > 0


def test_inverse_dynamics_is_b_qdd_plus_c_qd_plus_g(robot: RobotModel):
    dyn = RobotDynamics(robot)
    for seed in range(3):
        q, qd, qdd = _state(robot, seed)
        expected = dyn.mass_matrix(q) @ qdd + dyn.coriolis_matrix(q, qd) @ qd + dyn.gravity(q)
        np.testing.assert_allclose(dyn.inverse_dynamics(q, qd, qdd), expected, atol=1e-9)
        np.testing.assert_allclose(dyn.inverse_dynamics(q, 0 * qd, 0 * qdd), dyn.gravity(q))


def test_bdot_minus_2c_is_skew_symmetric(robot: RobotModel):
    """(6.4): Ḃ = C + Cᵀ, with Ḃ by a central difference of B along q̇."""
    dyn = RobotDynamics(robot)
    q, qd, _ = _state(robot, 7)
    Bdot, _ = line_derivatives(lambda t: dyn.mass_matrix(q + t * qd), h=1e-5)
    C = dyn.coriolis_matrix(q, qd)
    S = Bdot - 2 * C
    np.testing.assert_allclose(S, -S.T, atol=1e-6)


def test_effort_limits_are_the_urdfs(baxter: RobotModel):
    dyn = RobotDynamics(baxter)
    limits = dict(zip(baxter.names, dyn.effort_max, strict=True))
    # Baxter's URDF: shoulder and elbow joints 50 N·m, wrist joints 15 N·m
    assert limits["left_s0"] == 50.0 and limits["right_e1"] == 50.0
    assert limits["left_w0"] == 15.0 and limits["right_w2"] == 15.0


def test_results_are_not_overwritten_by_the_next_call(robot: RobotModel):
    """Each term is the caller's own array: Pinocchio's next computation (another state)
    leaves an earlier result as it was (the robot file's order passes Pinocchio's arrays
    on without a copy when the orders agree)."""
    dyn = RobotDynamics(robot)
    q, qd, qdd = _state(robot, 11)
    first = {
        "tau": dyn.inverse_dynamics(q, qd, qdd),
        "B": dyn.mass_matrix(q),
        "C": dyn.coriolis_matrix(q, qd),
        "g": dyn.gravity(q),
    }
    kept = {k: v.copy() for k, v in first.items()}
    q2, qd2, qdd2 = _state(robot, 12)
    dyn.inverse_dynamics(q2, qd2, qdd2)
    dyn.mass_matrix(q2)
    dyn.coriolis_matrix(q2, qd2)
    dyn.gravity(q2)
    for key, value in first.items():
        assert np.array_equal(value, kept[key]), key
    robot.update(q, qd)
    arm = next(iter(robot.arms))
    J, (p, R), a = robot.tool_jacobian(arm), robot.tool_pose(arm), robot.tool_bias_acceleration(arm)
    saved = [x.copy() for x in (J, p, R, a)]
    robot.update(q2, qd2)
    robot.tool_jacobian(arm), robot.tool_pose(arm), robot.tool_bias_acceleration(arm)
    for now, then in zip((J, p, R, a), saved, strict=True):
        assert np.array_equal(now, then)
