"""Surface waviness: a height field over the surface's own y–z plane (5.24–5.25).

The thesis gives the waviness along its circle only, Δ(s) = A cos(k s) sin(s) with s the
circle's angle (5.24). Here it is a property of the surface: at a point of the surface
plane, at polar angle θ about the wave centre c (measured from the surface's y axis),

    Δ(y, z) = A cos(k θ) sin θ,                θ = atan2(z − c_z, y − c_y),

so its trace along a circle about c that starts on c's +y side is (5.24), and the surface is
the same in every phase and under any path: an approach or a retract meets the same waves
the wipe rides. Δ is continuous everywhere but at c itself (taken as 0 there): at θ = ±π,
sin θ = 0 whatever k.
"""

from __future__ import annotations

import math

from forcectl.types import Vector
from forcectl.world.disturbances.base import Disturbance, DisturbanceSpec, SceneGeometry, register


class WavinessSpec(DisturbanceSpec):
    """Surface waviness Δ = A cos(k θ) sin θ about a centre of the surface (5.24–5.25)."""

    amplitude: float = 0.005
    """A [m]"""
    k: float = 2.0
    """k: waves per turn about the centre (5.24)."""
    center: tuple[float, float] | None = None
    """The wave centre c [m], (y, z) in the surface frame. Default: the centre of the
    task's first circle drawn on the surface, as it lies when the circle starts at the
    surface origin (where ``segment: {to: surface}`` touches): (−radius, 0), the thesis'
    configuration (§5.1); (0, 0) if the task draws no circle on the surface."""


@register
class Waviness(Disturbance):
    """Δ(y, z) [m] over the surface plane, added to the penetration (5.24–5.25)."""

    key = "waviness"
    Spec = WavinessSpec
    has_height = True

    def __init__(self, spec: WavinessSpec, geometry: SceneGeometry) -> None:
        super().__init__(spec, geometry)
        if spec.center is not None:
            self.center = (float(spec.center[0]), float(spec.center[1]))
        else:
            self.center = (-(geometry.circle_radius or 0.0), 0.0)
        self.amplitude = float(spec.amplitude)
        self.k = float(spec.k)

    def height(self, local: Vector) -> float:
        dy, dz = float(local[1]) - self.center[0], float(local[2]) - self.center[1]
        rho = math.hypot(dy, dz)
        if rho == 0.0:
            return 0.0
        theta = math.atan2(dz, dy)
        return self.amplitude * math.cos(self.k * theta) * (dz / rho)  # sin θ = dz/ρ
