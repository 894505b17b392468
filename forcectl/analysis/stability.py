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


def is_asymptotically_stable(G: float, R: float) -> bool:
    """All poles strictly inside the unit circle (a margin of 1e-9 counts G = 1 as unstable)."""
    return spectral_radius(G, R) < 1.0 - 1e-9
