"""The compiler: a validated task -> phases, each a stack of levels of constraint objects.

Also the checks that need the robot or the whole task: arms (the joint targets of joint
moves and tool poses in ``joint_targets``), where each constraint may stand (what it
``needs``), what a path phase must have; each constraint's own checks (e.g. force-loop
stability, 4.27–4.28, in ``constraints.force``) run as it is built. Every failure is a
``SpecError`` naming the file, line and field.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from forcectl._kernels import RowProgram
from forcectl.constraints import (
    CONSTRAINTS,
    PHASE_PROVIDES,
    CompileEnv,
    Constraint,
    CycleContext,
    ForceTarget,
    Needs,
    RowBlock,
    SpecProblem,
)
from forcectl.constraints.compiled import CompiledRows, load_inputs
from forcectl.errors import SpecError
from forcectl.estimation.sensing import SensingSetup, load_sensing
from forcectl.joint_targets import joint_move_target, tool_pose_target
from forcectl.model.robot import RobotModel
from forcectl.model.surface import Surface
from forcectl.solvers import HierarchicalProblem
from forcectl.solvers.registry import known_solvers
from forcectl.spec import task as ts
from forcectl.spec.load import LoadedTask
from forcectl.world.kinematic.scene import Scene

DEFAULT_JOINT_MOVE_STACK: list[list[Any]] = [
    [CONSTRAINTS["joint_limits"].Spec()],
    [CONSTRAINTS["joint_reference"].Spec()],
    [CONSTRAINTS["min_joint_velocity"].Spec()],
]


@dataclass(frozen=True)
class CompiledLevel:
    name: str
    constraints: tuple[Constraint, ...]


@dataclass
class Stack:
    """Levels of constraints, highest priority first."""

    levels: list[CompiledLevel]
    _layout: _Layout | None = field(default=None, init=False, repr=False, compare=False)

    def problem(self, ctx: CycleContext) -> HierarchicalProblem:
        """This cycle's rows, every level's stacked in one block (checked once).

        Each constraint writes its rows in place into the phase's block (``write``); the
        problem gets a copy of it, so that it stays valid after the next cycle."""
        layout = self._layout
        if layout is None or layout.n_u != ctx.n_u:
            layout = self._layout = _Layout.of(self.levels, ctx)
        if len(layout.program):  # the compiled constraints, in one call
            load_inputs(layout.program, ctx)
            layout.program.run(layout.A, layout.lower, layout.upper)
        for constraint, out in layout.blocks:
            constraint.write(ctx, out)
        return HierarchicalProblem.from_stacked(
            layout.A.copy(), layout.lower.copy(), layout.upper.copy(), layout.ends, self.names
        )

    @property
    def names(self) -> list[str]:
        return [level.name for level in self.levels]


@dataclass(frozen=True)
class _Layout:
    """A phase's block of rows over ``u``: the compiled constraints' program, and the other
    constraints' rows in it (their views)."""

    n_u: int
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    program: RowProgram
    blocks: tuple[tuple[Constraint, RowBlock], ...]
    ends: tuple[int, ...]

    @classmethod
    def of(cls, levels: list[CompiledLevel], ctx: CycleContext) -> _Layout:
        counts = [[c.row_count(ctx) for c in level.constraints] for level in levels]
        m = sum(map(sum, counts))
        A, lower, upper = np.zeros((m, ctx.n_u)), np.empty(m), np.empty(m)
        program = RowProgram()
        blocks, ends, end = [], [], 0
        for level, level_counts in zip(levels, counts, strict=True):
            for constraint, rows in zip(level.constraints, level_counts, strict=True):
                if isinstance(constraint, CompiledRows):
                    constraint.add_to(program, end, ctx)
                else:
                    view = slice(end, end + rows)
                    blocks.append((constraint, RowBlock(A[view], lower[view], upper[view])))
                end += rows
            ends.append(end)
        return cls(ctx.n_u, A, lower, upper, program, tuple(blocks), tuple(ends))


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

    @property
    def constraints(self) -> list[Constraint]:
        return [c for level in self.stack.levels for c in level.constraints]

    def finish(self) -> None:
        """Once the stack is built: what the loop asks of it every cycle, computed once."""
        self.needs_dynamics = any(Needs.DYNAMICS in c.needs for c in self.constraints)
        self.limit_levels = tuple(
            (i, level.constraints)
            for i, level in enumerate(self.stack.levels)
            if any(type(c).fault is not Constraint.fault for c in level.constraints)
        )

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
    scene: Scene
    """The simulator's contact and disturbances, which the controller does not know."""
    sensing: SensingSetup
    phases: list[Phase]
    q0: np.ndarray
    """Initial posture: the neutral configuration, kept 0.05 rad inside the limits."""
    warnings: list[str] = field(default_factory=list)
    """What compiles but will not do what it seems to (``file:line: what``)."""
    notes: list[str] = field(default_factory=list)
    """What the compiler worked out (the posture of a ``tool_pose`` phase)."""

    @property
    def Ts(self) -> float:
        return self.task.spec.cycle_time


def _constraint(spec: Any, loc: tuple[Any, ...], task: LoadedTask, env: CompileEnv) -> Constraint:
    try:
        return CONSTRAINTS[spec.type].from_spec(spec, env)
    except SpecProblem as exc:
        raise task.error((*loc, exc.field) if exc.field else loc, str(exc)) from None
    except ValueError as exc:  # a constructor's check of its arguments
        raise task.error(loc, str(exc)) from None


def _conflicting_force(above: ForceTarget, c: Constraint, phase: str) -> str | None:
    """A force reference outside the force bounds of a higher level is never reached: the
    bounds win (strict priority), and the reference's level is left unmet."""
    target = c.force_target()
    if target is None or target.reference is None or above.lower is None:
        return None
    assert above.upper is not None
    if above.lower <= target.reference <= above.upper:
        return None
    return (
        f"phase {phase!r}: the force reference {target.reference:g} N lies outside the bounds "
        f"{above.lower:g}..{above.upper:g} N of a higher level; the bounds win and the "
        "reference is never reached"
    )


def _path_joints(
    ph: ts.PhaseSpec, loc: tuple[Any, ...], task: LoadedTask, model: RobotModel
) -> np.ndarray:
    """The joints of a path phase's arms, the task arm's first (``arms``, default it alone)."""
    spec = task.spec
    arms = ph.arms or [spec.task_arm]
    for k, arm in enumerate(arms):
        if arm not in model.arms:
            raise task.error(
                (*loc, "arms", k), f"no arm {arm!r}; the robot has {sorted(model.arms)}"
            )
        if arm in arms[:k]:
            raise task.error((*loc, "arms", k), f"arm {arm!r} is named twice")
    if spec.task_arm not in arms:
        raise task.error(
            (*loc, "arms"), f"the task arm {spec.task_arm!r} must be in the problem of a path phase"
        )
    ordered = [spec.task_arm] + [a for a in arms if a != spec.task_arm]
    return np.array([j for arm in ordered for j in model.arms[arm].joint_indices])


def _check_torque_limits(
    model: RobotModel, active: np.ndarray, task: LoadedTask, loc: tuple[Any, ...]
) -> None:
    """Every active joint needs a τ_max > 0 (the URDF may give none: 0)."""
    missing = [model.names[i] for i in active if model.tau_max[i] <= 0.0]
    if missing:
        raise task.error(
            loc,
            f"torque limits need τ_max > 0 on every active joint; {missing} have none in the "
            "URDF: set torque_limits for their arm in the robot file",
        )


def _check_path_phase(phase: Phase, loc: tuple[Any, ...], task: LoadedTask) -> None:
    """A path phase needs the planner's limits and a constraint that follows the planner."""
    if phase.speed_limits is None:
        raise task.error(
            (*loc, "stack"),
            f"phase {phase.name!r}: a path phase needs a constraint that gives the path "
            "planner its limits ('path_limits')",
        )
    if not any(c.follows_planner for c in phase.constraints):
        raise task.error(
            (*loc, "stack"),
            f"phase {phase.name!r}: a path phase needs a constraint that makes s follow the "
            "planner ('path_tracking')",
        )


def compile_task(task: LoadedTask) -> CompiledTask:
    """Bind the task to its robot and scene; every phase gets its stack of constraints."""
    spec = task.spec
    try:
        model = RobotModel(task.robot, task.robot_path)
    except SpecError as exc:
        raise task.robot_error(exc.loc or (), str(exc)) from None
    if spec.task_arm not in model.arms:
        raise task.error(
            ("task_arm",), f"unknown arm {spec.task_arm!r}; the robot has {list(model.arms)}"
        )
    surface_spec = spec.scene.surface
    if surface_spec.held_by is not None:
        if surface_spec.held_by not in model.arms:
            raise task.error(
                ("scene", "surface", "held_by"),
                f"unknown arm {surface_spec.held_by!r}; the robot has {list(model.arms)}",
            )
        if surface_spec.held_by == spec.task_arm:
            raise task.error(
                ("scene", "surface", "held_by"), "the task arm cannot also hold the surface"
            )
    if spec.solver not in known_solvers():
        raise task.error(
            ("solver",), f"unknown solver {spec.solver!r}; known: {', '.join(known_solvers())}"
        )
    try:  # friction files and the sensing options, checked before any run
        sensing = load_sensing(
            spec.sensing, model, spec.task_arm, task.path.parent, task.robot_path
        )
    except SpecError as exc:
        raise task.error(exc.loc or ("sensing",), str(exc)) from None
    env = CompileEnv(spec.cycle_time, surface_spec.stiffness)
    margin = np.minimum(0.05, 0.25 * (model.upper - model.lower))
    q0 = np.clip(np.zeros(model.n), model.lower + margin, model.upper - margin)
    surface = Surface(surface_spec)
    posture = q0.copy()  # where the joint moves so far leave the robot (for tool poses)
    notes: list[str] = []
    warnings: list[str] = []
    phases: list[Phase] = []
    for i, ph in enumerate(spec.phases):
        loc: tuple[Any, ...] = ("phases", i)
        target = None
        if ph.joint_move is not None:
            active, target = joint_move_target(ph, loc, task, model)
            kind = "joint_move"
        elif ph.tool_pose is not None:
            active, target, note = tool_pose_target(ph, loc, task, model, surface, posture)
            notes.append(note)
            kind = "joint_move"
        else:
            active = _path_joints(ph, loc, task, model)
            kind = "path"
        holder = surface_spec.held_by
        moving = (
            kind == "path" and holder is not None and bool(ph.arms) and holder in (ph.arms or [])
        )
        provides = PHASE_PROVIDES[kind] | ({Needs.SURFACE} if moving else set())
        levels_spec = ph.stack if ph.stack is not None else DEFAULT_JOINT_MOVE_STACK
        levels: list[CompiledLevel] = []
        lower, upper, vel, acc = (
            limit[active] for limit in (model.lower, model.upper, model.vel_max, model.acc_max)
        )
        phase = Phase(
            i, ph, Stack(levels), active, (lower, upper, vel, acc), target, moving_surface=moving
        )
        for j, level in enumerate(levels_spec):
            if not level:
                raise task.error((*loc, "stack", j), "a level needs at least one constraint")
            objs = []
            for k, c in enumerate(level):
                cloc = (*loc, "stack", j, k, c.type)
                missing = CONSTRAINTS[c.type].needs - provides
                if missing:
                    what = " and ".join(sorted(n.value for n in missing))
                    this = "a joint move" if kind == "joint_move" else "a path phase"
                    raise task.error(cloc, f"{c.type!r} needs {what}; this phase is {this}")
                phase_env = replace(
                    env, force_target=phase.force_target, speed_limits=phase.speed_limits
                )
                obj = _constraint(c, cloc, task, phase_env)
                if Needs.DYNAMICS in obj.needs:
                    _check_torque_limits(model, active, task, cloc)
                objs.append(obj)
                warning = _conflicting_force(phase.force_target, obj, ph.name)
                if warning is not None:
                    warnings.append(f"{task.doc.path}:{task.doc.line_of(cloc)}: {warning}")
                phase.force_target = phase.force_target.merged(obj.force_target() or ForceTarget())
                phase.speed_limits = obj.path_speed_limits() or phase.speed_limits
            levels.append(CompiledLevel("+".join(o.describe() for o in objs), tuple(objs)))
        phase.finish()
        rows = {r for c in phase.constraints for r in c.tracked_position_rows()}
        phase.tracked_rows = tuple(sorted(rows))
        if kind == "path":
            _check_path_phase(phase, loc, task)
        elif target is not None:
            posture[active] = target
        phases.append(phase)
    return CompiledTask(
        task, model, surface, Scene(spec.scene), sensing, phases, q0, warnings, notes
    )
