"""Task files: robot, scene, sensing, and an ordered list of phases with their stacks.

A stack is a list of levels (highest priority first); a level is a list of constraints,
each written as a bare name (``joint_limits``) or a one-key mapping
(``force: {reference: 3, delta1: 0.03}``).
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from forcectl.spec.robot import Vec3

Positive = Annotated[float, Field(gt=0, allow_inf_nan=False, strict=True)]
NonNegative = Annotated[float, Field(ge=0, allow_inf_nan=False, strict=True)]

Row = Literal["x", "y", "z", "rx", "ry", "rz"]
"""Task-space rows of the path frame: position x y z, then the XZX Euler angles (5.3)."""


class Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


# --- constraints -----------------------------------------------------------------------


class JointLimitsSpec(Strict):
    """Joint position (with braking), velocity and acceleration limits (4.31–4.48)."""

    type: Literal["joint_limits"] = "joint_limits"


class JointReferenceSpec(Strict):
    """Track the joint-space trajectory generator's next state (joint moves), as (7.14)."""

    type: Literal["joint_reference"] = "joint_reference"
    qp: Positive = 0.01
    qv: Positive = 1.0


class ClikSpec(Strict):
    """Second-order closed-loop IK on the path (4.52–4.56) for the chosen rows."""

    type: Literal["clik"] = "clik"
    rows: list[Row] = ["x", "y", "z", "rx", "ry", "rz"]
    kp: Positive = 50.0
    kd: Positive = 50.0

    @field_validator("rows")
    @classmethod
    def _unique(cls, rows: list[str]) -> list[str]:
        if not rows:
            raise ValueError("rows must name at least one of x, y, z, rx, ry, rz")
        if len(set(rows)) != len(rows):
            raise ValueError(f"rows repeats a name: {rows}")
        return rows


class NormalPositionSpec(Strict):
    """Position reference along the force direction (level 4 of 5.18): CLIK on row x."""

    type: Literal["normal_position"] = "normal_position"
    kp: Positive = 50.0
    kd: Positive = 50.0
    depth: float = 0.0
    """Reference penetration along the surface normal [m]; 0 is the nominal surface."""


class _ForceBase(Strict):
    delta1: Positive = 0.03
    """Dominant time constant δ1 [s] of (4.14); must exceed the cycle time (4.28)."""
    delta2: Positive | None = None
    """Second time constant δ2 [s]; defaults to the cycle time, as in (4.26)."""
    stiffness: Positive | None = None
    """Estimated contact stiffness K [N/m]; defaults to the scene's K_amb (R = 1)."""


class ForceSpec(_ForceBase):
    """Force reference ``f = f_ref`` along the surface normal (4.16–4.19)."""

    type: Literal["force"] = "force"
    reference: float
    """f_ref [N]."""


class ForceBoundsSpec(_ForceBase):
    """Force bounds ``f_lb <= f <= f_ub`` along the surface normal (4.16–4.19)."""

    type: Literal["force_bounds"] = "force_bounds"
    lower: float
    upper: float

    @model_validator(mode="after")
    def _ordered(self) -> ForceBoundsSpec:
        if self.lower > self.upper:
            raise ValueError(f"lower = {self.lower} N is greater than upper = {self.upper} N")
        return self


class CartesianLimitsSpec(Strict):
    """Tool linear velocity and acceleration limits per axis of the path frame (4.65–4.66)."""

    type: Literal["cartesian_limits"] = "cartesian_limits"
    v_max: Positive = 0.25
    """[m/s]"""
    a_max: Positive = 2.0
    """[m/s²]"""


class PathLimitsSpec(Strict):
    """Path-abscissa limits ``0 <= sd <= sd_max``, ``|sdd| <= sdd_max`` (4.67–4.70)."""

    type: Literal["path_limits"] = "path_limits"
    sd_max: Positive = 0.1
    """[unit of s per s]: m/s on segments, rad/s on circles."""
    sdd_max: Positive = 0.5


class PathTrackingSpec(Strict):
    """Track the planner's next ``s`` and ``sd`` with weights sqrt(Qp), sqrt(Qv) (7.13–7.14)."""

    type: Literal["path_tracking"] = "path_tracking"
    qp: Positive = 0.01
    qv: Positive = 1.0


class MinJointVelocitySpec(Strict):
    """Lowest level: ``Ts qdd = -qd`` (4.71–4.72)."""

    type: Literal["min_joint_velocity"] = "min_joint_velocity"


ConstraintSpec = Annotated[
    JointLimitsSpec
    | JointReferenceSpec
    | ClikSpec
    | NormalPositionSpec
    | ForceSpec
    | ForceBoundsSpec
    | CartesianLimitsSpec
    | PathLimitsSpec
    | PathTrackingSpec
    | MinJointVelocitySpec,
    Field(discriminator="type"),
]
CONSTRAINT_TYPES = (
    "joint_limits",
    "joint_reference",
    "clik",
    "normal_position",
    "force",
    "force_bounds",
    "cartesian_limits",
    "path_limits",
    "path_tracking",
    "min_joint_velocity",
)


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


# --- paths and phases ------------------------------------------------------------------


class SegmentSpec(Strict):
    """Straight segment (5.7–5.8) from the tool's position at the phase start."""

    to: Literal["surface"] | Vec3 | None = None
    """End point in the path frame [m], or ``surface``: the surface frame's origin."""
    by: Vec3 | None = None
    """Or a displacement from the start [m] in the path frame."""
    overshoot: NonNegative = 0.0
    """Extend the segment past its end [m] (so contact happens while moving, §5.1.3)."""

    @model_validator(mode="after")
    def _one_end(self) -> SegmentSpec:
        if (self.to is None) == (self.by is None):
            raise ValueError("a segment needs exactly one of 'to' or 'by'")
        return self


class CircleSpec(Strict):
    """Circle in the y–z plane of the path frame (5.16–5.17), starting at the tool."""

    radius: Positive
    """A [m]"""
    turns: Positive = 1.0
    k: Positive = 1.0
    """Angular rate per unit of s: the circle angle is k·s [rad]."""


class PathSpec(Strict):
    frame: Literal["surface", "world"] = "surface"
    segment: SegmentSpec | None = None
    circle: CircleSpec | None = None

    @model_validator(mode="after")
    def _one_kind(self) -> PathSpec:
        if (self.segment is None) == (self.circle is None):
            raise ValueError("a path is exactly one of 'segment' or 'circle'")
        return self


class UntilTime(Strict):
    time: Positive
    """End the phase after this long [s]."""


Until = Literal["contact", "path_done", "motion_done"] | UntilTime


class PhaseSpec(Strict):
    name: str = Field(min_length=1)
    joint_move: dict[str, list[float]] | None = None
    """Target posture [rad] per arm, in the robot file's joint order."""
    speed: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False, strict=True)] = 1.0
    """A joint move's planner runs at this fraction of the joints' velocity limits."""
    path: PathSpec | None = None
    stack: list[list[ConstraintSpec]] | None = None
    until: Until | None = None
    timeout: Positive = 120.0
    """A phase that has not met ``until`` by then aborts the run safely [s]."""

    @field_validator("stack", mode="before")
    @classmethod
    def _items(cls, stack: Any) -> Any:
        if isinstance(stack, list):
            return [
                [_normalise_item(i) for i in level] if isinstance(level, list) else level
                for level in stack
            ]
        return stack

    @model_validator(mode="after")
    def _motion(self) -> PhaseSpec:
        if (self.joint_move is None) == (self.path is None):
            raise ValueError(f"phase {self.name!r} needs exactly one of 'joint_move' or 'path'")
        if self.path is not None and self.speed != 1.0:
            raise ValueError(
                f"phase {self.name!r}: speed applies to joint moves (a path's speed is "
                "path_limits.sd_max)"
            )
        if self.path is not None:
            if self.stack is None:
                raise ValueError(f"phase {self.name!r} follows a path and needs a 'stack'")
            kinds = {c.type for level in self.stack for c in level}
            for needed in ("path_limits", "path_tracking"):
                if needed not in kinds:
                    raise ValueError(
                        f"phase {self.name!r}: a path phase needs a '{needed}' constraint "
                        "(the planner takes sd_max/sdd_max from path_limits)"
                    )
            if self.until == "motion_done":
                raise ValueError("'motion_done' ends joint moves; use 'path_done' on paths")
        elif self.until in ("contact", "path_done"):
            raise ValueError(f"phase {self.name!r} is a joint move; it ends at 'motion_done'")
        return self


# --- scene and task --------------------------------------------------------------------


class Pose(Strict):
    position: Vec3
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    """Roll, pitch, yaw [deg] (fixed axes x, y, z)."""


class SurfaceSpec(Strict):
    """The contact surface: its frame's x axis is the normal, pointing into the surface."""

    held_by: str | None = None
    """Arm whose tool frame carries the surface (Fig. 5.1); or give ``pose`` in world."""
    offset: Vec3 = (0.0, 0.0, 0.0)
    """[m] in the holding arm's tool frame."""
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    pose: Pose | None = None
    stiffness: Positive = 1000.0
    """True contact stiffness K_amb [N/m] (5.6)."""
    extent: Positive = 0.2
    """Half-size of the square plate in its y–z plane [m]: no contact outside it."""
    thickness: Positive = 0.05
    """Penetrations deeper than this are behind the plate [m]: no contact."""

    @model_validator(mode="after")
    def _one_anchor(self) -> SurfaceSpec:
        if (self.held_by is None) == (self.pose is None):
            raise ValueError("a surface is either 'held_by' an arm or has a world 'pose'")
        return self


class WavinessSpec(Strict):
    """Surface waviness Δ = amplitude·cos(k s)·sin(s) added to the penetration (5.24–5.25)."""

    amplitude: float = 0.005
    k: float = 2.0


class SceneSpec(Strict):
    surface: SurfaceSpec
    waviness: WavinessSpec | None = None


class CorrectionSpec(Strict):
    """Rotation of the estimate onto the surface normal (7.16–7.20)."""

    alpha_y: float
    """Tangential offset along y per newton of normal force (7.16); FRIDA's was 0.3774.
    No default: the simulated estimate has no such offset unless the robot has one."""
    alpha_z: float
    """Tangential offset along z per newton of normal force (7.17); FRIDA's was 0.3120."""


class SensingSpec(Strict):
    mode: Literal["ideal", "observer"] = "ideal"
    """``ideal``: the measured force is the true contact force. ``observer``: it is
    estimated from simulated joint torques by the momentum observer (6.6–6.10)."""
    contact_threshold: NonNegative = 0.0
    """Contact is detected when the measured force first exceeds this [N]."""
    true_friction: str | None = None
    """The simulator's joint friction (a friction file, relative to this task file);
    default ``<robot file's folder>/<robot name>_friction.yaml``."""
    friction: str | None = None
    """The friction the observer assumes (e.g. an identified file); default: the true one."""
    torque_noise: NonNegative = 0.0
    """Std of the measured joint torques' noise, as a fraction of each joint's τ_max."""
    torque_bias: float = 0.0
    """Constant bias of the measured joint torques, as a fraction of each joint's τ_max."""
    seed: Annotated[int, Field(ge=0)] = 0
    """Seed of the torque noise."""
    observer_gain: Positive = 50.0
    """K_o [1/s] (7.1)."""
    deadzone: Literal["weighted", "component", "none"] = "weighted"
    """Residual conditioning: one deadzone on the weighted norm, keeping the direction
    (6.15–6.16), one per component (6.14), or none."""
    two_sigma: NonNegative | list[NonNegative] | None = None
    """The 2σ of (6.13), as fractions: one for all joints, or one per joint of the whole
    robot in the robot file's order; default: the observer's friction file's
    ``two_sigma``, else no deadzone. Only the task arm's joints are used."""
    correction: CorrectionSpec | None = None
    """Rotate the estimate onto the surface normal (7.16–7.20)."""
    filter: Annotated[float, Field(gt=0, le=1, allow_inf_nan=False, strict=True)] | None = None
    """λ of a first-order filter on the estimated force (the filter of 8.8),
    ``f ← (1 − λ) f + λ f_new``: what the force constraints see, lagging by ~Ts/λ."""

    @model_validator(mode="after")
    def _observer_only(self) -> SensingSpec:
        if self.mode == "ideal":
            extra = [
                name
                for name in ("true_friction", "friction", "two_sigma", "correction", "filter")
                if getattr(self, name) is not None
            ] + [name for name in ("torque_noise", "torque_bias") if getattr(self, name) != 0]
            if extra:
                raise ValueError(f"{', '.join(extra)} apply to mode: observer only")
        return self


class TaskSpec(Strict):
    robot: str
    """Robot file, relative to this task file."""
    task_arm: str
    """The arm that follows the paths and touches the surface."""
    cycle_time: Positive = 0.004
    """Ts [s]."""
    solver: str = "hqp-proxsuite"
    sensing: SensingSpec = SensingSpec()
    scene: SceneSpec
    phases: list[PhaseSpec] = Field(min_length=1)
    path_error_warning: Positive = 0.01
    """Warn once per phase when the tool's position error on the path exceeds this [m]
    (or when the path stalls: see ``forcectl.run.monitor``)."""

    @field_validator("sensing", mode="before")
    @classmethod
    def _sensing_shorthand(cls, value: Any) -> Any:
        return {"mode": value} if isinstance(value, str) else value
