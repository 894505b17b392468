"""The true surface under the tool on the MuJoCo plant: the scene's waviness (5.24–5.25)
and its soft patches (5.6 with the stiffness there).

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

A soft patch (``forcectl.world.disturbances.soft_patch``) changes the spring: before the
same steps the tool–plate pair's ``solref`` is set to the stiffness K under the tool, the
calibrated −K_amb (1 − d) w scaled by K/K_amb (``contact.calibrate``: the contact's force
is linear in it), its damper left as it is; the contact the step's collision makes takes
the pair's ``solref`` then. K is read at the same place as Δ, one engine step behind: the
thesis' wipe (5 mm/s) moves 5 µm in a 1 ms step, so a step rim (``edge: 0``) is met 5 µm
late.
"""

from __future__ import annotations

import mujoco
import numpy as np

from forcectl.world.disturbances import Disturbance
from forcectl.world.mujoco.model import PlantModel
from forcectl.world.mujoco.readout import ContactReadout


class TrueSurface:
    """Sets one engine's plate to the true surface under the tool (the module): the face to
    its height Δ, the contact to its stiffness K."""

    def __init__(
        self,
        plant: PlantModel,
        readout: ContactReadout,
        disturbances: tuple[Disturbance, ...],
    ) -> None:
        self.model = plant.model
        self.readout = readout
        self.heights = tuple(d for d in disturbances if d.has_height)
        """The disturbances that raise the face (waviness)."""
        self.stiffnesses = tuple(d for d in disturbances if d.has_stiffness)
        """The disturbances that change the contact's stiffness (soft patches), in order."""
        g = plant.surface_geom
        self._pos = self.model.geom_pos[g]  # a view: the box's centre in its body [m]
        self._base = self._pos.copy()
        R = np.empty(9)
        mujoco.mju_quat2Mat(R, self.model.geom_quat[g])
        self._normal = R.reshape(3, 3)[:, 0].copy()
        """The plate's normal (into it) in its body's frame."""
        self._shift = np.zeros(3)
        self._local = np.empty(3)
        self._solref = self.model.pair_solref[0]  # a view: the pair's (−k, −b)
        self._calibrated = float(self._solref[0])
        """−K_amb (1 − d) w, the spring ``contact.calibrate`` set."""
        self.surface_stiffness = plant.stiffness
        """The surface's own K_amb [N/m]."""
        self.height = 0.0
        """Δ [m] the face was last set to."""
        self.stiffness = plant.stiffness
        """K [N/m] the contact was last set to."""

    def update(self) -> None:
        """The face to Δ(y, z) and the contact to K(y, z) at the tool's place on the plate
        (its last computed position): Δ > 0 moves the face out of the plate, towards the
        tool."""
        local = self.readout.tool_in_surface(self._local)  # y, z: the face's motion keeps them
        if self.heights:
            height = 0.0
            for disturbance in self.heights:
                height += disturbance.height(local)
            self.height = height
            np.multiply(self._normal, -height, out=self._shift)
            np.add(self._base, self._shift, out=self._pos)
        if self.stiffnesses:
            stiffness = self.surface_stiffness
            for disturbance in self.stiffnesses:
                stiffness = disturbance.stiffness(local, stiffness)
            self.stiffness = stiffness
            self._solref[0] = self._calibrated * (stiffness / self.surface_stiffness)
