"""The simulated joint torque sensor: (6.1) terms, seeded noise of the stated size."""

from __future__ import annotations

import numpy as np

from forcectl.estimation.friction import load_friction
from forcectl.world.kinematic.torques import ContactLoad, JointTorqueSensor
from tests.locations import ROBOTS


def test_torque_is_inverse_dynamics_plus_friction_minus_contact(baxter_dynamics):
    dyn = baxter_dynamics
    rng = np.random.default_rng(0)
    robot = dyn.robot
    q = robot.lower + (robot.upper - robot.lower) * rng.uniform(0.3, 0.7, robot.n)
    qd, qdd = rng.uniform(-0.5, 0.5, robot.n), rng.uniform(-1, 1, robot.n)
    friction = load_friction(ROBOTS / "baxter_friction.yaml")
    robot.update(q, qd)
    J = robot.tool_jacobian("left")
    wrench = np.array([1.0, 2.0, 3.0, 0.0, 0.0, 0.5])
    tau = JointTorqueSensor(dyn, friction).measure(q, qd, qdd, ContactLoad(J, wrench))
    expected = (
        dyn.mass_matrix(q) @ qdd
        + dyn.coriolis_matrix(q, qd) @ qd
        + dyn.gravity(q)
        + friction.for_joints(robot.names).torque(qd)
        - J.T @ wrench
    )
    np.testing.assert_allclose(tau, expected, atol=1e-9)


def test_noise_and_bias_are_as_stated_and_seeded(baxter_dynamics):
    dyn = baxter_dynamics
    n = dyn.robot.n
    q, z = dyn.robot.lower * 0.5 + dyn.robot.upper * 0.5, np.zeros(n)
    std = np.linspace(0.05, 0.5, n)
    sensor = JointTorqueSensor(dyn, noise_std=std, bias=0.2, seed=3)
    truth = sensor.true_torque(q, z, z)
    samples = np.array([sensor.measure(q, z, z) for _ in range(4000)]) - truth
    np.testing.assert_allclose(samples.mean(axis=0), 0.2, atol=4 * std.max() / np.sqrt(4000))
    np.testing.assert_allclose(samples.std(axis=0), std, rtol=0.06)
    # the same seed gives the same readings; another seed does not
    again = JointTorqueSensor(dyn, noise_std=std, bias=0.2, seed=3)
    other = JointTorqueSensor(dyn, noise_std=std, bias=0.2, seed=4)
    first = np.array([again.measure(q, z, z) for _ in range(3)])
    np.testing.assert_allclose(first, samples[:3] + truth, rtol=0, atol=1e-12)
    assert not np.array_equal(other.measure(q, z, z), first[0])
