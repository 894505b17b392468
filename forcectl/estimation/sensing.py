"""The force the controller sees: the true contact force, or its sensorless estimate.

``ideal``: the measured normal force is the tool's force sensor's (the world's
``Observation.contact``; in the kinematic simulator, the contact model's).

``observer`` (ch. 6, 7.2–7.3): the joint torques a torque-sensing arm reports (the world's
``Observation.torques``: simulated by ``forcectl.world.kinematic.torques`` with the "true"
friction, noise and bias, or a real robot's) go
through the momentum observer (6.6), which turns them into residuals ``r ≈ τ_ext``; the
residuals are conditioned (deadzone 6.14–6.16); the task arm's residuals give the tool wrench by the
damped ``pinv(Jᵀ)`` of (6.10); its force, in the surface frame, pressing into the surface,
is the measurement, optionally corrected (7.16–7.20) and low-pass filtered with the
first-order filter of (8.8). The thesis filters only the force its dynamic velocity limit
uses; here the filtered value is what every force constraint and ``until: contact`` see,
so λ puts a lag of about ``Ts/λ`` inside the force loop. The true force stays in the log.

Timing: the torque read at the start of cycle k reflects the acceleration applied over
the cycle just ended (the previous command), as a real sensor's reading does.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Protocol

import numpy as np

from forcectl.errors import SpecError
from forcectl.estimation.conditioning import (
    apply_component_deadzones,
    apply_weighted_deadzone,
    external_wrench,
    weighted_deadzone,
)
from forcectl.estimation.friction import FrictionModel, load_friction
from forcectl.estimation.observer import MomentumObserver
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.frames import FramePose
from forcectl.model.kinematics import Kinematics
from forcectl.model.robot import RobotModel
from forcectl.model.vectors import cross
from forcectl.spec.sensing import CorrectionSpec, SensingSpec
from forcectl.types import Vector

if TYPE_CHECKING:
    from forcectl.world.seam import Observation


@dataclass(frozen=True)
class ForceReading:
    """One cycle's measurement, in the surface frame (x: the normal, into the surface)."""

    normal: float
    """The normal force pressing into the surface [N], what the force constraints use."""
    tangential: Vector | None = None
    """The estimated (y, z) components [N]; ``None`` when measured ideally."""
    torques: Vector | None = None
    """The measured joint torques [N·m], robot-file order; ``None`` when not simulated."""


class ForceSensing(Protocol):
    def read(self, kin: Kinematics, seen: Observation, surface: FramePose) -> ForceReading:
        """This cycle's force from the world's observation ``seen``: its force sensor
        (ideal sensing) or its measured joint torques (observer), with the cycle's
        kinematics and the nominal surface frame."""
        ...


class IdealSensing:
    """The force sensor's reading, as is."""

    def read(self, kin: Kinematics, seen: Observation, surface: FramePose) -> ForceReading:
        if seen.contact is None:
            raise ValueError("ideal sensing needs a force sensor: the world reports none")
        return ForceReading(seen.contact.force)


def correct_onto_normal(f: Vector, correction: CorrectionSpec) -> Vector:
    """(7.16–7.20): rotate ``f_old = [f_x, α_y f_x, α_z f_x]`` onto the normal (Rodrigues,
    7.19) for the corrected ``f_x``, and take the offsets out of the tangential parts."""
    fx = float(f[0])
    f_old = np.array([fx, correction.alpha_y * fx, correction.alpha_z * fx])  # (7.18)
    x = np.array([1.0, 0.0, 0.0]) * (1.0 if fx >= 0 else -1.0)
    axis = cross(f_old, x)
    s, c = math.hypot(*axis.tolist()), float(f_old @ x)
    if s > 0:
        w = axis / s
        theta = math.atan2(s, c)
        # (7.19) with the rotation taking f_old onto x (the sign convention of the thesis'
        # −sin θ (ω × f) is that of a rotation by −θ about −ω, the same rotation)
        f_new = (
            math.cos(theta) * f_old
            + math.sin(theta) * cross(w, f_old)
            + (1 - math.cos(theta)) * float(w @ f_old) * w
        )
    else:
        f_new = f_old
    return np.array(
        [f_new[0], f[1] - correction.alpha_y * fx, f[2] - correction.alpha_z * fx]
    )  # (7.20)


class ObserverSensing:
    """Measured joint torques -> momentum observer -> conditioned residual -> tool force (ch. 6)."""

    def __init__(
        self,
        dynamics: RobotDynamics,
        arm: str,
        Ts: float,
        spec: SensingSpec,
        assumed_friction: FrictionModel,
        two_sigma: Vector | None,
    ) -> None:
        model = dynamics.robot
        self.arm = arm
        self.spec = spec
        self.observer = MomentumObserver(dynamics, Ts, assumed_friction, spec.observer_gain)
        self.columns = np.array(model.arms[arm].joint_indices)
        # conditioning on the task arm's joints only: the other arm carries no contact
        # torque, and its noise would widen the weighted norm (6.15)
        self.tau_max_arm = dynamics.effort_max[self.columns]
        self.two_sigma = None if two_sigma is None else two_sigma[self.columns]
        self.deadzone_w = weighted_deadzone(self.two_sigma) if self.two_sigma is not None else 0.0
        self._filtered: float | None = None

    def _condition(self, r: Vector) -> Vector:
        """The task arm's residuals, with the deadzone the task asks for."""
        if self.two_sigma is None or self.spec.deadzone == "none":
            return r
        if self.spec.deadzone == "component":
            return apply_component_deadzones(r, self.tau_max_arm, self.two_sigma)  # (6.14)
        return apply_weighted_deadzone(r, self.tau_max_arm, self.deadzone_w)  # (6.15–6.16)

    def read(self, kin: Kinematics, seen: Observation, surface: FramePose) -> ForceReading:
        torques = seen.torques
        if torques is None:
            raise ValueError("ObserverSensing needs the measured joint torques")
        J = kin.arm(self.arm).J
        cols = self.columns
        r = self._condition(self.observer.update(kin.q, kin.qd, torques)[cols])
        f_tool = external_wrench(J[:, cols], r)  # (6.10), damped near singularities
        f = -(surface.rotation.T @ f_tool[:3])  # the tool on the surface, surface frame
        if self.spec.correction is not None:
            f = correct_onto_normal(f, self.spec.correction)
        fn = float(f[0])
        lam = self.spec.filter
        if lam is not None:
            self._filtered = fn if self._filtered is None else (1 - lam) * self._filtered + lam * fn
            fn = self._filtered  # (8.8)
        return ForceReading(fn, f[1:3].copy(), torques)


def _load(path: Path, key: str, model: RobotModel, arm: str) -> FrictionModel:
    """A friction file whose joints are the robot's, covering the task arm."""
    try:
        friction = load_friction(path)
    except SpecError as exc:
        raise SpecError(str(exc), ("sensing", key)) from None
    unknown = [n for n in friction.joints if n not in model.names]
    arm_joints = [model.names[i] for i in model.arms[arm].joint_indices]
    missing = [n for n in arm_joints if n not in friction.joints]
    if unknown or missing:
        problem = (
            f"names joints the robot does not have: {unknown}"
            if unknown
            else (f"lacks the task arm's joints {missing}")
        )
        raise SpecError(f"{path}: the friction file {problem}", ("sensing", key))
    return friction


def _friction_path(spec_path: str | None, default: Path, task_dir: Path) -> Path:
    return (task_dir / spec_path).resolve() if spec_path is not None else default


@dataclass(frozen=True)
class SensingSetup:
    """A task's sensing, with its friction files read and checked once, at compile time.

    ``start`` makes the stateful pieces of one run (observer, filter) afresh, so a compiled
    task can be run several times.
    """

    spec: SensingSpec
    true_friction: FrictionModel | None = None
    """The simulator's joint friction (observer mode)."""
    assumed_friction: FrictionModel | None = None
    """The friction the observer assumes (observer mode)."""
    two_sigma: Vector | None = None
    """Per joint of the whole robot, for the deadzone (6.13–6.16)."""

    @property
    def needs_torques(self) -> bool:
        return self.spec.mode == "observer"

    def start(self, dynamics: RobotDynamics | None, arm: str, Ts: float) -> ForceSensing:
        """Fresh sensing for one run (``dynamics`` is needed in observer mode)."""
        if self.spec.mode == "ideal":
            return IdealSensing()
        assert dynamics is not None and self.assumed_friction is not None
        return ObserverSensing(dynamics, arm, Ts, self.spec, self.assumed_friction, self.two_sigma)


def load_sensing(
    spec: SensingSpec, model: RobotModel, arm: str, task_dir: Path, robot_path: Path
) -> SensingSetup:
    """The sensing a task asks for; friction files are read here (``SpecError`` if bad)."""
    if spec.mode == "ideal":
        return SensingSetup(spec)
    default = robot_path.parent / f"{model.name}_friction.yaml"
    true_path = _friction_path(spec.true_friction, default, task_dir)
    if not true_path.is_file():
        raise SpecError(
            f"sensing: observer needs the true friction file {true_path} (set true_friction)",
            ("sensing", "true_friction"),
        )
    true_friction = _load(true_path, "true_friction", model, arm)
    assumed_path = _friction_path(spec.friction, true_path, task_dir)
    if not assumed_path.is_file():
        raise SpecError(f"no friction file {assumed_path}", ("sensing", "friction"))
    assumed = _load(assumed_path, "friction", model, arm)
    two_sigma: Vector | None
    if spec.two_sigma is not None:
        if np.size(spec.two_sigma) not in (1, model.n):
            raise SpecError(
                f"two_sigma has {np.size(spec.two_sigma)} values; the robot has {model.n} joints",
                ("sensing", "two_sigma"),
            )
        two_sigma = np.broadcast_to(np.asarray(spec.two_sigma, dtype=float), (model.n,)).copy()
    elif assumed.two_sigma is not None:
        two_sigma = assumed.for_joints(model.names).two_sigma
    else:
        two_sigma = None
    return SensingSetup(spec, true_friction, assumed, two_sigma)
