"""Joint limits with braking (4.31–4.48): bounds, and a worst-case closed-loop property."""

from __future__ import annotations

from dataclasses import dataclass

import hypothesis.extra.numpy as hnp
import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from forcectl.constraints.joint_limits import JointLimits, braking_bounds
from tests.constraints.ctxhelp import TS, random_context

TOL = 1e-9


def bounds1(q: float, qd: float, q_inf: float, q_sup: float, v: float, a: float):
    lo, hi = braking_bounds(
        np.array([q]),
        np.array([qd]),
        np.array([q_inf]),
        np.array([q_sup]),
        np.array([v]),
        np.array([a]),
        TS,
    )
    return float(lo[0]), float(hi[0])


def test_acceleration_bounds_far_from_everything() -> None:
    """(4.47): at rest mid-range only ±q̈_max remain."""
    assert bounds1(0.0, 0.0, -2.0, 2.0, 1.5, 10.0) == (-10.0, 10.0)


def test_velocity_bounds_4_45_4_46() -> None:
    v, a = 1.5, 10.0
    qd = v - 0.02  # (q̇_max − q̇)/Ts = 5 rad/s² < q̈_max
    lo, hi = bounds1(0.0, qd, -2.0, 2.0, v, a)
    assert hi == pytest.approx((v - qd) / TS, rel=1e-12)
    assert lo == -a
    lo, hi = bounds1(0.0, -qd, -2.0, 2.0, v, a)
    assert lo == pytest.approx(-(v - qd) / TS, rel=1e-12)
    assert hi == a


def test_velocity_at_the_limit_allows_no_speed_up() -> None:
    lo, hi = bounds1(0.0, 1.5, -2.0, 2.0, 1.5, 10.0)
    assert hi == pytest.approx(0.0, abs=1e-12) and lo == -10.0


def thesis_4_43_roots(q: float, qd: float, q_sup: float, a: float) -> np.ndarray:
    """Roots of (4.43), coefficients typed in from the thesis."""
    return np.roots(
        [TS**2 / (2 * a), TS * qd / a + TS**2 / 2, q - q_sup + TS * qd + qd**2 / (2 * a)]
    )


def thesis_4_44_roots(q: float, qd: float, q_inf: float, a: float) -> np.ndarray:
    return np.roots(
        [TS**2 / (2 * a), TS * qd / a - TS**2 / 2, -q + q_inf - TS * qd + qd**2 / (2 * a)]
    )


def test_position_upper_bound_is_the_larger_root_of_4_43() -> None:
    a, q_sup, qd = 10.0, 1.0, 0.5
    q = q_sup - qd**2 / (2 * a) - 0.001  # just inside the braking parabola (4.36)
    lo, hi = bounds1(q, qd, -1.0, q_sup, 1.5, a)
    roots = thesis_4_43_roots(q, qd, q_sup, a)
    assert np.all(np.isreal(roots))
    assert -a < max(roots.real) < a
    assert hi == pytest.approx(max(roots.real), rel=1e-9)
    assert lo == -a
    # with q̈ = hi the next state lies on the parabola (4.38) with equality
    q1, qd1 = q + TS * qd + TS**2 / 2 * hi, qd + TS * hi
    assert q1 == pytest.approx(q_sup - qd1**2 / (2 * a), abs=1e-12)


def test_position_lower_bound_is_the_smaller_root_of_4_44() -> None:
    a, q_inf, qd = 8.0, -1.2, -0.6
    q = q_inf + qd**2 / (2 * a) + 0.0015
    lo, hi = bounds1(q, qd, q_inf, 1.0, 1.5, a)
    roots = thesis_4_44_roots(q, qd, q_inf, a)
    assert np.all(np.isreal(roots))
    assert lo == pytest.approx(min(roots.real), rel=1e-9)
    assert hi == a
    q1, qd1 = q + TS * qd + TS**2 / 2 * lo, qd + TS * lo
    assert q1 == pytest.approx(q_inf + qd1**2 / (2 * a), abs=1e-12)


def test_at_rest_on_the_limit_cannot_move_further() -> None:
    lo, hi = bounds1(1.0, 0.0, -1.0, 1.0, 1.5, 10.0)
    assert hi == pytest.approx(0.0, abs=1e-12) and lo == -10.0
    lo, hi = bounds1(-1.0, 0.0, -1.0, 1.0, 1.5, 10.0)
    assert lo == pytest.approx(0.0, abs=1e-12) and hi == 10.0


def test_unsaveable_state_brakes_fully() -> None:
    """Past the parabola (braking distance 0.1 rad, 1 mrad left): the row pins q̈ = −q̈_max."""
    lo, hi = bounds1(0.999, 1.0, -1.0, 1.0, 1.5, 5.0)
    assert lo == hi == -5.0
    lo, hi = bounds1(-0.999, -1.0, -1.0, 1.0, 1.5, 5.0)
    assert lo == hi == 5.0


def test_rows_are_identity_over_joints() -> None:
    ctx = random_context(np.random.default_rng(3), n_paths=1)
    rows = JointLimits().rows(ctx)
    n = ctx.n_joints
    np.testing.assert_array_equal(rows.A, np.hstack([np.eye(n), np.zeros((n, 1))]))
    lo, hi = braking_bounds(ctx.q, ctx.qd, ctx.q_lower, ctx.q_upper, ctx.qd_max, ctx.qdd_max, TS)
    np.testing.assert_array_equal(rows.lower, lo)
    np.testing.assert_array_equal(rows.upper, hi)
    assert np.all(rows.lower <= rows.upper)


# ----- closed loop: worst-case accelerations never break a limit -------------------------

N_JOINTS = 16


@dataclass
class Joints:
    q_inf: np.ndarray
    q_sup: np.ndarray
    v: np.ndarray
    a: np.ndarray
    q: np.ndarray
    qd: np.ndarray


def joints_from_unit(u: np.ndarray) -> Joints:
    """Map samples in [0, 1] to limits and a start state inside the braking parabolas."""
    a = 2.0 + 18.0 * u[0]
    v = 0.5 + 2.0 * u[1]
    width = 0.02 + 0.48 * u[2]
    q_inf = -1.0 + u[5] - width / 2
    q_sup = q_inf + width
    qd = v * (2.0 * u[3] - 1.0)
    # (4.36)–(4.37): the admissible positions for this velocity
    lo = q_inf + np.maximum(-qd, 0.0) ** 2 / (2 * a)
    hi = q_sup - np.maximum(qd, 0.0) ** 2 / (2 * a)
    qd = np.where(lo <= hi, qd, 0.0)
    lo = np.where(lo <= hi, lo, q_inf)
    hi = np.where(lo <= hi, hi, q_sup)
    return Joints(q_inf, q_sup, v, a, lo + u[4] * (hi - lo), qd)


def segment_extremes(q, qd, qdd):
    """Min and max of q + t q̇ + t²/2 q̈ over t in [0, Ts] (ends and the vertex)."""
    with np.errstate(divide="ignore", invalid="ignore"):
        t_v = np.where(qdd != 0.0, -qd / qdd, 0.0)
    t_v = np.clip(t_v, 0.0, TS)
    ends = [q, q + TS * qd + 0.5 * TS**2 * qdd, q + t_v * qd + 0.5 * t_v**2 * qdd]
    return np.minimum.reduce(ends), np.maximum.reduce(ends)


def simulate(j: Joints, mode: str, seed: int):
    """Apply the upper bound, the lower bound or a random admissible q̈ every cycle.

    Yields (cycle, lo, hi, qdd, q, qd, seg_min, seg_max) after each step (4.34–4.35).
    """
    rng = np.random.default_rng(seed)
    q, qd = j.q.copy(), j.qd.copy()
    cycles = int(np.ceil((np.max((j.q_sup - j.q_inf) / j.v) + 2 * np.max(j.v / j.a) + 0.2) / TS))
    for k in range(cycles):
        lo, hi = braking_bounds(q, qd, j.q_inf, j.q_sup, j.v, j.a, TS)
        qdd = {"upper": hi, "lower": lo}.get(mode)
        if qdd is None:
            qdd = lo + rng.uniform(0.0, 1.0, q.size) * (hi - lo)
        seg_min, seg_max = segment_extremes(q, qd, qdd)
        q, qd = q + TS * qd + 0.5 * TS**2 * qdd, qd + TS * qdd
        yield k, lo, hi, qdd, q, qd, seg_min, seg_max


unit_samples = hnp.arrays(np.float64, (6, N_JOINTS), elements=st.floats(0.0, 1.0))
SETTINGS = settings(
    max_examples=30,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow],
)


@SETTINGS
@given(u=unit_samples, mode=st.sampled_from(["upper", "lower", "random"]), seed=st.integers(0, 99))
def test_limits_hold_at_every_cycle(u: np.ndarray, mode: str, seed: int) -> None:
    j = joints_from_unit(u)
    for k, lo, hi, qdd, q, qd, _, _ in simulate(j, mode, seed):
        assert np.all(lo <= hi), f"cycle {k}: empty interval"
        assert np.all(np.abs(qdd) <= j.a + TOL), f"cycle {k}: |q̈| > q̈_max"
        assert np.all(q <= j.q_sup + TOL), f"cycle {k}: q above q_sup by {np.max(q - j.q_sup)}"
        assert np.all(q >= j.q_inf - TOL), f"cycle {k}: q below q_inf by {np.max(j.q_inf - q)}"
        assert np.all(np.abs(qd) <= j.v + TOL), f"cycle {k}: |q̇| > q̇_max"
        # the state stays viable: inside both braking parabolas (4.36–4.37)
        assert np.all(q + np.maximum(qd, 0) ** 2 / (2 * j.a) <= j.q_sup + TOL)
        assert np.all(q - np.maximum(-qd, 0) ** 2 / (2 * j.a) >= j.q_inf - TOL)


ON_PARABOLA = np.full((6, N_JOINTS), 0.5)
"""All joints alike: a = 11, v = 1.5; u[3] = 0.5 + 0.004 gives q̇ = 0.012 < a Ts."""
ON_PARABOLA[3] = 0.504
ON_PARABOLA[4] = 1.0  # on the upper parabola: q = q_sup − q̇²/(2a)


@settings(SETTINGS, max_examples=20)
@example(u=ON_PARABOLA, mode="upper")
@given(u=unit_samples, mode=st.sampled_from(["upper", "lower"]))
def test_pushing_into_a_limit_settles_on_it(u: np.ndarray, mode: str) -> None:
    """Always taking the bound towards a limit, the joint comes to rest at that limit.

    "At rest" is judged against one cycle of full acceleration: the gap to the limit below
    1 % of a Ts²/2 and |q̇| below 5 % of a Ts, so bounds that are too cautious (stalling short
    of the limit) or that bounce off it every cycle (a limit cycle of amplitude ~ a Ts) fail.
    """
    j = joints_from_unit(u)
    *_, last = simulate(j, mode, 0)
    q, qd = last[4], last[5]
    gap = j.q_sup - q if mode == "upper" else q - j.q_inf
    worst_gap = np.max(gap / (j.a * TS**2 / 2))
    worst_qd = np.max(np.abs(qd) / (j.a * TS))
    assert worst_gap <= 0.01, f"ends {worst_gap:.3g} a Ts²/2 short of the limit"
    assert worst_qd <= 0.05, f"still moving at {worst_qd:.3g} a Ts at the limit"


@pytest.mark.xfail(
    strict=True,
    reason="known gap: (4.38) bounds q at the samples only; between samples q(t) can exceed "
    "q_sup by up to ~0.045 a Ts² (7e-6 rad here). Closing it needs the exact discrete-time "
    "braking curve (a continuous-parabola patch makes the joint bounce at the limit).",
)
@SETTINGS
@example(u=ON_PARABOLA, mode="upper", seed=0)
@given(u=unit_samples, mode=st.sampled_from(["upper", "lower", "random"]), seed=st.integers(0, 99))
def test_limits_hold_between_cycles(u: np.ndarray, mode: str, seed: int) -> None:
    """With q̈ constant over a cycle, q(t) stays in [q_inf, q_sup] for all t, not only at k+1."""
    j = joints_from_unit(u)
    for k, *_, seg_min, seg_max in simulate(j, mode, seed):
        over = np.max(seg_max - j.q_sup)
        under = np.max(j.q_inf - seg_min)
        assert over <= TOL, f"cycle {k}: q(t) above q_sup by {over:.3g} rad inside the cycle"
        assert under <= TOL, f"cycle {k}: q(t) below q_inf by {under:.3g} rad inside the cycle"
