"""What a scene disturbance is: a spec under ``scene:`` and what it changes in the world.

A disturbance is known to the simulator only: the controller keeps the nominal surface
(the one the task file declares), and the contact force comes from the disturbed one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar, TypeVar

from forcectl.model.frames import FramePose
from forcectl.spec.base import Strict
from forcectl.types import Vector


class DisturbanceSpec(Strict):
    """The parameters of one disturbance, written under its key in ``scene:``."""


@dataclass(frozen=True)
class SceneGeometry:
    """What a disturbance may know of the task beyond its own spec, for its defaults."""

    circle_radius: float | None = None
    """The radius [m] of the task's first circle drawn on the surface (None: none)."""


class Disturbance:
    """A change of the simulated world the controller is not told about.

    A subclass sets ``key`` (its name under ``scene:``) and ``Spec``, and overrides what it
    disturbs: the true surface pose, or the surface's height over its own plane.
    """

    key: ClassVar[str]
    Spec: ClassVar[type[DisturbanceSpec]]
    has_height: ClassVar[bool] = False
    """Whether ``height`` is not zero everywhere (a physics plant then moves its face)."""

    def __init__(self, spec: Any, geometry: SceneGeometry) -> None:
        self.spec = spec

    def surface_pose(self, nominal: FramePose, t: float) -> FramePose:
        """The true surface frame at time ``t`` [s], given the nominal one."""
        return nominal

    def height(self, local: Vector) -> float:
        """Surface height Δ [m] added to the penetration (5.25) at ``local``, a point in
        the true surface frame [m] (x the normal, the surface plane y–z)."""
        return 0.0


D = TypeVar("D", bound=type[Disturbance])

DISTURBANCES: dict[str, type[Disturbance]] = {}
"""Every disturbance type by its key under ``scene:``, filled by ``@register``."""


def register(cls: D) -> D:
    """Make a disturbance known to task files and the simulator."""
    if cls.key in DISTURBANCES:
        raise TypeError(f"disturbance {cls.key!r} is registered twice")
    DISTURBANCES[cls.key] = cls
    return cls
