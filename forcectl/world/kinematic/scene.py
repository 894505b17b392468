"""The simulated world around the robot: the contact and the disturbances of the surface.

Built once by the compiler from the task's ``scene:``. The controller works with the
*nominal* surface frame (``forcectl.model.surface``: where the task file says the surface
is); the contact force comes from the surface as the disturbances make it
(``Scene.true_contact``), which only the simulator knows.
"""

from __future__ import annotations

from dataclasses import dataclass

from forcectl.model.frames import FramePose
from forcectl.spec.scene import SceneSpec
from forcectl.spec.task import TaskSpec
from forcectl.types import Vector
from forcectl.world.disturbances import DISTURBANCES, Disturbance, SceneGeometry
from forcectl.world.kinematic.contact import ElasticContact
from forcectl.world.seam import Contact


@dataclass(frozen=True, slots=True)
class TrueContact:
    """The contact of the tool with the true surface, and what made it (5.6, 5.25)."""

    contact: Contact
    """The force along the true surface's normal [N]."""
    height: float
    """The true surface's height Δ over its plane under the tool [m] (5.25)."""
    depth: float
    """The spring's compression x_rel + Δ [m] (0 out of contact)."""
    stiffness: float
    """The true contact stiffness under the tool [N/m]: K_amb, or a disturbance's there."""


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
        self._heights = tuple(d for d in self.disturbances if d.has_height)
        self._stiffnesses = tuple(d for d in self.disturbances if d.has_stiffness)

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
        return self.touch(tool, nominal, t).contact

    def touch(self, tool: Vector, nominal: FramePose, t: float) -> TrueContact:
        """``true_contact`` with the surface's height, the spring's depth and the stiffness
        under the tool: the disturbances' pose in order, then their heights added and their
        stiffnesses composed in order, from K_amb, at the tool's point of the true frame."""
        pose = nominal
        for disturbance in self.disturbances:
            pose = disturbance.surface_pose(pose, t)
        local = pose.to_local(tool)
        height = 0.0
        for disturbance in self._heights:
            height += disturbance.height(local)
        stiffness = self.contact.stiffness
        for disturbance in self._stiffnesses:
            stiffness = disturbance.stiffness(local, stiffness)
        depth = self.contact.depth(local, height)
        contact = Contact(stiffness * depth, pose.rotation[:, 0])  # (5.6, 5.25)
        return TrueContact(contact, height, depth, stiffness)
