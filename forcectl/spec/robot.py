"""Robot files: which URDF, which joints move, the tool, and the limits the URDF lacks."""

from __future__ import annotations

from pydantic import Field, model_validator

from forcectl.spec.base import Positive, Strict, Vec3


class UrdfSource(Strict):
    """Where the URDF lives: a file inside an installed package's data, or a plain path."""

    package: str | None = None
    """Distribution name (e.g. ``example-robot-data``); ``path`` is then inside its data."""
    path: str


class Tool(Strict):
    """The tool frame in the flange frame (5.1): a translation [m], orientation unchanged."""

    position: Vec3 = (0.0, 0.0, 0.0)


class ArmSpec(Strict):
    joints: list[str] = Field(min_length=1)
    flange: str
    """Frame of the URDF the tool is mounted on."""
    tool: Tool = Tool()
    acceleration_limits: list[Positive]
    """Joint acceleration limits [rad/s²], one per joint (URDFs carry none)."""
    velocity_limits: list[Positive] | None = None
    """Overrides the URDF's velocity limits [rad/s] when given."""
    torque_limits: list[Positive] | None = None
    """Overrides the URDF's effort limits τ_max [N·m] when given (``torque_limits`` rows and
    the report's |τ|/τ_max)."""

    @model_validator(mode="after")
    def _lengths(self) -> ArmSpec:
        n = len(self.joints)
        if len(self.acceleration_limits) != n:
            raise ValueError(
                f"acceleration_limits has {len(self.acceleration_limits)} values for {n} joints"
            )
        for name in ("velocity_limits", "torque_limits"):
            values = getattr(self, name)
            if values is not None and len(values) != n:
                raise ValueError(f"{name} has {len(values)} values for {n} joints")
        return self


class RobotSpec(Strict):
    name: str
    urdf: UrdfSource
    locked_joints: list[str] = []  # noqa: RUF012  (pydantic copies it)
    """Joints fixed at their neutral position (buildReducedModel)."""
    arms: dict[str, ArmSpec] = Field(min_length=1)
