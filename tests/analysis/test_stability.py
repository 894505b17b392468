"""Force-loop stability (4.20–4.30): poles of (4.27)/(4.28) and of the loop for any δ2.

That the poles predict the simulated loop is checked in tests/constraints/test_force.py.
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.analysis.stability import force_loop_poles, is_asymptotically_stable, loop_poles

TS = 0.004


def _thesis_427(G: float, R: float) -> np.ndarray:
    # Φ(z) = z² + z (2R − 2GR + 1)/(2GR) + (1 − 2R)/(2GR)   (4.27), typed from the thesis
    return np.roots([1.0, (2 * R - 2 * G * R + 1) / (2 * G * R), (1 - 2 * R) / (2 * G * R)])


@pytest.mark.parametrize(
    ("G", "R"), [(1.0, 1.0), (7.5, 1.0), (25.0, 0.1), (25.0, 10.0), (2.0, 0.3)]
)
def test_poles_match_4_27(G: float, R: float) -> None:
    expected = np.sort_complex(_thesis_427(G, R))
    np.testing.assert_allclose(np.sort_complex(force_loop_poles(G, R)), expected, atol=1e-12)
    general = loop_poles(TS, G * TS, TS, R * 1000.0, 1000.0)
    np.testing.assert_allclose(np.sort_complex(general), expected, atol=1e-9)


def test_g_equal_one_is_the_stability_limit_4_28() -> None:
    np.testing.assert_allclose(sorted(force_loop_poles(1.0, 1.0).real), [-1.0, 0.5], atol=1e-12)
    assert not is_asymptotically_stable(1.0, 1.0)
    assert is_asymptotically_stable(1.01, 1.0)
    assert not is_asymptotically_stable(0.9, 1.0)
