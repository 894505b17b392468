"""The δ1 schedule (``stability.schedule``) against the force loop's own analysis: the
region it keeps (G ≥ 2, R ≥ R+(G)) is well behaved by the brute-force test of
``force_loop.well_behaved`` (stable, real poles, a monotone step of F found by its
impulse response); the δ1 it picks is the fastest in that region for the interval; the
bandwidth goal is met at R = 1; the closed-form pole radius is ``np.roots``'."""

from __future__ import annotations

import math

import numpy as np
import pytest

from forcectl.stability.force_loop import LoopAnalysis, r_complex_bounds, well_behaved
from forcectl.stability.poles import force_loop_poles
from forcectl.stability.schedule import (
    G_MIN,
    Delta1Schedule,
    fastest_bandwidth,
    goal_gain,
    pole_radius,
    safe_gain,
)

Ts = 0.004


@pytest.mark.parametrize("G", np.geomspace(G_MIN, 20000, 12))
def test_every_stiffness_above_the_real_pole_boundary_is_well_behaved_from_g_2(G):
    boundary = r_complex_bounds(float(G))[1]
    for R in boundary * np.geomspace(1.0 + 1e-6, 1000, 12):
        assert well_behaved(float(G), float(R)), (G, R)


def test_below_g_2_real_poles_can_still_chatter():
    """Why the schedule stops at G = 2: R = 1/2 has real poles from G = 1 on, but its
    step falls back until G = 2 (a pole near −1)."""
    assert LoopAnalysis.of(1.5, 0.5).real and LoopAnalysis.of(1.5, 0.5).stable
    assert not well_behaved(1.5, 0.5)
    assert well_behaved(2.05, 0.5)


@pytest.mark.parametrize("R_min", [1.0, 0.6, 0.4, 0.2, 0.1, 0.03, 0.01, 1e-4, 1e-7])
def test_the_safe_gain_is_the_fastest_real_pole_loop_for_the_interval(R_min):
    G = safe_gain(R_min)
    assert G >= G_MIN
    # the interval's every R (up to 100 × R_min) is well behaved at G ...
    for R in R_min * np.geomspace(1, 100, 6):
        assert well_behaved(G, float(R)), (G, R)
    # ... and a loop 10 % faster would leave R_min with complex poles (unless G = 2)
    if G > G_MIN * 1.1:
        assert not LoopAnalysis.of(G / 1.1, R_min).real


@pytest.mark.parametrize("goal", [0.5, 2.0, 5.0, 12.0])
def test_the_goal_gain_has_the_goal_bandwidth_at_r_1(goal):
    G = goal_gain(goal, Ts)
    assert LoopAnalysis.of(G, 1.0, Ts).bandwidth == pytest.approx(goal, rel=1e-3)


def test_the_thesis_tuning_is_a_goal_of_5_25_hz():
    """δ1 = 0.03 s at Ts = 4 ms: G = 7.5; its bandwidth is the default goal."""
    b = LoopAnalysis.of(7.5, 1.0, Ts).bandwidth
    assert b == pytest.approx(5.25, abs=0.01)
    assert goal_gain(b, Ts) * Ts == pytest.approx(0.03, rel=1e-3)


def test_a_goal_above_nyquist_or_the_fastest_loop_is_refused():
    with pytest.raises(ValueError, match="Nyquist"):
        goal_gain(200.0, Ts)
    fastest = fastest_bandwidth(Ts)
    assert fastest == pytest.approx(LoopAnalysis.of(2.0, 1.0, Ts).bandwidth)
    with pytest.raises(ValueError, match="fastest force loop without chatter"):
        goal_gain(1.01 * fastest, Ts)


def test_the_closed_form_radius_is_that_of_the_roots():
    rng = np.random.default_rng(5)
    for _ in range(200):
        G, R = float(rng.uniform(1.01, 300)), float(10 ** rng.uniform(-3, 3))
        expected = float(np.max(np.abs(force_loop_poles(G, R))))
        assert pole_radius(G, R) == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_a_wide_interval_slows_the_loop_and_a_narrow_one_meets_the_goal():
    schedule = Delta1Schedule(Ts, 5.25)
    narrow = schedule.at(1000.0, 980.0, 1020.0)
    assert narrow.delta1 == pytest.approx(0.03, rel=1e-3)
    wide = schedule.at(1000.0, 100.0, 10000.0)  # R_min = 0.1
    assert wide.delta1 > 0.1
    assert LoopAnalysis.of(wide.delta1 / Ts, 0.1).real
    # the worst radius is at the softest contact the interval allows (R largest), and is
    # that loop's spectral radius
    assert wide.pole_radius == pytest.approx(
        LoopAnalysis.of(wide.delta1 / Ts, 10.0).spectral_radius, rel=1e-9
    )
    assert math.isfinite(narrow.pole_radius) and narrow.pole_radius < wide.pole_radius < 1


def test_the_arm_s_reach_keeps_the_braking_of_a_force_step_within_it():
    """A 3 N step on 100 N/m through the closed loop itself (F of 4.29 at R = 1, from
    rest): the tool's depth x = f/K, its acceleration by second differences. After the
    δ2 = Ts part's one-cycle pulse (the first two differences: a push no δ1 tames, which
    the joints' limits clip at every stiffness), the braking of the approach stays within
    the arm's a_n = 3.8 m/s² at the scheduled δ1; at the thesis' 0.03 s it would not (the
    joints saturate: the overshoot the schedule's reach avoids)."""
    a_n, e, K = 3.8, 3.0, 100.0
    schedule = Delta1Schedule(Ts, 5.25)
    soft = schedule.at(K, 99.0, 101.0, step=e, reach=a_n)
    assert soft.delta1 > 0.03

    def braking(delta1: float) -> float:
        x = e * LoopAnalysis.of(delta1 / Ts, 1.0, Ts).step_response(3000) / K
        return -float(np.min(np.diff(x, 2)[2:] / Ts**2))

    assert braking(soft.delta1) <= a_n * 1.05
    assert braking(0.03) > 2 * a_n
    nominal = schedule.at(1000.0, 990.0, 1010.0, step=e, reach=a_n)
    assert nominal.delta1 == pytest.approx(0.03, rel=1e-3)  # the goal's: the arm can


def test_the_worst_radius_over_an_interval_is_at_one_of_its_ends():
    """With a fixed δ1 (no schedule) the interval may reach complex, even unstable poles
    at its under-estimating end: the rows' radius is the largest over the whole interval,
    against np.roots on a dense grid of R."""
    from forcectl.constraints.force_gains import worst_radius

    rng = np.random.default_rng(8)
    for _ in range(300):
        delta1 = float(rng.uniform(1.05, 50)) * Ts
        K = float(10 ** rng.uniform(2, 4))
        low, high = sorted(10 ** rng.uniform(1.5, 4.5, 2))
        dense = max(
            float(np.max(np.abs(force_loop_poles(delta1 / Ts, K / k))))
            for k in np.geomspace(low, high, 400)
        )
        assert worst_radius(Ts, delta1, Ts, K, low, high) == pytest.approx(dense, rel=1e-6)
    # the thesis' δ1 with K = 1000 and a range up to 20,000 N/m: unstable at its top
    assert worst_radius(Ts, 0.03, Ts, 1000.0, 50.0, 20000.0) > 1.0
