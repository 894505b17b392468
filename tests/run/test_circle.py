"""The circle path (5.16-5.17): G = dg/ds and dG = dG/ds, by central differences."""

import numpy as np
import pytest

from forcectl.run.paths import Circle


@pytest.mark.parametrize("s", [0.0, 0.3, 1.7, 5.0, np.float64(2.2)])
def test_derivatives_are_those_of_g(s):
    path = Circle(start=np.array([0.1, 0.65, -0.2]), radius=0.05, k=1.3, turns=2.0)
    h = 1e-5
    np.testing.assert_allclose(path.G(s), (path.g(s + h) - path.g(s - h)) / (2 * h), atol=1e-9)
    np.testing.assert_allclose(path.dG(s), (path.G(s + h) - path.G(s - h)) / (2 * h), atol=1e-8)
    # starts where it is told, at the radius from its centre, in the frame's y-z plane
    np.testing.assert_allclose(path.g(0.0), path.start)
    assert np.linalg.norm(path.g(s) - path.center) == pytest.approx(path.radius)
    assert path.g(s)[0] == path.start[0]
