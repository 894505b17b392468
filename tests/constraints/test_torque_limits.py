"""``torque_limits``: the rows against Pinocchio's RNEA with external forces, and in a run.

The expected torques come from ``pin.rnea(model, data, q, v, a, fext)`` with the contact
force applied at the tool as a spatial force on the tool's parent joint: a computation that
shares neither the mass matrix, the bias split nor the tool Jacobian with the constraint.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from forcectl.api import load, run
from forcectl.constraints import CycleContext, JointDynamics
from forcectl.constraints.torque_limits import TorqueLimits
from forcectl.model.dynamics import RobotDynamics, contact_torques
from forcectl.model.robot import RobotModel
from forcectl.spec.load import load_robot
from tests.clirun import forcectl
from tests.locations import ROBOTS, TASKS, line_of

SHORT = ["phases.wipe.path.circle.turns=0.02"]


@pytest.fixture(scope="module")
def baxter() -> RobotModel:
    path = ROBOTS / "baxter.yaml"
    spec, _ = load_robot(path)
    return RobotModel(spec, path.resolve())


def _rnea_with_forces(
    robot: RobotModel, q, qd, qdd, forces: list[tuple[str, np.ndarray]]
) -> np.ndarray:
    """τ by Pinocchio's RNEA with each (arm, f [N], world) applied to that arm's body at the
    left tool's point (the contact point)."""
    model, data = robot.model, robot.model.createData()
    q_pin = robot.to_pin(q)
    pin.forwardKinematics(model, data, q_pin)
    pin.updateFramePlacements(model, data)
    point = data.oMf[robot.arms["left"].tool_frame].translation
    fext = [pin.Force.Zero() for _ in range(model.njoints)]
    for arm, force in forces:
        joint = model.frames[robot.arms[arm].tool_frame].parentJoint
        fext[joint] = data.oMi[joint].actInv(pin.Force(force, np.cross(point, force)))
    tau = pin.rnea(model, data, q_pin, robot.to_pin(qd), robot.to_pin(qdd), fext)
    return robot.from_pin(np.asarray(tau))


@pytest.mark.parametrize("seed", range(8))
def test_the_rows_give_the_torques_of_rnea_with_the_contact(baxter: RobotModel, seed: int):
    rng = np.random.default_rng(seed)
    robot = baxter
    q = rng.uniform(robot.lower, robot.upper)
    qd = rng.uniform(-robot.vel_max, robot.vel_max)
    active = np.array(robot.arms["left"].joint_indices)
    qdd = np.zeros(robot.n)
    qdd[active] = rng.uniform(-robot.acc_max[active], robot.acc_max[active])
    qd_held = qd.copy()
    qd_held[np.setdiff1d(np.arange(robot.n), active)] = 0.0  # the other arm is still
    f = rng.normal(size=3) * 10.0  # the surface's force on the tool [N]
    expected = _rnea_with_forces(robot, q, qd_held, qdd, [("left", f)])[active]

    dyn = RobotDynamics(robot)
    kin = robot.kinematics(q, qd_held)
    dynamics = JointDynamics(
        B=dyn.mass_matrix(q)[np.ix_(active, active)],
        bias=dyn.bias(q, qd_held)[active],
        external=contact_torques(kin.arm("left").J, f)[active],
        tau_max=robot.tau_max[active],
    )
    np.testing.assert_allclose(dynamics.torques(qdd[active]), expected, atol=1e-9, rtol=1e-9)

    # the rows: -τ_max <= τ(q̈) <= τ_max as bounds on B q̈ over u = [q̈; s̈]
    ctx = CycleContext(
        Ts=0.004,
        q=q[active],
        qd=qd_held[active],
        q_lower=robot.lower[active],
        q_upper=robot.upper[active],
        qd_max=robot.vel_max[active],
        qdd_max=robot.acc_max[active],
        n_paths=1,
        dynamics=dynamics,
    )
    rows = TorqueLimits(fraction=0.8).rows(ctx)
    u = np.concatenate([qdd[active], [0.3]])
    value = rows.A @ u
    tau_max = robot.tau_max[active]
    np.testing.assert_allclose(value - rows.lower, expected + 0.8 * tau_max, atol=1e-9)
    np.testing.assert_allclose(rows.upper - value, 0.8 * tau_max - expected, atol=1e-9)
    assert not rows.A[:, -1].any()  # s̈ does not load the motors


def _ratios(result) -> dict[str, float]:
    return result.metrics["limits"]["torque_ratio_by_joint"]


@pytest.mark.slow
def test_a_run_with_torque_limits_keeps_every_motor_within_tau_max(tmp_path):
    """wipe_circle loads Baxter's shoulders past τ_max while it moves home (left_s1 1.13,
    right_s1 1.2 of 50 N·m, the report says); with the rows on the first level of every
    phase the largest |τ|/τ_max is 1, and the run still completes."""
    plain = run(load(TASKS / "wipe_circle.yaml", SHORT), results=tmp_path / "plain")
    assert plain.metrics["limits"]["torque_max_ratio"] > 1.05
    limited = [
        *SHORT,
        "phases.home.stack=[[joint_limits, torque_limits], [joint_reference]]",
        "phases.approach.stack.0=[joint_limits, torque_limits]",
        "phases.wipe.stack.0=[joint_limits, torque_limits]",
        "phases.retract.stack.0=[joint_limits, torque_limits]",
    ]
    result = run(load(TASKS / "wipe_circle.yaml", limited), results=tmp_path / "limited")
    assert result.outcome.exit_code == 0
    assert result.metrics["limits"]["torque_max_ratio"] <= 1.0 + 1e-9
    assert max(_ratios(result).values()) <= 1.0 + 1e-9


def _robot_with(tmp_path: Path, left_torques: str) -> Path:
    text = (ROBOTS / "baxter.yaml").read_text()
    text = text.replace(
        "    acceleration_limits: [3.0, 3.0, 3.0, 3.0, 8.0, 8.0, 8.0]\n  right:",
        f"    acceleration_limits: [3.0, 3.0, 3.0, 3.0, 8.0, 8.0, 8.0]\n"
        f"    torque_limits: {left_torques}\n  right:",
        1,
    )
    robot = tmp_path / "baxter.yaml"
    robot.write_text(text)
    return robot


def _task_with(tmp_path: Path, robot: Path, extra: str = "") -> Path:
    text = (TASKS / "wipe_circle.yaml").read_text()
    text = text.replace("robot: ../robots/baxter.yaml", f"robot: {robot}", 1)
    task = tmp_path / "task.yaml"
    task.write_text(text + extra)
    return task


def test_a_posture_the_motors_cannot_hold_is_a_fault(tmp_path):
    """τ_max of 5 N·m on left_s1: gravity alone needs more at the start of the wipe (the
    first phase with the rows): exit 3, braked, the report says which joint."""
    robot = _robot_with(tmp_path, "[50, 5, 50, 50, 15, 15, 15]")
    task = _task_with(tmp_path, robot)
    proc = forcectl(
        "run", str(task), "--set", SHORT[0], "--set",
        "phases.approach.stack.0=[joint_limits, torque_limits]",
        "--results", str(tmp_path / "r"), "-q", timeout=300,
    )  # fmt: skip
    assert proc.returncode == 3, proc.stdout + proc.stderr
    assert "Traceback" not in proc.stderr
    (run_dir,) = (tmp_path / "r").iterdir()
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["outcome"]["status"] == "failed"
    message = summary["outcome"]["message"]
    assert "torque limits cannot be met" in message and "left_s1" in message
    assert "approach" in message


@pytest.mark.parametrize(
    "torques, expected, at",
    [
        ("[50, 0, 50, 50, 15, 15, 15]", "torque_limits", "torque_limits"),
        ("[50, -5, 50, 50, 15, 15, 15]", "torque_limits", "torque_limits"),
        # a count is checked against the arm's joints: located at the arm, as for the
        # acceleration and velocity limits
        ("[50, 50]", "torque_limits has 2 values for 7 joints", "  left:"),
    ],
)
def test_bad_torque_limits_in_the_robot_file_are_located_errors(tmp_path, torques, expected, at):
    robot = _robot_with(tmp_path, torques)
    task = _task_with(tmp_path, robot)
    proc = forcectl("validate", str(task))
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert expected in proc.stderr and "Traceback" not in proc.stderr
    assert f"{robot}:{line_of(robot, at)}" in proc.stderr


def test_a_fraction_outside_0_1_is_a_located_error(tmp_path):
    proc = forcectl(
        "validate", str(TASKS / "wipe_circle.yaml"),
        "--set", "phases.wipe.stack.0=[joint_limits, {torque_limits: {fraction: 0}}]",
    )  # fmt: skip
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert "fraction" in proc.stderr and "Traceback" not in proc.stderr


@pytest.mark.slow
@pytest.mark.parametrize("log_process", [False, True])
def test_the_logged_torques_carry_the_contact_on_both_arms(
    tmp_path, baxter: RobotModel, log_process: bool
):
    """In contact, /joint_state.torque is RNEA's with the force on the tool and its reaction
    on the holding arm (the surface is the right tool frame in wipe_circle, its normal x),
    whether the run or its log process fills it."""
    result = run(load(TASKS / "wipe_circle.yaml", SHORT), results=tmp_path, log_process=log_process)
    log = result.log
    phases = log.strings("/joint_state", "phase")
    force = log.column("/force", "true")
    assert len(force) == len(phases)
    Q, QD, QDD, TAU = (
        log.matrix("/joint_state", key)
        for key in ("position", "velocity", "acceleration", "torque")
    )
    checked = 0
    for k in np.flatnonzero((force > 1.0) & np.array([p == "wipe" for p in phases]))[::50]:
        q, qd, qdd, logged = Q[k], QD[k], QDD[k], TAU[k]
        normal = baxter.kinematics(q, qd).pose("right")[1][:, 0]
        f_tool = -force[k] * normal
        expected = _rnea_with_forces(baxter, q, qd, qdd, [("left", f_tool), ("right", -f_tool)])
        np.testing.assert_allclose(logged, expected, atol=1e-8)
        right = np.array(baxter.arms["right"].joint_indices)
        still = _rnea_with_forces(baxter, q, qd, qdd, [])
        assert np.abs(logged[right] - still[right]).max() > 0.01  # the reaction is there
        checked += 1
    assert checked >= 5
