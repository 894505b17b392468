"""The drive ``ideal``: the engine's robot follows the command as the thesis' ideal robot
does, and only the contact is physical.

Each cycle the command is integrated exactly into a reference (2.2–2.3: q, q̇ at the
cycle's end). The engine then takes the cycle's ``n`` steps, each with the joint
torques of inverse dynamics (``mj_inverse``: M q̈ + c − Jᵀf(q̈), the contact's force
included, computed between ``mj_step1`` and ``mj_step2`` so that M, the bias forces and
the contact are the current state's) for a desired acceleration, which MuJoCo then
realises. The desired accelerations are the command's, changed by the least amount that
lands the engine's semi-implicit Euler steps on the reference's q and q̇ at the cycle's
end: held constant, they would leave q ahead by ½ q̈ dt per step (Euler's q advances with
the step's final velocity). Planned from the engine's state at the cycle's start, this
also removes whatever the last cycle left (a deadbeat correction, no gains): at every
cycle boundary the engine's joint state is the kinematic plant's, to rounding.
"""

from __future__ import annotations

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


class IdealDrive:
    """Inverse dynamics of the desired acceleration at each engine step (see the module)."""

    def __init__(
        self, model: mujoco.MjModel, data: mujoco.MjData, qpos: Vector, dof: Vector, n: int
    ) -> None:
        if sorted(dof) != list(range(model.nv)):
            raise ValueError("IdealDrive: the robot's joints must be every dof of the engine")
        self.model = model
        self.data = data
        self.qpos = qpos
        """Each robot-file joint's ``qpos`` address in the engine."""
        self.dof = dof
        """Each robot-file joint's dof (``qvel``) address."""
        self.n = n
        """Engine steps per cycle."""
        self.dt = float(model.opt.timestep)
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
        # the engine's arrays, views of its memory (read once: each read is a call)
        self._q, self._v, self._qacc = data.qpos, data.qvel, data.qacc
        self._applied, self._inverse = data.qfrc_applied, data.qfrc_inverse
        self._engine_order = np.empty((n, model.nv))
        """The cycle's accelerations, a row a step, in the engine's dof order."""

    def cycle(self, q_end: Vector, qd_end: Vector, qdd: Vector) -> None:
        """The cycle's ``n`` engine steps toward the reference's end state (``q_end``,
        ``qd_end``) under its commanded acceleration ``qdd`` (robot-file order). The
        engine's data must hold its current state's forward dynamics (``mj_forward``):
        they are its first step's ``mj_step1``. On return they hold the new state's."""
        m, d, x = self.model, self.data, self._x
        np.subtract(q_end, self._q[self.qpos], out=x[0])
        x[1] = qd_end
        x[2] = self._v[self.dof]
        x[3] = qdd
        self._engine_order[:, self.dof] = self._gains @ x
        step1, inverse, step2 = mujoco.mj_step1, mujoco.mj_inverseSkip, mujoco.mj_step2
        for k in range(self.n):
            if k:
                step1(m, d)
            np.copyto(self._qacc, self._engine_order[k])
            inverse(m, d, VELOCITY_STAGE, 1)
            np.copyto(self._applied, self._inverse)
            step2(m, d)
        mujoco.mj_forward(m, d)


VELOCITY_STAGE = int(mujoco.mjtStage.mjSTAGE_VEL)
"""``mj_inverseSkip`` skips the position and velocity stages ``mj_step1`` computed."""
