"""A stop's braking: after a fault, Ctrl-C or SIGTERM the robot is brought to rest as
fast as each joint's acceleration limit allows, every step recorded (the path abscissa is
the controller's: it ends with the run)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from forcectl.run.cycle_log import CycleLog
from forcectl.types import Vector
from forcectl.world.seam import Command, World, WorldFault

REST = 1e-9
"""A stop's braking ends once every joint is this slow [rad/s] for ``REST_CYCLES``: a
physics engine's velocity is the command's to rounding, never exactly 0 (the kinematic
plant's reaches 0 within a cycle or two of it, and stops there as before)."""
REST_CYCLES = 5


@dataclass(frozen=True)
class Stopped:
    """How the braking ended: the controller's time then [s], and the world's fault that
    ended it early (None: at rest)."""

    t: float
    fault: WorldFault | None = None


def brake_to_rest(
    world: World, acc_max: Vector, Ts: float, t: float, log: CycleLog, phase: str
) -> Stopped:
    """Every joint to rest (0, or within ``REST``) at q̈ = −q̇/Ts clipped to ``acc_max``
    [rad/s²], from time ``t`` [s], each step's joint state in ``log``; a world that fails
    meanwhile ends it."""
    all_joints = np.arange(len(acc_max))
    joints = world.joint_state()
    quiet = 0  # cycles within REST so far
    for _ in range(100000):
        speed = float(np.max(np.abs(joints.qd)))
        quiet = quiet + 1 if speed <= REST else 0
        if speed <= 0.0 or quiet > REST_CYCLES:
            break
        qdd = np.clip(-joints.qd / Ts, -acc_max, acc_max)
        try:
            world.apply(Command(all_joints, qdd))
        except WorldFault as fault:
            return Stopped(t, fault)
        t += Ts
        joints = world.joint_state()
        log.braking(t, phase, joints.q, joints.qd, qdd)
    return Stopped(t)
