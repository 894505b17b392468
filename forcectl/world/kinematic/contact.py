"""Elastic contact along the surface normal (5.6) with a finite plate."""

from __future__ import annotations

import numpy as np

from forcectl.types import Vector


class ElasticContact:
    """``f = K_amb (x_rel + Δ)`` when positive, else 0. ``K_amb`` [N/m] is the *true* stiffness.

    The plate is finite: a square of half-size ``extent`` [m] in its y–z plane and
    ``thickness`` [m] deep, so a tool passing beside or behind it feels nothing.
    """

    def __init__(self, stiffness: float, extent: float = np.inf, thickness: float = np.inf) -> None:
        if not stiffness > 0:
            raise ValueError(f"ElasticContact: stiffness must be positive, got {stiffness}")
        self.stiffness = stiffness
        self.extent = extent
        self.thickness = thickness

    def force(self, position: Vector, height: float = 0.0) -> float:
        """Normal force [N] at tool ``position`` in the surface frame [m] (5.6, 5.25).

        ``position[0]`` is the penetration x_rel; ``height`` is the surface's local height
        Δ [m] there (waviness), which adds to it.
        """
        if abs(position[1]) > self.extent or abs(position[2]) > self.extent:
            return 0.0
        x = float(position[0]) + height
        return self.stiffness * x if 0.0 <= x <= self.thickness else 0.0
