"""A phase's geometric path g(s) as a task file writes it: a segment, a circle or a
segment travelled back and forth, drawn in the surface frame or the world (4.49)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from forcectl.spec.base import NonNegative, Positive, Strict, Vec3


class SegmentSpec(Strict):
    """Straight segment (5.7–5.8) from the tool's position at the phase start."""

    to: Literal["surface", "surface_origin"] | Vec3 | None = None
    """End point in the path frame [m]; ``surface``: the foot of the perpendicular from the
    start to the surface plane (an approach along the normal); ``surface_origin``: the
    surface frame's origin (an approach aimed at it, oblique from a start beside it)."""
    by: Vec3 | None = None
    """Or a displacement from the start [m] in the path frame."""
    overshoot: NonNegative = 0.0
    """Extend the segment past its end [m] (so contact happens while moving, §5.1.3)."""

    @model_validator(mode="after")
    def _one_end(self) -> SegmentSpec:
        if (self.to is None) == (self.by is None):
            raise ValueError("a segment needs exactly one of 'to' or 'by'")
        return self


class CircleSpec(Strict):
    """Circle in the y–z plane of the path frame (5.16–5.17), starting at the tool."""

    radius: Positive
    """A [m]"""
    turns: Positive = 1.0
    """How many times round [turns]."""
    k: Positive = 1.0
    """Angular rate per unit of s: the circle angle is k·s [rad]."""


class BackAndForthSpec(Strict):
    """A segment along an axis of the path frame travelled in both directions (ch. 8):
    from the tool ``length`` along +``axis``, back, and so on, at rest at each end."""

    length: Positive
    """[m]"""
    passes: Annotated[int, Field(ge=1, strict=True)] = 2
    """One-way passes: 2 is there and back."""
    axis: Literal["y", "z"] = "y"
    """The path frame's axis the segment lies on (the surface's y in Fig. 8.1)."""


class PathSpec(Strict):
    """The geometric path g(s) of a phase, from the tool's position when it starts (4.49)."""

    frame: Literal["surface", "world"] = "surface"
    """The frame the path is drawn in: the surface frame (x the normal) or the world."""
    segment: SegmentSpec | None = None
    """A straight segment (5.7–5.8); s is its length [m]."""
    circle: CircleSpec | None = None
    """A circle in the frame's y–z plane (5.16–5.17); s is the angle over k [rad]."""
    back_and_forth: BackAndForthSpec | None = None
    """A segment travelled there and back (ch. 8); s is the distance travelled [m]."""

    @model_validator(mode="after")
    def _one_kind(self) -> PathSpec:
        kinds = [self.segment, self.circle, self.back_and_forth]
        if sum(k is not None for k in kinds) != 1:
            raise ValueError("a path is exactly one of 'segment', 'circle' or 'back_and_forth'")
        return self
