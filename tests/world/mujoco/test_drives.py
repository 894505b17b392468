"""The feedback drives (``computed_torque``, ``servo``) against what their control laws
predict, computed here from Pinocchio's mass matrix and Jacobian, not the engine's:

- pressed into a surface and held, a computed-torque arm yields by
  q − q_ref = M⁻¹ Jᵀf / K_p (K_p = ω²) and a servo arm by (q − q_ref)_i = (Jᵀf)_i / K_i
  (K_i = M_ii(q_0) ω²; gravity compensated), f the contact's force on the tool;
- in free motion a servo without feed-forward lags a reference accelerating at q̈ by about
  q̈ / ω² (so doubling the bandwidth quarters the error), and computed torque, which feeds
  the acceleration forward, tracks it far closer;
- the joint state reported is the reference's (the seam), the engine's is the truth."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from forcectl.api import load
from forcectl.model.dynamics import RobotDynamics
from forcectl.spec.plant import MujocoOptions
from forcectl.world.kinematic.plant import Plant
from forcectl.world.kinematic.torques import JointTorqueSensor
from forcectl.world.mujoco.world import MujocoWorld, plant_model
from forcectl.world.seam import Command
from tests.locations import TASKS
from tests.world.pressing import CASES, pressing

ARMATURE = 0.1


def pinocchio_mass_matrix(task, q: np.ndarray) -> np.ndarray:
    """M(q) + diag(armature), robot-file order, from Pinocchio's ``crba``."""
    model = task.model
    pm = model.model
    M = model.from_pin(model.from_pin(pin.crba(pm, pm.createData(), model.to_pin(q))).T).T
    return M + ARMATURE * np.eye(model.n)


def pressed_world(robot: str, drive: str, bandwidth: float = 25.0, sensor: bool = False):
    """The task's home posture held 3 mm into a 1000 N/m surface by the drive, for 1 s;
    ``sensor``: with noiseless, frictionless joint torque sensors."""
    name = CASES[robot]
    task = load(TASKS / f"{name}.yaml")
    spec = task.task.spec
    options = MujocoOptions(drive=drive, bandwidth=bandwidth, armature=ARMATURE)
    surface = pressing(name, 1000.0, 0.003)
    q0 = task.phases[0].joint_target
    world = MujocoWorld(
        plant_model(task.model, surface, spec.task_arm, options),
        q0,
        task.Ts,
        tuple(task.model.names),
        options,
        JointTorqueSensor(RobotDynamics(task.model)) if sensor else None,
    )
    still = Command(np.arange(task.model.n), np.zeros(task.model.n))
    for _ in range(250):
        world.apply(still)
    return world, task, q0


def contact_torque(task, q: np.ndarray, on_tool: np.ndarray) -> np.ndarray:
    """Jᵀf of the contact's force on the tool at the tool point, and of its reaction on the
    arm that holds the surface (if one does) at the same point, by Pinocchio's Jacobians."""
    model, spec = task.model, task.task.spec
    model.update(q, np.zeros(model.n))
    torque = model.tool_jacobian(spec.task_arm)[:3].T @ on_tool
    holder = spec.scene.surface.held_by
    if holder is not None:
        p, p_h = model.tool_pose(spec.task_arm)[0], model.tool_pose(holder)[0]
        J_h = model.tool_jacobian(holder)
        J_point = J_h[:3] - pin.skew(p - p_h) @ J_h[3:]  # v_h + ω_h × (p − p_h)
        torque -= J_point.T @ on_tool
    return torque


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize("drive", ["ideal", "computed_torque", "servo"])
def test_the_torque_sensors_read_the_motors_holding_the_press(robot: str, drive: str):
    """At rest, whatever the drive, the motors hold gravity and the contact: τ = g(q) −
    Jᵀf (6.1 at q̇ = q̈ = 0), g from Pinocchio's ``rnea``, at the engine's true joints."""
    world, task, _ = pressed_world(robot, drive, sensor=True)
    seen = world.observe()
    q = world.engine_state().q
    model = task.model
    zero = np.zeros(model.n)
    gravity = model.from_pin(
        pin.rnea(model.model, model.model.createData(), model.to_pin(q), zero, zero)
    )
    expected = gravity - contact_torque(task, q, seen.truth.on_tool)
    assert seen.torques is not None
    np.testing.assert_allclose(seen.torques, expected, atol=1e-3 * np.abs(expected).max())
    assert world.observe().torques is seen.torques  # one reading a cycle


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize("drive", ["computed_torque", "servo"])
def test_a_pressed_arm_yields_as_its_control_law_says(robot: str, drive: str):
    world, task, q0 = pressed_world(robot, drive)
    seen = world.observe()
    assert seen.truth is not None and seen.truth.tracking_error is not None
    np.testing.assert_allclose(seen.q, q0, atol=1e-15)  # the reference: held still
    q = world.engine_state().q
    np.testing.assert_allclose(seen.truth.tracking_error, q - q0, atol=1e-15)
    load_torque = contact_torque(task, q, seen.truth.on_tool)
    omega = 2 * np.pi * 25.0
    M = pinocchio_mass_matrix(task, q)
    if drive == "computed_torque":
        expected = np.linalg.solve(M, load_torque) / omega**2
    else:
        expected = load_torque / (np.diag(pinocchio_mass_matrix(task, q0)) * omega**2)
    error = seen.truth.tracking_error
    assert np.abs(error).max() > 1e-5  # it does yield: the check below is not 0 = 0
    np.testing.assert_allclose(error, expected, atol=0.01 * np.abs(expected).max())
    # the tool is shallower than commanded, the force below K_amb × 3 mm (5.6)
    assert 0 < seen.truth.penetration < 0.003
    assert seen.contact.force == pytest.approx(1000.0 * seen.truth.penetration, rel=0.01)


def free_motion_error(drive: str, bandwidth: float) -> float:
    """The largest joint tracking error over 1 s of a smooth motion, ±0.2 rad/s² on every
    joint, out of contact (the surface of the Panda's wipe is 5 cm away)."""
    task = load(TASKS / "wipe_circle_panda.yaml")
    spec = task.task.spec
    options = MujocoOptions(drive=drive, bandwidth=bandwidth, armature=ARMATURE)
    q0 = task.phases[0].joint_target
    world = MujocoWorld(
        plant_model(task.model, spec.scene.surface, spec.task_arm, options),
        q0,
        task.Ts,
        tuple(task.model.names),
        options,
    )
    exact = Plant(q0, task.Ts)
    joints = np.arange(task.model.n)
    worst = 0.0
    for k in range(250):
        qdd = 0.2 * np.cos(2 * np.pi * k * task.Ts) * np.ones(task.model.n)
        world.apply(Command(joints, qdd))
        exact.step(joints, qdd)
        seen = world.observe()
        np.testing.assert_allclose(seen.q, exact.q, atol=1e-12)  # the reference reported
        assert seen.contact.force == 0.0
        worst = max(worst, float(np.abs(seen.truth.tracking_error).max()))
    return worst


def test_a_servo_lags_by_the_acceleration_over_its_bandwidth_squared():
    """Without feed-forward the servo's error is about q̈ / ω² (0.2 rad/s² at 25 Hz:
    8.1e-6 rad, within a factor the joints' coupling makes); at twice the bandwidth a
    quarter of it. Computed torque, which feeds the acceleration forward, does better."""
    servo_25, servo_50 = free_motion_error("servo", 25.0), free_motion_error("servo", 50.0)
    lag = 0.2 / (2 * np.pi * 25.0) ** 2
    assert 0.3 * lag < servo_25 < 3 * lag
    assert servo_50 / servo_25 == pytest.approx(0.25, rel=0.3)
    assert free_motion_error("computed_torque", 25.0) < 0.2 * servo_25
