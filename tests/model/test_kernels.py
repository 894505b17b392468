"""The cycle's compiled kernels (``forcectl._kernels``) at their edges: shapes that do not
match are refused with a ValueError (never a crash inside compiled code), and arrays of
any layout are read as numpy means them."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl import _kernels
from forcectl.constraints.joint_limits import braking_bounds
from forcectl.model.frames import FramePose, tool_state
from forcectl.model.kinematics import ArmKinematics

rng = np.random.default_rng(2)
R = np.linalg.qr(rng.normal(size=(3, 3)))[0]


def _outputs(n: int) -> tuple[np.ndarray, ...]:
    return np.empty(6), np.empty(6), np.empty((6, n)), np.empty(6), np.empty((3, 3))


def test_tool_state_refuses_a_joint_that_is_not_a_column() -> None:
    J = rng.normal(size=(6, 7))
    with pytest.raises(ValueError, match="not a column"):
        _kernels.tool_state(
            np.zeros(3), R, J, np.array([0, 9]), np.zeros(6), np.zeros(3), np.eye(3),
            np.zeros(2), *_outputs(2),
        )  # fmt: skip
    with pytest.raises(ValueError, match="one value"):
        _kernels.tool_state(
            np.zeros(3), R, J, np.array([0, 1]), np.zeros(6), np.zeros(3), np.eye(3),
            np.zeros(3), *_outputs(2),
        )  # fmt: skip


def test_tool_state_reads_any_layout_of_the_jacobian() -> None:
    """A Fortran-ordered J, a strided velocity vector and a column subset give the same
    state as contiguous copies."""
    J = np.asfortranarray(rng.normal(size=(6, 14)))
    qd_all = rng.normal(size=14)
    active = np.array([7, 8, 9, 10, 11, 12, 13])
    frame = FramePose(rng.normal(size=3), np.linalg.qr(rng.normal(size=(3, 3)))[0])
    arm = ArmKinematics(rng.normal(size=3), R, J, rng.normal(size=6))
    strided = tool_state(arm, active, frame, qd_all[7:])
    plain = tool_state(
        ArmKinematics(arm.position, R.copy(), np.ascontiguousarray(J), arm.bias.copy()),
        active,
        frame,
        qd_all[7:].copy(),
    )
    for a, b in zip(
        (strided.x, strided.xd, strided.J, strided.bias, strided.rotation),
        (plain.x, plain.xd, plain.J, plain.bias, plain.rotation),
        strict=True,
    ):
        np.testing.assert_array_equal(a, b)
    # the columns are those named, in that order (the Jacobian's columns are the joints')
    np.testing.assert_allclose(strided.J[:3], frame.rotation.T @ J[:3, active], atol=1e-12)


@pytest.mark.parametrize(
    "call",
    [
        lambda: braking_bounds(
            np.zeros(3), np.zeros(3), -np.ones(3), np.ones(3), np.ones(3), np.ones(2), 0.004
        ),
        lambda: _kernels.friction_torque(np.zeros(3), np.zeros((3, 3)), 0.01, np.empty(3)),
        lambda: _kernels.friction_torque(np.zeros(3), np.zeros((3, 4)), 0.0, np.empty(3)),
        lambda: _kernels.external_wrench(np.zeros((6, 7)), np.zeros(6), 0.01, np.empty(6)),
        lambda: _kernels.RowProgram().add_clik(0, np.array([0, 6]), _kernels.ClikParams()),
        lambda: _kernels.normal_kinematics(
            np.zeros(3),
            np.zeros(3),
            np.zeros(3),
            np.zeros((6, 7)),
            np.array([0, 1]),
            np.zeros(6),
            np.empty(3),
        ),
    ],
    ids=["braking", "friction-shape", "friction-band", "wrench", "clik-row", "normal"],
)
def test_mismatched_input_is_a_value_error(call) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError):
        call()


def test_outputs_must_be_float64_arrays_of_their_own_shape() -> None:
    """The kernels write into the caller's arrays: one it cannot write in place (another
    dtype) is refused rather than silently converted into a copy nobody reads."""
    with pytest.raises(TypeError):
        _kernels.friction_torque(np.zeros(3), np.zeros((3, 4)), 0.01, np.empty(3, np.float32))


def _joints(program: _kernels.RowProgram, n: int = 3) -> None:
    program.set_joints(
        0.004, np.zeros(n), np.zeros(n), -np.ones(n), np.ones(n), np.ones(n), np.ones(n)
    )


def test_a_program_refuses_to_run_without_its_inputs_or_outside_its_block() -> None:
    program = _kernels.RowProgram()
    limits = _kernels.PathLimitsParams()
    limits.sd_max, limits.sdd_max = 0.1, 0.5
    program.add_path_limits(0, limits)
    A, lo, hi = np.zeros((1, 4)), np.empty(1), np.empty(1)
    with pytest.raises(ValueError, match="needs the joints"):
        program.run(A, lo, hi)
    _joints(program)
    with pytest.raises(ValueError, match="needs the path"):
        program.run(A, lo, hi)
    z = np.zeros(3)
    program.set_path(0.0, 0.05, 0.0, 0.0, z, z, z, z)
    program.run(A, lo, hi)
    assert A[0, 3] == 1.0 and lo[0] <= hi[0]
    program.add_joint_limits(1, 3)  # rows 1..3 of a block of one row
    with pytest.raises(ValueError, match="outside the block"):
        program.run(A, lo, hi)


def test_a_program_runs_each_entry_at_its_row() -> None:
    """Two entries in one program write what each writes alone, at their rows."""
    both = _kernels.RowProgram()
    both.add_min_joint_velocity(0, 3)
    both.add_joint_limits(3, 3)
    _joints(both)
    A, lo, hi = np.zeros((6, 4)), np.empty(6), np.empty(6)
    both.run(A, lo, hi)
    for entry, rows in (("add_min_joint_velocity", slice(0, 3)), ("add_joint_limits", slice(3, 6))):
        alone = _kernels.RowProgram()
        getattr(alone, entry)(0, 3)
        _joints(alone)
        A1, lo1, hi1 = np.zeros((3, 4)), np.empty(3), np.empty(3)
        alone.run(A1, lo1, hi1)
        np.testing.assert_array_equal(A[rows], A1)
        np.testing.assert_array_equal(lo[rows], lo1)
        np.testing.assert_array_equal(hi[rows], hi1)


def _rotation(rng: np.random.Generator) -> np.ndarray:
    """A random rotation (QR of a Gaussian matrix, its determinant made +1)."""
    Q, R = np.linalg.qr(rng.standard_normal((3, 3)))
    Q = Q @ np.diag(np.sign(np.diag(R)))
    return Q if np.linalg.det(Q) > 0 else -Q


def test_pose_in_frame_is_the_local_position_and_xzx_angles() -> None:
    """Against (5.5) in numpy, and angles that rebuild the relative rotation as
    Rx(φ) Rz(θ) Rx(ψ) with θ in [0, π] (5.3)."""
    rng = np.random.default_rng(11)

    def rx(a: float) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])

    def rz(a: float) -> np.ndarray:
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])

    for _ in range(50):
        frame_p, frame_R = rng.standard_normal(3), _rotation(rng)
        p, R = rng.standard_normal(3), _rotation(rng)
        position, angles = np.empty(3), np.empty(3)
        _kernels.pose_in_frame(frame_p, frame_R, p, R, position, angles)
        np.testing.assert_allclose(position, frame_R.T @ (p - frame_p), atol=1e-14)
        phi, theta, psi = angles
        assert 0.0 <= theta <= np.pi
        np.testing.assert_allclose(rx(phi) @ rz(theta) @ rx(psi), frame_R.T @ R, atol=1e-12)


def test_point_between_frames() -> None:
    rng = np.random.default_rng(12)
    point, from_p, to_p = rng.standard_normal((3, 3))
    from_R, to_R = _rotation(rng), _rotation(rng)
    out = np.empty(3)
    _kernels.point_between(point, from_p, from_R, to_p, to_R, out)
    world = from_R @ point + from_p
    np.testing.assert_allclose(out, to_R.T @ (world - to_p), atol=1e-14)
    np.testing.assert_allclose(to_R @ out + to_p, world, atol=1e-14)  # and back


def test_points_and_rotations_in_any_layout_give_the_same_answer() -> None:
    """Columns of a matrix (strided), a block of a matrix, a column-major rotation, all
    read-only: the answer of their contiguous copies."""
    rng = np.random.default_rng(13)
    points = rng.standard_normal((3, 3))  # the points are its columns
    from_R, to_R = _rotation(rng), _rotation(rng)
    padded = np.zeros((4, 4))
    padded[:3, :3] = from_R  # a block of a larger matrix: rows 32 bytes apart
    strided = (points[:, 0], points[:, 1], padded[:3, :3], points[:, 2], np.asfortranarray(to_R))
    for array in strided:
        array.flags.writeable = False
    out = np.empty(3)
    _kernels.point_between(*strided, out)
    expected = np.empty(3)
    _kernels.point_between(*(np.array(a, order="C") for a in strided), expected)
    np.testing.assert_array_equal(out, expected)
    np.testing.assert_allclose(out, to_R.T @ (from_R @ points[:, 0] + points[:, 1] - points[:, 2]))


def test_held_contact_torques_do_the_work_of_the_force_on_the_relative_velocity() -> None:
    """τ_extᵀ q̇ = f · (v_tool − v_surface point) for any q̇ (power, 6.1): the surface
    point moves with the holder's body, v_h + ω_h × (p_tool − p_h)."""
    rng = np.random.default_rng(7)
    n = 9
    J_tool, J_holder = rng.normal(size=(6, n)), rng.normal(size=(6, n))
    p_tool, p_holder, f = rng.normal(size=3), rng.normal(size=3), rng.normal(size=3)
    out = np.empty(n)
    _kernels.held_contact_torques(J_tool, J_holder, p_tool, p_holder, f, out)
    for _ in range(5):
        qd = rng.normal(size=n)
        v_holder, w_holder = J_holder[:3] @ qd, J_holder[3:] @ qd
        relative = J_tool[:3] @ qd - (v_holder + np.cross(w_holder, p_tool - p_holder))
        assert out @ qd == pytest.approx(f @ relative, rel=1e-12, abs=1e-12)
    with pytest.raises(ValueError, match="6 x n"):
        _kernels.held_contact_torques(J_tool, J_holder[:, :3], p_tool, p_holder, f, out)
