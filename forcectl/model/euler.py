"""XZX Euler angles (φ, θ, ψ), R = Rx(φ) Rz(θ) Rx(ψ), and the analytic-Jacobian map (5.3).

The map ``T(Φ)`` turns an angular velocity ω (in the reference frame) into Euler rates,
Φ̇ = T ω; it is the inverse of E(Φ) with ω = E Φ̇, and is singular where sin θ = 0
(the tool's x axis along the reference frame's x axis).
"""

from __future__ import annotations

import math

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
    """Angles with θ in [0, π]. (Scalar math on Python floats: every cycle calls it, and
    numpy's ufuncs cost a microsecond each on a scalar.)"""
    r00, r01, r02 = float(R[0, 0]), float(R[0, 1]), float(R[0, 2])
    r10, r20 = float(R[1, 0]), float(R[2, 0])
    theta = math.atan2(math.hypot(r10, r20), r00)
    return np.array([math.atan2(r20, r10), theta, math.atan2(r02, -r01)])


def rate_matrix(phi: Vector) -> Matrix:
    """E(Φ): ω = E Φ̇."""
    cf, sf = np.cos(phi[0]), np.sin(phi[0])
    ct, st = np.cos(phi[1]), np.sin(phi[1])
    return np.array([[1.0, 0.0, ct], [0.0, -sf, cf * st], [0.0, cf, sf * st]])


def _trig(phi: Vector) -> tuple[float, float, float, float]:
    f, t = float(phi[0]), float(phi[1])
    return math.cos(f), math.sin(f), math.cos(t), math.sin(t)


def analytic_map(phi: Vector) -> Matrix:
    """T(Φ) of (5.3): Φ̇ = T ω."""
    cf, sf, ct, st = _trig(phi)
    return np.array([[1.0, -cf * ct / st, -sf * ct / st], [0.0, -sf, cf], [0.0, cf / st, sf / st]])


def analytic_map_rate(phi: Vector, phi_dot: Vector, T: Matrix | None = None) -> Matrix:
    """Ṫ = −T Ė T, with Ė = ∂E/∂φ φ̇ + ∂E/∂θ θ̇; ``T``: T(Φ) when the caller has it."""
    cf, sf, ct, st = _trig(phi)
    df, dt = float(phi_dot[0]), float(phi_dot[1])
    dE = np.array(
        [
            [0.0, 0.0, -st * dt],
            [0.0, -cf * df, -sf * st * df + cf * ct * dt],
            [0.0, -sf * df, cf * st * df + sf * ct * dt],
        ]
    )
    if T is None:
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
