"""Closed-loop IK on the path (4.52–4.56) and the normal position reference (5.18, level 4)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.constraints import CycleContext
from forcectl.constraints.base import ContextError
from forcectl.constraints.path_following import ClosedLoopIK, NormalPosition
from forcectl.model.euler import wrap_angle
from forcectl.run.paths import Circle, Segment
from tests.constraints.ctxhelp import random_context

ALL = ["x", "y", "z", "rx", "ry", "rz"]


def path_terms(ctx: CycleContext, h: float = 1e-5):
    """x_ref, G = ∂g/∂s and Ġ ṡ = ∂²g/∂s² ṡ², from finite differences of g (4.49–4.51)."""
    assert ctx.path is not None
    g, s, sd = ctx.path.path.g, ctx.path.s, ctx.path.sd
    G = (g(s + h) - g(s - h)) / (2 * h)
    dG_sd = (g(s + h) - 2 * g(s) + g(s - h)) / h**2 * sd**2
    x_ref = np.concatenate([g(s), ctx.path.orientation_ref])
    return x_ref, np.concatenate([G, np.zeros(3)]), np.concatenate([dG_sd, np.zeros(3)])


def thesis_clik(ctx: CycleContext, kp: float, kd: float, x_ref_shift: np.ndarray | None = None):
    """(4.55)–(4.56) typed in: A = [J_A  −G], b = Ġṡ − J̇_A q̇ + Kd (G ṡ − J_A q̇) + Kp e."""
    assert ctx.tool is not None and ctx.path is not None
    x_ref, G, dG_sd = path_terms(ctx)
    if x_ref_shift is not None:
        x_ref = x_ref + x_ref_shift
    e = x_ref - ctx.tool.x
    e[3:] = wrap_angle(e[3:])
    A = np.hstack([ctx.tool.J, -G[:, None]])
    b = dG_sd - ctx.tool.bias + kd * (G * ctx.path.sd - ctx.tool.J @ ctx.qd) + kp * e
    return A, b, e, G, dG_sd


@pytest.mark.parametrize(
    "path",
    [
        Circle(start=np.array([0.0, 0.1, 0.2]), radius=0.01, k=2.0, turns=1.0),
        Segment.between(np.array([0.1, 0.2, 0.3]), np.array([0.0, 0.25, 0.1])),
    ],
)
def test_all_six_rows(path) -> None:
    rng = np.random.default_rng(1)
    for _ in range(10):
        ctx = random_context(rng, path=path)
        kp, kd = rng.uniform(1, 100), rng.uniform(1, 100)
        rows = ClosedLoopIK(ALL, kp=kp, kd=kd).rows(ctx)
        A, b, *_ = thesis_clik(ctx, kp, kd)
        np.testing.assert_allclose(rows.A, A, atol=1e-8)
        np.testing.assert_allclose(rows.lower, b, rtol=1e-6, atol=1e-5)
        np.testing.assert_array_equal(rows.lower, rows.upper)


def test_solution_obeys_the_error_dynamics() -> None:
    """Any u solving the six rows gives ë + Kd ė + Kp e = 0 (4.52) with ẍ = J_A q̈ + J̇_A q̇."""
    rng = np.random.default_rng(2)
    kp, kd = 50.0, 30.0
    for _ in range(10):
        ctx = random_context(rng)
        assert ctx.tool is not None and ctx.path is not None
        rows = ClosedLoopIK(ALL, kp=kp, kd=kd).rows(ctx)
        u = np.linalg.lstsq(rows.A, rows.lower, rcond=None)[0]
        qdd, sdd = u[:7], u[7]
        _, _, e, G, dG_sd = thesis_clik(ctx, kp, kd)
        e_dot = G * ctx.path.sd - ctx.tool.xd
        e_ddot = (dG_sd + G * sdd) - (ctx.tool.J @ qdd + ctx.tool.bias)
        np.testing.assert_allclose(e_ddot + kd * e_dot + kp * e, 0.0, atol=1e-4)


@pytest.mark.parametrize(
    ("names", "index"),
    [(["y", "z", "rx", "ry", "rz"], [1, 2, 3, 4, 5]), (["z", "x"], [2, 0]), (["ry"], [4])],
)
def test_row_subset_in_the_given_order(names: list[str], index: list[int]) -> None:
    ctx = random_context(np.random.default_rng(3))
    full = ClosedLoopIK(ALL).rows(ctx)
    part = ClosedLoopIK(names).rows(ctx)
    np.testing.assert_array_equal(part.A, full.A[index])
    np.testing.assert_array_equal(part.lower, full.lower[index])
    np.testing.assert_array_equal(part.upper, full.upper[index])


def test_default_gains_are_50() -> None:
    ctx = random_context(np.random.default_rng(4))
    rows = ClosedLoopIK(ALL).rows(ctx)
    _, b, *_ = thesis_clik(ctx, 50.0, 50.0)
    np.testing.assert_allclose(rows.lower, b, rtol=1e-6, atol=1e-5)


def test_orientation_error_is_wrapped() -> None:
    """Reference φ = −π + 0.01 and tool φ = π − 0.01 are 0.02 rad apart, not 2π − 0.02."""
    rng = np.random.default_rng(5)
    ctx = random_context(rng)
    assert ctx.tool is not None and ctx.path is not None
    x = ctx.tool.x.copy()
    x[3] = np.pi - 0.01
    ctx = replace(
        ctx,
        tool=replace(ctx.tool, x=x),
        path=replace(ctx.path, orientation_ref=np.array([-np.pi + 0.01, x[4], x[5]])),
    )
    kp = 40.0
    with_err = ClosedLoopIK(["rx"], kp=kp).rows(ctx).lower[0]
    ctx0 = replace(ctx, path=replace(ctx.path, orientation_ref=x[3:].copy()))
    no_err = ClosedLoopIK(["rx"], kp=kp).rows(ctx0).lower[0]
    assert with_err - no_err == pytest.approx(kp * 0.02, rel=1e-9)


def test_needs_exactly_one_path_variable() -> None:
    ctx = random_context(np.random.default_rng(6), n_paths=2)
    with pytest.raises(ValueError, match="one path"):
        ClosedLoopIK(ALL).rows(ctx)


def test_needs_a_path_phase() -> None:
    rng = np.random.default_rng(7)
    with pytest.raises(ContextError, match="clik"):
        ClosedLoopIK(ALL).rows(random_context(rng, n_paths=0))
    with pytest.raises(ContextError, match="clik"):
        ClosedLoopIK(ALL).rows(random_context(rng, tool=None))


@pytest.mark.parametrize(
    ("kwargs", "fragments"),
    [
        ({"rows": ["x", "w"]}, ["ClosedLoopIK", "'w'"]),
        ({"rows": []}, ["ClosedLoopIK", "[]"]),
        ({"rows": ["x"], "kp": 0.0}, ["ClosedLoopIK", "kp=0.0"]),
        ({"rows": ["x"], "kd": -2.0}, ["ClosedLoopIK", "kd=-2.0"]),
    ],
)
def test_clik_argument_validation(kwargs: dict, fragments: list[str]) -> None:
    with pytest.raises(ValueError) as err:
        ClosedLoopIK(**kwargs)
    for fragment in fragments:
        assert fragment in str(err.value)


def test_clik_rejects_nan_gains() -> None:
    """A NaN gain is not positive; the force and limit constraints reject NaN the same way."""
    with pytest.raises(ValueError, match="ClosedLoopIK"):
        ClosedLoopIK(["x"], kp=float("nan"))


def test_describe_lists_rows() -> None:
    assert ClosedLoopIK(["y", "z", "rx"]).describe() == "clik(y,z,rx)"
    assert NormalPosition().describe() == "normal_position"


def test_normal_position_is_row_x_with_a_depth_shift() -> None:
    rng = np.random.default_rng(8)
    for depth in (0.0, 0.002, -0.001):
        ctx = random_context(rng)
        kp, kd = 20.0, 35.0
        rows = NormalPosition(kp=kp, kd=kd, depth=depth).rows(ctx)
        A, b, *_ = thesis_clik(ctx, kp, kd, x_ref_shift=np.array([depth, 0, 0, 0, 0, 0]))
        assert rows.A.shape == (1, 8)
        np.testing.assert_allclose(rows.A[0], A[0], atol=1e-8)
        assert rows.lower[0] == pytest.approx(b[0], rel=1e-6, abs=1e-5)
        assert rows.upper[0] == rows.lower[0]
        base = ClosedLoopIK(["x"], kp=kp, kd=kd).rows(ctx).lower[0]
        assert rows.lower[0] - base == pytest.approx(kp * depth, rel=1e-9, abs=1e-12)


def test_normal_position_validation_names_its_class() -> None:
    with pytest.raises(ValueError, match="NormalPosition"):
        NormalPosition(kp=-1.0)
