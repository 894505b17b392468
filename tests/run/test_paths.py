"""Every path's ``point(s)``, the cycle's one call, is its g, G and ∂G/∂s at s."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.run.paths import BackAndForth, Circle, Segment, path_from_spec
from forcectl.spec.path import PathSpec

PATHS = [
    Segment.between(np.array([0.1, -0.2, 0.3]), np.array([0.4, 0.1, -0.2])),
    Circle(np.array([0.02, 0.05, -0.1]), radius=0.05, k=2.0, turns=1.5),
    BackAndForth(np.array([0.0, 0.1, 0.2]), np.array([0.0, 0.0, 1.0]), length=0.08, passes=3),
]


@pytest.mark.parametrize("path", PATHS, ids=lambda p: type(p).__name__)
def test_point_is_g_G_and_dG(path) -> None:  # type: ignore[no-untyped-def]
    for s in np.linspace(0.0, path.s_end, 23):
        g, G, dG = path.point(float(s))
        np.testing.assert_allclose(g, path.g(s), rtol=0, atol=1e-15)
        np.testing.assert_allclose(G, path.G(s), rtol=0, atol=1e-15)
        np.testing.assert_allclose(dG, path.dG(s), rtol=0, atol=1e-15)


def test_a_segment_to_the_surface_goes_along_its_normal() -> None:
    """``to: surface`` ends at the foot of the perpendicular from the start (an approach
    along the normal); ``to: surface_origin`` at the origin, oblique from beside it."""
    n = np.array([1.0, 2.0, 2.0]) / 3.0  # a tilted surface normal, in the path frame
    origin, start = np.array([0.3, 0.0, 0.1]), np.array([0.1, -0.05, 0.2])
    foot = start - np.dot(start - origin, n) * n  # the perpendicular's foot, by hand
    along = path_from_spec(PathSpec(segment={"to": "surface"}), start, origin, n)
    np.testing.assert_allclose(along.g(along.s_end), foot, atol=1e-15)
    np.testing.assert_allclose(np.cross(along.direction, n), 0.0, atol=1e-15)
    aimed = path_from_spec(PathSpec(segment={"to": "surface_origin"}), start, origin, n)
    np.testing.assert_allclose(aimed.g(aimed.s_end), origin, atol=1e-15)
