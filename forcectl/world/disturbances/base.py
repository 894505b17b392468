"""What a scene disturbance is: a spec under ``scene:`` and what it changes in the world.

A disturbance is known to the simulator only: the controller keeps the nominal surface
(the one the task file declares), and the contact force comes from the disturbed one.
"""

from __future__ import annotations

from typing import Any, ClassVar, TypeVar

from forcectl.model.frames import FramePose
from forcectl.spec.base import Strict


class DisturbanceSpec(Strict):
    """The parameters of one disturbance, written under its key in ``scene:``."""


class Disturbance:
    """A change of the simulated world the controller is not told about.

    A subclass sets ``key`` (its name under ``scene:``) and ``Spec``, and overrides what it
    disturbs: the true surface pose, or the surface height along the path.
    """

    key: ClassVar[str]
    Spec: ClassVar[type[DisturbanceSpec]]

    def __init__(self, spec: Any) -> None:
        self.spec = spec

    def surface_pose(self, nominal: FramePose, t: float) -> FramePose:
        """The true surface frame at time ``t`` [s], given the nominal one."""
        return nominal

    def height(self, s: float) -> float:
        """Surface height Δ [m] added to the penetration at path abscissa ``s`` (5.25);
        applies on paths drawn on the surface."""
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
