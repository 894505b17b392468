"""Inverse kinematics within the joint limits: a damped least-squares step that puts a
joint the step would take past a limit on that limit and shares the rest of the error
among the other joints; and a tool pose solved with it (for ``tool_pose`` phases).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from forcectl.model.robot import RobotModel
from forcectl.types import Matrix, Vector

DAMPING = 1e-3
MAX_STEP = 0.2
"""Largest error one iteration aims to remove (position [m] and angle [rad] rows alike)."""


def clamped_step(J: Matrix, e: Vector, q: Vector, lo: Vector, hi: Vector) -> Vector:
    """Damped least squares ``Jᵀ(J Jᵀ + λ²I)⁻¹ e`` over joints at ``q`` with limits
    ``lo``, ``hi``; a joint the step would take past a limit is put on it and the rest of
    the error is shared among the other joints."""
    norm = float(np.linalg.norm(e))
    if norm > MAX_STEP:
        e = e * (MAX_STEP / norm)
    step = np.zeros(len(q))
    free = np.ones(len(q), dtype=bool)
    residual = e
    while free.any():
        Jf = J[:, free]
        trial = step.copy()
        trial[free] = Jf.T @ np.linalg.solve(Jf @ Jf.T + DAMPING**2 * np.eye(len(e)), residual)
        target = q + trial
        over = free & ((target > hi) | (target < lo))
        if not over.any():
            return trial
        step[over] = np.clip(target[over], lo[over], hi[over]) - q[over]
        free &= ~over
        residual = e - J[:, ~free] @ step[~free]
    return step


@dataclass(frozen=True)
class PoseSolution:
    q: Vector
    """The posture found (all joints, robot-file order) [rad]."""
    position_error: float
    """[m]"""
    angle_error: float
    """[rad]"""


def solve_tool_pose(
    model: RobotModel,
    arm: str,
    q_start: Vector,
    position: Vector,
    rotation: Matrix,
    iterations: int = 300,
    restarts: int = 12,
) -> PoseSolution:
    """The posture of ``arm``'s joints that puts its tool at the world ``position`` [m]
    with ``rotation``; the other joints stay as in ``q_start``.

    A local method gets stuck where a joint meets its limit, so it starts from
    ``q_start``, from the middle of the joint ranges and from ``restarts`` postures drawn
    in them (a fixed seed: the same answer every time); of the postures that reach the
    pose, the one nearest to ``q_start`` wins, else the closest miss."""
    active = np.array(model.arms[arm].joint_indices)
    lo, hi = model.lower[active], model.upper[active]
    rng = np.random.default_rng(0)
    seeds = [np.asarray(q_start, dtype=float)[active], (lo + hi) / 2]
    seeds += [lo + (hi - lo) * rng.uniform(0.1, 0.9, len(active)) for _ in range(restarts)]
    best: PoseSolution | None = None
    for seed in seeds:
        q = np.array(q_start, dtype=float)
        q[active] = seed
        found = _descend(model, arm, active, q, position, rotation, iterations)
        if best is None or _better(found, best, np.asarray(q_start)[active], active):
            best = found
    assert best is not None
    return best


def _better(a: PoseSolution, b: PoseSolution, start: Vector, active: Vector) -> bool:
    reached_a, reached_b = _reached(a), _reached(b)
    if reached_a != reached_b:
        return reached_a
    if reached_a:  # both reach it: the nearer posture
        return bool(np.linalg.norm(a.q[active] - start) < np.linalg.norm(b.q[active] - start))
    return a.position_error + a.angle_error < b.position_error + b.angle_error


def _reached(s: PoseSolution) -> bool:
    return s.position_error < 1e-5 and s.angle_error < 1e-4


def _descend(
    model: RobotModel,
    arm: str,
    active: Vector,
    q: Vector,
    position: Vector,
    rotation: Matrix,
    iterations: int,
) -> PoseSolution:
    lo, hi = model.lower[active], model.upper[active]
    zero = np.zeros(model.n)
    error = np.zeros(6)
    for iteration in range(iterations + 1):
        kin = model.kinematics(q, zero)
        tool = kin.arm(arm)
        error = np.concatenate(
            [position - tool.position, pin.log3(rotation @ tool.rotation.T)]
        )  # world-frame position and rotation errors, as the geometric Jacobian's rows
        if iteration == iterations or np.max(np.abs(error)) < 1e-9:
            break
        step = clamped_step(tool.J[:, active], error, q[active], lo, hi)
        if np.max(np.abs(step)) < 1e-12:
            break
        q[active] += step
    return PoseSolution(q, float(np.linalg.norm(error[:3])), float(np.linalg.norm(error[3:])))


def aligned_rotation(current: Matrix, axis: Vector, direction: Vector) -> Matrix:
    """``current`` turned by the smallest rotation that takes its ``axis`` (a column
    index's unit vector, in its own frame) onto the world ``direction``."""
    a = current @ np.asarray(axis, dtype=float)
    b = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    v = np.cross(a, b)
    c = float(np.dot(a, b))
    if np.linalg.norm(v) < 1e-12:
        if c > 0:
            return current
        # opposite: half a turn about any axis normal to a
        normal = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(normal) < 1e-6:
            normal = np.cross(a, [0.0, 1.0, 0.0])
        return np.asarray(pin.exp3(np.pi * normal / np.linalg.norm(normal)) @ current)
    angle = np.arctan2(np.linalg.norm(v), c)
    return np.asarray(pin.exp3(angle * v / np.linalg.norm(v)) @ current)
