"""XZX Euler angles (φ, θ, ψ), R = Rx(φ) Rz(θ) Rx(ψ), and the analytic-Jacobian map (5.3).

The map ``T(Φ)`` turns an angular velocity ω (in the reference frame) into Euler rates,
Φ̇ = T ω; it is the inverse of E(Φ) with ω = E Φ̇, and is singular where sin θ = 0
(the tool's x axis along the reference frame's x axis).
"""

from __future__ import annotations

import numpy as np

from forcectl.types import Matrix, Vector


def rot_x(a: float) -> Matrix:
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(a: float) -> Matrix:
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def matrix_from_xzx(phi: Vector) -> Matrix:
    return rot_x(phi[0]) @ rot_z(phi[1]) @ rot_x(phi[2])


def xzx_from_matrix(R: Matrix) -> Vector:
    """Angles with θ in [0, π]."""
    theta = np.arctan2(np.hypot(R[1, 0], R[2, 0]), R[0, 0])
    phi = np.arctan2(R[2, 0], R[1, 0])
    psi = np.arctan2(R[0, 2], -R[0, 1])
    return np.array([phi, theta, psi])


def rate_matrix(phi: Vector) -> Matrix:
    """E(Φ): ω = E Φ̇."""
    cf, sf = np.cos(phi[0]), np.sin(phi[0])
    ct, st = np.cos(phi[1]), np.sin(phi[1])
    return np.array([[1.0, 0.0, ct], [0.0, -sf, cf * st], [0.0, cf, sf * st]])


def analytic_map(phi: Vector) -> Matrix:
    """T(Φ) of (5.3): Φ̇ = T ω."""
    cf, sf = np.cos(phi[0]), np.sin(phi[0])
    ct, st = np.cos(phi[1]), np.sin(phi[1])
    return np.array([[1.0, -cf * ct / st, -sf * ct / st], [0.0, -sf, cf], [0.0, cf / st, sf / st]])


def analytic_map_rate(phi: Vector, phi_dot: Vector) -> Matrix:
    """Ṫ = −T Ė T, with Ė = ∂E/∂φ φ̇ + ∂E/∂θ θ̇."""
    cf, sf = np.cos(phi[0]), np.sin(phi[0])
    ct, st = np.cos(phi[1]), np.sin(phi[1])
    dE = phi_dot[0] * np.array(
        [[0.0, 0.0, 0.0], [0.0, -cf, -sf * st], [0.0, -sf, cf * st]]
    ) + phi_dot[1] * np.array([[0.0, 0.0, -st], [0.0, 0.0, cf * ct], [0.0, 0.0, sf * ct]])
    T = analytic_map(phi)
    return -T @ dE @ T


def wrap_angle(a: Vector) -> Vector:
    """Angles to (−π, π]."""
    return np.asarray(np.pi - np.mod(np.pi - np.asarray(a), 2.0 * np.pi))


def rpy_matrix(rpy: Vector) -> Matrix:
    """Roll-pitch-yaw about fixed x, y, z: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    r, p, y = rpy
    cp, sp = np.cos(p), np.sin(p)
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return rot_z(y) @ ry @ rot_x(r)
