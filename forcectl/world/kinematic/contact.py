"""Elastic contact along the surface normal (5.6) with a finite plate."""

from __future__ import annotations

import numpy as np

from forcectl.types import Vector


class ElasticContact:
    """``f = K_amb (x_rel + Δ)`` when positive, else 0. ``K_amb`` [N/m] is the surface's *true*
    stiffness (``stiffness``), which a disturbance may change at a point (a soft patch).

    The plate is finite: a square of half-size ``extent`` [m] in its y–z plane and
    ``thickness`` [m] deep, so a tool passing beside or behind it feels nothing.
    """

    def __init__(self, stiffness: float, extent: float = np.inf, thickness: float = np.inf) -> None:
        if not stiffness > 0:
            raise ValueError(f"ElasticContact: stiffness must be positive, got {stiffness}")
        self.stiffness = stiffness
        self.extent = extent
        self.thickness = thickness

    def depth(self, position: Vector, height: float = 0.0) -> float:
        """The spring's compression x_rel + Δ [m] at tool ``position`` in the surface frame
        [m] (5.6, 5.25): ``position[0]`` is the penetration x_rel, ``height`` the surface's
        local height Δ there (waviness); 0 out of contact (before the surface, beside the
        plate or behind it)."""
        if abs(position[1]) > self.extent or abs(position[2]) > self.extent:
            return 0.0
        x = float(position[0]) + height
        return x if 0.0 <= x <= self.thickness else 0.0

    def force(self, position: Vector, height: float = 0.0) -> float:
        """Normal force [N] at tool ``position`` in the surface frame [m] on the surface's
        own stiffness: K_amb times the ``depth`` (5.6, 5.25). Where a disturbance changes
        the stiffness, the scene multiplies the depth by its own (``Scene.touch``)."""
        return self.stiffness * self.depth(position, height)
