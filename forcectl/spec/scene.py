"""The task file's ``scene:``: the contact surface (held by an arm or fixed in the world,
its true stiffness K_amb of 5.6) and the disturbances only the simulator knows, one key
per registered disturbance (``forcectl.world.disturbances``)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from pydantic import Field, create_model, model_validator

from forcectl.spec.base import Positive, Strict, Vec3
from forcectl.world.disturbances import DISTURBANCES


class Pose(Strict):
    """A fixed pose in the world."""

    position: Vec3
    """[m] in the world frame."""
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    """Roll, pitch, yaw [deg] (fixed axes x, y, z)."""


class SurfaceSpec(Strict):
    """The contact surface: its frame's x axis is the normal, pointing into the surface."""

    held_by: str | None = None
    """Arm whose tool frame carries the surface (Fig. 5.1); or give ``pose`` in world."""
    offset: Vec3 = (0.0, 0.0, 0.0)
    """[m] in the holding arm's tool frame."""
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)
    """Rotation of the surface frame in the holding arm's tool frame: roll, pitch, yaw
    [deg] (fixed axes x, y, z)."""
    pose: Pose | None = None
    """Or a surface fixed in the world (no arm holds it)."""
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


class _SceneBase(Strict):
    """The surface and, each under its own key, the disturbances only the simulator knows
    (``forcectl.world.disturbances``: one optional key per registered disturbance)."""

    surface: SurfaceSpec


if TYPE_CHECKING:
    SceneSpec = _SceneBase
else:
    SceneSpec = create_model(
        "SceneSpec",
        __base__=_SceneBase,
        **{
            key: (cls.Spec | None, Field(None, description=cls.Spec.__doc__))
            for key, cls in DISTURBANCES.items()
        },
    )
