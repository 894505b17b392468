"""The plant's step: exact integration of a cycle's constant accelerations (2.2-2.3)."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl import _kernels
from forcectl.world.kinematic.plant import Plant


def test_a_step_is_the_closed_form_to_the_bit_with_idle_joints_at_rest() -> None:
    rng = np.random.default_rng(5)
    Ts = 0.004
    plant = Plant(rng.normal(size=14), Ts)
    plant.qd[:] = rng.normal(size=14)
    q, qd = plant.q.copy(), plant.qd.copy()
    for _ in range(200):
        active = np.sort(rng.choice(14, 7, replace=False))
        qdd_active = rng.normal(size=7) * 5
        qdd = np.zeros(14)
        qdd[active] = qdd_active
        q = q + (Ts * qd + 0.5 * Ts**2 * qdd)  # (2.2), numpy's order of operations
        qd = qd + Ts * qdd  # (2.3)
        plant.step(active, qdd_active)
        np.testing.assert_array_equal(plant.q, q)
        np.testing.assert_array_equal(plant.qd, qd)
        np.testing.assert_array_equal(plant.qdd, qdd)


def test_a_step_refuses_mismatched_joints() -> None:
    plant = Plant(np.zeros(3), 0.004)
    with pytest.raises(ValueError, match="active joints"):
        plant.step(np.array([0, 1]), np.zeros(3))
    with pytest.raises(ValueError, match="not one"):
        plant.step(np.array([0, 3]), np.zeros(2))


def test_a_world_point_in_a_frame() -> None:
    rng = np.random.default_rng(6)
    R, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    p, origin, out = rng.normal(size=3), rng.normal(size=3), np.empty(3)
    _kernels.to_local(p, origin, R, out)
    np.testing.assert_allclose(out, R.T @ (p - origin), atol=1e-15)
