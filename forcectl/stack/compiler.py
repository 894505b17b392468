"""The compiler: a validated task -> phases, each a stack of levels of constraint objects.

Also the checks that need the robot or the whole task: arms (the joint targets of joint
moves and tool poses in ``joint_targets``), where each constraint may stand (what it
``needs``), what a path phase must have; each constraint's own checks (e.g. force-loop
stability, 4.27–4.28, in ``constraints.force``) run as it is built. Every failure is a
``SpecError`` naming the file, line and field.

``compile_task`` runs the steps in order: the robot (``_robot``), the task's arms and
solver (``_check_task``), the sensing (``_sensing``), the plant (``plant.check_plant``),
then each phase (``_PhaseCompiler``:
its joints, then level by level its constraints, then what the loop asks of it).
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any, Literal

import numpy as np

from forcectl.constraints import (
    CONSTRAINTS,
    PHASE_PROVIDES,
    CompileEnv,
    Constraint,
    ForceTarget,
    Needs,
    SpecProblem,
)
from forcectl.errors import SpecError
from forcectl.estimation.sensing import SensingSetup, load_sensing
from forcectl.joint_targets import joint_move_target, tool_pose_target
from forcectl.model.robot import RobotModel
from forcectl.model.surface import Surface
from forcectl.solvers.registry import known_solvers
from forcectl.spec import task as ts
from forcectl.spec.load import LoadedTask
from forcectl.stack.layout import CompiledLevel, Stack
from forcectl.stack.phase import CompiledTask, Phase
from forcectl.stack.plant import check_plant

DEFAULT_JOINT_MOVE_STACK: list[list[Any]] = [
    [CONSTRAINTS["joint_limits"].Spec()],
    [CONSTRAINTS["joint_reference"].Spec()],
    [CONSTRAINTS["min_joint_velocity"].Spec()],
]

Kind = Literal["joint_move", "path"]
"""What a phase is: a joint move (``joint_move``, ``tool_pose``) or a path phase."""


def compile_task(task: LoadedTask) -> CompiledTask:
    """Bind the task to its robot and surface; every phase gets its stack of constraints."""
    model = _robot(task)
    _check_task(task, model)
    sensing = _sensing(task, model)
    check_plant(task, model)
    compiler = _PhaseCompiler(task, model)
    phases = [compiler.phase(i, ph) for i, ph in enumerate(task.spec.phases)]
    return CompiledTask(
        task,
        model,
        compiler.surface,
        sensing,
        phases,
        compiler.q0,
        compiler.warnings,
        compiler.notes,
        tuple(compiler.env.estimates.values()),
    )


def _robot(task: LoadedTask) -> RobotModel:
    """The task's robot; an error of its robot file is located there."""
    try:
        return RobotModel(task.robot, task.robot_path)
    except SpecError as exc:
        raise task.robot_error(exc.loc or (), str(exc)) from None


def _check_task(task: LoadedTask, model: RobotModel) -> None:
    """The task arm and the arm holding the surface are the robot's, and differ; the
    solver is known."""
    spec = task.spec
    if spec.task_arm not in model.arms:
        raise task.error(
            ("task_arm",), f"unknown arm {spec.task_arm!r}; the robot has {list(model.arms)}"
        )
    holder = spec.scene.surface.held_by
    if holder is not None:
        if holder not in model.arms:
            raise task.error(
                ("scene", "surface", "held_by"),
                f"unknown arm {holder!r}; the robot has {list(model.arms)}",
            )
        if holder == spec.task_arm:
            raise task.error(
                ("scene", "surface", "held_by"), "the task arm cannot also hold the surface"
            )
    if spec.solver not in known_solvers():
        raise task.error(
            ("solver",), f"unknown solver {spec.solver!r}; known: {', '.join(known_solvers())}"
        )


def _sensing(task: LoadedTask, model: RobotModel) -> SensingSetup:
    """The sensing options and their friction files, checked before any run."""
    spec = task.spec
    try:
        return load_sensing(spec.sensing, model, spec.task_arm, task.path.parent, task.robot_path)
    except SpecError as exc:
        raise task.error(exc.loc or ("sensing",), str(exc)) from None


def _initial_posture(model: RobotModel) -> np.ndarray:
    """The neutral configuration, kept 0.05 rad (or a quarter of a joint's range) inside
    the limits."""
    margin = np.minimum(0.05, 0.25 * (model.upper - model.lower))
    return np.asarray(np.clip(np.zeros(model.n), model.lower + margin, model.upper - margin))


@dataclass(frozen=True)
class _Provided:
    """What a phase is and what its cycle context carries (``Constraint.needs``)."""

    kind: Kind
    provides: frozenset[Needs]


class _PhaseCompiler:
    """The phases in order, with what they share: the robot, the nominal surface, the
    posture the joint moves so far leave the robot in (where a tool pose starts from), and
    the notes and warnings."""

    def __init__(self, task: LoadedTask, model: RobotModel) -> None:
        surface = task.spec.scene.surface
        self.task = task
        self.model = model
        self.env = CompileEnv(task.spec.cycle_time, surface.stiffness)
        self.q0 = _initial_posture(model)
        self.surface = Surface(surface)
        self.posture = self.q0.copy()
        self.notes: list[str] = []
        self.warnings: list[str] = []

    def phase(self, i: int, ph: ts.PhaseSpec) -> Phase:
        """Phase ``i``: its joints and target, its stack level by level, what it declares."""
        loc: tuple[Any, ...] = ("phases", i)
        active, target, kind = self._joints(ph, loc)
        holder = self.task.spec.scene.surface.held_by
        moving = kind == "path" and holder is not None and holder in (ph.arms or [])
        provided = _Provided(kind, PHASE_PROVIDES[kind] | ({Needs.SURFACE} if moving else set()))
        model = self.model
        lower, upper, vel, acc = (
            limit[active] for limit in (model.lower, model.upper, model.vel_max, model.acc_max)
        )
        phase = Phase(
            i, ph, Stack([]), active, (lower, upper, vel, acc), target, moving_surface=moving
        )
        levels = ph.stack if ph.stack is not None else DEFAULT_JOINT_MOVE_STACK
        names = ph.level_names if ph.stack is not None else (None,) * len(levels)
        for j, (level, name) in enumerate(zip(levels, names, strict=True)):
            built = self._level(phase, level, (*loc, "stack", j), provided, name)
            phase.stack.levels.append(built)
        phase.finish()
        _one_estimate(phase, loc, self.task)
        rows = {r for c in phase.constraints for r in c.tracked_position_rows()}
        phase.tracked_rows = tuple(sorted(rows))
        if kind == "path":
            _check_path_phase(phase, loc, self.task)
        elif target is not None:
            self.posture[active] = target
        return phase

    def _joints(
        self, ph: ts.PhaseSpec, loc: tuple[Any, ...]
    ) -> tuple[np.ndarray, np.ndarray | None, Kind]:
        """The phase's active joints, its joint target (joint moves) and its kind."""
        if ph.joint_move is not None:
            active, target = joint_move_target(ph, loc, self.task, self.model)
            return active, target, "joint_move"
        if ph.tool_pose is not None:
            active, target, note = tool_pose_target(
                ph, loc, self.task, self.model, self.surface, self.posture
            )
            self.notes.append(note)
            return active, target, "joint_move"
        return _path_joints(ph, loc, self.task, self.model), None, "path"

    def _level(
        self,
        phase: Phase,
        level: list[Any],
        loc: tuple[Any, ...],
        provided: _Provided,
        name: str | None,
    ) -> CompiledLevel:
        """A level of the stack, its constraints built in order (each sees what the ones
        above it declared), named as the task file names it or by its constraints."""
        if not level:
            raise self.task.error(loc, "a level needs at least one constraint")
        built = [self._item(phase, c, (*loc, k, c.type), provided) for k, c in enumerate(level)]
        return CompiledLevel(name or "+".join(c.describe() for c in built), tuple(built))

    def _item(
        self, phase: Phase, spec: Any, loc: tuple[Any, ...], provided: _Provided
    ) -> Constraint:
        """One constraint of a level, where it may stand; what it declares (force target,
        the planner's limits) is merged into the phase's."""
        missing = CONSTRAINTS[spec.type].needs - provided.provides
        if missing:
            what = " and ".join(sorted(n.value for n in missing))
            this = "a joint move" if provided.kind == "joint_move" else "a path phase"
            raise self.task.error(loc, f"{spec.type!r} needs {what}; this phase is {this}")
        env = replace(self.env, force_target=phase.force_target, speed_limits=phase.speed_limits)
        constraint = _constraint(spec, loc, self.task, env)
        if Needs.DYNAMICS in constraint.needs:
            _check_torque_limits(self.model, phase.active, self.task, loc)
        warning = _conflicting_force(phase.force_target, constraint, phase.name)
        if warning is not None:
            self.warnings.append(f"{self.task.doc.path}:{self.task.line_of(loc)}: {warning}")
        phase.force_target = phase.force_target.merged(constraint.force_target() or ForceTarget())
        phase.speed_limits = constraint.path_speed_limits() or phase.speed_limits
        return constraint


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


def _one_estimate(phase: Phase, loc: tuple[Any, ...], task: LoadedTask) -> None:
    """A phase's force rows that estimate the stiffness learn one estimate: the same
    settings (the log and the report follow one K̂ a phase)."""
    estimates = {id(e): e for c in phase.constraints if (e := getattr(c, "estimate", None))}
    if len(estimates) > 1:
        raise task.error(
            (*loc, "stack"),
            f"phase {phase.name!r}: its force rows estimate the stiffness with different "
            "settings; give them the same (a YAML anchor: stiffness: &k {estimate: …} and "
            "stiffness: *k)",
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
