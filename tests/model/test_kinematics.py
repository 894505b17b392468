"""The per-cycle kinematics snapshot: what it reads, once, and that it is not read stale."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.model.robot import RobotModel


def test_the_snapshot_is_the_model_at_its_update(baxter: RobotModel) -> None:
    q = np.linspace(-0.5, 0.5, baxter.n)
    qd = np.linspace(0.2, -0.2, baxter.n)
    kin = baxter.kinematics(q, qd)
    arm = kin.arm("left")
    p, R = baxter.tool_pose("left")
    np.testing.assert_array_equal(arm.position, p)
    np.testing.assert_array_equal(arm.rotation, R)
    np.testing.assert_array_equal(arm.J, baxter.tool_jacobian("left"))
    np.testing.assert_array_equal(arm.bias, baxter.tool_bias_acceleration("left"))
    assert kin.arm("left") is arm  # read once per cycle
    np.testing.assert_array_equal(kin.pose("right")[0], baxter.tool_pose("right")[0])


def test_a_snapshot_read_after_the_next_update_is_refused(baxter: RobotModel) -> None:
    q = np.zeros(baxter.n)
    kin = baxter.kinematics(q, q)
    kin.pose("left")  # read this cycle: fine
    baxter.update(q + 0.1, q)
    kin.pose("left")  # already read: the cached value of its own cycle
    with pytest.raises(RuntimeError, match="updated again"):
        kin.arm("right")
