"""How the engine's robot follows the command: three drives, each a model of a robot.

Each cycle the command is integrated exactly into a reference (2.2–2.3: the joints'
constant acceleration q̈ over the cycle from the reference's state q_r0, q̇_r0); a drive
takes the cycle's ``n`` engine steps toward it, its joint torques computed between
``mj_step1`` and ``mj_step2`` so that the mass matrix, the bias forces and the contact
are the current state's.

- ``ideal`` (``IdealDrive``): the thesis' ideal robot, only the contact physical. Each
  step's torques are inverse dynamics (``mj_inverse``: M q̈ + c − Jᵀf(q̈), the contact's
  force included) of a desired acceleration, the command's changed by the least amount
  that lands the engine's semi-implicit Euler steps on the reference's q and q̇ at the
  cycle's end: held constant, they would leave q ahead by ½ q̈ dt per step (Euler's q
  advances with the step's final velocity). Planned from the engine's state at the
  cycle's start, this also removes whatever the last cycle left (a deadbeat correction,
  no gains): at every cycle boundary the engine's joint state is the kinematic plant's,
  to rounding.
- ``computed_torque`` (``ComputedTorqueDrive``): a torque-controlled arm. Its model's
  inverse dynamics of the reference's acceleration plus PD feedback of the error to the
  reference's state at the step, τ = M(q) (q̈ + K_p e + K_d ė) + c(q, q̇), K_p = ω²,
  K_d = 2ζω. The model is the engine's own but blind to the contact: under a force f
  the arm yields by e = −M⁻¹ Jᵀf / K_p at rest.
- ``servo`` (``ServoDrive``): joint position servos with gravity compensation, an
  industrial position-controlled arm: τ_i = K_i (e_i + 2ζ/ω ė_i), K_i = M_ii(q_0) ω² (each
  joint's gain scaled by its inertia at the start posture), gravity compensated by the
  engine (every robot body's ``gravcomp``), no feed-forward: the arm lags a moving
  reference and yields by e_i = −(Jᵀf)_i / K_i at rest.

The reference at a step's start, τ = k dt into the cycle, is the exact integration's:
q_r = q_r0 + q̇_r0 τ + ½ q̈ τ², q̇_r = q̇_r0 + q̈ τ (2.2–2.3 over part of a cycle).

The joints' true friction fr(q̇) (6.11, ``robots/<robot>_friction.yaml``), where a task's
sensing simulates torque sensors, acts on the engine as the joint force −fr(q̇) at each
step, and the motors' torques are what the drive applies against it: ``ideal`` overcomes
it exactly (its motors give inverse dynamics + fr, so the motion is unchanged, as on the
kinematic plant, 6.1); the feedback drives do not know it (their motors give their law,
and friction slows the arm). ``sample`` gives the motors' torques at the cycle's end, which
the world's torque sensors read: the drive's law at the state the controller then sees
(for ``ideal``, inverse dynamics of the commanded q̈ there, plus fr(q̇): the kinematic
plant's 6.1 on the engine's state and contact). Averaged over the cycle's steps instead,
the reading mixed the step states' friction and the identification on it was biased.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from forcectl.types import Matrix, Vector


def cycle_profile(n: int) -> Matrix:
    """``P`` (n × 2) such that step k's acceleration is ``ā + P[k] @ r``, the least
    change from ā (sum of squares) meeting n Euler steps of ``dt``

        dt Σ a_k = Δv,    dt² Σ (n − k) a_k = Δq − n dt v₀,

    with ``r = (Δv/dt − n ā, (Δq − n dt v₀)/dt² − n(n+1)/2 ā)``. It takes two steps
    at least: one cannot meet both."""
    if n < 2:
        raise ValueError(f"cycle_profile: the ideal drive needs 2 engine steps a cycle, got {n}")
    C = np.vstack([np.ones(n), np.arange(n, 0, -1, dtype=float)])
    return np.asarray(C.T @ np.linalg.inv(C @ C.T))


class EngineSteps:
    """What every drive shares: the engine, where the robot-file joints are in it, and
    views of its arrays (read once: each read of ``data.x`` is a call)."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, qpos: Vector, dof: Vector, n: int
    ) -> None:
        if sorted(dof) != list(range(model.nv)):
            raise ValueError(f"{type(self).__name__}: the robot's joints must be every dof")
        self.model = model
        self.data = data
        self.qpos = qpos
        """Each robot-file joint's ``qpos`` address in the engine."""
        self.dof = dof
        """Each robot-file joint's dof (``qvel``) address."""
        self.n = n
        """Engine steps per cycle."""
        self.dt = float(model.opt.timestep)
        self._q, self._v, self._qacc = data.qpos, data.qvel, data.qacc
        self._applied = data.qfrc_applied
        self._engine_order = np.empty((n, model.nv))
        """The cycle's per-step values, a row a step, in the engine's dof order (the ideal
        drive's accelerations; the feedback drives' constant q̈ in its first row)."""
        self.before_step: Callable[[], None] | None = None
        """Called before each of the engine's position stages (``mj_step1`` and the
        closing ``mj_forward``): the true surface's height (``surface``), or None."""
        self.friction: Friction | None = None
        """The joints' true friction fr(q̇) (robot-file order), or None: frictionless."""
        self.motor = np.zeros(model.nv)
        """The motors' torques ``sample`` gave [N·m], engine dof order."""
        self._friction = np.zeros(model.nv)

    def friction_now(self) -> Vector:
        """fr(q̇) at the engine's velocity [N·m], engine dof order."""
        assert self.friction is not None
        self._friction[self.dof] = self.friction.torque(self._v[self.dof])
        return self._friction

    def cycle(self, start: Reference, end: Reference, qdd: Vector) -> None:
        """The cycle's ``n`` engine steps toward the reference: from ``start`` (its state
        at the cycle's start, robot-file order) under ``qdd`` to ``end``."""
        raise NotImplementedError

    def sample(self, end: Reference, qdd: Vector) -> Vector:
        """The motors' torques [N·m, engine dof order] at the engine's current state, the
        reference there being ``end`` under ``qdd`` (robot-file order); the data must hold
        the state's forward dynamics, and still does on return."""
        raise NotImplementedError


class IdealDrive(EngineSteps):
    """Inverse dynamics of the desired acceleration at each engine step (the module)."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, qpos: Vector, dof: Vector, n: int
    ) -> None:
        super().__init__(model, data, qpos, dof, n)
        self.profile = cycle_profile(n)
        # a step's acceleration, linear in (q_end − q0, q̇_end, q̇0, q̈): the profile's
        # r expanded, so that a cycle's accelerations are one product ``gains @ x``
        P, w = self.profile, n * (n + 1) / 2.0
        dt = self.dt
        self._gains = np.column_stack(
            [
                P[:, 1] / dt**2,
                P[:, 0] / dt,
                -P[:, 0] / dt - n * P[:, 1] / dt,
                1 - n * P[:, 0] - w * P[:, 1],
            ]
        )
        self._x = np.empty((4, len(dof)))
        self._inverse = data.qfrc_inverse

    def cycle(self, start: Reference, end: Reference, qdd: Vector) -> None:
        """The cycle's ``n`` engine steps toward the reference's end state under its
        commanded acceleration ``qdd`` (robot-file order; ``start`` is not needed: the
        steps are planned from the engine's own state). The engine's data must hold its
        current state's forward dynamics (``mj_forward``): they are its first step's
        ``mj_step1``. On return they hold the new state's."""
        m, d, x = self.model, self.data, self._x
        np.subtract(end.q, self._q[self.qpos], out=x[0])
        x[1] = end.qd
        x[2] = self._v[self.dof]
        x[3] = qdd
        self._engine_order[:, self.dof] = self._gains @ x
        step1, inverse, step2 = mujoco.mj_step1, mujoco.mj_inverseSkip, mujoco.mj_step2
        before = self.before_step
        for k in range(self.n):
            if k:
                if before is not None:
                    before()
                step1(m, d)
            np.copyto(self._qacc, self._engine_order[k])
            inverse(m, d, VELOCITY_STAGE, 1)
            np.copyto(self._applied, self._inverse)  # motors − friction: inverse dynamics
            step2(m, d)
        if before is not None:
            before()
        mujoco.mj_forward(m, d)

    def sample(self, end: Reference, qdd: Vector) -> Vector:
        """Inverse dynamics of the commanded ``qdd`` at the current state, contact
        included, plus the friction the motors overcome (6.1); the forward dynamics are
        computed again after it (the inverse changed the contact's forces in the data)."""
        m, d = self.model, self.data
        self._qacc[self.dof] = qdd
        mujoco.mj_inverseSkip(m, d, VELOCITY_STAGE, 1)
        np.copyto(self.motor, self._inverse)
        if self.friction is not None:
            self.motor += self.friction_now()
        mujoco.mj_forward(m, d)
        return self.motor


class Friction(Protocol):
    """The joints' friction: fr(q̇) [N·m] of their velocities (``FrictionModel``)."""

    def torque(self, qd: Vector) -> Vector: ...


class Reference(Protocol):
    """A joint state of the reference (robot-file order)."""

    q: Vector
    qd: Vector


@dataclass(frozen=True)
class InnerLoop:
    """The feedback drives' loop: natural frequency ``omega`` [rad/s] and damping ratio
    ``zeta``; K_p = ω², K_d = 2ζω."""

    omega: float
    zeta: float

    @classmethod
    def of(cls, bandwidth: float, damping_ratio: float) -> InnerLoop:
        """From the task file's ``bandwidth`` [Hz] and ``damping_ratio``."""
        return cls(2.0 * math.pi * bandwidth, damping_ratio)

    @property
    def kp(self) -> float:
        return self.omega**2

    @property
    def kd(self) -> float:
        return 2.0 * self.zeta * self.omega


class FeedbackDrive(EngineSteps):
    """A drive whose torques feed back the error to the reference's state at each step's
    start (``computed_torque``, ``servo``: the module); ``torques`` makes them."""

    def __init__(
        self,
        model: mujoco.MjModel,
        data: mujoco.MjData,
        qpos: Vector,
        dof: Vector,
        n: int,
        loop: InnerLoop,
    ) -> None:
        super().__init__(model, data, qpos, dof, n)
        self.loop = loop
        tau = self.dt * np.arange(n)
        self._at = np.column_stack([np.ones(n), tau, 0.5 * tau**2])
        """A step's reference, ``_at @ (q_r0, q̇_r0, q̈)``; its velocity ``_rate @ ...``."""
        self._rate = np.column_stack([np.zeros(n), np.ones(n), tau])
        self._x = np.empty((3, len(dof)))
        self._q_ref = np.empty((n, model.nv))
        self._qd_ref = np.empty((n, model.nv))
        self._e = np.empty(model.nv)
        self._ed = np.empty(model.nv)
        self._passive = data.qfrc_passive
        self._at_end = np.zeros((3, model.nv))
        """The reference's q, q̇, q̈ at the cycle's end in the engine's order (``sample``)."""
        self._engine_qpos = np.empty(model.nv, dtype=int)
        self._engine_qpos[dof] = qpos  # the engine's qpos of each dof (hinges and slides)
        self.prepare()

    def prepare(self) -> None:
        """What the drive's law needs beside the common state (called at the end of
        construction, the data holding the start posture's forward dynamics)."""

    def cycle(self, start: Reference, end: Reference, qdd: Vector) -> None:
        """The cycle's ``n`` engine steps, each with the drive's torques for the error to
        the reference at its start (from ``start``, the reference's state at the cycle's
        start, under ``qdd``); ``end`` is where the reference is at the cycle's end. The
        engine's data must hold its current state's forward dynamics (``mj_forward``):
        they are its first step's ``mj_step1``. On return they hold the new state's."""
        m, d, x = self.model, self.data, self._x
        x[0], x[1], x[2] = start.q, start.qd, qdd
        self._q_ref[:, self.dof] = self._at @ x
        self._qd_ref[:, self.dof] = self._rate @ x
        qdd_engine = self._engine_order[0]
        qdd_engine[self.dof] = qdd  # the reference's q̈, the same at every step
        step1, step2 = mujoco.mj_step1, mujoco.mj_step2
        e, ed = self._e, self._ed
        friction, before = self.friction, self.before_step
        for k in range(self.n):
            if k:
                if before is not None:
                    before()
                step1(m, d)
            np.subtract(self._q_ref[k], self._q[self._engine_qpos], out=e)
            np.subtract(self._qd_ref[k], self._v, out=ed)
            self.torques(qdd_engine, e, ed, self._qd_ref[k], self._applied)
            if friction is not None:  # the motors' law, against the joints' friction
                self._applied -= self.friction_now()
            step2(m, d)
        if before is not None:
            before()
        mujoco.mj_forward(m, d)

    def sample(self, end: Reference, qdd: Vector) -> Vector:
        """The drive's law at the current state for the error to ``end``; with the
        engine's passive forces, which are the servo's (its damping and gravity
        compensation: the model has no springs, no fluid; none for computed torque)."""
        e, ed, at_end = self._e, self._ed, self._at_end
        at_end[0, self.dof], at_end[1, self.dof], at_end[2, self.dof] = end.q, end.qd, qdd
        np.subtract(at_end[0], self._q[self._engine_qpos], out=e)
        np.subtract(at_end[1], self._v, out=ed)
        self.torques(at_end[2], e, ed, at_end[1], self.motor)
        self.motor += self._passive
        return self.motor

    def torques(self, qdd: Vector, e: Vector, ed: Vector, qd_ref: Vector, out: Vector) -> None:
        """The law's joint torques into ``out`` (the engine's ``qfrc_applied`` in a step)
        from the reference's acceleration ``qdd`` and velocity ``qd_ref``, the error ``e``
        [rad] and its rate ``ed`` [rad/s], all in the engine's dof order."""
        raise NotImplementedError


class ComputedTorqueDrive(FeedbackDrive):
    """τ = M(q) (q̈ + K_p e + K_d ė) + c(q, q̇), blind to the contact (the module)."""

    def prepare(self) -> None:
        self._a = np.empty(self.model.nv)
        self._bias = self.data.qfrc_bias

    def torques(self, qdd: Vector, e: Vector, ed: Vector, qd_ref: Vector, out: Vector) -> None:
        a, loop = self._a, self.loop
        np.multiply(e, loop.kp, out=a)
        a += loop.kd * ed
        a += qdd
        mujoco.mj_mulM(self.model, self.data, out, a)
        out += self._bias


class ServoDrive(FeedbackDrive):
    """τ_i = K_i (e_i + 2ζ/ω ė_i), K_i = M_ii(q_0) ω²; gravity compensated by the engine's
    ``gravcomp`` (the module). The data must hold the start posture's forward dynamics.

    Each joint's gains are its own, but the arm's inertia couples them: a mode of the arm
    can be ten times lighter than the diagonal says (Panda), too light for an explicit
    damper of 2ζω M_ii at a millisecond. The damping on the joint's own velocity is
    therefore the engine's joint damping, which its integrator (``implicitfast``) takes
    implicitly, stable at any gain; the applied torque is K_i e_i + D_i q̇_r,i, so that the
    sum is D_i (q̇_r − q̇)_i as the law says."""

    def prepare(self) -> None:
        model, data, loop = self.model, self.data, self.loop
        M = np.zeros((model.nv, model.nv))
        mujoco.mj_fullM(model, data, M)
        self.stiffness = np.diag(M) * loop.kp
        """Each dof's K_i [N·m/rad], engine order."""
        self.damping = np.diag(M) * loop.kd
        """Each dof's D_i = K_i 2ζ/ω [N·m·s/rad], engine order."""
        model.dof_damping[:] = self.damping  # −D q̇, implicit (the class)

    def torques(self, qdd: Vector, e: Vector, ed: Vector, qd_ref: Vector, out: Vector) -> None:
        np.multiply(self.stiffness, e, out=out)
        out += self.damping * qd_ref


VELOCITY_STAGE = int(mujoco.mjtStage.mjSTAGE_VEL)
"""``mj_inverseSkip`` skips the position and velocity stages ``mj_step1`` computed."""
