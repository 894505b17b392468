"""What every constraint is: a spec (its YAML form), a row builder over ``u = [qdd; sdd]``,
and what it declares to the compiler and the run loop.

A constraint module holds its spec model and its ``Constraint`` subclass, registered with
``@register``; ``forcectl.constraints`` imports the modules, and the task file's union of
constraint types is derived from the registry (``constraint_specs``).
"""

from __future__ import annotations

import abc
import enum
import functools
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol, TypeVar

import numpy as np

from forcectl.constraints.stiffness import Resolved, StiffnessEstimate
from forcectl.model.frames import FramePose, NormalKinematics, ToolState
from forcectl.spec.base import Strict
from forcectl.types import Matrix, Vector


class PathCurve(Protocol):
    """A geometric path g(s) in its frame, with G = ∂g/∂s and ∂G/∂s (4.49–4.51)."""

    @property
    def s_end(self) -> float: ...

    def g(self, s: float) -> Vector: ...

    def G(self, s: float) -> Vector: ...

    def dG(self, s: float) -> Vector: ...

    def point(self, s: float) -> tuple[Vector, Vector, Vector]:
        """(g, G, ∂G/∂s) at s in one call (every cycle asks for the three)."""
        ...


@dataclass(frozen=True)
class Rows:
    """``lower <= A u <= upper``; ``lower == upper`` marks equalities, ±inf one-sided rows."""

    A: Matrix
    lower: Vector
    upper: Vector

    @classmethod
    def equality(cls, A: Matrix, b: Vector) -> Rows:
        b = np.atleast_1d(np.asarray(b, dtype=float))
        return cls(np.atleast_2d(A), b, b.copy())


class RowBlock:
    """Where a constraint writes its rows in a cycle: views of the stacked block of the
    problem's rows over ``u = [qdd; sdd]`` (``Stack.problem``), or a block of its own
    (``Constraint.rows``). ``A`` starts at zero; a constraint sets every entry it may make
    non-zero, every cycle, and every bound."""

    __slots__ = ("A", "lower", "upper")

    def __init__(self, A: Matrix, lower: Vector, upper: Vector) -> None:
        self.A = A
        self.lower = lower
        self.upper = upper

    @classmethod
    def zeros(cls, rows: int, n_u: int) -> RowBlock:
        return cls(np.zeros((rows, n_u)), np.empty(rows), np.empty(rows))

    def set(self, A_joints: Matrix, lower: Vector | float, upper: Vector | float) -> None:
        """Rows over the joints (the path columns stay zero) and their bounds."""
        self.A[:, : A_joints.shape[-1]] = A_joints
        self.lower[:] = lower
        self.upper[:] = upper

    def equal(self, A_joints: Matrix, b: Vector | float) -> None:
        """Equality rows ``A_joints qdd = b`` (the path columns stay zero)."""
        self.set(A_joints, b, b)


@dataclass(frozen=True)
class JointDynamics:
    """(6.1) over the active joints, with the contact: ``τ = B q̈ + h − τ_ext``.

    The inactive joints are held (q̈ = 0), so the active rows of B q̈ need only B's active
    block."""

    B: Matrix
    """B(q), active rows and columns."""
    bias: Vector
    """h = C(q, q̇) q̇ + g(q) [N·m] (RNEA with q̈ = 0)."""
    external: Vector
    """τ_ext = J_cᵀ f [N·m]: the joint torques of the contact force f on the tool (the
    measured or estimated normal force, along the surface normal) and of its reaction −f on
    the arm that holds the surface (J_c: the tool point's velocity relative to the surface
    point it touches)."""
    tau_max: Vector
    """τ_max [N·m] (the robot file's ``torque_limits``, else the URDF's)."""

    def torques(self, qdd: Vector) -> Vector:
        """τ that the accelerations ``qdd`` (active joints) ask of the motors [N·m]."""
        return np.asarray(self.B @ qdd + self.bias - self.external)


@dataclass(frozen=True)
class SurfaceMotion:
    """The surface frame as its holding arm (in the problem) moves it, world-aligned."""

    position: Vector
    rotation: Matrix
    J: Matrix
    """6 × active joints: ``[v; ω]`` of the frame."""
    bias: Vector
    """6: its classical acceleration at q̈ = 0 (J̇ q̇)."""
    velocity: Vector
    """6: ``[v; ω]`` now."""
    start: FramePose
    """Its pose when the phase started."""
    t: float
    """Time since the phase started [s]."""


# Made every cycle, so not frozen: a frozen dataclass' __init__ sets each field through
# object.__setattr__, which the cycle's value types felt (benchmarks/NOTES.md). What reads
# them (the constraints, the log) never writes them.
@dataclass
class PathState:
    """The path abscissa now and the planner's next reference (§1 of the digest)."""

    path: PathCurve
    s: float
    sd: float
    s_ref: float
    """Planner's s[k+1]."""
    sd_ref: float
    """Planner's ṡ[k+1]."""
    orientation_ref: Vector
    """Constant XZX orientation reference Φ [rad] (5.16)."""

    @functools.cached_property
    def point(self) -> tuple[Vector, Vector, Vector]:
        """g(s), G(s) = ∂g/∂s and ∂G/∂s at this cycle's s (5.16–5.17), computed once: the
        path rows and the log read the same."""
        return self.path.point(self.s)


@dataclass(slots=True)
class JointTarget:
    """The joint-space planner's next state for a joint move."""

    q_ref: Vector
    qd_ref: Vector


@dataclass(slots=True)
class CycleContext:
    """One cycle's state, restricted to the phase's active joints (robot-file order)."""

    Ts: float
    q: Vector
    qd: Vector
    q_lower: Vector
    q_upper: Vector
    qd_max: Vector
    qdd_max: Vector
    n_paths: int = 0
    path: PathState | None = None
    tool: ToolState | None = None
    normal: NormalKinematics | None = None
    force: float = 0.0
    """Measured (or estimated) normal force f_mis [N]."""
    joint_target: JointTarget | None = None
    dynamics: JointDynamics | None = None
    surface: SurfaceMotion | None = None
    posture: Vector | None = None
    """The active joints' positions when the phase started [rad]."""
    phase_time: float = 0.0
    """Time since the phase started [s] (what a force profile of ``time`` follows)."""

    @property
    def n_joints(self) -> int:
        return int(self.q.shape[0])

    @property
    def n_u(self) -> int:
        return self.n_joints + self.n_paths


class ContextError(RuntimeError):
    """A constraint needs something the phase does not provide (a compile-time bug)."""


class Needs(enum.Enum):
    """Parts of the cycle context a constraint reads; a phase provides some of them."""

    PATH = "a path"
    """``ctx.path``, ``ctx.tool`` and ``ctx.normal``: path phases."""
    JOINT_TARGET = "a joint move"
    """``ctx.joint_target``: joint moves."""
    DYNAMICS = "the joint dynamics"
    """``ctx.dynamics``: every phase, computed only where a constraint needs it."""
    SURFACE = "the arm that holds the surface in the problem (the phase's arms)"
    """``ctx.surface``: path phases whose ``arms`` include the surface's holding arm."""


PHASE_PROVIDES = {
    "path": frozenset({Needs.PATH, Needs.DYNAMICS}),
    "joint_move": frozenset({Needs.JOINT_TARGET, Needs.DYNAMICS}),
}
"""What each kind of phase puts in the cycle context."""


class ConstraintSpec(Strict):
    """A stack item as written in a task file: ``name`` or ``name: {params}``."""

    type: str


@dataclass(frozen=True)
class ForceTarget:
    """What a phase asks of the normal force, for the log and the report [N]."""

    reference: float | None = None
    lower: float | None = None
    upper: float | None = None

    def merged(self, other: ForceTarget) -> ForceTarget:
        return ForceTarget(
            other.reference if other.reference is not None else self.reference,
            other.lower if other.lower is not None else self.lower,
            other.upper if other.upper is not None else self.upper,
        )


@dataclass(frozen=True)
class CompileEnv:
    """What a constraint may need from its task and phase when it is built from its spec."""

    Ts: float
    """Cycle time [s]."""
    contact_stiffness: float
    """The scene's true K_amb [N/m]: the default estimate, and the stability check."""
    force_target: ForceTarget | None = None
    """The force reference and bounds declared by the constraints above, in this phase."""
    speed_limits: tuple[float, float] | None = None
    """(ṡ_max, s̈_max) declared by a constraint above, in this phase (``path_limits``)."""
    estimates: dict[Resolved, StiffnessEstimate] = field(default_factory=dict)
    """The task's online stiffness estimates by their settings, shared by every phase's
    compile (``constraints.stiffness``: rows that ask alike share one)."""


class SpecProblem(ValueError):
    """A spec that validates alone but not in its task (e.g. an unstable force loop);
    the compiler turns it into a located error at ``field`` of the stack item."""

    def __init__(self, field: str | None, message: str) -> None:
        super().__init__(message)
        self.field = field


class Constraint(abc.ABC):
    """A small object turning a cycle's state into rows over ``u``.

    A subclass sets ``name`` (its type tag in task files), ``Spec`` (its pydantic model)
    and ``needs``, and writes its rows (``row_count``, ``write``); it overrides
    ``from_spec`` when its parameters are not the spec's fields one to one, and the
    ``force_target`` / ``path_speed_limits`` / ``tracked_position_rows`` /
    ``held_path_rows`` declarations when it has something to say there.
    """

    name: ClassVar[str] = "constraint"
    Spec: ClassVar[type[Any]]
    """The pydantic model of its task-file form (a ``ConstraintSpec`` subclass)."""
    needs: ClassVar[frozenset[Needs]] = frozenset()
    """Context parts ``rows`` reads: the compiler allows the constraint only in phases
    that provide them."""
    follows_planner: ClassVar[bool] = False
    """It makes the path abscissa follow the planner's reference; a path phase needs one."""
    profiled: bool = False
    """Its parameters change inside the phase (a force profile, a stiffness estimate): the
    stack calls ``follow`` every cycle before its rows."""
    moving_target: bool = False
    """Its ``force_target`` changes inside the phase (a force profile): the log reads it
    every cycle, not once a phase."""

    @classmethod
    def from_spec(cls, spec: Any, env: CompileEnv) -> Constraint:
        """The constraint a validated spec describes (``SpecProblem`` if it cannot be)."""
        return cls(**spec.model_dump(exclude={"type"}))

    @abc.abstractmethod
    def row_count(self, ctx: CycleContext) -> int:
        """How many rows ``write`` writes (the same every cycle of a phase)."""

    @abc.abstractmethod
    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        """This cycle's rows into ``out`` (``row_count`` rows over ``ctx.n_u`` columns):
        in place, so that a cycle's rows are one block with no copies and no per-row
        objects (``Stack.problem``)."""

    def rows(self, ctx: CycleContext) -> Rows:
        """This cycle's rows in a block of their own (``write`` into fresh arrays)."""
        out = RowBlock.zeros(self.row_count(ctx), ctx.n_u)
        self.write(ctx, out)
        return Rows(out.A, out.lower, out.upper)

    def describe(self) -> str:
        return self.name

    def reset(self) -> None:  # noqa: B027  (a hook: stateless constraints keep nothing)
        """Forget per-run state (called when a phase starts)."""

    def force_target(self) -> ForceTarget | None:
        """The force reference or bounds this constraint imposes, for the log (now: a
        profiled one's changes every cycle)."""
        return None

    def follow(self, ctx: CycleContext) -> None:  # noqa: B027  (a hook: most follow nothing)
        """Set this cycle's values of its profiled parameters (``profiled``)."""

    def path_speed_limits(self) -> tuple[float, float] | None:
        """(ṡ_max, s̈_max) the path planner must respect, if this constraint sets them."""
        return None

    def tracked_position_rows(self) -> tuple[int, ...]:
        """Path-frame position rows (0 x, 1 y, 2 z) this constraint makes the tool follow:
        the path error is measured on them."""
        return ()

    def held_path_rows(self) -> tuple[int, ...]:
        """Path-frame rows (0–2 position x y z, 3–5 the XZX angles) this constraint holds
        the tool to along the path: the reachability check (``run.reach``) asks the
        inverse kinematics for them."""
        return ()

    def fault(self, ctx: CycleContext, u: Vector, joints: Sequence[str]) -> str | None:
        """For a limit of the hardware, which a cycle must meet or stop the run: why the
        answer ``u`` leaves it (``joints``: the active joints' names), else None. Called
        only when the level that holds it was not met; the default is no such limit."""
        return None


C = TypeVar("C", bound=type[Constraint])

CONSTRAINTS: dict[str, type[Constraint]] = {}
"""Every constraint type by its task-file name, filled by ``@register``."""


def register(cls: C) -> C:
    """Make a constraint type known to task files and the compiler."""
    tag = cls.Spec.model_fields["type"].default
    if tag != cls.name:
        raise TypeError(f"{cls.__name__}: Spec type {tag!r} differs from name {cls.name!r}")
    if cls.name in CONSTRAINTS:
        raise TypeError(f"constraint type {cls.name!r} is registered twice")
    CONSTRAINTS[cls.name] = cls
    return cls


def constraint_specs() -> tuple[type[ConstraintSpec], ...]:
    """The spec model of every registered constraint type, in registration order."""
    return tuple(cls.Spec for cls in CONSTRAINTS.values())


@functools.lru_cache(maxsize=64)
def identity(n: int, scale: float = 1.0) -> Matrix:
    """``scale · I`` (n × n; shared, read-only: built once per size)."""
    eye = scale * np.eye(n)
    eye.setflags(write=False)
    return eye


def require_path(ctx: CycleContext, who: str) -> PathState:
    if ctx.path is None or ctx.tool is None:
        raise ContextError(f"{who} needs a path phase")
    return ctx.path
