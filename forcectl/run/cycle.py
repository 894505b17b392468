"""One control cycle's values, each a named object: what the controller sensed, what it
decided, and how long that took; what the world reported is its ``Observation``
(``forcectl.world.seam``). A ``Cycle`` holds them all. The loop, the log and the monitors
take these, not argument lists."""

from __future__ import annotations

from dataclasses import dataclass

from forcectl.constraints import CycleContext
from forcectl.estimation.sensing import ForceReading
from forcectl.model.frames import FramePose, NormalKinematics, ToolState
from forcectl.model.kinematics import ArmKinematics, Kinematics
from forcectl.solvers import Solution
from forcectl.types import Vector
from forcectl.world.seam import Observation


@dataclass(slots=True)
class Tracked:
    """The tool as the path rows read it, and the frame they read it in: in a moving
    surface frame, the tool relative to that frame (``forcectl.model.relative``)."""

    tool: ArmKinematics
    frame: FramePose


@dataclass(slots=True)
class Sensed:
    """What the controller knows this cycle, from the world's observation."""

    kin: Kinematics
    """The kinematics at the observed (q, q̇)."""
    tool: ArmKinematics
    """The task arm's tool, in the world."""
    surface: FramePose
    """The nominal surface frame: where the task file says the surface is."""
    normal: NormalKinematics
    """The tool along the surface normal (4.7, 5.13)."""
    tracked: Tracked | None
    """The tool in the moving surface frame (None: the tool in the world)."""
    frame_motion: ArmKinematics | None
    """The surface frame's motion, when its holding arm is in the problem."""
    reading: ForceReading
    """The measured (or estimated) force."""


@dataclass(slots=True)
class Decision:
    """What the controller decided: the rows' context, the solver's answer, and the path
    error it watches (computed after the cycle's clock, with the log)."""

    ctx: CycleContext
    tool: ToolState | None = None
    """The tool in the path frame (path phases)."""
    reference: Vector | None = None
    """g(s), the path's point, in the path frame [m] (path phases)."""
    error: float | None = None
    """‖g(s) − p‖ over the phase's tracked rows [m] (None: no tracked rows)."""
    solution: Solution | None = None
    """The solver's answer, once solved (as recorded: a failed one as zeros)."""


@dataclass(slots=True)
class CycleTimes:
    """The controller's compute time in one cycle [s], by part: kinematics and sensing,
    the planner with the constraint rows, the solve, and the whole cycle."""

    model: float
    constraints: float
    solve: float
    total: float


@dataclass(slots=True)
class Cycle:
    """One control cycle at ``t`` [s]: what the world reported, what the controller
    sensed and decided, and how long that took."""

    t: float
    seen: Observation
    sensed: Sensed
    decision: Decision
    times: CycleTimes
