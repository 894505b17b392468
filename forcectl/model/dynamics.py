"""Rigid-body dynamics of the robot model (6.1): B(q), C(q, q̇), g(q), inverse dynamics.

Everything in the robot file's joint order, like the rest of ``RobotModel``. Pinocchio
computes the terms on the reduced model (locked joints held at their reference values).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from forcectl.model.robot import RobotModel
from forcectl.types import Matrix, Vector


class RobotDynamics:
    """B q̈ + C q̇ + g of (6.1) for one ``RobotModel`` (its own Pinocchio data)."""

    def __init__(self, robot: RobotModel) -> None:
        self.robot = robot
        self.data = robot.model.createData()
        perm = robot.from_pin(np.arange(robot.n))
        self._perm = perm.astype(int)
        self._square = np.ix_(self._perm, self._perm)
        """Rows and columns of a Pinocchio matrix in the robot file's order."""
        self._in_order = robot.in_pin_order
        # Pinocchio's functions return arrays of their own (pin 4.1; tests/model asserts
        # it), so in the robot file's order a result is passed on as it is
        self.effort_max = np.asarray(robot.model.effortLimit, dtype=float)[self._perm].copy()
        """Joint torque limits from the URDF [N·m] (τ_i,max of 6.13, 6.15)."""

    def _pin(self, x: Vector) -> Vector:
        return self.robot.to_pin(x)  # float64, in Pinocchio's order

    def inverse_dynamics(self, q: Vector, qd: Vector, qdd: Vector) -> Vector:
        """τ = B(q) q̈ + C(q, q̇) q̇ + g(q) [N·m] (6.1 without friction and contact)."""
        to_pin = self.robot.to_pin  # every cycle's log: no second float conversion
        tau = pin.rnea(self.robot.model, self.data, to_pin(q), to_pin(qd), to_pin(qdd))
        return self.robot.from_pin(tau)

    def _matrix(self, X: Matrix) -> Matrix:
        return np.asarray(X) if self._in_order else np.asarray(X)[self._square]

    def bias(self, q: Vector, qd: Vector) -> Vector:
        """h = C(q, q̇) q̇ + g(q) [N·m]: RNEA with q̈ = 0."""
        return self.inverse_dynamics(q, qd, np.zeros_like(np.asarray(qd, dtype=float)))

    def mass_matrix(self, q: Vector) -> Matrix:
        """B(q), symmetric (pin 4.1 fills both triangles)."""
        B = pin.crba(self.robot.model, self.data, self._pin(q))
        return self._matrix(B)

    def coriolis_matrix(self, q: Vector, qd: Vector) -> Matrix:
        """C(q, q̇) with Ḃ − 2C skew-symmetric (6.4), as the observer's Cᵀ q̇ needs."""
        C = pin.computeCoriolisMatrix(self.robot.model, self.data, self._pin(q), self._pin(qd))
        return self._matrix(C)

    def gravity(self, q: Vector) -> Vector:
        """g(q) [N·m]."""
        g = pin.computeGeneralizedGravity(self.robot.model, self.data, self._pin(q))
        return self.robot.from_pin(g)

    def momentum(self, q: Vector, qd: Vector) -> Vector:
        """p = B(q) q̇ (6.2)."""
        return self.mass_matrix(q) @ np.asarray(qd, dtype=float)


def contact_torques(J: Matrix, force: Vector) -> Vector:
    """τ_ext = Jᵀ [f; 0] [N·m]: the joint torques of a force ``f`` [N] (world frame) applied
    at the point whose world-aligned geometric Jacobian is ``J`` (6 × n), as it enters (6.1):
    B q̈ + C q̇ + g = τ + τ_ext."""
    return np.asarray(J[:3].T @ np.asarray(force, dtype=float))
