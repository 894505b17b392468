"""Elastic contact along the surface normal (5.6), with optional waviness (5.24–5.25)."""

from __future__ import annotations

import numpy as np

from forcectl.spec.task import WavinessSpec


class ElasticContact:
    """``f = K_amb (x_rel + Δ)`` when positive, else 0. ``K_amb`` [N/m] is the *true* stiffness.

    The plate is finite: a square of half-size ``extent`` [m] in its y–z plane and
    ``thickness`` [m] deep, so a tool passing beside or behind it feels nothing.
    """

    def __init__(
        self,
        stiffness: float,
        waviness: WavinessSpec | None = None,
        extent: float = np.inf,
        thickness: float = np.inf,
    ) -> None:
        if not stiffness > 0:
            raise ValueError(f"ElasticContact: stiffness must be positive, got {stiffness}")
        self.stiffness = stiffness
        self.waviness = waviness
        self.extent = extent
        self.thickness = thickness

    def height(self, s: float) -> float:
        """Δ(s) = A cos(k s) sin(s) [m] (5.24), s the abscissa of the path on the surface."""
        if self.waviness is None:
            return 0.0
        return float(self.waviness.amplitude * np.cos(self.waviness.k * s) * np.sin(s))

    def force(self, position: np.ndarray, s: float = 0.0, on_surface_path: bool = False) -> float:
        """Normal force [N] at tool ``position`` in the surface frame [m] (5.6, 5.25).

        ``position[0]`` is the penetration x_rel; waviness applies only on surface paths.
        """
        if abs(position[1]) > self.extent or abs(position[2]) > self.extent:
            return 0.0
        x = float(position[0]) + (self.height(s) if on_surface_path else 0.0)
        return self.stiffness * x if 0.0 <= x <= self.thickness else 0.0
