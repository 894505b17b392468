"""Reference tracking with √Q row weights (7.13–7.14), for the path and for joint moves."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from forcectl.constraints.base import ContextError
from forcectl.constraints.tracking import JointReference, PathTracking
from tests.constraints.ctxhelp import TS, random_context


@pytest.mark.parametrize(("qp", "qv"), [(0.01, 1.0), (2.0, 0.3)])
def test_path_rows_are_7_14(qp: float, qv: float) -> None:
    """A u − b = [√Qv (ṡ + Ts s̈) − √Qv ṡ_ref ;  √Qp (s + Ts ṡ + Ts²/2 s̈) − √Qp s_ref]."""
    rng = np.random.default_rng(1)
    for _ in range(10):
        ctx = random_context(rng)
        p = ctx.path
        assert p is not None
        rows = PathTracking(qp=qp, qv=qv).rows(ctx)
        assert rows.A.shape == (2, 8)
        np.testing.assert_array_equal(rows.A[:, :7], 0.0)
        np.testing.assert_array_equal(rows.lower, rows.upper)
        u = rng.normal(size=8)
        sdd = u[7]
        expected = [
            np.sqrt(qv) * (p.sd + TS * sdd) - np.sqrt(qv) * p.sd_ref,
            np.sqrt(qp) * (p.s + TS * p.sd + TS**2 / 2 * sdd) - np.sqrt(qp) * p.s_ref,
        ]
        np.testing.assert_allclose(rows.A @ u - rows.lower, expected, rtol=1e-9, atol=1e-14)


def test_joint_rows_track_the_planner_state() -> None:
    rng = np.random.default_rng(2)
    qp, qv = 0.01, 1.0
    for n_paths in (0, 1):
        ctx = random_context(rng, n_paths=n_paths)
        target = ctx.joint_target
        assert target is not None
        rows = JointReference(qp=qp, qv=qv).rows(ctx)
        assert rows.A.shape == (14, 7 + n_paths)
        u = rng.normal(size=7 + n_paths)
        qdd = u[:7]
        expected = np.concatenate(
            [
                np.sqrt(qv) * (ctx.qd + TS * qdd - target.qd_ref),
                np.sqrt(qp) * (ctx.q + TS * ctx.qd + TS**2 / 2 * qdd - target.q_ref),
            ]
        )
        np.testing.assert_allclose(rows.A @ u - rows.lower, expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_array_equal(rows.lower, rows.upper)


def test_exact_solution_lands_on_the_reference() -> None:
    """If the planner's reference is reachable in one cycle, solving the rows reaches it."""
    rng = np.random.default_rng(3)
    ctx = random_context(rng, n_paths=0)
    target = ctx.joint_target
    assert target is not None
    qdd = rng.normal(size=7)
    reachable = replace(
        target, q_ref=ctx.q + TS * ctx.qd + TS**2 / 2 * qdd, qd_ref=ctx.qd + TS * qdd
    )
    ctx = replace(ctx, joint_target=reachable)
    rows = JointReference(qp=0.01, qv=1.0).rows(ctx)
    u = np.linalg.lstsq(rows.A, rows.lower, rcond=None)[0]
    np.testing.assert_allclose(u, qdd, rtol=1e-8, atol=1e-8)


def test_contexts_required() -> None:
    rng = np.random.default_rng(4)
    with pytest.raises(ContextError, match="joint_reference"):
        JointReference(0.01, 1.0).rows(random_context(rng, joint_target=None))
    with pytest.raises(ContextError, match="path_tracking"):
        PathTracking(0.01, 1.0).rows(random_context(rng, n_paths=0))


@pytest.mark.parametrize("cls", [PathTracking, JointReference])
@pytest.mark.parametrize(("qp", "qv"), [(0.0, 1.0), (0.01, -1.0)])
def test_weights_must_be_positive(cls: type, qp: float, qv: float) -> None:
    with pytest.raises(ValueError) as err:
        cls(qp=qp, qv=qv)
    message = str(err.value)
    assert cls.__name__ in message and str(qp) in message and str(qv) in message
