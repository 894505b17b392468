"""Tool kinematics in a task frame: analytic Jacobian (5.14–5.15), J̇_A q̇, normal row (4.7)."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.model.euler import matrix_from_xzx, rpy_matrix, wrap_angle, xzx_from_matrix
from forcectl.model.frames import FramePose, normal_kinematics, tool_state
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.model.robot import RobotModel
from tests.model.fdhelp import central_diff, line_derivatives

PANDA_Q = np.array([-0.0044, 0.2061, 0.0042, -2.4011, -0.0017, 2.6072, 0.5347])
BAXTER_Q = np.array([0.3, -0.5, 0.2, 1.2, -0.3, 0.9, 0.4, -0.3, -0.4, 0.1, 1.0, 0.2, 0.8, -0.5])

X_DOWN = FramePose(np.array([0.5, 0.0, 0.3]), rpy_matrix(np.radians([0.0, 90.0, 0.0])))
"""A surface-like frame: x (the normal) pointing down, origin above the Panda's tool."""
TILTED = FramePose(np.array([0.1, -0.2, 0.4]), rpy_matrix(np.array([0.3, 1.2, -0.7])))

CASES = [
    ("panda", "arm", PANDA_Q, X_DOWN),
    ("panda", "arm", PANDA_Q, TILTED),
    ("baxter", "left", BAXTER_Q, X_DOWN),
    ("baxter", "right", BAXTER_Q, TILTED),
]


def now(model: RobotModel, arm: str) -> ArmKinematics:
    """The arm's kinematics at the model's last ``update``."""
    return Kinematics(model, np.zeros(model.n), np.zeros(model.n)).arm(arm)


def task_coordinates(model: RobotModel, arm: str, q: np.ndarray, frame: FramePose) -> np.ndarray:
    """x(q) = [frame-local tool position; XZX angles of R_frameᵀ R_tool], written out here."""
    model.update(q, np.zeros(model.n))
    p, R = model.tool_pose(arm)
    local = frame.rotation.T @ (p - frame.position)
    return np.concatenate([local, xzx_from_matrix(frame.rotation.T @ R)])


def normal_coordinate(model: RobotModel, arm: str, q: np.ndarray, frame: FramePose) -> float:
    model.update(q, np.zeros(model.n))
    p, _ = model.tool_pose(arm)
    return float(frame.rotation[:, 0] @ (p - frame.position))


@pytest.fixture(params=CASES, ids=[f"{c[0]}-{c[1]}-{i}" for i, c in enumerate(CASES)])
def case(request: pytest.FixtureRequest, panda: RobotModel, baxter: RobotModel):
    name, arm, q, frame = request.param
    model = panda if name == "panda" else baxter
    active = np.array(model.arms[arm].joint_indices)
    rng = np.random.default_rng(len(name) + len(arm))
    qd = np.zeros(model.n)
    qd[active] = rng.uniform(-0.8, 0.8, active.size)
    return model, arm, q.copy(), qd, active, frame


def test_postures_are_away_from_the_euler_singularity(case) -> None:
    model, arm, q, _, _, frame = case
    theta = task_coordinates(model, arm, q, frame)[4]
    assert 0.3 < theta < np.pi - 0.3


def test_state_pose_and_rotation(case) -> None:
    model, arm, q, qd, active, frame = case
    model.update(q, qd)
    st = tool_state(now(model, arm), active, frame, qd[active])
    p, R = model.tool_pose(arm)
    np.testing.assert_allclose(st.rotation, frame.rotation.T @ R, atol=1e-14)
    np.testing.assert_allclose(matrix_from_xzx(st.x[3:]), st.rotation, atol=1e-12)
    np.testing.assert_allclose(frame.position + frame.rotation @ st.x[:3], p, atol=1e-12)


def test_analytic_jacobian_by_finite_differences(case) -> None:
    model, arm, q, qd, active, frame = case
    model.update(q, qd)
    st = tool_state(now(model, arm), active, frame, qd[active])
    assert st.J.shape == (6, active.size)

    def x_of(qa: np.ndarray) -> np.ndarray:
        full = q.copy()
        full[active] = qa
        x = task_coordinates(model, arm, full, frame)
        x[3:] = st.x[3:] + wrap_angle(x[3:] - st.x[3:])  # no jumps across ±π
        return x

    np.testing.assert_allclose(st.J, central_diff(x_of, q[active]), atol=1e-7)


def test_velocity_is_J_A_qd_and_the_rate_of_x(case) -> None:
    model, arm, q, qd, active, frame = case
    model.update(q, qd)
    st = tool_state(now(model, arm), active, frame, qd[active])
    np.testing.assert_allclose(st.xd, st.J @ qd[active], atol=1e-14)
    x0 = task_coordinates(model, arm, q, frame)

    def x_line(t: float) -> np.ndarray:
        x = task_coordinates(model, arm, q + t * qd, frame)
        x[3:] = x0[3:] + wrap_angle(x[3:] - x0[3:])
        return x

    rate, _ = line_derivatives(x_line, h=1e-6)
    np.testing.assert_allclose(st.xd, rate, atol=1e-7)


def test_bias_by_finite_differences(case) -> None:
    """J̇_A q̇ = d/dt[J_A(q + t q̇)] q̇ = d²x/dt² along q + t q̇ (q̈ = 0)."""
    model, arm, q, qd, active, frame = case
    model.update(q, qd)
    st = tool_state(now(model, arm), active, frame, qd[active])
    h = 1e-6

    def J_A(x: np.ndarray) -> np.ndarray:
        model.update(x, np.zeros(model.n))
        return tool_state(now(model, arm), active, frame, np.zeros(active.size)).J

    fd = (J_A(q + h * qd) - J_A(q - h * qd)) @ qd[active] / (2 * h)
    np.testing.assert_allclose(st.bias, fd, atol=1e-6)

    x0 = task_coordinates(model, arm, q, frame)

    def x_line(t: float) -> np.ndarray:
        x = task_coordinates(model, arm, q + t * qd, frame)
        x[3:] = x0[3:] + wrap_angle(x[3:] - x0[3:])
        return x

    _, acc = line_derivatives(x_line, h=1e-4)
    np.testing.assert_allclose(st.bias, acc, atol=1e-5)


def test_normal_kinematics_by_finite_differences(case) -> None:
    model, arm, q, qd, active, frame = case
    model.update(q, qd)
    nk = normal_kinematics(now(model, arm), active, frame)
    assert nk.depth == pytest.approx(normal_coordinate(model, arm, q, frame), abs=1e-14)

    def depth_of(qa: np.ndarray) -> float:
        full = q.copy()
        full[active] = qa
        return normal_coordinate(model, arm, full, frame)

    np.testing.assert_allclose(nk.J, central_diff(depth_of, q[active]), atol=1e-8)
    rate, acc = line_derivatives(lambda t: normal_coordinate(model, arm, q + t * qd, frame))
    assert float(nk.J @ qd[active]) == pytest.approx(float(rate), abs=1e-7)
    assert nk.bias == pytest.approx(float(acc), abs=1e-5)
    model.update(q, qd)
    # the normal is row x of the task frame
    st = tool_state(now(model, arm), active, frame, qd[active])
    np.testing.assert_allclose(nk.J, st.J[0], atol=1e-14)
    assert nk.bias == pytest.approx(st.bias[0], abs=1e-12)
    assert nk.depth == pytest.approx(st.x[0], abs=1e-14)


def test_depth_sign_inside_the_surface(panda: RobotModel) -> None:
    """(5.6): x_rel ≥ 0 inside. The Panda tool is at z ≈ 0.15 m; x of X_DOWN points down."""
    panda.update(PANDA_Q, np.zeros(7))
    p, _ = panda.tool_pose("arm")
    above = FramePose(np.array([0.0, 0.0, p[2] - 0.01]), X_DOWN.rotation)
    below = FramePose(np.array([0.0, 0.0, p[2] + 0.02]), X_DOWN.rotation)
    active = np.arange(7)
    kin = now(panda, "arm")
    assert normal_kinematics(kin, active, above).depth == pytest.approx(-0.01, abs=1e-12)
    assert normal_kinematics(kin, active, below).depth == pytest.approx(0.02, abs=1e-12)


def test_frame_to_local() -> None:
    R = rpy_matrix(np.array([0.2, -0.4, 1.0]))
    frame = FramePose(np.array([1.0, 2.0, 3.0]), R)
    local = np.array([0.3, -0.1, 0.7])
    np.testing.assert_allclose(frame.to_local(frame.position + R @ local), local, atol=1e-14)
