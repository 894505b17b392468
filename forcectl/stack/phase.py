"""What the compiler makes of a task: its phases, each with its stack and what the run
loop asks of it, and the robot, surface and sensing they are bound to."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from forcectl.constraints import Constraint, ForceTarget, Needs
from forcectl.constraints.force import ForceRow
from forcectl.constraints.stiffness import StiffnessEstimate
from forcectl.estimation.sensing import SensingSetup
from forcectl.model.robot import RobotModel
from forcectl.model.surface import Surface
from forcectl.spec import task as ts
from forcectl.spec.load import LoadedTask
from forcectl.stack.layout import Stack


@dataclass
class Phase:
    index: int
    spec: ts.PhaseSpec
    stack: Stack
    active: np.ndarray
    """Indices of the active joints in the robot's joint vector."""
    joint_limits: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    """The active joints' position limits (lower, upper) [rad], velocity [rad/s] and
    acceleration [rad/s²] limits, as every cycle's context carries them."""
    joint_target: np.ndarray | None = None
    speed_limits: tuple[float, float] | None = None
    """(ṡ_max, s̈_max) of the path planner, declared by a constraint (``path_limits``)."""
    force_target: ForceTarget = field(default_factory=ForceTarget)
    """The force reference and bounds the phase's constraints impose (for the log)."""
    tracked_rows: tuple[int, ...] = ()
    """Path-frame position rows the tool follows (the path error is measured on them)."""
    moving_surface: bool = False
    """The arm that holds the surface is in the problem: the tool is followed in the
    moving surface frame (``forcectl.model.relative``)."""
    needs_dynamics: bool = False
    """A constraint of the stack reads ``ctx.dynamics`` (the loop computes it then)."""
    limit_levels: tuple[tuple[int, tuple[Constraint, ...]], ...] = ()
    """The levels holding a hardware limit (``Constraint.fault``), with their constraints."""
    estimating: ForceRow | None = None
    """The force row whose K̂, interval, δ1 and pole radius the log records: the phase's
    ``force`` reference if it estimates, else its highest estimating row (None: no row
    estimates; a phase's estimating rows share one estimate, the compiler checks)."""

    @property
    def constraints(self) -> list[Constraint]:
        return [c for level in self.stack.levels for c in level.constraints]

    @property
    def force_profiled(self) -> bool:
        """A constraint's force target follows a profile: it changes inside the phase."""
        return any(c.moving_target for c in self.constraints)

    def current_force_target(self) -> ForceTarget:
        """The force reference and bounds the constraints impose now (``force_target`` is
        the phase's at its start; a profile's moves), merged in the stack's order."""
        target = ForceTarget()
        for constraint in self.constraints:
            target = target.merged(constraint.force_target() or ForceTarget())
        return target

    def finish(self) -> None:
        """Once the stack is built: what the loop asks of it every cycle, computed once."""
        self.needs_dynamics = any(Needs.DYNAMICS in c.needs for c in self.constraints)
        self.limit_levels = tuple(
            (i, level.constraints)
            for i, level in enumerate(self.stack.levels)
            if any(type(c).fault is not Constraint.fault for c in level.constraints)
        )
        rows = [c for c in self.constraints if isinstance(c, ForceRow) and c.estimate is not None]
        self.estimating = next((c for c in rows if c.name == "force"), rows[0] if rows else None)

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def is_path(self) -> bool:
        return self.spec.path is not None

    @property
    def until(self) -> ts.Until:
        if self.spec.until is not None:
            return self.spec.until
        return "path_done" if self.is_path else "motion_done"


@dataclass
class CompiledTask:
    task: LoadedTask
    model: RobotModel
    surface: Surface
    """The nominal surface frame: what the controller works with."""
    sensing: SensingSetup
    phases: list[Phase]
    q0: np.ndarray
    """Initial posture: the neutral configuration, kept 0.05 rad inside the limits."""
    warnings: list[str] = field(default_factory=list)
    """What compiles but will not do what it seems to (``file:line: what``)."""
    notes: list[str] = field(default_factory=list)
    """What the compiler worked out (the posture of a ``tool_pose`` phase)."""
    estimates: tuple[StiffnessEstimate, ...] = ()
    """The online stiffness estimates the phases' force rows share (each run resets them)."""

    @property
    def Ts(self) -> float:
        return self.task.spec.cycle_time
