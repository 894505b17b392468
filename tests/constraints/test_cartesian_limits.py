"""Tool linear velocity / acceleration limits (4.57–4.58) as bounds on J q̈ (4.65–4.66, 4.69)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.constraints.base import ContextError
from forcectl.constraints.cartesian_limits import CartesianLimits
from tests.constraints.ctxhelp import TS, random_context


def test_bounds_are_4_65_4_66_combined_by_4_69() -> None:
    rng = np.random.default_rng(1)
    v_max, a_max = 0.25, 2.0
    for _ in range(30):
        ctx = random_context(rng)
        assert ctx.tool is not None
        J, b = ctx.tool.J[:3], ctx.tool.bias[:3]
        xd = J @ ctx.qd
        # (4.65): (J + Ts J̇) q̇ written as J q̇ + Ts J̇q̇
        lb1 = (-v_max - (xd + TS * b)) / TS
        ub1 = (v_max - (xd + TS * b)) / TS
        lb2, ub2 = -a_max - b, a_max - b  # (4.66)
        rows = CartesianLimits(v_max, a_max).rows(ctx)
        np.testing.assert_array_equal(rows.A, np.hstack([J, np.zeros((3, 1))]))
        lo, hi = np.maximum(lb1, lb2), np.minimum(ub1, ub2)
        band = lo <= hi  # rows with an empty band are pinned (next test)
        np.testing.assert_allclose(rows.lower[band], lo[band], rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(rows.upper[band], hi[band], rtol=1e-12, atol=1e-9)


def test_bounds_keep_next_velocity_and_acceleration_inside() -> None:
    """At either end of each row: |ẋ[k+1]| ≤ ẋ_max (4.57), |ẍ| ≤ ẍ_max (4.58), one of them tight."""
    rng = np.random.default_rng(2)
    v_max, a_max = 0.1, 1.5
    for _ in range(30):
        ctx = random_context(rng)
        assert ctx.tool is not None
        xd = ctx.tool.xd[:3]
        xd_scaled = xd * min(1.0, 0.9 * v_max / np.max(np.abs(xd)))  # a state within 4.57
        tool = replace(ctx.tool, xd=np.concatenate([xd_scaled, ctx.tool.xd[3:]]))
        rows = CartesianLimits(v_max, a_max).rows(replace(ctx, tool=tool))
        assert np.all(rows.lower <= rows.upper)
        for y, sign in ((rows.lower, -1.0), (rows.upper, 1.0)):
            acc = tool.bias[:3] + y  # ẍ = J̇q̇ + J q̈
            vel = xd_scaled + TS * acc  # (4.62)
            assert np.all(np.abs(vel) <= v_max + 1e-12)
            assert np.all(np.abs(acc) <= a_max + 1e-12)
            tight = np.isclose(sign * vel, v_max) | np.isclose(sign * acc, a_max)
            assert np.all(tight)


def test_unreachable_rows_are_pinned_to_the_hardest_braking() -> None:
    """(4.65) and (4.66) cannot both hold when |ẋ| > ẋ_max + Ts ẍ_max (derived from them):
    such a row is pinned to ẍ = ∓ẍ_max against the motion; the others keep a band."""
    rng = np.random.default_rng(3)
    v_max, a_max = 0.1, 1.5
    seen = 0
    for _ in range(30):
        ctx = random_context(rng)
        assert ctx.tool is not None
        rows = CartesianLimits(v_max, a_max).rows(ctx)
        xd, bias = ctx.tool.xd[:3], ctx.tool.bias[:3]
        reachable = np.abs(xd) <= v_max + TS * a_max
        assert np.all(rows.lower[reachable] <= rows.upper[reachable])
        pinned = ~reachable
        seen += int(pinned.sum())
        np.testing.assert_array_equal(rows.lower[pinned], rows.upper[pinned])
        brake = -np.sign(xd[pinned]) * a_max - bias[pinned]  # ẍ = J̇q̇ + J q̈ = ∓ẍ_max
        np.testing.assert_allclose(rows.lower[pinned], brake, rtol=1e-12, atol=1e-12)
    assert seen > 0  # the random states do include unreachable rows


def test_needs_a_tool() -> None:
    with pytest.raises(ContextError, match="cartesian_limits"):
        CartesianLimits(0.1, 1.0).rows(random_context(np.random.default_rng(4), tool=None))


@pytest.mark.parametrize(("v", "a"), [(0.0, 1.0), (0.1, -1.0), (float("nan"), 1.0)])
def test_arguments_must_be_positive(v: float, a: float) -> None:
    with pytest.raises(ValueError) as err:
        CartesianLimits(v, a)
    message = str(err.value)
    assert "CartesianLimits" in message and str(v) in message and str(a) in message
