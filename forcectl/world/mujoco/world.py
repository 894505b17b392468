"""MuJoCo behind the seam (``forcectl.world.seam``): ``plant: mujoco``.

Each cycle ``apply`` integrates the command exactly into a reference (2.2–2.3, the
kinematic plant's ``Plant``) and the drive takes the engine's steps toward it (``drive``:
``ideal``, inverse dynamics; ``computed_torque``; ``servo``); ``observe`` reads the
engine: the tool's contact force along the surface normal, the contact's own
(``readout``), which is the truth and, for a massless tool, the measured force (an ideal
force sensor; a tool with mass has a wrist sensor, compensated for its load), with the
tool's penetration and the engine's joints' error to the reference; the joint
state it reports is the reference's (the seam: the controller acts from what it
commanded; with ``ideal`` the engine's state is the reference's to rounding). The
joint torque sensors a task's ``sensing: observer`` simulates read the motors' torques,
the joints' true friction acting on the engine (``drive``), with their noise and bias.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import mujoco
import numpy as np

from forcectl.model.frames import FramePose
from forcectl.model.robot import RobotModel
from forcectl.spec.plant import MujocoOptions
from forcectl.spec.scene import SurfaceSpec
from forcectl.types import Matrix, Vector
from forcectl.world.disturbances import Disturbance
from forcectl.world.kinematic.plant import Plant
from forcectl.world.kinematic.scene import Scene
from forcectl.world.kinematic.torques import JointTorqueSensor
from forcectl.world.mujoco.contact import ContactSpring
from forcectl.world.mujoco.drive import (
    ComputedTorqueDrive,
    EngineSteps,
    IdealDrive,
    InnerLoop,
    ServoDrive,
)
from forcectl.world.mujoco.model import ModelOptions, PlantModel, build_model
from forcectl.world.mujoco.readout import ContactReadout
from forcectl.world.mujoco.surface import TrueSurface
from forcectl.world.seam import Command, JointState, Observation, Truth, WorldFault


def quiet_engine_log() -> None:
    """MuJoCo's own warnings neither printed nor appended to ``MUJOCO_LOG.TXT`` in the
    current folder (a process-wide setting): a diverged simulation is the world's
    ``WorldFault``, one line."""
    config = mujoco.MjLogConfig.get()
    config.logto_console = False
    config.logto_file = False
    config.set()


def steps_per_cycle(Ts: float, timestep: float) -> int:
    """How many engine steps of ``timestep`` make the cycle ``Ts`` [s]: a whole number, 2
    at least (the task file's validation says so to the user)."""
    n = round(Ts / timestep)
    if n < 2 or abs(n * timestep - Ts) > 1e-9 * Ts:
        raise ValueError(
            f"steps_per_cycle: the timestep {timestep:g} s does not divide the cycle "
            f"{Ts:g} s into 2 steps or more"
        )
    return n


def true_surface_rotation(scene: Scene) -> Matrix | None:
    """The rotation the scene's disturbances give the surface in its own frame (None:
    none). The engine's surface is fixed in its body: a disturbance on it must be a fixed
    rotation about the surface's origin (``orientation_error``); the compiler refuses the
    others (``forcectl.stack.plant``)."""
    if not scene.disturbances:
        return None
    pose = FramePose(np.zeros(3), np.eye(3))
    for disturbance in scene.disturbances:
        pose = disturbance.surface_pose(pose, 0.0)
    return pose.rotation


def plant_model(
    robot: RobotModel,
    surface: SurfaceSpec,
    task_arm: str,
    options: MujocoOptions,
    surface_rotation: Matrix | None = None,
) -> PlantModel:
    """The engine's model of a task's robot and surface, from its ``plant.mujoco`` options
    and the scene's contact stiffness K_amb (5.6); ``surface_rotation``: the true surface
    turned in its own frame (``true_surface_rotation``)."""
    spring = ContactSpring(surface.stiffness, options.impedance, options.contact_damping)
    rotation = None if surface_rotation is None else tuple(map(tuple, surface_rotation))
    model_options = ModelOptions(
        options.armature,
        options.timestep,
        options.tool_radius,
        tool_mass=options.tool_mass,
        gravity_compensation=options.drive == "servo",
        surface_rotation=rotation,
    )
    return build_model(robot, surface, task_arm, spring, model_options)


def make_drive(
    options: MujocoOptions, plant: PlantModel, data: mujoco.MjData, n: int
) -> IdealDrive | ComputedTorqueDrive | ServoDrive:
    """The task's drive (``plant.mujoco.drive``) on one engine's data, which holds the
    start posture's forward dynamics."""
    if options.drive == "ideal":
        return IdealDrive(plant.model, data, plant.qpos, plant.dof, n)
    loop = InnerLoop.of(options.bandwidth, options.damping_ratio)
    kind = ComputedTorqueDrive if options.drive == "computed_torque" else ServoDrive
    return kind(plant.model, data, plant.qpos, plant.dof, n, loop)


class MujocoWorld:
    """One run's engine, from the start posture ``q0`` [rad] (robot-file order) at rest."""

    def __init__(
        self,
        plant: PlantModel,
        q0: Vector,
        Ts: float,
        joint_names: tuple[str, ...],
        options: MujocoOptions | None = None,
        torque_sensor: JointTorqueSensor | None = None,
        disturbances: tuple[Disturbance, ...] = (),
    ) -> None:
        self.Ts = Ts
        self.joint_names = joint_names
        # the world's own copy: its drive and surface write into the model (the servo's
        # joint damping, the moving face), which must not reach another world on it
        plant = dataclasses.replace(plant, model=copy.deepcopy(plant.model))
        self.plant = plant
        model = plant.model
        quiet_engine_log()
        self.data = mujoco.MjData(model)
        self.data.qpos[plant.qpos] = q0
        mujoco.mj_forward(model, self.data)
        self.reference = Plant(q0, Ts)
        """The command integrated exactly (2.2–2.3): what the drive follows."""
        self._start = JointState(self.reference.q.copy(), self.reference.qd.copy())
        """The reference's state at the cycle's start (the feedback drives' reference)."""
        n = steps_per_cycle(Ts, float(model.opt.timestep))
        self.drive: EngineSteps = make_drive(options or MujocoOptions(), plant, self.data, n)
        self.readout = ContactReadout(plant, self.data)
        self.surface: TrueSurface | None = None
        """The true surface under the tool: the height and the stiffness the scene's
        ``disturbances`` give it (waviness, a soft patch; None: neither)."""
        if any(d.has_height or d.has_stiffness for d in disturbances):
            self.surface = TrueSurface(plant, self.readout, disturbances)
            self.surface.update()
            mujoco.mj_forward(model, self.data)
            self.drive.before_step = self.surface.update
        self.torque_sensor = torque_sensor
        """The joint torque sensors a task's sensing simulates (None: none): they read the
        motors' torques, with the true friction acting on the engine (``drive``)."""
        if torque_sensor is not None:
            self.drive.friction = torque_sensor.friction  # None: frictionless joints
        self._torques: Vector | None = None
        self._torques_at = -1
        self.steps = 0
        self._q, self._v = self.data.qpos, self.data.qvel  # views of the engine's memory

    @property
    def t(self) -> float:
        """The simulated time [s]: the cycles taken times Ts."""
        return self.steps * self.Ts

    def observe(self) -> Observation:
        state = self.joint_state()
        contact = self.readout.contact()
        measured = self.readout.wrist_force() if self.plant.force_sensor is not None else contact
        depth = self._penetration() if self.data.ncon else 0.0
        error = self._q[self.plant.qpos] - state.q
        height = self.surface.height if self.surface is not None else 0.0
        truth = Truth(contact, contact.on_tool, depth, height, error)
        torques = self._torque_reading()
        return Observation(self.steps, state.q, state.qd, measured, torques, truth)

    def _torque_reading(self) -> Vector | None:
        """The sensors' reading of the motors' torques at the cycle's end (the drive's
        ``sample``: its law there, under the command just applied; at rest before the
        first, the torques that hold the start posture), read once a cycle: the same
        sample until the next ``apply``."""
        sensor = self.torque_sensor
        if sensor is None:
            return None
        if self._torques_at != self.steps:
            reference = self.reference
            motor = self.drive.sample(reference, reference.qdd)
            self._torques = sensor.read(motor[self.plant.dof])
            self._torques_at = self.steps
        return self._torques

    def _penetration(self) -> float:
        """The tool point's depth behind the plate's face, on the plate [m] (0 elsewhere)."""
        x = self.readout.tool_in_surface()
        extent = self.plant.extent
        return max(0.0, float(x[0])) if abs(x[1]) <= extent and abs(x[2]) <= extent else 0.0

    def joint_state(self) -> JointState:
        return JointState(self.reference.q.copy(), self.reference.qd.copy())

    def engine_state(self) -> JointState:
        """The engine's own joint state (robot-file order): the robot's true joints."""
        return JointState(self._q[self.plant.qpos], self._v[self.plant.dof])

    def apply(self, command: Command) -> None:
        reference, start = self.reference, self._start
        np.copyto(start.q, reference.q)
        np.copyto(start.qd, reference.qd)
        reference.step(command.joints, command.qdd)
        self.drive.cycle(start, reference, reference.qdd)
        self.steps += 1
        self._check()

    def _check(self) -> None:
        """A state the engine cannot go on from is a ``WorldFault`` naming it: non-finite,
        or one MuJoCo found bad (its warning) and reset, time and all, to the model's
        reference posture; or the tool past the plate's thickness (a tool between the face and
        the back of the box, 2 T deep, touches it: the depth is read only then; to pass
        unseen, a tool would cross the whole box within one cycle)."""
        at = f"at t = {self.t:.3f} s"
        reset = self.data.time < self.t - 0.5 * self.drive.dt
        if reset or not math.isfinite(float(self._q.sum() + self._v.sum())):  # NaN, inf: in the sum
            raise WorldFault(f"the MuJoCo simulation diverged {at}: a non-finite joint state")
        if not self.data.ncon:  # behind the face, the tool's sphere is inside the box: a contact
            return
        x = self.readout.tool_in_surface()
        thickness, extent = self.plant.thickness, self.plant.extent
        if x[0] > thickness and abs(x[1]) <= extent and abs(x[2]) <= extent:
            raise WorldFault(
                f"the MuJoCo simulation went through the surface {at}: the tool is "
                f"{1000 * x[0]:.1f} mm deep, beyond the plate's {1000 * thickness:g} mm"
            )
