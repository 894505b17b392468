"""XZX Euler angles and the analytic-Jacobian map T of (5.3)."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from forcectl.model.euler import (
    analytic_map,
    analytic_map_rate,
    matrix_from_xzx,
    rate_matrix,
    rot_x,
    rot_z,
    rpy_matrix,
    wrap_angle,
    xzx_from_matrix,
)
from tests.model.fdhelp import vee

RNG_SEED = 20140101


def random_angles(rng: np.random.Generator, n: int) -> np.ndarray:
    """(φ, θ, ψ) with θ away from the singularities sin θ = 0."""
    phi = rng.uniform(-np.pi, np.pi, n)
    theta = rng.uniform(0.1, np.pi - 0.1, n)
    psi = rng.uniform(-np.pi, np.pi, n)
    return np.stack([phi, theta, psi], axis=1)


def test_elementary_rotations_match_axis_angle() -> None:
    for a in (-2.0, -0.3, 0.0, 0.7, 3.0):
        np.testing.assert_allclose(rot_x(a), pin.exp3(np.array([a, 0.0, 0.0])), atol=1e-14)
        np.testing.assert_allclose(rot_z(a), pin.exp3(np.array([0.0, 0.0, a])), atol=1e-14)


def test_matrix_is_x_z_x_product() -> None:
    """R = Rx(φ) Rz(θ) Rx(ψ), built from axis-angle exponentials independently of the module."""
    rng = np.random.default_rng(RNG_SEED)
    for phi in random_angles(rng, 20):
        expected = (
            pin.exp3(np.array([phi[0], 0, 0]))
            @ pin.exp3(np.array([0, 0, phi[1]]))
            @ pin.exp3(np.array([phi[2], 0, 0]))
        )
        np.testing.assert_allclose(matrix_from_xzx(phi), expected, atol=1e-13)


def test_round_trip_angles() -> None:
    rng = np.random.default_rng(RNG_SEED + 1)
    for phi in random_angles(rng, 300):
        back = xzx_from_matrix(matrix_from_xzx(phi))
        assert 0.0 <= back[1] <= np.pi
        np.testing.assert_allclose(wrap_angle(back - phi), 0.0, atol=1e-10)


def test_round_trip_matrix_any_rotation() -> None:
    """Any rotation (θ of either sign) comes back as the same matrix, with θ in [0, π]."""
    rng = np.random.default_rng(RNG_SEED + 2)
    for _ in range(100):
        R = pin.exp3(rng.normal(size=3))
        phi = xzx_from_matrix(R)
        assert 0.0 <= phi[1] <= np.pi
        np.testing.assert_allclose(matrix_from_xzx(phi), R, atol=1e-10)


def test_rate_matrix_by_finite_differences() -> None:
    """ω from Ṙ Rᵀ = [ω]× along Φ(t) = Φ0 + t Φ̇ equals E(Φ0) Φ̇."""
    rng = np.random.default_rng(RNG_SEED + 3)
    h = 1e-6
    for phi in random_angles(rng, 50):
        phi_dot = rng.normal(size=3)
        R = matrix_from_xzx(phi)
        R_dot = (matrix_from_xzx(phi + h * phi_dot) - matrix_from_xzx(phi - h * phi_dot)) / (2 * h)
        S = R_dot @ R.T
        np.testing.assert_allclose(S, -S.T, atol=1e-8)  # Ṙ Rᵀ is skew
        np.testing.assert_allclose(rate_matrix(phi) @ phi_dot, vee(S), atol=1e-8)


def test_rate_matrix_forward_difference_as_specified() -> None:
    """The same with ω from the skew part of (R(t+h) R(t)ᵀ − I) / h."""
    rng = np.random.default_rng(RNG_SEED + 4)
    h = 1e-7
    for phi in random_angles(rng, 20):
        phi_dot = rng.normal(size=3)
        R = matrix_from_xzx(phi)
        S = (matrix_from_xzx(phi + h * phi_dot) @ R.T - np.eye(3)) / h
        np.testing.assert_allclose(rate_matrix(phi) @ phi_dot, vee(S), atol=1e-5)


def thesis_T(phi: np.ndarray) -> np.ndarray:
    """(5.3), typed in from the thesis."""
    cf, sf = np.cos(phi[0]), np.sin(phi[0])
    ct, st = np.cos(phi[1]), np.sin(phi[1])
    return np.array(
        [
            [1.0, -cf * ct / st, -sf * ct / st],
            [0.0, -sf, cf],
            [0.0, cf / st, sf / st],
        ]
    )


def test_analytic_map_is_thesis_5_3_and_inverse_of_E() -> None:
    rng = np.random.default_rng(RNG_SEED + 5)
    for phi in random_angles(rng, 100):
        T = analytic_map(phi)
        np.testing.assert_allclose(T, thesis_T(phi), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(T @ rate_matrix(phi), np.eye(3), atol=1e-10)
        np.testing.assert_allclose(rate_matrix(phi) @ T, np.eye(3), atol=1e-10)


def test_analytic_map_gives_euler_rates_of_a_rotation() -> None:
    """Rotate by ω for a short time (world frame); the Euler angles move at T ω."""
    rng = np.random.default_rng(RNG_SEED + 6)
    h = 1e-6
    for phi in random_angles(rng, 50):
        omega = rng.normal(size=3)
        R = matrix_from_xzx(phi)
        plus = xzx_from_matrix(pin.exp3(h * omega) @ R)
        minus = xzx_from_matrix(pin.exp3(-h * omega) @ R)
        rates = wrap_angle(plus - minus) / (2 * h)
        np.testing.assert_allclose(analytic_map(phi) @ omega, rates, rtol=1e-6, atol=1e-6)


def test_analytic_map_rate_by_finite_differences() -> None:
    """Ṫ along Φ(t) = Φ0 + a t + b t² (Φ̇(0) = a) against (T(Φ(h)) − T(Φ(−h))) / 2h."""
    rng = np.random.default_rng(RNG_SEED + 7)
    h = 1e-6
    for phi in random_angles(rng, 50):
        phi[1] = np.clip(phi[1], 0.2, np.pi - 0.2)
        a, b = rng.normal(size=3), rng.normal(size=3)

        def traj(t: float, phi: np.ndarray = phi, a: np.ndarray = a, b: np.ndarray = b):
            return phi + a * t + b * t**2

        fd = (analytic_map(traj(h)) - analytic_map(traj(-h))) / (2 * h)
        np.testing.assert_allclose(analytic_map_rate(phi, a), fd, rtol=1e-6, atol=1e-6)


def test_analytic_map_rate_ignores_psi_rate() -> None:
    """T does not depend on ψ, so ψ̇ contributes nothing to Ṫ."""
    phi = np.array([0.4, 1.1, -0.8])
    np.testing.assert_allclose(analytic_map_rate(phi, np.array([0.0, 0.0, 5.0])), 0.0, atol=0)


@pytest.mark.parametrize(
    ("a", "expected"),
    [
        (0.0, 0.0),
        (0.1, 0.1),
        (-0.1, -0.1),
        (np.pi, np.pi),
        (-np.pi, np.pi),
        (3 * np.pi, np.pi),
        (2 * np.pi + 0.25, 0.25),
        (-2 * np.pi - 0.25, -0.25),
        (np.pi + 0.5, -np.pi + 0.5),
        (-np.pi - 0.5, np.pi - 0.5),
    ],
)
def test_wrap_angle_values(a: float, expected: float) -> None:
    assert float(wrap_angle(a)) == pytest.approx(expected, abs=1e-12)


def test_wrap_angle_range_and_equivalence() -> None:
    rng = np.random.default_rng(RNG_SEED + 8)
    a = rng.uniform(-50, 50, 1000)
    w = wrap_angle(a)
    assert w.shape == a.shape
    assert np.all(w > -np.pi) and np.all(w <= np.pi)
    turns = (a - w) / (2 * np.pi)
    np.testing.assert_allclose(turns, np.round(turns), atol=1e-9)


def test_rpy_matrix_matches_pinocchio() -> None:
    rng = np.random.default_rng(RNG_SEED + 9)
    for rpy in rng.uniform(-3, 3, (20, 3)):
        np.testing.assert_allclose(rpy_matrix(rpy), pin.rpy.rpyToMatrix(*rpy), atol=1e-13)


def test_rpy_pitch_90_points_x_down() -> None:
    R = rpy_matrix(np.radians([0.0, 90.0, 0.0]))
    np.testing.assert_allclose(R[:, 0], [0.0, 0.0, -1.0], atol=1e-15)
