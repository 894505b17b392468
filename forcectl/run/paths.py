"""Geometric paths g(s) in a path frame, with G = ∂g/∂s and ∂G/∂s (4.49–4.51).

Positions only: the orientation reference is held constant at the tool's orientation
when the phase starts, as in (5.7) and (5.16).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.spec.task import PathSpec
from forcectl.types import Vector


@dataclass(frozen=True)
class Segment:
    """Straight segment from ``start`` along a unit direction; s is arc length [m] (5.7)."""

    start: Vector
    direction: Vector
    length: float

    @classmethod
    def between(cls, start: Vector, end: Vector) -> Segment:
        delta = np.asarray(end, dtype=float) - np.asarray(start, dtype=float)
        length = float(np.linalg.norm(delta))
        if length <= 0.0:
            raise ValueError("a segment needs distinct start and end points")
        return cls(np.asarray(start, dtype=float), delta / length, length)

    @property
    def s_end(self) -> float:
        return self.length

    def g(self, s: float) -> Vector:
        return self.start + s * self.direction

    def G(self, s: float) -> Vector:
        return self.direction

    def dG(self, s: float) -> Vector:
        return np.zeros(3)


@dataclass(frozen=True)
class Circle:
    """Circle in the frame's y–z plane, x fixed (5.16–5.17):
    ``g(s) = [x0, A cos(k s) + y0, A sin(k s) + z0]``, starting at ``start`` for s = 0."""

    start: Vector
    radius: float
    k: float
    turns: float

    @property
    def center(self) -> Vector:
        return self.start - np.array([0.0, self.radius, 0.0])

    @property
    def s_end(self) -> float:
        return 2.0 * np.pi * self.turns / self.k

    def g(self, s: float) -> Vector:
        a = self.k * s
        return self.center + self.radius * np.array([0.0, np.cos(a), np.sin(a)])

    def G(self, s: float) -> Vector:
        a = self.k * s
        return self.radius * self.k * np.array([0.0, -np.sin(a), np.cos(a)])

    def dG(self, s: float) -> Vector:
        a = self.k * s
        return -self.radius * self.k**2 * np.array([0.0, np.cos(a), np.sin(a)])


Path = Segment | Circle


def path_from_spec(spec: PathSpec, start: Vector, surface_origin: Vector) -> Path:
    """The phase's path in its frame, starting at the tool's current position ``start``."""
    if spec.segment is not None:
        seg = spec.segment
        if seg.by is not None:
            end = start + np.array(seg.by)
        elif seg.to == "surface":
            end = np.array(surface_origin, dtype=float)
        else:
            end = np.array(seg.to, dtype=float)
        path = Segment.between(start, end)
        if seg.overshoot > 0:
            path = Segment(path.start, path.direction, path.length + seg.overshoot)
        return path
    assert spec.circle is not None
    c = spec.circle
    return Circle(np.asarray(start, dtype=float), c.radius, c.k, c.turns)
