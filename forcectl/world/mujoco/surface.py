"""The true surface's height on the MuJoCo plant: the scene's waviness (5.24–5.25).

The engine's plate is a box whose face is the surface plane. Waviness makes the true
surface Δ(y, z) higher than that plane (``forcectl.world.disturbances.waviness``), and the
thesis' contact presses on it as f = K_amb (x_rel + Δ) along the plate's normal (5.25).
The engine does the same: before each of its steps the box's face is set Δ above the plane
at the point of the plate under the tool (where the last position stage left it, one
engine step behind: 1.5e-6 m of height in the thesis' wipe, 1.5 mN at 1000 N/m; Δ the
truth reports is that one), moving along its own normal within the body that
carries it (the world, or the holding arm's flange, which then feels the reaction). The
contact is then the calibrated spring on the true surface's height (5.6, 5.25), its
normal the plate's, as the kinematic plant has it; the slope of the waves, which would
tilt the contact's normal, is left out with it.

MuJoCo's own height field is not used: under a 5 mm tool sphere it makes one contact per
prism it touches (30 of them 1 mm into a flat field of 2 mm cells, MuJoCo's cap of 50 at
3 mm), each with the calibrated spring, so that the force is a multiple of K_amb · p that
changes with the grid.
"""

from __future__ import annotations

import mujoco
import numpy as np

from forcectl.world.disturbances import Disturbance
from forcectl.world.mujoco.model import PlantModel
from forcectl.world.mujoco.readout import ContactReadout


class SurfaceHeight:
    """Sets one engine's plate to the scene's surface height under the tool (the module)."""

    def __init__(
        self,
        plant: PlantModel,
        readout: ContactReadout,
        disturbances: tuple[Disturbance, ...],
    ) -> None:
        self.model = plant.model
        self.readout = readout
        self.disturbances = disturbances
        g = plant.surface_geom
        self._pos = self.model.geom_pos[g]  # a view: the box's centre in its body [m]
        self._base = self._pos.copy()
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, self.model.geom_quat[g])
        self._normal = R.reshape(3, 3)[:, 0].copy()
        """The plate's normal (into it) in its body's frame."""
        self.height = 0.0
        """Δ [m] the face was last set to."""

    def update(self) -> None:
        """The face to Δ(y, z) at the tool's place on the plate (its last computed
        position): Δ > 0 moves it out of the plate, towards the tool."""
        local = self.readout.tool_in_surface()  # y, z: unchanged by the face's own motion
        height = 0.0
        for disturbance in self.disturbances:
            height += disturbance.height(local)
        self.height = height
        np.subtract(self._base, height * self._normal, out=self._pos)
