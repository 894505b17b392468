"""A soft (or hard) patch: a disc of the surface whose contact stiffness is not K_amb.

The thesis' Fig. 5.13–5.16 study a wrong stiffness estimate: the force rows' K against the
true K_amb, one number for the whole surface (R = K/K_amb of 4.27). A real surface's
stiffness changes along the path (a sponge on a plate, a rubber mat, a joint between two
tiles): here, within ``radius`` of ``center`` in the surface plane the spring of 5.6 is
K_patch instead, so that the loop's R changes as the tool crosses the patch, and at a held
penetration the force jumps by K_patch/K_amb there before the loop brings it back.

At a distance ρ from the centre the stiffness is K + w(ρ) (K_patch − K), K the one the
disturbances before this one left (the surface's K_amb alone), with

    w(ρ) = 1 for ρ ≤ r − e/2,    0 for ρ ≥ r + e/2,    linear between,

r the radius and e the rim's width (e = 0: a step at ρ = r, the rim itself inside the
patch). The task file's load-time stability check judges the force loops against K_amb
only: a patch much stiffer than K can make the loop unstable there (R = K/K_patch).
"""

from __future__ import annotations

import math

from forcectl.spec.base import NonNegative, Positive
from forcectl.types import Vector
from forcectl.world.disturbances.base import Disturbance, DisturbanceSpec, SceneGeometry, register

DEFAULT_RADIUS = 0.02
"""The patch's radius [m] where the task draws no circle on the surface."""


class SoftPatchSpec(DisturbanceSpec):
    """A disc of the surface with a contact stiffness of its own, its rim blended (``edge``)."""

    stiffness: Positive
    """K_patch: the patch's true contact stiffness [N/m] (5.6; the surface's is
    ``surface.stiffness``)."""
    center: tuple[float, float] | None = None
    """The patch's centre [m], (y, z) in the surface frame. Default: on the task's first
    circle drawn on the surface, opposite the point it starts from, when it starts at the
    surface origin (where ``segment: {to: surface}`` touches): (−2 radius, 0), the circle's
    centre being (−radius, 0) as for ``waviness``; (0, 0) if the task draws no circle on the
    surface."""
    radius: NonNegative | None = None
    """The patch's radius in the surface plane [m], to the middle of its rim. Default: half
    the radius of the task's first circle on the surface; 0.02 if there is none."""
    edge: NonNegative = 0.0
    """The rim's width [m], centred on ``radius``, over which the stiffness goes linearly
    from the patch's to the surface's; 0: a step. A rim wider than the patch's diameter
    leaves its centre short of K_patch."""


@register
class SoftPatch(Disturbance):
    """K_patch [N/m] within the disc, blended into the surface's stiffness over its rim."""

    key = "soft_patch"
    Spec = SoftPatchSpec
    has_stiffness = True

    def __init__(self, spec: SoftPatchSpec, geometry: SceneGeometry) -> None:
        super().__init__(spec, geometry)
        circle = geometry.circle_radius
        if spec.center is not None:
            self.center = (float(spec.center[0]), float(spec.center[1]))
        else:
            self.center = (-2.0 * circle, 0.0) if circle is not None else (0.0, 0.0)
        if spec.radius is not None:
            self.radius = float(spec.radius)
        else:
            self.radius = 0.5 * circle if circle is not None else DEFAULT_RADIUS
        self.edge = float(spec.edge)
        self.patch_stiffness = float(spec.stiffness)

    def share(self, local: Vector) -> float:
        """w: how much of the patch's stiffness is at ``local`` [m] (surface frame), 0 to 1."""
        rho = math.hypot(float(local[1]) - self.center[0], float(local[2]) - self.center[1])
        if self.edge == 0.0:
            return 1.0 if rho <= self.radius else 0.0
        return min(1.0, max(0.0, (self.radius + 0.5 * self.edge - rho) / self.edge))

    def stiffness(self, local: Vector, K: float) -> float:
        return K + self.share(local) * (self.patch_stiffness - K)
