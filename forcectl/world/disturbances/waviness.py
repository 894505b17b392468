"""Surface waviness along a path drawn on the surface (5.24–5.25)."""

from __future__ import annotations

import numpy as np

from forcectl.world.disturbances.base import Disturbance, DisturbanceSpec, register


class WavinessSpec(DisturbanceSpec):
    """Surface waviness Δ = amplitude·cos(k s)·sin(s) added to the penetration (5.24–5.25)."""

    amplitude: float = 0.005
    """A [m]"""
    k: float = 2.0
    """k [1/unit of s]: waves per unit of the path abscissa (5.24)."""


@register
class Waviness(Disturbance):
    """Δ(s) = A cos(k s) sin(s) [m] (5.24), s the abscissa of the path on the surface."""

    key = "waviness"
    Spec = WavinessSpec

    def height(self, s: float) -> float:
        return float(self.spec.amplitude * np.cos(self.spec.k * s) * np.sin(s))
