"""The world a compiled task runs against, by its ``plant:``: the thesis' kinematic
simulator or MuJoCo (``forcectl.world``), each with the scene and the torque sensors the
task file declares."""

from __future__ import annotations

from collections.abc import Callable

from forcectl.model.dynamics import RobotDynamics
from forcectl.spec.plant import MujocoPlant, plant_kind
from forcectl.stack import CompiledTask
from forcectl.world.kinematic.scene import Scene
from forcectl.world.kinematic.torques import JointTorqueSensor
from forcectl.world.kinematic.world import KinematicWorld
from forcectl.world.seam import World


def torque_sensors(task: CompiledTask) -> JointTorqueSensor | None:
    """The joint torque sensors the task's sensing simulates (``sensing: observer``: its
    true friction, noise and bias), or None."""
    if not task.sensing.needs_torques:
        return None
    return JointTorqueSensor.simulating(task.sensing, RobotDynamics(task.model))


def kinematic_world(task: CompiledTask) -> KinematicWorld:
    """The thesis' simulator of a compiled task: its robot, surface, start posture, the
    scene its task file declares (the contact, the disturbances the controller does not
    know) and its torque sensors."""
    arm = task.task.spec.task_arm
    scene = Scene.of(task.task.spec)
    return KinematicWorld(
        task.model, task.surface, scene, task.q0, task.Ts, arm, torque_sensors(task)
    )


def mujoco_world(task: CompiledTask) -> World:
    """The MuJoCo plant of a compiled task (``plant: mujoco``): the engine's model of its
    robot and of the true surface (its orientation error; its height, waviness, moved
    under the tool), its torque sensors, from its start posture at rest."""
    from forcectl.world.mujoco.world import (  # imports MuJoCo
        MujocoWorld,
        plant_model,
        true_surface_rotation,
    )

    spec = task.task.spec
    assert isinstance(spec.plant, MujocoPlant)
    scene = Scene.of(spec)
    surface, options = spec.scene.surface, spec.plant.mujoco
    plant = plant_model(task.model, surface, spec.task_arm, options, true_surface_rotation(scene))
    names = tuple(task.model.names)
    return MujocoWorld(
        plant, task.q0, task.Ts, names, options, torque_sensors(task), scene.disturbances
    )


WORLDS: dict[str, Callable[[CompiledTask], World]] = {
    "kinematic": kinematic_world,
    "mujoco": mujoco_world,
}
"""The world of each ``plant:`` kind."""


def world_of(task: CompiledTask) -> World:
    """The world a task's ``plant:`` names."""
    return WORLDS[plant_kind(task.task.spec.plant)](task)
