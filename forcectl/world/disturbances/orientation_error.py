"""A surface orientation error (ch. 8): the true surface is rotated about its own z axis."""

from __future__ import annotations

import numpy as np
from pydantic import field_validator

from forcectl.model.euler import rot_z
from forcectl.model.frames import FramePose
from forcectl.world.disturbances.base import (
    Disturbance,
    DisturbanceSpec,
    SceneGeometry,
    register,
)


class OrientationErrorSpec(DisturbanceSpec):
    """The true surface is the declared one rotated about its own z axis (Fig. 8.1)."""

    z_deg: float
    """Rotation about the surface frame's z axis [deg], |z_deg| < 90; the thesis' was
    negative."""

    @field_validator("z_deg")
    @classmethod
    def _below_edge_on(cls, value: float) -> float:
        if not (np.isfinite(value) and abs(value) < 90.0):
            raise ValueError(
                f"{value:g}°: a rotation of 90° or more turns the surface edge-on or "
                "over (|z_deg| < 90)"
            )
        return value


@register
class OrientationError(Disturbance):
    """The normal tilts by ``z_deg`` towards the surface's y axis: along y the true plane
    rises (or falls) by tan(θ) per metre, which the controller does not know (ch. 8)."""

    key = "orientation_error"
    Spec = OrientationErrorSpec

    def __init__(self, spec: OrientationErrorSpec, geometry: SceneGeometry) -> None:
        super().__init__(spec, geometry)
        self.rotation = rot_z(float(np.radians(spec.z_deg)))

    def surface_pose(self, nominal: FramePose, t: float) -> FramePose:
        return FramePose(nominal.position, nominal.rotation @ self.rotation)
