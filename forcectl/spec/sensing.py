"""The task file's ``sensing:``: how the controller knows the contact force, measured or
estimated by the momentum observer from simulated joint torques (ch. 6–7)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from forcectl.spec.base import Fraction, NonNegative, Positive, Strict


class CorrectionSpec(Strict):
    """Rotation of the estimate onto the surface normal (7.16–7.20)."""

    alpha_y: float
    """Tangential offset along y per newton of normal force (7.16); FRIDA's was 0.3774.
    No default: the simulated estimate has no such offset unless the robot has one."""
    alpha_z: float
    """Tangential offset along z per newton of normal force (7.17); FRIDA's was 0.3120."""


class SensingSpec(Strict):
    mode: Literal["ideal", "observer"] = "ideal"
    """``ideal``: the measured force is the true contact force. ``observer``: it is
    estimated from simulated joint torques by the momentum observer (6.6–6.10)."""
    contact_threshold: NonNegative = 0.0
    """Contact is detected when the measured force first exceeds this [N]."""
    true_friction: str | None = None
    """The simulator's joint friction (a friction file, relative to this task file);
    default ``<robot file's folder>/<robot name>_friction.yaml``."""
    friction: str | None = None
    """The friction the observer assumes (e.g. an identified file); default: the true one."""
    torque_noise: NonNegative = 0.0
    """Std of the measured joint torques' noise, as a fraction of each joint's τ_max."""
    torque_bias: float = 0.0
    """Constant bias of the measured joint torques, as a fraction of each joint's τ_max."""
    seed: Annotated[int, Field(ge=0)] = 0
    """Seed of the torque noise."""
    observer_gain: Positive = 50.0
    """K_o [1/s] (7.1)."""
    deadzone: Literal["weighted", "component", "none"] = "weighted"
    """Residual conditioning: one deadzone on the weighted norm, keeping the direction
    (6.15–6.16), one per component (6.14), or none."""
    two_sigma: NonNegative | list[NonNegative] | None = None
    """The 2σ of (6.13), as fractions: one for all joints, or one per joint of the whole
    robot in the robot file's order; default: the observer's friction file's
    ``two_sigma``, else no deadzone. Only the task arm's joints are used."""
    correction: CorrectionSpec | None = None
    """Rotate the estimate onto the surface normal (7.16–7.20)."""
    filter: Fraction | None = None
    """λ of a first-order filter on the estimated force (the filter of 8.8),
    ``f ← (1 − λ) f + λ f_new``: what the force constraints see, lagging by ~Ts/λ."""

    @model_validator(mode="after")
    def _observer_only(self) -> SensingSpec:
        if self.mode == "ideal":
            extra = [
                name
                for name in ("true_friction", "friction", "two_sigma", "correction", "filter")
                if getattr(self, name) is not None
            ] + [name for name in ("torque_noise", "torque_bias") if getattr(self, name) != 0]
            if extra:
                raise ValueError(f"{', '.join(extra)} apply to mode: observer only")
        return self
