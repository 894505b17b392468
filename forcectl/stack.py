"""The compiler: a validated task -> phases, each a stack of levels of constraint objects.

Also the checks that need the robot or the physics: arms and joint targets, force-loop
stability (4.27–4.28). Every failure is a ``SpecError`` naming the file, line and field.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from forcectl.analysis.stability import force_loop_poles, loop_poles
from forcectl.constraints import (
    CartesianLimits,
    ClosedLoopIK,
    Constraint,
    CycleContext,
    ForceBounds,
    ForceReference,
    JointLimits,
    JointReference,
    MinJointVelocity,
    NormalPosition,
    PathLimits,
    PathTracking,
)
from forcectl.errors import SpecError
from forcectl.estimation.sensing import make_sensing
from forcectl.model.robot import RobotModel
from forcectl.sim.surface import Surface
from forcectl.solvers import HierarchicalProblem, Level
from forcectl.solvers.registry import known_solvers
from forcectl.spec import LoadedTask
from forcectl.spec import task as ts

DEFAULT_JOINT_MOVE_STACK: list[list[Any]] = [
    [ts.JointLimitsSpec()],
    [ts.JointReferenceSpec()],
    [ts.MinJointVelocitySpec()],
]


@dataclass(frozen=True)
class CompiledLevel:
    name: str
    constraints: tuple[Constraint, ...]


@dataclass
class Stack:
    """Levels of constraints, highest priority first."""

    levels: list[CompiledLevel]

    def problem(self, ctx: CycleContext) -> HierarchicalProblem:
        out = []
        for level in self.levels:
            if len(level.constraints) == 1:
                r = level.constraints[0].rows(ctx)
                out.append(Level(r.A, r.lower, r.upper, level.name))
                continue
            rows = [c.rows(ctx) for c in level.constraints]
            out.append(
                Level(
                    np.vstack([r.A for r in rows]),
                    np.concatenate([r.lower for r in rows]),
                    np.concatenate([r.upper for r in rows]),
                    level.name,
                )
            )
        return HierarchicalProblem(out)

    @property
    def names(self) -> list[str]:
        return [level.name for level in self.levels]


@dataclass
class Phase:
    index: int
    spec: ts.PhaseSpec
    stack: Stack
    active: np.ndarray
    """Indices of the active joints in the robot's joint vector."""
    joint_target: np.ndarray | None = None
    path_limits: PathLimits | None = None
    force_lower: float | None = None
    force_upper: float | None = None
    force_reference: float | None = None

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
    phases: list[Phase]
    q0: np.ndarray
    """Initial posture: the neutral configuration, kept 0.05 rad inside the limits."""

    @property
    def Ts(self) -> float:
        return self.task.spec.cycle_time


def _constraint(spec: Any, loc: tuple[Any, ...], task: LoadedTask, K_amb: float) -> Constraint:
    Ts = task.spec.cycle_time
    if isinstance(spec, ts.ForceSpec | ts.ForceBoundsSpec):
        delta2 = spec.delta2 if spec.delta2 is not None else Ts
        K = spec.stiffness if spec.stiffness is not None else K_amb
        _check_force_loop(spec.delta1, delta2, K, K_amb, Ts, loc, task)
        if isinstance(spec, ts.ForceSpec):
            return ForceReference(spec.reference, spec.delta1, delta2, K)
        return ForceBounds(spec.lower, spec.upper, spec.delta1, delta2, K)
    if isinstance(spec, ts.JointLimitsSpec):
        return JointLimits()
    if isinstance(spec, ts.JointReferenceSpec):
        return JointReference(spec.qp, spec.qv)
    if isinstance(spec, ts.ClikSpec):
        return ClosedLoopIK(spec.rows, spec.kp, spec.kd)
    if isinstance(spec, ts.NormalPositionSpec):
        return NormalPosition(spec.kp, spec.kd, spec.depth)
    if isinstance(spec, ts.CartesianLimitsSpec):
        return CartesianLimits(spec.v_max, spec.a_max)
    if isinstance(spec, ts.PathLimitsSpec):
        return PathLimits(spec.sd_max, spec.sdd_max)
    if isinstance(spec, ts.PathTrackingSpec):
        return PathTracking(spec.qp, spec.qv)
    if isinstance(spec, ts.MinJointVelocitySpec):
        return MinJointVelocity()
    raise task.error(loc, f"constraint {spec.type!r} is not supported here")


def _check_force_loop(
    delta1: float, delta2: float, K: float, K_amb: float, Ts: float, loc: Any, task: LoadedTask
) -> None:
    """Reject time constants that make the force loop unstable or marginal.

    Poles of (4.27) for δ2 = Ts; for another δ2, of the same closed loop (4.24–4.25) with
    δ2 kept (``forcectl.analysis.stability.loop_poles``).
    """
    G, R = delta1 / Ts, K / K_amb
    poles = force_loop_poles(G, R) if delta2 == Ts else loop_poles(Ts, delta1, delta2, K, K_amb)
    radius = float(np.max(np.abs(poles)))
    if radius >= 1.0 - 1e-9:
        mags = ", ".join(f"{abs(p):.3f}" for p in poles)
        why = (
            f"delta1 = {delta1:g} s must be greater than the cycle time Ts = {Ts:g} s"
            if G <= 1.0
            else f"delta1 = {delta1:g} s, delta2 = {delta2:g} s with K/K_amb = {R:g}"
        )
        raise task.error(
            (*loc, "delta1"),
            f"{why}: the force loop (4.27) with G = δ1/Ts = {G:.3g}, R = {R:.3g} has pole "
            f"magnitudes {mags} (needs < 1; G = 1 is the stability limit of 4.28)",
        )
    if delta2 > delta1:
        raise task.error(
            (*loc, "delta2"),
            f"delta2 = {delta2:g} s exceeds delta1 = {delta1:g} s; δ1 is the dominant "
            "time constant of (4.14)",
        )


def _joint_target(
    phase: ts.PhaseSpec, loc: Any, task: LoadedTask, model: RobotModel
) -> tuple[np.ndarray, np.ndarray]:
    assert phase.joint_move is not None
    active: list[int] = []
    target: list[float] = []
    for arm, values in phase.joint_move.items():
        if arm not in model.arms:
            raise task.error(
                (*loc, "joint_move", arm), f"unknown arm {arm!r}; the robot has {list(model.arms)}"
            )
        idx = model.arms[arm].joint_indices
        if len(values) != len(idx):
            raise task.error(
                (*loc, "joint_move", arm),
                f"{len(values)} values for the {len(idx)} joints of arm {arm!r}",
            )
        for k, (i, v) in enumerate(zip(idx, values, strict=True)):
            if not model.lower[i] <= v <= model.upper[i]:
                raise task.error(
                    (*loc, "joint_move", arm, k),
                    f"{model.names[i]} target {v:g} rad is outside its limits "
                    f"[{model.lower[i]:g}, {model.upper[i]:g}] rad",
                )
        active.extend(idx)
        target.extend(values)
    return np.array(active), np.array(target)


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
        make_sensing(
            spec.sensing, model, spec.task_arm, spec.cycle_time, task.path.parent, task.robot_path
        )
    except SpecError as exc:
        raise task.error(exc.loc or ("sensing",), str(exc)) from None
    K_amb = surface_spec.stiffness
    phases: list[Phase] = []
    task_joints = np.array(model.arms[spec.task_arm].joint_indices)
    for i, ph in enumerate(spec.phases):
        loc: tuple[Any, ...] = ("phases", i)
        target = None
        if ph.joint_move is not None:
            active, target = _joint_target(ph, loc, task, model)
        else:
            active = task_joints
        levels_spec = ph.stack if ph.stack is not None else DEFAULT_JOINT_MOVE_STACK
        levels: list[CompiledLevel] = []
        phase = Phase(i, ph, Stack(levels), active, target)
        for j, level in enumerate(levels_spec):
            if not level:
                raise task.error((*loc, "stack", j), "a level needs at least one constraint")
            objs = []
            for k, c in enumerate(level):
                cloc = (*loc, "stack", j, k, c.type)
                if ph.joint_move is not None and c.type not in (
                    "joint_limits",
                    "joint_reference",
                    "min_joint_velocity",
                ):
                    raise task.error(cloc, f"{c.type!r} needs a path; this phase is a joint move")
                if ph.joint_move is None and c.type == "joint_reference":
                    raise task.error(cloc, "'joint_reference' is for joint moves")
                obj = _constraint(c, cloc, task, K_amb)
                objs.append(obj)
                if isinstance(obj, PathLimits):
                    phase.path_limits = obj
                if isinstance(obj, ForceBounds):
                    phase.force_lower, phase.force_upper = obj.lower, obj.upper
                if isinstance(obj, ForceReference):
                    phase.force_reference = obj.reference
            levels.append(CompiledLevel("+".join(o.describe() for o in objs), tuple(objs)))
        phases.append(phase)
    margin = np.minimum(0.05, 0.25 * (model.upper - model.lower))
    q0 = np.clip(np.zeros(model.n), model.lower + margin, model.upper - margin)
    return CompiledTask(task, model, Surface(surface_spec), phases, q0)
