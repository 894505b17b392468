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
    disturbs: the true surface pose, the surface's height over its own plane, or its
    contact stiffness.
    """

    key: ClassVar[str]
    Spec: ClassVar[type[DisturbanceSpec]]
    has_height: ClassVar[bool] = False
    """Whether ``height`` is not zero everywhere (a physics plant then moves its face)."""
    has_stiffness: ClassVar[bool] = False
    """Whether ``stiffness`` changes K anywhere (a physics plant then sets its contact's
    stiffness under the tool before each of its steps)."""

    def __init__(self, spec: Any, geometry: SceneGeometry) -> None:
        self.spec = spec

    def surface_pose(self, nominal: FramePose, t: float) -> FramePose:
        """The true surface frame at time ``t`` [s], given the nominal one."""
        return nominal

    def height(self, local: Vector) -> float:
        """Surface height Δ [m] added to the penetration (5.25) at ``local``, a point in
        the true surface frame [m] (x the normal, the surface plane y–z)."""
        return 0.0

    def stiffness(self, local: Vector, K: float) -> float:
        """The true contact stiffness [N/m] at ``local``, a point in the true surface frame
        [m], given ``K`` [N/m], the stiffness there so far (the surface's K_amb of 5.6, as
        the disturbances before this one left it)."""
        return K


D = TypeVar("D", bound=type[Disturbance])

DISTURBANCES: dict[str, type[Disturbance]] = {}
"""Every disturbance type by its key under ``scene:``, filled by ``@register``."""


def register(cls: D) -> D:
    """Make a disturbance known to task files and the simulator."""
    if cls.key in DISTURBANCES:
        raise TypeError(f"disturbance {cls.key!r} is registered twice")
    DISTURBANCES[cls.key] = cls
    return cls
