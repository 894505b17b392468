"""What the engine's state says about the contact: the surface frame, the tool's
penetration and the contact's force, read from MuJoCo's data after ``mj_forward``."""

from __future__ import annotations

import mujoco
import numpy as np

from forcectl.world.mujoco.model import PlantModel
from forcectl.world.seam import Contact


class ContactReadout:
    """The task arm's contact with the surface in one engine's data."""

    def __init__(self, plant: PlantModel, data: mujoco.MjData) -> None:
        self.plant = plant
        self.data = data
        self._wrench = np.zeros(6)
        self._acc = np.zeros(6)
        self._offset = np.empty(3)
        # views of the engine's memory, read once (each read of ``data.x`` is a call)
        g, site = plant.surface_geom, plant.tool_sites[plant.task_arm]
        self._box_rotation = data.geom_xmat[g].reshape(3, 3)
        self._box_centre = data.geom_xpos[g]
        self._tool = data.site_xpos[site]
        self._tool_rotation = data.site_xmat[site].reshape(3, 3)

    def normal(self) -> np.ndarray:
        """The surface normal (world, into the surface): the box's x axis."""
        return self._box_rotation[:, 0].copy()

    def tool_in_surface(self, out: np.ndarray | None = None) -> np.ndarray:
        """The tool point in the surface frame [m]: x its depth behind the face (x_rel of
        5.6, plus the surface's height Δ where the face is moved to it, 5.25; negative
        before it), y and z where it is on the plate. Into ``out`` (3,) if given (no new
        array: the engine's every step reads it), else a new array."""
        local = np.empty(3) if out is None else out
        np.subtract(self._tool, self._box_centre, out=self._offset)
        np.matmul(self._offset, self._box_rotation, out=local)
        local[0] += self.plant.thickness  # the face is T before the centre: the box is 2 T deep
        return local

    def wrist_force(self) -> Contact:
        """The wrist force sensor's reading along the surface normal [N], pressing when
        positive, compensated for the tool's load as an F/T sensor's software does: the
        sensor gives the arm's force on the tool F_arm (tool frame), and the contact's is
        F_c = m (a − g) − F_arm (Newton on the tool, a its centre's acceleration; MuJoCo's
        object acceleration is a − g already, an accelerometer's: the world's is −g)."""
        p, d = self.plant, self.data
        assert p.force_sensor is not None and p.tool_body is not None
        by_arm = self._tool_rotation @ d.sensordata[p.force_sensor : p.force_sensor + 3]
        mujoco.mj_objectAcceleration(
            p.model, d, mujoco.mjtObj.mjOBJ_BODY, p.tool_body, self._acc, 0
        )
        m = p.tool_mass
        on_tool = m * self._acc[3:] - by_arm  # F_c [N, world]
        normal = self.normal()
        reading = round(float(-on_tool @ normal) / RESOLUTION) * RESOLUTION
        return Contact(reading, normal)

    def contact(self) -> Contact:
        """The contact's own force along the surface normal [N], pressing when positive
        (``mj_contactForce``, in the contact frame whose normal points from its first geom
        to its second: which of the two is the tool is read, not assumed)."""
        m, d, p = self.plant.model, self.data, self.plant
        normal = self.normal()
        force = 0.0
        for i in range(d.ncon):
            g1, g2 = d.contact.geom[i]
            if {int(g1), int(g2)} != {p.tool_geom, p.surface_geom}:
                continue
            mujoco.mj_contactForce(m, d, i, self._wrench)
            into = d.contact.frame[i][:3] * (1.0 if g1 == p.tool_geom else -1.0)
            force += float(self._wrench[0] * (into @ normal))
        return Contact(force, normal)


RESOLUTION = 1e-6
"""The wrist sensor's resolution [N], finer than any F/T sensor's: the rounding its load
compensation leaves (1e-14 N) reads as 0, not as a contact (``until: contact``)."""
