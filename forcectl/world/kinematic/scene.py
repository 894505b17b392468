"""The simulated world around the robot: the contact and the disturbances of the surface.

Built once by the compiler from the task's ``scene:``. The controller works with the
*nominal* surface frame (``forcectl.model.surface``: where the task file says the surface
is); the contact force comes from the surface as the disturbances make it
(``Scene.true_contact``), which only the simulator knows.
"""

from __future__ import annotations

from forcectl.model.frames import FramePose
from forcectl.spec.scene import SceneSpec
from forcectl.spec.task import TaskSpec
from forcectl.types import Vector
from forcectl.world.disturbances import DISTURBANCES, Disturbance, SceneGeometry
from forcectl.world.kinematic.contact import ElasticContact
from forcectl.world.seam import Contact


class Scene:
    """The plate's elastic contact (5.6) and every disturbance the scene spec names.

    Stateless: a compiled task's scene serves each of its runs unchanged.
    """

    def __init__(self, spec: SceneSpec, geometry: SceneGeometry | None = None) -> None:
        surface = spec.surface
        self.contact = ElasticContact(surface.stiffness, surface.extent, surface.thickness)
        geometry = geometry or SceneGeometry()
        self.disturbances: tuple[Disturbance, ...] = tuple(
            cls(getattr(spec, key), geometry)
            for key, cls in DISTURBANCES.items()
            if getattr(spec, key, None) is not None
        )

    @classmethod
    def of(cls, task: TaskSpec) -> Scene:
        """The scene of a task file, with what its disturbances' defaults read of the
        task (the first circle drawn on the surface)."""
        radius = next(
            (
                p.path.circle.radius
                for p in task.phases
                if p.path is not None and p.path.circle is not None and p.path.frame == "surface"
            ),
            None,
        )
        return cls(task.scene, SceneGeometry(circle_radius=radius))

    def true_contact(self, tool: Vector, nominal: FramePose, t: float) -> Contact:
        """The contact at world point ``tool`` [m], given the nominal surface frame, at time
        ``t`` [s]: the disturbed surface's pose, its height there (5.25), its spring (5.6)."""
        return self.contact_and_height(tool, nominal, t)[0]

    def contact_and_height(
        self, tool: Vector, nominal: FramePose, t: float
    ) -> tuple[Contact, float]:
        """``true_contact`` and the surface's height Δ [m] under the tool (5.25)."""
        pose = nominal
        for disturbance in self.disturbances:
            pose = disturbance.surface_pose(pose, t)
        local = pose.to_local(tool)
        height = 0.0
        for disturbance in self.disturbances:
            height += disturbance.height(local)
        return Contact(self.contact.force(local, height), pose.rotation[:, 0]), height
