"""Task files: robot, scene, sensing, and an ordered list of phases with their stacks.

A stack is a list of levels (highest priority first); a level is a list of constraints,
each written as a bare name (``joint_limits``) or a one-key mapping
(``force: {reference: 3, delta1: 0.03}``), or a mapping that also names it
(``{name: contact, items: [...]}``).
"""

from __future__ import annotations

import math
import re
from typing import TYPE_CHECKING, Annotated, Any, Literal, Union

from pydantic import (
    Discriminator,
    Field,
    GetJsonSchemaHandler,
    PrivateAttr,
    SerializerFunctionWrapHandler,
    Tag,
    ValidationError,
    field_validator,
    model_serializer,
    model_validator,
)
from pydantic.json_schema import JsonSchemaValue
from pydantic_core import CoreSchema, InitErrorDetails, PydanticCustomError

from forcectl.constraints import CONSTRAINTS, ConstraintSpec, constraint_specs
from forcectl.spec.base import Fraction, Positive, Strict, Vec3
from forcectl.spec.path import PathSpec
from forcectl.spec.plant import MujocoPlant, Plant
from forcectl.spec.scene import SceneSpec
from forcectl.spec.sensing import SensingSpec

if TYPE_CHECKING:
    StackItem = ConstraintSpec
else:
    # the union of every registered constraint's spec, tagged by ``type``
    StackItem = Annotated[Union[constraint_specs()], Field(discriminator="type")]  # noqa: UP007


def _normalise_item(item: Any) -> Any:
    """``name`` or ``{name: {params}}`` -> ``{"type": name, **params}``."""
    if isinstance(item, str):
        return {"type": item}
    if isinstance(item, dict) and len(item) == 1:
        ((name, params),) = item.items()
        if params is None:
            params = {}
        if isinstance(params, dict):
            return {"type": name, **params}
    return item


def _normalise_items(items: Any) -> Any:
    return [_normalise_item(i) for i in items] if isinstance(items, list) else items


# --- stack levels ----------------------------------------------------------------------


LEVEL_NAME = re.compile(r"^[A-Za-z_][A-Za-z0-9_-]*$")


class NamedLevel(Strict):
    """A stack level with a name: ``{name: contact, items: [force: {reference: 3}]}``.
    ``--set phases.<phase>.stack.contact.…`` addresses it wherever it stands."""

    name: Annotated[str, Field(json_schema_extra={"pattern": LEVEL_NAME.pattern})]
    """Unique in its phase; a letter or ``_`` first, then letters, digits, ``_`` or ``-``
    (never a number: a number is a level's position)."""
    items: list[StackItem]
    """The level's constraints, as an unnamed level lists them."""

    @field_validator("name")
    @classmethod
    def _name(cls, name: str) -> str:
        if not LEVEL_NAME.fullmatch(name):
            raise ValueError(
                f"a level name starts with a letter or '_' and has only letters, digits, "
                f"'_' and '-' (got {name!r})"
            )
        return name

    @field_validator("items", mode="before")
    @classmethod
    def _items(cls, items: Any) -> Any:
        return _normalise_items(items)


def _level_form(level: Any) -> str:
    """A level mapping with ``name`` or ``items`` is a named level; anything else is read
    as a list of items (and told it should be one)."""
    named = isinstance(level, NamedLevel) or (
        isinstance(level, dict) and ("name" in level or "items" in level)
    )
    return "named" if named else "list"


def file_level(level: Any) -> tuple[str | None, Any]:
    """A level as a file writes it: (its name, its items); (None, ``level``) for a level
    that is not a named one."""
    if isinstance(level, dict) and _level_form(level) == "named":
        return level.get("name"), level.get("items")
    return None, level


def item_type(item: Any) -> str | None:
    """The constraint type of a stack item as a file writes it (None: not an item)."""
    tag = item if isinstance(item, str) else next(iter(item)) if isinstance(item, dict) else None
    single = isinstance(item, str) or (isinstance(item, dict) and len(item) == 1)
    return tag if single and tag in CONSTRAINTS else None


class _LevelSchema:
    """A level's JSON Schema: the items of a list (the constraint union, as before named
    levels) or a named level, ``{items: …, anyOf: [{type: array}, NamedLevel]}``: ``items``
    constrains arrays only, so this is the ``oneOf`` pydantic writes, one level shallower."""

    def __get_pydantic_json_schema__(
        self, core: CoreSchema, handler: GetJsonSchemaHandler
    ) -> JsonSchemaValue:
        listed, named = handler(core)["oneOf"]
        return {"items": listed["items"], "anyOf": [{"type": "array"}, named]}


if TYPE_CHECKING:
    StackLevel = list[StackItem]
else:
    # as written: a list of items, or a named level; validated, every level is a list
    StackLevel = Annotated[
        Union[Annotated[list[StackItem], Tag("list")], Annotated[NamedLevel, Tag("named")]],  # noqa: UP007
        Discriminator(_level_form),
        _LevelSchema(),
    ]


# --- phases ------------------------------------------------------------------


class UntilTime(Strict):
    time: Positive
    """End the phase after this long [s]."""


Until = Literal["contact", "path_done", "motion_done"] | UntilTime


class ToolPoseSpec(Strict):
    """Move the tool to a pose: solved by inverse kinematics within the joint limits when
    the task is compiled, then run as a joint move to the posture found."""

    frame: Literal["surface", "world"] = "surface"
    """The frame ``position`` and ``tool_z`` are given in."""
    position: Vec3
    """Where the tool goes [m] in the frame; in the surface frame x is the normal into the
    surface: ``[-0.05, 0, 0]`` is 5 cm before the surface origin."""
    tool_z: Vec3 = (1.0, 0.0, 0.0)
    """The direction the tool's z axis points to, in the frame; default the frame's x: in
    the surface frame, the normal into the surface (the tool perpendicular to it)."""
    arm: str | None = None
    """The arm that moves; default the task arm."""


class PhaseSpec(Strict):
    """One state of the task (§5.1): a joint move, a tool pose or a path, its stack, when
    it ends."""

    name: str = Field(min_length=1)
    """Its name, in logs, reports and ``--set phases.<name>.…``."""
    joint_move: dict[str, list[float]] | None = None
    """Target posture [rad] per arm, in the robot file's joint order."""
    tool_pose: ToolPoseSpec | None = None
    """Or a tool pose (a joint move to the posture inverse kinematics finds for it)."""
    speed: Fraction = 1.0
    """A joint move's planner runs at this fraction of the joints' velocity limits."""
    path: PathSpec | None = None
    """Or a path to follow, with a ``stack``."""
    arms: list[str] | None = None
    """A path phase's arms in the problem (default: the task arm alone). Naming the arm
    that holds the surface puts its joints in the decision vector beside the task arm's:
    the tool is then followed in the moving surface frame, and ``hold`` or ``present`` rows
    say what the surface does."""
    relative_terms: bool = True
    """With the holding arm in the problem: the rows take the surface frame's motion into
    account (false: as if the frame were still at its current pose, the still-frame J_Δ,
    for comparison)."""
    stack: list[StackLevel] | None = None
    """Levels of constraints, highest priority first; a level is a list of items, or
    ``{name: <level name>, items: [...]}``; an item is a bare name (``joint_limits``) or
    ``{name: {parameters}}``. A joint move's default: joint limits, joint reference,
    minimum joint velocity."""
    until: Until | None = None
    """When the phase ends: ``contact``, ``path_done``, ``motion_done`` or ``{time: s}``;
    default ``path_done`` for paths, ``motion_done`` for joint moves."""
    timeout: Positive = 120.0
    """A phase that has not met ``until`` by then aborts the run safely [s]."""
    stall_timeout: Positive = 3.0
    """A path phase whose abscissa has not progressed for this long aborts the run safely,
    naming the joint nearest to its limit [s] (an out-of-reach path stalls)."""

    _level_names: tuple[str | None, ...] = PrivateAttr(default=())

    @property
    def level_names(self) -> tuple[str | None, ...]:
        """Each level's name (None: an unnamed level), in the stack's order."""
        if self.stack is None:
            return ()
        return self._level_names or (None,) * len(self.stack)

    @field_validator("stack", mode="before")
    @classmethod
    def _items(cls, stack: Any) -> Any:
        if isinstance(stack, list):
            return [_normalise_items(level) for level in stack]
        return stack

    @model_validator(mode="after")
    def _named_levels(self) -> PhaseSpec:
        """Named levels become lists of items like the others; their names, unique in the
        phase, are kept beside the stack (``level_names``)."""
        stack: list[Any] | None = self.stack
        if not stack or not any(isinstance(level, NamedLevel) for level in stack):
            return self
        names: list[str | None] = []
        for j, level in enumerate(stack):
            name = level.name if isinstance(level, NamedLevel) else None
            if name is not None and name in names:
                raise _located(
                    ("stack", j, "name"),
                    f"level name {name!r} is given twice (levels {names.index(name)} and "
                    f"{j}); a phase's level names are unique",
                    {"name": name},
                )
            names.append(name)
        levels = [list(lv.items) if isinstance(lv, NamedLevel) else lv for lv in stack]
        object.__setattr__(self, "stack", levels)  # frozen: set once, while validating
        self._level_names = tuple(names)
        return self

    @model_serializer(mode="wrap")
    def _dump_level_names(self, handler: SerializerFunctionWrapHandler) -> Any:
        """Named levels are dumped as the file writes them (the resolved configuration)."""
        out = handler(self)
        if any(self.level_names) and isinstance(out, dict) and isinstance(out["stack"], list):
            out["stack"] = [
                level if name is None else {"name": name, "items": level}
                for name, level in zip(self.level_names, out["stack"], strict=True)
            ]
        return out

    @model_validator(mode="after")
    def _motion(self) -> PhaseSpec:
        kinds = [self.joint_move, self.tool_pose, self.path]
        if sum(k is not None for k in kinds) != 1:
            raise ValueError(
                f"phase {self.name!r} needs exactly one of 'joint_move', 'tool_pose' or 'path'"
            )
        if self.path is not None and self.speed != 1.0:
            raise ValueError(
                f"phase {self.name!r}: speed applies to joint moves (a path's speed is "
                "path_limits.sd_max)"
            )
        if self.path is not None:
            if self.stack is None:
                raise ValueError(f"phase {self.name!r} follows a path and needs a 'stack'")
            if self.until == "motion_done":
                raise ValueError("'motion_done' ends joint moves; use 'path_done' on paths")
        elif self.until in ("contact", "path_done"):
            raise ValueError(f"phase {self.name!r} is a joint move; it ends at 'motion_done'")
        return self


def _located(loc: tuple[str | int, ...], message: str, value: Any) -> ValidationError:
    """A check across fields, as an error at ``loc`` (below the model's own location)."""
    error = PydanticCustomError("value_error", "{message}", {"message": message})
    details = InitErrorDetails(type=error, loc=loc, input=value)
    return ValidationError.from_exception_data("PhaseSpec", [details])


# --- the task --------------------------------------------------------------------------


class TaskSpec(Strict):
    robot: str
    """Robot file, relative to this task file."""
    task_arm: str
    """The arm that follows the paths and touches the surface."""
    cycle_time: Positive = 0.004
    """Ts [s]."""
    solver: str = "hqp"
    """The backend that solves each cycle's stack (``forcectl bench`` lists them)."""
    sensing: SensingSpec = SensingSpec()
    scene: SceneSpec
    phases: list[PhaseSpec] = Field(min_length=1)
    """The phases, run in order (a state machine, §5.1)."""
    path_error_warning: Positive = 0.01
    """Warn once per phase when the tool's position error on the path exceeds this [m]
    (or when the path stalls: see ``forcectl.run.monitor``)."""
    plant: Plant = "kinematic"
    """What the controller acts on: ``kinematic``, the thesis' simulator, or ``mujoco`` (a
    physics engine; ``{mujoco: {timestep: 0.001, …}}`` with its options)."""

    @field_validator("sensing", mode="before")
    @classmethod
    def _sensing_shorthand(cls, value: Any) -> Any:
        return {"mode": value} if isinstance(value, str) else value

    @field_validator("plant", mode="before")
    @classmethod
    def _plant_shorthand(cls, value: Any) -> Any:
        return {"mujoco": {}} if value == "mujoco" else value

    @model_validator(mode="after")
    def _timestep_divides_the_cycle(self) -> TaskSpec:
        """The engine takes a whole number of steps a cycle, two at least (one step cannot
        land on both q and q̇ of the exact integration: ``world.mujoco.drive``), and a
        feedback drive's gains are stable at that step (``MujocoOptions.bandwidth``)."""
        if isinstance(self.plant, MujocoPlant):
            dt, Ts = self.plant.mujoco.timestep, self.cycle_time
            n = round(Ts / dt)
            if n < 2 or abs(n * dt - Ts) > 1e-9 * Ts:
                k = max(2, math.ceil(Ts / dt))
                raise _located(
                    ("plant", "mujoco", "timestep"),
                    f"the engine's timestep {dt:g} s must divide the cycle time {Ts:g} s "
                    f"into 2 steps or more (the nearest below: {Ts:g} s / {k} = "
                    f"{Ts / k:g} s)",
                    dt,
                )
            options = self.plant.mujoco
            omega = 2.0 * math.pi * options.bandwidth
            if options.drive != "ideal" and (
                omega * dt > 0.5 or 2.0 * options.damping_ratio * omega * dt > 1.0
            ):
                # rounded down: the figure said is one the check takes
                top = (
                    math.floor(10 * min(0.5, 0.5 / options.damping_ratio) / (2 * math.pi * dt)) / 10
                )
                raise _located(
                    ("plant", "mujoco", "bandwidth"),
                    f"the {options.drive} drive's bandwidth {options.bandwidth:g} Hz is too "
                    f"high for the engine's timestep {dt:g} s at damping ratio "
                    f"{options.damping_ratio:g}: at most {top:g} Hz (ω·dt ≤ 0.5, "
                    "2ζω·dt ≤ 1), or a smaller timestep",
                    options.bandwidth,
                )
        return self
