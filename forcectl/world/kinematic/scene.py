"""The simulated world around the robot: the contact and the disturbances of the surface.

Built once by the compiler from the task's ``scene:``. The controller works with the
*nominal* surface frame (``forcectl.model.surface``: where the task file says the surface
is); the contact force comes from the surface as the disturbances make it
(``Scene.true_contact``), which only the simulator knows.
"""

from __future__ import annotations

from forcectl.model.frames import FramePose
from forcectl.spec.task import SceneSpec
from forcectl.types import Vector
from forcectl.world.disturbances import DISTURBANCES, Disturbance
from forcectl.world.kinematic.contact import ElasticContact
from forcectl.world.seam import Contact


class Scene:
    """The plate's elastic contact (5.6) and every disturbance the scene spec names.

    Stateless: a compiled task's scene serves each of its runs unchanged.
    """

    def __init__(self, spec: SceneSpec) -> None:
        surface = spec.surface
        self.contact = ElasticContact(surface.stiffness, surface.extent, surface.thickness)
        self.disturbances: tuple[Disturbance, ...] = tuple(
            cls(getattr(spec, key))
            for key, cls in DISTURBANCES.items()
            if getattr(spec, key, None) is not None
        )

    def true_contact(
        self, tool: Vector, nominal: FramePose, t: float, s: float, on_surface_path: bool
    ) -> Contact:
        """The contact at world point ``tool`` [m], given the nominal surface frame, at time
        ``t`` [s] and path abscissa ``s`` (surface heights apply on paths drawn on the
        surface)."""
        pose, height = nominal, 0.0
        for disturbance in self.disturbances:
            pose = disturbance.surface_pose(pose, t)
            if on_surface_path:
                height += disturbance.height(s)
        return Contact(self.contact.force(pose.to_local(tool), height), pose.rotation[:, 0])
