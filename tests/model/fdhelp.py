"""Finite differences shared by the model tests (central differences, rotation logs)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin


def central_diff(
    f: Callable[[np.ndarray], np.ndarray], x: np.ndarray, h: float = 1e-6
) -> np.ndarray:
    """Columns ∂f/∂x_i by central differences: (f(x + h e_i) − f(x − h e_i)) / 2h."""
    x = np.asarray(x, dtype=float)
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        cols.append((np.asarray(f(x + e)) - np.asarray(f(x - e))) / (2.0 * h))
    return np.stack(cols, axis=-1)


def line_derivatives(
    f: Callable[[float], np.ndarray], h: float = 1e-4
) -> tuple[np.ndarray, np.ndarray]:
    """First and second derivative at t = 0 of f(t) (central, O(h²))."""
    fp, f0, fm = np.asarray(f(h)), np.asarray(f(0.0)), np.asarray(f(-h))
    return (fp - fm) / (2.0 * h), (fp - 2.0 * f0 + fm) / h**2


def rotation_diff(
    R_of: Callable[[np.ndarray], np.ndarray], x: np.ndarray, h: float = 1e-6
) -> np.ndarray:
    """Columns ω_i with Ṙ = [ω]× R (world-frame angular velocity per unit x_i).

    ω_i = log(R(x + h e_i) R(x − h e_i)ᵀ) / 2h.
    """
    x = np.asarray(x, dtype=float)
    cols = []
    for i in range(x.size):
        e = np.zeros_like(x)
        e[i] = h
        cols.append(pin.log3(R_of(x + e) @ R_of(x - e).T) / (2.0 * h))
    return np.stack(cols, axis=-1)


def vee(S: np.ndarray) -> np.ndarray:
    """The vector of the skew-symmetric part of a 3 × 3 matrix."""
    A = 0.5 * (S - S.T)
    return np.array([A[2, 1], A[0, 2], A[1, 0]])
