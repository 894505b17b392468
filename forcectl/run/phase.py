"""One phase while it runs: its planner, path and frame, and when it is over (§5.1).

``enter_phase`` sets a phase up from the robot's joint state: a joint move gets a
joint-space planner at ``speed`` times the velocity limits; a path phase gets its path
``g(s)`` from the tool's current position in the path frame, a planner on ``s`` within the
path limits, the orientation to hold, the position rows the phase tracks (for the path
error) and a ``PathWatch``. The path abscissa is the controller's own state, not the
world's: the phase integrates it from the solution's s̈ (4.34–4.35), from 0 at its start.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.model.euler import xzx_from_matrix
from forcectl.model.frames import FramePose
from forcectl.run.monitor import PathWatch
from forcectl.run.paths import Path, path_from_spec, stops
from forcectl.run.planner import PlannedStep, Planner
from forcectl.spec import task as ts
from forcectl.stack import CompiledTask, Phase
from forcectl.types import Vector


@dataclass
class PhaseRun:
    phase: Phase
    start_t: float
    planner: Planner
    path: Path | None = None
    frame: FramePose | None = None
    orientation_ref: np.ndarray | None = None
    tracked_rows: np.ndarray | None = None
    watch: PathWatch | None = None
    solver_warned: bool = False
    planned_end: float | None = None
    """When the joint move's first plan ends [s] (for the progress display)."""
    stops: tuple[float, ...] = ()
    """Abscissae the path planner brings s to at rest, in turn (the last is the end)."""
    stop_index: int = 0
    surface_start: FramePose | None = None
    """The surface frame's pose when the phase started (``hold``, ``present``)."""
    posture: np.ndarray | None = None
    """The active joints' positions when the phase started [rad] (``joint_posture``)."""
    s: float = 0.0
    """The path abscissa [m along a segment, rad around a circle] (0 in a joint move)."""
    sd: float = 0.0
    """ṡ [its unit per s]."""

    def advance(self, sdd: float, Ts: float) -> None:
        """Integrate s̈ over one cycle ``Ts`` [s] (4.34–4.35, as 2.2–2.3)."""
        self.s += Ts * self.sd + 0.5 * Ts**2 * sdd
        self.sd += Ts * sdd

    def fraction(self, t: float) -> float | None:
        """How far the phase is, 0..1 (``RunProgress.fraction``)."""
        until = self.phase.until
        if isinstance(until, ts.UntilTime):
            return min(1.0, (t - self.start_t) / until.time)
        if self.path is not None:
            return min(1.0, self.s / self.path.s_end)
        if self.planned_end is not None and self.planned_end > self.start_t:
            return min(1.0, (t - self.start_t) / (self.planned_end - self.start_t))
        return None

    def plan(self, q: Vector, qd: Vector) -> PlannedStep:
        """This cycle's planner step from the joint state ``q``, ``qd`` (robot-file order):
        joints to the target, or s to the next stop; ``finished`` only at the last stop."""
        if self.path is None:
            active = self.phase.active
            step = self.planner.step(q[active].tolist(), qd[active].tolist())
            if self.planned_end is None:
                self.planned_end = self.start_t + self.planner.remaining
            return step
        step = self.planner.step([self.s], [self.sd])
        if step.finished and self.stop_index + 1 < len(self.stops):
            self.stop_index += 1
            self.planner.retarget(np.array([self.stops[self.stop_index]]))
            return PlannedStep(step.position, step.velocity, False)
        return step

    def ended(
        self, t: float, qd: Vector, finished: bool, force: float, contact_threshold: float
    ) -> bool:
        """Whether the phase's ``until`` is met at time ``t`` [s], joint velocities ``qd``
        and measured force ``force`` [N]."""
        until = self.phase.until
        if isinstance(until, ts.UntilTime):
            return t - self.start_t >= until.time - 1e-12
        if until == "contact":
            return force > contact_threshold
        if until == "path_done":
            # ṡ >= 0 (4.67): a path end passed at rest is done even if the planner,
            # whose target is behind, never reports it
            passed = self.path is not None and self.s >= self.path.s_end
            return (finished or passed) and abs(self.sd) < 1e-3
        return finished and float(np.max(np.abs(qd))) < 1e-3  # motion_done


def enter_phase(task: CompiledTask, phase: Phase, q: Vector, qd: Vector, t: float) -> PhaseRun:
    """Set ``phase`` up from the joint state ``q``, ``qd`` at time ``t`` [s]."""
    for constraint in phase.constraints:
        constraint.reset()
    model = task.model
    if phase.joint_target is not None:
        planner = Planner(
            task.Ts,
            phase.joint_target,
            phase.spec.speed * model.vel_max[phase.active],
            model.acc_max[phase.active],
        )
        return PhaseRun(phase, t, planner, posture=q[phase.active].copy())
    assert phase.spec.path is not None and phase.speed_limits is not None
    spec = task.task.spec
    kin = model.kinematics(q, qd)
    surface = task.surface.pose(kin)
    frame = surface if phase.spec.path.frame == "surface" else FramePose(np.zeros(3), np.eye(3))
    tool = kin.arm(spec.task_arm)
    path = path_from_spec(
        phase.spec.path,
        frame.to_local(tool.position),
        frame.to_local(surface.position),
        frame.rotation.T @ surface.rotation[:, 0],
    )
    sd_max, sdd_max = phase.speed_limits
    path_stops = stops(path)
    planner = Planner(task.Ts, np.array(path_stops[:1]), np.array([sd_max]), np.array([sdd_max]))
    return PhaseRun(
        phase,
        t,
        planner,
        path,
        frame,
        xzx_from_matrix(frame.rotation.T @ tool.rotation),
        np.array(phase.tracked_rows, dtype=int),
        watch=PathWatch(phase.name, spec.path_error_warning, sd_max),
        stops=path_stops,
        surface_start=surface,
        posture=q[phase.active].copy(),
    )


def until_text(until: ts.Until) -> str:
    return f"time {until.time:g} s" if isinstance(until, ts.UntilTime) else str(until)
