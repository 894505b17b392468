"""Geometric paths g(s) in a path frame, with G = ∂g/∂s and ∂G/∂s (4.49–4.51).

Positions only: the orientation reference is held constant at the tool's orientation
when the phase starts, as in (5.7) and (5.16).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from forcectl.spec.path import PathSpec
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

    def point(self, s: float) -> tuple[Vector, Vector, Vector]:
        return self.g(s), self.direction, np.zeros(3)


@dataclass(frozen=True)
class Circle:
    """Circle in the frame's y–z plane, x fixed (5.16–5.17):
    ``g(s) = [x0, A cos(k s) + y0, A sin(k s) + z0]``, starting at ``start`` for s = 0."""

    start: Vector
    radius: float
    k: float
    turns: float

    @functools.cached_property
    def center(self) -> tuple[float, float, float]:
        """As floats: g, G and dG run every cycle, on Python floats."""
        x0, y0, z0 = (self.start - np.array([0.0, self.radius, 0.0])).tolist()
        return x0, y0, z0

    @property
    def s_end(self) -> float:
        return 2.0 * np.pi * self.turns / self.k

    # g, G, dG run every cycle: scalar trigonometry on Python floats (a numpy ufunc costs
    # a microsecond on a scalar)
    def g(self, s: float) -> Vector:
        a = self.k * float(s)
        x0, y0, z0 = self.center
        return np.array([x0, y0 + self.radius * math.cos(a), z0 + self.radius * math.sin(a)])

    def G(self, s: float) -> Vector:
        a, v = self.k * float(s), self.radius * self.k
        return np.array([0.0, -v * math.sin(a), v * math.cos(a)])

    def dG(self, s: float) -> Vector:
        a, w = self.k * float(s), self.radius * self.k**2
        return np.array([0.0, -w * math.cos(a), -w * math.sin(a)])

    def point(self, s: float) -> tuple[Vector, Vector, Vector]:
        """g, G and ∂G/∂s from one cosine and sine."""
        a = self.k * float(s)
        c, sn = math.cos(a), math.sin(a)
        x0, y0, z0 = self.center
        r, v, w = self.radius, self.radius * self.k, self.radius * self.k**2
        return (
            np.array([x0, y0 + r * c, z0 + r * sn]),
            np.array([0.0, -v * sn, v * c]),
            np.array([0.0, -w * c, -w * sn]),
        )


@dataclass(frozen=True)
class BackAndForth:
    """A segment from ``start`` along a unit ``direction`` and back, ``passes`` one-way
    passes of ``length`` [m]; s is the distance travelled [m]. Each end is a stop: the
    planner brings ṡ to 0 there (``stops``), so the tool's velocity G ṡ stays continuous
    where G reverses (ch. 8, the back-and-forth segment)."""

    start: Vector
    direction: Vector
    length: float
    passes: int

    @property
    def s_end(self) -> float:
        return self.length * self.passes

    @property
    def stops(self) -> tuple[float, ...]:
        return tuple(self.length * (i + 1) for i in range(self.passes))

    def _pass(self, s: float) -> tuple[int, float]:
        """(pass index, distance along it) of ``s``; the end of a pass belongs to it."""
        i = int(min(self.passes - 1, max(0.0, np.ceil(s / self.length - 1e-12) - 1)))
        return i, s - i * self.length

    def g(self, s: float) -> Vector:
        i, u = self._pass(s)
        return self.start + self.direction * (u if i % 2 == 0 else self.length - u)

    def G(self, s: float) -> Vector:
        i, _ = self._pass(s)
        return self.direction if i % 2 == 0 else -self.direction

    def dG(self, s: float) -> Vector:
        return np.zeros(3)

    def point(self, s: float) -> tuple[Vector, Vector, Vector]:
        return self.g(s), self.G(s), np.zeros(3)


Path = Segment | Circle | BackAndForth


def stops(path: Path) -> tuple[float, ...]:
    """Abscissae where the path must be at rest: its end, and a back-and-forth's turns."""
    return path.stops if isinstance(path, BackAndForth) else (path.s_end,)


def path_from_spec(
    spec: PathSpec, start: Vector, surface_origin: Vector, surface_normal: Vector
) -> Path:
    """The phase's path in its frame, starting at the tool's current position ``start``;
    the surface's origin and unit normal (its x axis) in the same frame."""
    if spec.segment is not None:
        seg = spec.segment
        if seg.by is not None:
            end = start + np.array(seg.by)
        elif seg.to == "surface":  # along the normal, to the foot of the perpendicular
            n = np.asarray(surface_normal, dtype=float)
            end = start - float(np.dot(start - surface_origin, n)) * n
        elif seg.to == "surface_origin":
            end = np.array(surface_origin, dtype=float)
        else:
            end = np.array(seg.to, dtype=float)
        path = Segment.between(start, end)
        if seg.overshoot > 0:
            path = Segment(path.start, path.direction, path.length + seg.overshoot)
        return path
    if spec.back_and_forth is not None:
        bf = spec.back_and_forth
        axis = np.zeros(3)
        axis["xyz".index(bf.axis)] = 1.0
        return BackAndForth(np.asarray(start, dtype=float), axis, bf.length, bf.passes)
    assert spec.circle is not None
    c = spec.circle
    return Circle(np.asarray(start, dtype=float), c.radius, c.k, c.turns)
