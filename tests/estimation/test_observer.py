"""The momentum observer against the analytic first-order response of (6.8)."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.estimation.friction import load_friction
from forcectl.estimation.observer import MomentumObserver
from forcectl.model.dynamics import RobotDynamics
from forcectl.world.kinematic.torques import ContactLoad, JointTorqueSensor
from tests.locations import ROBOTS

TS = 0.004
K_O = 50.0


def _posture(dyn: RobotDynamics) -> np.ndarray:
    robot = dyn.robot
    return robot.lower + 0.4 * (robot.upper - robot.lower)


def _tool_jacobian(dyn: RobotDynamics, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
    dyn.robot.update(q, qd)
    return dyn.robot.tool_jacobian("left")


def test_residual_at_rest_is_the_exact_first_order_step_response(baxter_dynamics):
    """Constant wrench on the resting left tool: r_k = Jᵀ f (1 − exp(−K_o t_k)) (6.8)."""
    dyn = baxter_dynamics
    q, qd = _posture(dyn), np.zeros(dyn.robot.n)
    J = _tool_jacobian(dyn, q, qd)
    wrench = np.array([3.0, -1.0, 2.0, 0.1, 0.0, -0.2])
    sensor = JointTorqueSensor(dyn)
    observer = MomentumObserver(dyn, TS, gain=K_O)
    tau_ext = J.T @ wrench
    for k in range(200):
        r = observer.update(q, qd, sensor.measure(q, qd, 0 * qd, ContactLoad(J, wrench)))
        expected = tau_ext * (1.0 - np.exp(-K_O * k * TS))
        np.testing.assert_allclose(r, expected, atol=1e-9)
    assert np.abs(r - tau_ext).max() < 1e-4 * np.abs(tau_ext).max()  # settled after 0.8 s


def test_time_constant_is_one_over_the_gain(baxter_dynamics):
    """At t = 1/K_o the residual has reached 1 − 1/e of the step, for another gain too."""
    dyn = baxter_dynamics
    q, qd = _posture(dyn), np.zeros(dyn.robot.n)
    J = _tool_jacobian(dyn, q, qd)
    wrench = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0])
    gain = 25.0
    observer = MomentumObserver(dyn, TS, gain=gain)
    sensor = JointTorqueSensor(dyn)
    steps = round(1.0 / gain / TS)  # 10 cycles = 40 ms = 1/K_o
    for _ in range(steps + 1):
        r = observer.update(q, qd, sensor.measure(q, qd, 0 * qd, ContactLoad(J, wrench)))
    tau_ext = J.T @ wrench
    np.testing.assert_allclose(r, tau_ext * (1 - np.exp(-1.0)), rtol=1e-9, atol=1e-12)


def test_moving_arm_with_friction_finds_the_contact_torque(baxter_dynamics):
    """The arm moves (constant accelerations, integrated as the plant does) with the true
    friction in the measured torques and in the observer: after a few time constants r
    tracks Jᵀ f to within the momentum's integration error."""
    dyn = baxter_dynamics
    friction = load_friction(ROBOTS / "baxter_friction.yaml")
    n = dyn.robot.n
    q = _posture(dyn)
    qd = np.zeros(n)
    qdd = np.where(np.arange(n) < 7, 0.3, 0.0) * np.array([1, -1, 1, -1, 1, -1, 1] * 2)
    wrench = np.array([2.0, 1.0, -3.0, 0.0, 0.0, 0.0])
    sensor = JointTorqueSensor(dyn, friction)
    observer = MomentumObserver(dyn, TS, friction=friction, gain=K_O)
    errors = []
    for k in range(150):
        J = _tool_jacobian(dyn, q, qd)
        tau_ext = J.T @ wrench
        r = observer.update(q, qd, sensor.measure(q, qd, qdd, ContactLoad(J, wrench)))
        if k * TS > 5.0 / K_O:
            errors.append(np.abs(r - tau_ext).max() / np.abs(tau_ext).max())
        q = q + TS * qd + 0.5 * TS**2 * qdd  # (2.2)
        qd = qd + TS * qdd  # (2.3)
    assert max(errors) < 0.02, f"largest relative error {max(errors):.3%}"


def test_bad_gain_or_cycle_is_refused(baxter_dynamics):
    with pytest.raises(ValueError, match="gain K_o must be > 0"):
        MomentumObserver(baxter_dynamics, TS, gain=0.0)
    with pytest.raises(ValueError, match="Ts must be > 0"):
        MomentumObserver(baxter_dynamics, 0.0)
