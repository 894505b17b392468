"""Measured joint torques of a simulated robot (6.1), as a torque-sensing arm reports them.

``τ = B(q) q̈ + C(q, q̇) q̇ + g(q) + fr(q̇) − Jᵀ f_contact``: the plant still follows the
commanded accelerations; this is what the joint torque sensors (or motor currents) would
read while it does, with the "true" friction, Gaussian noise and a constant bias, seeded.
``f_contact`` is the wrench the environment exerts on the tool (world frame, at the tool
point), so that ``τ_ext = Jᵀ f_contact`` of (6.9) is what the observer should find.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from forcectl.model.dynamics import RobotDynamics
from forcectl.types import Matrix, Vector

if TYPE_CHECKING:
    from forcectl.estimation.friction import FrictionModel
    from forcectl.estimation.sensing import SensingSetup


@dataclass(slots=True)
class ContactLoad:
    """The environment's wrench on the tool and the Jacobian it acts through: a 6 × n
    Jacobian with ``[f; m]``, or the contact point's 3 × n with the force alone [N]."""

    jacobian: Matrix
    wrench: Vector


class JointTorqueSensor:
    """Joint torques from the rigid-body model, the true friction, noise and bias."""

    def __init__(
        self,
        dynamics: RobotDynamics,
        friction: FrictionModel | None = None,
        noise_std: float | Vector = 0.0,
        bias: float | Vector = 0.0,
        seed: int = 0,
    ) -> None:
        n = dynamics.robot.n
        self.dynamics = dynamics
        self.friction = friction.for_joints(dynamics.robot.names) if friction else None
        self.noise_std = np.broadcast_to(np.asarray(noise_std, dtype=float), (n,)).copy()
        self.bias = np.broadcast_to(np.asarray(bias, dtype=float), (n,)).copy()
        if (self.noise_std < 0).any():
            raise ValueError(f"JointTorqueSensor: noise_std must be >= 0, got {self.noise_std}")
        self.rng = np.random.default_rng(seed)

    @classmethod
    def simulating(cls, setup: SensingSetup, dynamics: RobotDynamics) -> JointTorqueSensor:
        """The sensors a task's ``sensing: observer`` simulates: its true friction, noise
        and bias (fractions of each joint's τ_max) and seed."""
        tau_max, spec = dynamics.effort_max, setup.spec
        return cls(
            dynamics,
            setup.true_friction,
            noise_std=spec.torque_noise * tau_max,
            bias=spec.torque_bias * tau_max,
            seed=spec.seed,
        )

    def true_torque(
        self, q: Vector, qd: Vector, qdd: Vector, load: ContactLoad | None = None
    ) -> Vector:
        """τ of (6.1) without noise or bias [N·m], with the contact's ``load``."""
        tau = self.dynamics.inverse_dynamics(q, qd, qdd)
        if self.friction is not None:
            tau = tau + self.friction.torque(qd)
        if load is not None:
            tau = tau - load.jacobian.T @ load.wrench  # τ_ext = Jᵀ f (6.9)
        return tau

    def measure(
        self, q: Vector, qd: Vector, qdd: Vector, load: ContactLoad | None = None
    ) -> Vector:
        """What the sensors read: the true torque plus bias and noise."""
        return self.read(self.true_torque(q, qd, qdd, load))

    def read(self, tau: Vector) -> Vector:
        """What the sensors read of a true torque ``tau`` [N·m] (a physics engine's motor
        torques, say): plus bias and noise."""
        return tau + self.bias + self.noise_std * self.rng.standard_normal(tau.shape)
