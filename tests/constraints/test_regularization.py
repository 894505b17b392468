"""Joint-velocity minimisation as the lowest level, Ts q̈ = −q̇ (4.71–4.72)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from forcectl.constraints.regularization import MinJointVelocity
from tests.constraints.ctxhelp import TS, random_context


@pytest.mark.parametrize("n_paths", [0, 1])
def test_rows_are_4_72(n_paths: int) -> None:
    rng = np.random.default_rng(1)
    ctx = random_context(rng, n_paths=n_paths)
    rows = MinJointVelocity().rows(ctx)
    n = ctx.n_joints
    np.testing.assert_array_equal(rows.A[:, :n], TS * np.eye(n))
    np.testing.assert_array_equal(rows.A[:, n:], 0.0)
    np.testing.assert_array_equal(rows.lower, -ctx.qd)
    np.testing.assert_array_equal(rows.upper, -ctx.qd)


def test_residual_is_the_next_velocity() -> None:
    """(4.71): the row residual A u − b is q̇[k+1] = q̇ + Ts q̈ (4.35), zero when it stops."""
    rng = np.random.default_rng(2)
    ctx = random_context(rng)
    rows = MinJointVelocity().rows(ctx)
    u = rng.normal(size=ctx.n_u)
    np.testing.assert_allclose(rows.A @ u - rows.lower, ctx.qd + TS * u[:7], atol=1e-15)
    stop = np.concatenate([-ctx.qd / TS, [0.0]])
    np.testing.assert_allclose(rows.A @ stop - rows.lower, 0.0, atol=1e-15)


def test_joint_posture_asks_a_velocity_back_to_the_start() -> None:
    """The row residual is q̇[k+1] + gain (q − q_start): zero when the next velocity points
    back at the phase's starting posture; at the start posture it is (4.72)."""
    from forcectl.constraints.regularization import JointPosture

    rng = np.random.default_rng(3)
    ctx = random_context(rng)
    start = ctx.q + rng.normal(scale=0.1, size=ctx.n_joints)
    ctx = dataclasses.replace(ctx, posture=start)
    rows = JointPosture(gain=2.0).rows(ctx)
    u = rng.normal(size=ctx.n_u)
    next_velocity = ctx.qd + TS * u[: ctx.n_joints]
    np.testing.assert_allclose(
        rows.A @ u - rows.lower, next_velocity + 2.0 * (ctx.q - start), atol=1e-14
    )
    at_start = JointPosture(gain=2.0).rows(dataclasses.replace(ctx, posture=ctx.q))
    plain = MinJointVelocity().rows(ctx)
    np.testing.assert_allclose(at_start.lower, plain.lower, atol=1e-15)
