"""The simulated world around the robot: the surface, its contact and the disturbances.

Built once by the compiler from the task's ``scene:``. The controller sees the *nominal*
surface (``Scene.surface``: where the task file says it is); the contact force comes from
the surface as the disturbances make it (``Scene.true_force``), which only the simulator
knows.
"""

from __future__ import annotations

from dataclasses import dataclass

from forcectl.model.frames import FramePose
from forcectl.model.kinematics import Kinematics
from forcectl.sim.contact import ElasticContact
from forcectl.sim.disturbances import DISTURBANCES, Disturbance
from forcectl.sim.surface import Surface
from forcectl.spec.task import SceneSpec
from forcectl.types import Vector


class Scene:
    def __init__(self, spec: SceneSpec) -> None:
        surface = spec.surface
        self.spec = spec
        self.surface = Surface(surface)
        self.contact = ElasticContact(surface.stiffness, surface.extent, surface.thickness)
        self.disturbances: tuple[Disturbance, ...] = tuple(
            cls(getattr(spec, key))
            for key, cls in DISTURBANCES.items()
            if getattr(spec, key, None) is not None
        )

    @property
    def stiffness(self) -> float:
        """The true K_amb [N/m] (5.6)."""
        return self.contact.stiffness

    def nominal_surface(self, kin: Kinematics) -> FramePose:
        """The surface frame the controller works in (after this cycle's kinematics)."""
        return self.surface.pose(kin)

    def true_contact(
        self, tool: Vector, nominal: FramePose, t: float, s: float, on_surface_path: bool
    ) -> Contact:
        """The contact at world point ``tool`` [m], time ``t`` [s] and path abscissa ``s``
        (surface heights apply on paths drawn on the surface)."""
        pose, height = nominal, 0.0
        for disturbance in self.disturbances:
            pose = disturbance.surface_pose(pose, t)
            if on_surface_path:
                height += disturbance.height(s)
        return Contact(self.contact.force(pose.to_local(tool), height), pose.rotation[:, 0])


@dataclass(frozen=True)
class Contact:
    """The true contact: the normal force [N] and the true normal (world, into the surface)."""

    force: float
    normal: Vector
