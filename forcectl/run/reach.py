"""Can the task arm follow each path within its joint limits? Checked before any run.

The phases are walked kinematically from the task's initial posture: a joint move puts
its arms at their targets, a path phase is followed by inverse kinematics at points of
its path 2 mm of arc apart, each started from the last, as the CLIK (4.52–4.56) follows
it continuously in a run. The rows asked for are those the phase's constraints hold
(``held_path_rows``): the CLIK's rows, and the normal where a force row holds the tool
on the surface. The orientation reference is the tool's at the phase start, as in a run.
A phase that ends at contact is followed only up to the surface.

Each step is a damped least-squares step that clamps joints at their limits and shares
their part of the error among the others, so a point is unreachable when the closest
posture within the limits is still more than 1 mm or 1° away. Like the run, the check is
local: a point that another posture could reach but the path's continuation cannot is
reported too; that is the point the run would stall on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.constraints.path_following import task_error
from forcectl.model.euler import xzx_from_matrix
from forcectl.model.frames import FramePose, tool_state
from forcectl.model.ik import clamped_step
from forcectl.run.paths import Path, path_from_spec
from forcectl.stack import CompiledTask, Phase
from forcectl.types import Vector

ARC_STEP = 0.002
"""Distance between checked points along a path [m]."""
MAX_POINTS = 2000
POSITION_TOL = 1e-3
"""Position error above which a point is out of reach [m]."""
ANGLE_TOL = np.radians(1.0)
"""Orientation error above which a point is out of reach [rad]."""
ITERATIONS = 40


@dataclass(frozen=True)
class Unreachable:
    """The first point of a path the arm cannot reach within its joint limits."""

    phase: Phase
    s: float
    """Path abscissa of the point (its unit is the path's)."""
    fraction: float
    """How far along the path the point lies, 0..1."""
    point: Vector
    """Its position in the path frame [m]."""
    position_error: float
    """Distance of the closest posture found within the limits [m]."""
    angle_error: float
    """Largest orientation row error there [rad]."""
    at_limits: tuple[str, ...]
    """The joints on a limit there, e.g. ``left_e1 at its upper limit 2.618 rad``."""
    posture: Vector
    """That closest posture (all joints, robot-file order) [rad]."""

    def message(self) -> str:
        x, y, z = (1000.0 * v for v in self.point)
        frame = self.phase.spec.path.frame if self.phase.spec.path is not None else "world"
        limits = (
            "; ".join(self.at_limits)
            if self.at_limits
            else "no joint on a limit: the edge of the workspace or a singularity"
        )
        return (
            f"phase {self.phase.name!r}: the path leaves the arm's reach within its joint "
            f"limits {100 * self.fraction:.0f} % along (s = {self.s:.4g}, point "
            f"({x:.1f}, {y:.1f}, {z:.1f}) mm in the {frame} frame): the closest posture is "
            f"{1000 * self.position_error:.1f} mm and {np.degrees(self.angle_error):.1f}° "
            f"away ({limits}); the run would stall there"
        )


def reach_warning(task: CompiledTask) -> str | None:
    """``file:line: message`` of the first unreachable path point, or None."""
    found = find_unreachable(task)
    if found is None:
        return None
    doc = task.task.doc
    return f"{doc.path}:{doc.line_of(('phases', found.phase.index, 'path'))}: {found.message()}"


def find_unreachable(task: CompiledTask) -> Unreachable | None:
    """The first path point of the task that its arm cannot reach, or None."""
    q = task.q0.copy()
    for phase in task.phases:
        if phase.joint_target is not None:
            q[phase.active] = phase.joint_target
            continue
        found = _follow(task, phase, q)
        if found is not None:
            return found
    return None


def _follow(task: CompiledTask, phase: Phase, q: Vector) -> Unreachable | None:
    """Follow the phase's path from posture ``q`` (updated in place to its end)."""
    assert phase.spec.path is not None
    model = task.model
    arm = task.task.spec.task_arm
    rows = np.array(sorted({r for c in phase.constraints for r in c.held_path_rows()}), int)
    if rows.size == 0:
        return None
    kin = model.kinematics(q, np.zeros(model.n))
    surface = task.surface.pose(kin)
    frame = surface if phase.spec.path.frame == "surface" else FramePose(np.zeros(3), np.eye(3))
    tool = kin.arm(arm)
    path = path_from_spec(
        phase.spec.path,
        frame.to_local(tool.position),
        frame.to_local(surface.position),
        frame.rotation.T @ surface.rotation[:, 0],
    )
    orientation = xzx_from_matrix(frame.rotation.T @ tool.rotation)
    previous, touched = 0.0, False
    for s in _samples(path):
        if phase.until == "contact":
            s, touched = _contact(path, frame, surface, previous, s)
            previous = s
        g = path.g(s)
        error = _solve(task, phase, q, frame, np.concatenate([g, orientation]), rows)
        position = rows[rows < 3]
        p_err = float(np.linalg.norm(error[rows < 3])) if position.size else 0.0
        a_err = float(np.max(np.abs(error[rows >= 3]))) if (rows >= 3).any() else 0.0
        if p_err > POSITION_TOL or a_err > ANGLE_TOL:
            return Unreachable(
                phase, s, s / path.s_end, g, p_err, a_err, _at_limits(task, phase, q), q.copy()
            )
        if phase.until == "contact" and touched:
            break
    return None


def _contact(
    path: Path, frame: FramePose, surface: FramePose, s0: float, s1: float
) -> tuple[float, bool]:
    """``s1``, or the abscissa in [s0, s1] where the path meets the surface (the depth is
    linear on a segment, interpolated on a circle), and whether it has."""

    def depth(s: float) -> float:
        return float(surface.to_local(frame.position + frame.rotation @ path.g(s))[0])

    d0, d1 = depth(s0), depth(s1)
    if d1 < 0:
        return s1, False
    if d0 >= 0:
        return s0, True
    return s0 + (s1 - s0) * (-d0) / (d1 - d0), True


def _samples(path: Path) -> Vector:
    """Abscissae ``ARC_STEP`` of arc apart (both paths move at a constant |∂g/∂s|)."""
    arc = path.s_end * float(np.linalg.norm(path.G(0.0)))
    n = int(min(MAX_POINTS, max(2, np.ceil(arc / ARC_STEP) + 1)))
    return np.linspace(0.0, path.s_end, n)


def _solve(
    task: CompiledTask, phase: Phase, q: Vector, frame: FramePose, x_ref: Vector, rows: Vector
) -> Vector:
    """Move ``q`` (in place) towards ``x_ref`` on ``rows``; the remaining error (rows)."""
    model = task.model
    arm = task.task.spec.task_arm
    active = phase.active
    lo, hi = model.lower[active], model.upper[active]
    zero_qd = np.zeros(len(active))
    for iteration in range(ITERATIONS + 1):
        kin = model.kinematics(q, np.zeros(model.n))
        tool = tool_state(kin.arm(arm), active, frame, zero_qd)
        error = task_error(x_ref, tool.x)[rows]
        if iteration == ITERATIONS or np.max(np.abs(error)) < 1e-7:
            break
        step = clamped_step(tool.J[rows], error, q[active], lo, hi)
        if np.max(np.abs(step)) < 1e-9:
            break  # stuck on the limits
        q[active] += step
    return error


def _at_limits(task: CompiledTask, phase: Phase, q: Vector) -> tuple[str, ...]:
    model = task.model
    out = []
    for i in phase.active:
        for side, limit in (("lower", model.lower[i]), ("upper", model.upper[i])):
            if abs(q[i] - limit) < 1e-6:
                out.append(f"{model.names[i]} at its {side} limit {limit:.4g} rad")
    return tuple(out)
