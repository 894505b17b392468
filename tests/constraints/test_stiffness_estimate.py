"""The online stiffness estimate (``constraints.stiffness``) on synthetic contacts whose
spring (5.6) is typed in here: f = K (x − x₀) with an offset x₀ the estimator is not told,
a force reading with noise, a stiffness that steps. What it must learn, what it must
skip (no contact, no motion, a sample no spring in the range explains), and its interval;
then the force rows that share it, and the task file's errors."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.constraints.force import ForceReference
from forcectl.constraints.stiffness import (
    EstimateSettings,
    Resolved,
    Sample,
    StiffnessEstimate,
)
from forcectl.errors import SpecError
from tests.constraints.ctxhelp import random_context
from tests.locations import TASKS

WIPE = TASKS / "wipe_circle.yaml"


def estimate(**settings) -> StiffnessEstimate:
    return StiffnessEstimate(Resolved.of(EstimateSettings(**settings), 1000.0, 0.004))


def press(est: StiffnessEstimate, K, depths, offset=0.002, noise=0.0, seed=0):
    """Feed cycles of depth x [m] with f = K (x − offset) (K a number or one per cycle)."""
    rng = np.random.default_rng(seed)
    Ks = np.broadcast_to(np.asarray(K, dtype=float), np.shape(depths))
    for k, (x, stiffness) in enumerate(zip(depths, Ks, strict=True)):
        f = max(0.0, stiffness * (x - offset)) + noise * rng.standard_normal()
        est.update(k, f, float(x))


def test_it_learns_the_spring_whatever_the_surface_offset():
    est = estimate(guess=1000, range=(100, 10000))
    depths = 0.002 + np.linspace(0.0002, 0.003, 40)  # a press-in: 0.2 to 3 mm
    press(est, 4321.0, depths)
    assert pytest.approx(4321.0, rel=1e-5) == est.K  # the prior weighs λⁿ / P₀
    assert est.low <= 4321.0 <= est.high
    assert est.last is Sample.LEARNT and est.samples == 39


def test_with_noise_it_converges_and_its_interval_holds_the_truth():
    """0.01 N of noise on every reading, a 3 mm press-in over 200 cycles."""
    hits = 0
    for seed in range(20):
        est = estimate(guess=1000, range=(100, 10000), resolution=0.01)
        press(est, 2500.0, 0.002 + np.linspace(0.0005, 0.0035, 200), noise=0.01, seed=seed)
        assert pytest.approx(2500.0, rel=0.05) == est.K
        hits += est.low <= 2500.0 <= est.high
    assert hits >= 18  # a ±3σ interval: rarely misses


def test_without_motion_or_contact_it_holds_and_forgets_nothing():
    est = estimate()
    press(est, 3000.0, 0.002 + np.concatenate([np.linspace(0.0002, 0.003, 20), np.full(50, 0.003)]))
    assert pytest.approx(3000.0, rel=1e-5) == est.K  # the low-pass settled: still learning
    K, P, version = est.K, est.P, est.version
    press(est, 3000.0, np.full(50, 0.005))  # steady wiping on a flat surface
    assert est.last is Sample.NO_MOTION
    press(est, 3000.0, np.linspace(0.0, 0.0019, 50))  # off the surface (offset 2 mm)
    assert est.last is Sample.NO_CONTACT
    assert (est.K, est.P, est.version) == (K, P, version)


def test_a_sample_no_spring_in_the_range_explains_is_skipped_and_a_step_relearnt():
    """The surface moving under a still tool (a wave, a patch's rim): Δf with Δx of the
    wrong sign. Far beyond the residuals' spread it is a change of the contact: what was
    learnt is forgotten (the interval is the whole range again), K̂ kept as the guess."""
    est = estimate(range=(500, 2000))
    press(est, 1000.0, 0.002 + np.linspace(0.0002, 0.003, 40))
    K, samples = est.K, est.samples
    assert est.high - est.low < 100
    est.update("a", 3.0, 0.010)  # the filter restarts here
    est.update("b", 1.0, 0.010020)  # 2 N less while the tool went 20 µm deeper
    assert est.last is Sample.INCONSISTENT
    assert (est.K, est.samples) == (K, samples)
    assert (est.low, est.high) == (500, 2000)


def test_after_a_step_in_stiffness_it_catches_up():
    """1000 → 300 N/m: within 5 % after the samples the forgetting (λ = 0.95) needs."""
    est = estimate(range=(100, 10000))
    press(est, 1000.0, 0.002 + np.linspace(0.0002, 0.003, 60))
    # the same surface, softer: the force falls from 3 to 0.9 N at the rim (a sample no
    # spring explains), then the loop presses 7 mm deeper
    before = est.samples
    depths = 0.005 + np.linspace(0.0001, 0.007, 100)
    press(est, 300.0, np.concatenate([[0.005], depths]))
    assert pytest.approx(300.0, rel=0.05) == est.K
    assert est.samples - before <= 100


def test_the_rows_that_share_it_learn_once_a_cycle_and_take_its_value():
    est = estimate(range=(100, 10000))
    a = ForceReference(3.0, 0.03, 0.004, est.K, estimate=est)
    b = ForceReference(3.0, 0.03, 0.004, est.K, estimate=est)
    rng = np.random.default_rng(2)
    for k in range(10):
        ctx = random_context(rng, n_paths=1)
        assert ctx.normal is not None
        ctx.normal.depth = 0.002 + 0.0003 * (k + 1)
        ctx.force = 2000.0 * (ctx.normal.depth - 0.002)
        a.follow(ctx)
        b.follow(ctx)  # the same cycle: no second sample
    assert est.samples == 9
    assert a.stiffness == b.stiffness == pytest.approx(2000.0)
    assert np.isfinite(a.pole_radius) and a.pole_radius < 1


def test_a_task_with_estimates_shares_one_per_setting_and_schedules_delta1():
    task = load(
        WIPE,
        [
            "phases.wipe.force.stiffness=estimate",
            "phases.wipe.force_bounds.stiffness=estimate",
            "phases.wipe.force.delta1=auto",
        ],
    )
    assert len(task.estimates) == 1
    wipe = next(p for p in task.phases if p.name == "wipe")
    assert wipe.estimating is not None
    rows = [c for c in wipe.constraints if getattr(c, "estimate", None) is not None]
    assert len(rows) == 2 and rows[0].estimate is rows[1].estimate
    # before anything is learnt, the scheduled δ1 is safe for a decade each side of K_amb
    force = next(c for c in rows if c.name == "force")
    assert force.delta1 > 0.1 and force.stiffness == 1000.0


@pytest.mark.parametrize(
    ("override", "message"),
    [
        ("phases.wipe.force.stiffness={estimate: {guess: 50, range: [100, 5000]}}",
         "guess 50 N/m lies outside range [100, 5000]"),
        ("phases.wipe.force.stiffness={estimate: {range: [2000, 5000]}}",
         "guess 1000 N/m (the scene's stiffness) lies outside its range"),
        ("phases.wipe.force.stiffness={estimate: {range: [5000, 2000]}}", "needs low < high"),
        ("phases.wipe.force.delta1=auto", "it needs stiffness: estimate"),
    ],
)  # fmt: skip
def test_a_bad_estimate_is_a_located_error(override, message):
    with pytest.raises(SpecError, match=r"wipe_circle\.yaml:\d+") as error:
        load(WIPE, [override])
    assert message in str(error.value)


@pytest.mark.parametrize(
    ("bandwidth", "message"),
    [(200, "at or above Nyquist, 1/(2 Ts) = 125 Hz"), (50, "the fastest force loop")],
)
def test_a_bandwidth_goal_the_loop_cannot_have_is_a_located_error(bandwidth, message):
    overrides = [
        "phases.wipe.force.stiffness=estimate",
        f"phases.wipe.force.delta1={{auto: {{bandwidth: {bandwidth}}}}}",
    ]
    with pytest.raises(SpecError, match=r"wipe_circle\.yaml:\d+") as error:
        load(WIPE, overrides)
    assert message in str(error.value) and "delta1" in str(error.value)


def test_a_phase_whose_rows_estimate_differently_is_a_located_error():
    """One K̂ a phase (the log and the report follow one): two settings are refused."""
    overrides = [
        "phases.wipe.force.stiffness={estimate: {range: [100, 5000]}}",
        "phases.wipe.force_bounds.stiffness={estimate: {guess: 500}}",
    ]
    with pytest.raises(SpecError, match=r"wipe_circle\.yaml:\d+: phases\[2\]\.stack") as error:
        load(WIPE, overrides)
    assert "estimate the stiffness with different settings" in str(error.value)


def test_the_log_follows_the_force_reference_row():
    """Both rows estimate and schedule: the phase's logged row is ``force`` (f_ref 3 N:
    its reach bound, √(3 / (K a_n)), is the slower), not the higher ``force_bounds``."""
    task = load(
        WIPE,
        [
            "phases.wipe.force.stiffness=estimate",
            "phases.wipe.force_bounds.stiffness=estimate",
            "phases.wipe.force.delta1=auto",
            "phases.wipe.force_bounds.delta1=auto",
        ],
    )
    wipe = next(p for p in task.phases if p.name == "wipe")
    assert wipe.estimating is not None and wipe.estimating.name == "force"
