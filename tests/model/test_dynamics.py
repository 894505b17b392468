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
