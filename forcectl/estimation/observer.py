"""Momentum observer (6.2–6.8): external joint torques from measured joint torques.

With the momentum ``p = B(q) q̇`` (6.2) and ``α = Cᵀ q̇ − g − fr + τ`` (6.5), the
residual ``r = K_o [p − ∫ (α + r) dt]`` (6.6) obeys ``ṙ = K_o (τ_ext − r)`` (6.7): each
component follows its external torque through a first-order lag of time constant ``1/K_o``
(6.8), from positions, velocities and torques alone (no accelerations).

Discretisation (cycle ``Ts``; state and torque sampled at the start of each cycle):

* ``p − p(0)`` is taken as is (no integration error in the momentum itself), with ``p(0)``
  the momentum at the first sample, where ``r = 0``;
* the integral advances by the rectangle rule on the *current* torque sample,
  ``I_k = I_{k−1} + Ts (α_k + r_{k−1})``: a torque read at the start of cycle k reflects
  the acceleration applied over the cycle just ended, the one that changed ``p`` from
  ``p_{k−1}`` to ``p_k`` (with the previous sample's torque instead, every step in the
  acceleration would leave a transient of ``0.18 B Δq̈`` in ``r``);
* the gain is ``K_d = (1 − exp(−K_o Ts)) / Ts`` rather than ``K_o``, so that for a
  constant external torque the samples of ``r`` are exactly the continuous step response
  ``τ_ext (1 − exp(−K_o t))`` of (6.8): ``r_k − r_{k−1} = K_d Ts (τ_ext − r_{k−1})``. With
  ``K_o = 50`` and ``Ts = 4 ms`` the plain ``K_o`` would make the lag 10 % slower.
"""

from __future__ import annotations

import numpy as np

from forcectl.estimation.friction import FrictionModel
from forcectl.model.dynamics import RobotDynamics
from forcectl.types import Vector

DEFAULT_GAIN = 50.0
"""K_o [1/s] of the experiments (7.1)."""


class MomentumObserver:
    """Residual ``r`` ≈ τ_ext of (6.6), one ``update`` per control cycle."""

    def __init__(
        self,
        dynamics: RobotDynamics,
        Ts: float,
        friction: FrictionModel | None = None,
        gain: float | Vector = DEFAULT_GAIN,
    ) -> None:
        n = dynamics.robot.n
        gain = np.broadcast_to(np.asarray(gain, dtype=float), (n,)).copy()
        if not (np.isfinite(gain).all() and (gain > 0).all()):
            raise ValueError(f"MomentumObserver: gain K_o must be > 0, got {gain}")
        if not Ts > 0:
            raise ValueError(f"MomentumObserver: Ts must be > 0, got {Ts}")
        self.dynamics = dynamics
        self.Ts = float(Ts)
        self.friction = friction.for_joints(dynamics.robot.names) if friction else None
        self.gain = gain
        self.k_d = -np.expm1(-gain * self.Ts) / self.Ts
        self.r = np.zeros(n)
        self._p0: Vector | None = None
        self._integral = np.zeros(n)

    def alpha(self, q: Vector, qd: Vector, tau: Vector) -> Vector:
        """α = Cᵀ(q, q̇) q̇ − g(q) − fr(q̇) + τ of (6.5) [N·m]."""
        d = self.dynamics
        a = d.coriolis_matrix(q, qd).T @ qd - d.gravity(q) + tau
        if self.friction is not None:
            a -= self.friction.torque(qd)
        return np.asarray(a, dtype=float)

    def update(self, q: Vector, qd: Vector, tau: Vector) -> Vector:
        """Advance one sample with the measured state and joint torques; returns ``r``."""
        q, qd, tau = (np.asarray(v, dtype=float) for v in (q, qd, tau))
        p = self.dynamics.momentum(q, qd)
        if self._p0 is None:  # the first sample: the reference momentum, r = 0
            self._p0 = p
            return self.r
        self._integral = self._integral + self.Ts * (self.alpha(q, qd, tau) + self.r)
        self.r = self.k_d * (p - self._p0 - self._integral)  # (6.6)
        return self.r
