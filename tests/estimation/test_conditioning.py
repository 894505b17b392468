"""Force from residuals (6.10) and the deadzones (6.14–6.16), against Table 7.1 and lstsq."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.estimation.conditioning import (
    apply_component_deadzones,
    apply_weighted_deadzone,
    external_wrench,
    weighted_deadzone,
    weighted_norm,
)
from tests.estimation.test_friction import TABLE_7_1


def test_weighted_deadzone_of_table_7_1_follows_6_16():
    """(6.16)/(7.2), sqrt(Σ (2σ_i)² / 7), over Table 7.1's 2σ column.

    The thesis prints 5.6442 % for it, but the column as printed gives 5.1023 %: the sum of
    squares is 182.23 (%²), and 5.6442 % would need 223.0. No reading of (7.2) we tried
    (other n, σ instead of 2σ, a subset of joints, mean plus deviation) gives 5.6442, so the
    printed value is taken for a slip and the formula is what is checked.
    """
    column = TABLE_7_1[:, 0]
    by_hand = np.sqrt(
        (6.1866**2 + 4.5636**2 + 5.3296**2 + 3.7623**2 + 5.5676**2 + 5.4584**2 + 4.4474**2) / 7
    )
    assert by_hand == pytest.approx(5.1023, abs=1e-4)
    assert weighted_deadzone(column / 100) * 100 == pytest.approx(by_hand, rel=1e-12)
    assert weighted_deadzone(column / 100) * 100 != pytest.approx(5.6442, abs=0.1)


def test_weighted_deadzone_keeps_the_direction_and_removes_exactly_the_deadzone():
    rng = np.random.default_rng(0)
    tau_max = np.array([50, 50, 50, 50, 15, 15, 15.0])
    for _ in range(20):
        r = rng.normal(0, 5, 7)
        dz = 0.056442
        out = apply_weighted_deadzone(r, tau_max, dz)
        n = weighted_norm(r, tau_max)
        if n <= dz:
            assert np.array_equal(out, np.zeros(7))
            continue
        cos = out @ r / (np.linalg.norm(out) * np.linalg.norm(r))
        assert cos == pytest.approx(1.0, abs=1e-12)
        assert weighted_norm(out, tau_max) == pytest.approx(n - dz, abs=1e-12)


def test_component_deadzones_rotate_the_residual():
    tau_max = np.array([50.0, 15.0])
    r = np.array([6.0, 2.0])
    out = apply_component_deadzones(r, tau_max, np.array([0.06, 0.06]))
    np.testing.assert_allclose(out, [3.0, 1.1])  # 6 − 3, 2 − 0.9
    assert out[1] / out[0] != pytest.approx(r[1] / r[0])  # direction changed


def test_weighted_norm_is_one_at_every_joints_maximum():
    tau_max = np.array([50.0, 15.0, 3.0])
    assert weighted_norm(tau_max, tau_max) == pytest.approx(1.0)
    assert weighted_norm(-tau_max, tau_max) == pytest.approx(1.0)


def test_wrench_is_least_squares_when_well_conditioned():
    rng = np.random.default_rng(1)
    J = rng.standard_normal((6, 7))
    f = rng.standard_normal(6)
    r = J.T @ f
    np.testing.assert_allclose(external_wrench(J, r), f, atol=1e-10)
    noisy = r + rng.normal(0, 0.1, 7)
    expected = np.linalg.lstsq(J.T, noisy, rcond=None)[0]
    np.testing.assert_allclose(external_wrench(J, noisy), expected, atol=1e-10)


def test_wrench_stays_bounded_at_a_singularity():
    """A Jacobian with a direction it cannot push in: that component gets no force, and no
    component exceeds |r| / sigma_min."""
    J = np.zeros((6, 7))
    J[:5, :5] = np.eye(5)
    J[5, 5] = 1e-9  # almost singular sixth direction
    r = np.ones(7)
    f = external_wrench(J, r, sigma_min=1e-2)
    assert np.all(np.isfinite(f))
    assert abs(f[5]) <= 1e-9 / 1e-4 * 1.0 + 1e-12
    np.testing.assert_allclose(f[:5], 1.0)


def test_wrench_is_the_damped_pseudo_inverse_of_the_svd():
    """(6.10) with the damping of the module docstring, computed from numpy's SVD of J,
    on random and nearly rank-deficient Jacobians (one row almost another, singular values
    on both sides of sigma_min)."""
    rng = np.random.default_rng(4)
    sigma_min = 1e-2
    for trial in range(100):
        J = rng.standard_normal((6, 7))
        if trial % 2:
            J[5] = J[4] * (1.0 + 1e-4) + 10.0 ** rng.uniform(-6, -1) * rng.standard_normal(7)
        r = rng.standard_normal(7)
        U, s, Vt = np.linalg.svd(J, full_matrices=False)
        gain = np.where(s > 0, s / (s**2 + np.maximum(sigma_min**2 - s**2, 0.0)), 0.0)
        expected = U @ (gain * (Vt @ r))
        np.testing.assert_allclose(
            external_wrench(J, r, sigma_min), expected, atol=1e-9 * (1 + np.abs(expected).max())
        )
