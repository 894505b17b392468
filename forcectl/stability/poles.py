"""Stability of the force loop (4.20–4.30), with δ2 = Ts, G = δ1/Ts and R = K/K_amb."""

from __future__ import annotations

import numpy as np


def characteristic_coefficients(G: float, R: float) -> tuple[float, float, float]:
    """Φ(z) = z² + a1 z + a0 (4.27)."""
    return 1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)


def force_loop_poles(G: float, R: float) -> np.ndarray:
    """Closed-loop poles: roots of (4.27); R = 1 gives (4.28)."""
    return np.asarray(np.roots(characteristic_coefficients(G, R)), dtype=complex)


def spectral_radius(G: float, R: float) -> float:
    return float(np.max(np.abs(force_loop_poles(G, R))))


def closed_loop_matrix(
    Ts: float, delta1: float, delta2: float, K: float, K_amb: float
) -> np.ndarray:
    """State matrix of (f, ε̇) under the control law (4.25) and the plant (4.24).

    With δ2 = Ts it is (4.26), whose characteristic polynomial is (4.27); for other δ2 the
    same derivation holds with δ2 kept as is.
    """
    d12 = delta1 * delta2
    return np.array(
        [
            [
                1 - Ts**2 * K_amb / (2 * K * d12),
                Ts * K_amb - Ts**2 * K_amb * (delta1 + delta2) / (2 * d12),
            ],
            [-Ts / (K * d12), 1 - Ts * (delta1 + delta2) / d12],
        ]
    )


def loop_poles(Ts: float, delta1: float, delta2: float, K: float, K_amb: float) -> np.ndarray:
    """Closed-loop poles of the force loop for any δ2 (eigenvalues of ``closed_loop_matrix``)."""
    return np.asarray(np.linalg.eigvals(closed_loop_matrix(Ts, delta1, delta2, K, K_amb)))


def is_asymptotically_stable(G: float, R: float) -> bool:
    """All poles strictly inside the unit circle (a margin of 1e-9 counts G = 1 as unstable)."""
    return spectral_radius(G, R) < 1.0 - 1e-9
