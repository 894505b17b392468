"""3-vector helpers for the per-cycle kinematics (numpy's ``cross`` on 3-vectors costs an
order of magnitude more than these; ``benchmarks/NOTES.md``)."""

from __future__ import annotations

import numpy as np

from forcectl.types import Matrix, Vector


def cross(a: Vector, b: Vector) -> Vector:
    """a × b of two 3-vectors."""
    ax, ay, az = a.tolist()
    bx, by, bz = b.tolist()
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def skew(v: Vector) -> Matrix:
    """[v]×: skew(v) @ w = v × w."""
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
