"""Tasks of the arm that holds the surface, when it is in the problem.

``hold`` keeps the surface frame at its pose of the phase's start; ``present`` moves it
along a declared motion, a tilt ``θ(t) = θ0 r(t) sin(2π t / T)`` about one axis of the
frame (through its origin), whose amplitude ramps in over the first half period
(``r`` the quintic smoothstep), so that the surface starts at rest: a step in its
velocity would ask both arms for more acceleration than their limits give.

Both are six rows on the frame's classical acceleration, like the CLIK's (4.52–4.56),
in world axes:

    J_s q̈ = a_des − J̇_s q̇,   a_des = a_ff + kd (v_des − v) + kp e,

with ``e`` the position error and, for the orientation, ``log(R_des Rᵀ)`` (world axes). They
can sit at any level: above the wipe, the surface does what it is told and the wipe adapts;
below, the wipe wins when both cannot be met.
"""

from __future__ import annotations

import abc
import math
from typing import Literal

import numpy as np
import pinocchio as pin
from pydantic import Field

from forcectl.constraints.base import (
    Constraint,
    ConstraintSpec,
    CycleContext,
    Needs,
    RowBlock,
    SurfaceMotion,
    register,
)
from forcectl.spec.base import Positive
from forcectl.types import Matrix, Vector

_AXES = {"x": 0, "y": 1, "z": 2}


class _SurfaceTaskSpec(ConstraintSpec):
    """The gains of a task on the surface frame's pose (as the CLIK's)."""

    kp: Positive = 50.0
    """Position/orientation gain [1/s²]."""
    kd: Positive = 50.0
    """Velocity gain [1/s]."""


class _SurfaceTask(Constraint):
    """Six rows that make the surface frame follow a pose: ``J_s q̈ = a_des − J̇_s q̇``
    (as 4.55–4.56); a subclass says which pose (``target``)."""

    needs = frozenset({Needs.SURFACE})

    def __init__(self, kp: float = 50.0, kd: float = 50.0) -> None:
        self.kp, self.kd = kp, kd

    @abc.abstractmethod
    def target(self, s: SurfaceMotion) -> tuple[Matrix, Vector, Vector]:
        """``(R_des, v_des, a_ff)`` now: the frame's rotation (its position stays that of
        the phase's start), its velocity ``[v; ω]`` and feed-forward acceleration (6 each)."""

    def row_count(self, ctx: CycleContext) -> int:
        return 6

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        s = ctx.surface
        assert s is not None
        R_des, v_des, a_ff = self.target(s)
        error = np.concatenate([s.start.position - s.position, pin.log3(R_des @ s.rotation.T)])
        a_des = a_ff + self.kd * (v_des - s.velocity) + self.kp * error
        out.equal(s.J, a_des - s.bias)


class HoldSpec(_SurfaceTaskSpec):
    """Keep the surface frame at its pose of the phase's start (6 rows)."""

    type: Literal["hold"] = "hold"


@register
class Hold(_SurfaceTask):
    name = "hold"
    Spec = HoldSpec

    def target(self, s: SurfaceMotion) -> tuple[Matrix, Vector, Vector]:
        zero = np.zeros(6)
        return s.start.rotation, zero, zero


class PresentSpec(_SurfaceTaskSpec):
    """Tilt the surface frame by ``θ0 sin(2π t / period)`` about one of its axes."""

    type: Literal["present"] = "present"
    axis: Literal["x", "y", "z"] = "y"
    """The frame's axis (at the phase's start) the surface tilts about."""
    tilt_deg: float = Field(gt=0.0, lt=90.0)
    """θ0 [deg]: the largest tilt (below 90°)."""
    period: Positive
    """T [s]."""


@register
class Present(_SurfaceTask):
    name = "present"
    Spec = PresentSpec

    def __init__(
        self, axis: str, tilt_deg: float, period: float, kp: float = 50.0, kd: float = 50.0
    ) -> None:
        super().__init__(kp, kd)
        self.axis, self.theta0, self.period = axis, math.radians(tilt_deg), period

    def target(self, s: SurfaceMotion) -> tuple[Matrix, Vector, Vector]:
        theta, theta_d, theta_dd = self.tilt(s.t)
        local = np.zeros(3)
        local[_AXES[self.axis]] = 1.0
        u = s.start.rotation @ local  # the tilt axis, fixed in the world
        R_des = pin.exp3(u * theta) @ s.start.rotation
        zero = np.zeros(3)
        return R_des, np.concatenate([zero, u * theta_d]), np.concatenate([zero, u * theta_dd])

    def tilt(self, t: float) -> tuple[float, float, float]:
        """θ, θ̇, θ̈ at ``t`` [s] since the phase started."""
        w = 2.0 * math.pi / self.period
        ramp_time = 0.5 * self.period
        x = min(t / ramp_time, 1.0)
        r = x**3 * (10.0 - 15.0 * x + 6.0 * x * x)  # C² from rest to 1
        r_d = 30.0 * x * x * (1.0 - x) ** 2 / ramp_time if x < 1.0 else 0.0
        r_dd = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x) / ramp_time**2 if x < 1.0 else 0.0
        sin, cos = math.sin(w * t), math.cos(w * t)
        theta = self.theta0 * r * sin
        theta_d = self.theta0 * (r_d * sin + r * w * cos)
        theta_dd = self.theta0 * (r_dd * sin + 2.0 * r_d * w * cos - r * w * w * sin)
        return theta, theta_d, theta_dd

    def describe(self) -> str:
        return f"present(±{math.degrees(self.theta0):g}° about {self.axis}, {self.period:g} s)"
