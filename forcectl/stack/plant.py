"""The checks of a task's ``plant:`` that need more than its own fields: the engine is
installed, the task asks nothing of it that it cannot do yet, and the robot builds in it.
Each failure is a ``SpecError`` naming the file, line and field, before anything runs."""

from __future__ import annotations

from forcectl.errors import SpecError
from forcectl.model.robot import RobotModel
from forcectl.spec.load import LoadedTask
from forcectl.spec.plant import MujocoPlant
from forcectl.world import mujoco as mujoco_plant
from forcectl.world.disturbances import DISTURBANCES

ON_MUJOCO = ("orientation_error", "waviness", "soft_patch")
"""The scene disturbances the MuJoCo plant builds: a fixed rotation of its surface, a
height over it and a stiffness along it (``forcectl.world.mujoco.surface``); a new one is
refused until it is."""


def check_plant(task: LoadedTask, model: RobotModel) -> None:
    """A MuJoCo plant's task: MuJoCo installed, no scene disturbance but those it builds
    (``ON_MUJOCO``: every shipped one), and a robot the engine can build."""
    plant = task.spec.plant
    if not isinstance(plant, MujocoPlant):
        return
    if not mujoco_plant.available():
        raise task.error(
            ("plant",), f"the MuJoCo plant needs MuJoCo, not installed: {mujoco_plant.INSTALL}"
        )
    for key in DISTURBANCES:
        if key not in ON_MUJOCO and getattr(task.spec.scene, key, None) is not None:
            raise task.error(
                ("scene", key),
                f"{key} is not built on the MuJoCo plant yet: remove it, or use plant: kinematic",
            )
    from forcectl.world.mujoco.world import plant_model  # imports MuJoCo: only here

    try:
        plant_model(model, task.spec.scene.surface, task.spec.task_arm, plant.mujoco)
    except SpecError as exc:
        raise task.robot_error(("urdf",), str(exc)) from None
