"""Friction identification on simulated unloaded motions with a known true friction."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.estimation.friction import load_friction
from forcectl.estimation.identification import (
    IdentificationError,
    differentiate,
    identify_friction,
)
from forcectl.world.kinematic.torques import JointTorqueSensor
from tests.locations import ROBOTS

TS = 0.004


def _excitation(dyn, seconds: float = 40.0, seed: int = 0):
    """Every joint swings both ways around mid-range, two sines each (a fast one near the
    acceleration limit and a slow one), so each sees a spread of speeds in both directions."""
    robot = dyn.robot
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, seconds, TS)
    mid = 0.5 * (robot.lower + robot.upper)
    amp = 0.25 * np.minimum(robot.upper - robot.lower, 2.0)
    w1 = np.sqrt(0.9 * robot.acc_max / (0.76 * amp)) * rng.uniform(0.85, 1.0, robot.n)
    w2 = 0.45 * w1
    phase = rng.uniform(0, 2 * np.pi, robot.n)
    a1, a2 = 0.7 * amp, 0.3 * amp
    q = mid + a1 * np.sin(np.outer(t, w1)) + a2 * np.sin(np.outer(t, w2) + phase)
    qd = a1 * w1 * np.cos(np.outer(t, w1)) + a2 * w2 * np.cos(np.outer(t, w2) + phase)
    qdd = -a1 * w1**2 * np.sin(np.outer(t, w1)) - a2 * w2**2 * np.sin(np.outer(t, w2) + phase)
    return t, q, qd, qdd


def test_identified_parameters_within_5_percent_and_2_sigma_from_the_noise(baxter_dynamics):
    dyn = baxter_dynamics
    truth = load_friction(ROBOTS / "baxter_friction.yaml").for_joints(dyn.robot.names)
    noise = 0.005 * dyn.effort_max  # 0.5 % of each joint's maximum torque
    sensor = JointTorqueSensor(dyn, truth, noise_std=noise, seed=1)
    _, q, qd, qdd = _excitation(dyn)
    tau = np.array([sensor.measure(*s) for s in zip(q, qd, qdd, strict=True)])
    fit = identify_friction(dyn, q, qd, qdd, tau)
    rel = np.abs(fit.model.theta - truth.theta) / np.abs(truth.theta)
    # "excited": the fit's own standard error is below 1.5 % of the value, so a 5 % error
    # would be a > 3σ event. Not excited here: the wrist joints' viscous terms (d ≈ 0.05
    # N·m·s/rad gives 0.09 N·m at 1.8 rad/s, against 0.075 N·m of noise on a 15 N·m joint).
    excited = fit.std_error / np.abs(fit.model.theta) < 0.015
    assert excited.sum() >= 28, f"only {excited.sum()} of 56 parameters excited"
    assert rel[excited].max() < 0.05, f"worst excited parameter off by {rel[excited].max():.1%}"
    # the fit leaves the noise: 2σ of (6.13) is 2 × 0.5 % for every joint
    np.testing.assert_allclose(fit.two_sigma, 0.01, rtol=0.05)
    assert fit.deadzone == pytest.approx(0.01, rel=0.05)


def test_acceleration_by_central_differences_is_zero_phase(baxter_dynamics):
    t, _, qd, qdd = _excitation(baxter_dynamics, seconds=4.0)
    est = differentiate(t, qd)
    # second order: |error| <= Ts² max|d³q̇/dt³| / 6 inside (d³q̇/dt³ from q̈ by differences)
    third = np.abs(np.diff(qdd, n=2, axis=0) / TS**2).max(axis=0)
    inside = np.abs(est[1:-1] - qdd[1:-1])
    assert (inside.max(axis=0) <= 1.2 * TS**2 * third / 6 + 1e-12).all()
    # and no lag: the estimate is much closer to q̈(t) than to q̈(t − Ts)
    lagged = np.abs(est[2:-1] - qdd[1:-2]).max()
    assert lagged > 10 * inside.max()


def test_too_few_samples_in_a_band_names_the_joint(baxter_dynamics):
    dyn = baxter_dynamics
    _, q, qd, qdd = _excitation(dyn, seconds=6.0)
    qd[:, 3] = np.abs(qd[:, 3])  # left_e1 never moves backwards
    tau = np.array([dyn.inverse_dynamics(*s) for s in zip(q, qd, qdd, strict=True)])
    with pytest.raises(IdentificationError, match=r"left_e1 \(\d+ above \+0.01, 0 below"):
        identify_friction(dyn, q, qd, qdd, tau)


def test_time_stamps_must_increase(baxter_dynamics):
    t = np.array([0.0, 0.004, 0.004, 0.012])
    with pytest.raises(IdentificationError, match=r"sample 2 .* follows t = 0\.004"):
        differentiate(t, np.zeros((4, 2)))
