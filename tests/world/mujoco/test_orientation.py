"""The scene's ``orientation_error`` on the MuJoCo plant: the engine's surface is the true
one, turned about its own z axis by the angle the controller is not told (ch. 8), fixed
or carried by the holding arm; the normal the world reports and its contact are that
surface's, as the kinematic scene computes them (``Scene.true_contact``)."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.model.euler import rot_z
from forcectl.spec.plant import MujocoOptions
from forcectl.world.kinematic.scene import Scene
from forcectl.world.mujoco.world import MujocoWorld, plant_model, true_surface_rotation
from tests.locations import TASKS
from tests.world.pressing import CASES


@pytest.mark.parametrize("robot", sorted(CASES))
def test_the_engines_surface_is_the_true_one(robot: str):
    task = load(TASKS / f"{CASES[robot]}.yaml", ["scene.orientation_error={z_deg: -10}"])
    spec = task.task.spec
    scene = Scene.of(spec)
    rotation = true_surface_rotation(scene)
    np.testing.assert_allclose(rotation, rot_z(np.radians(-10.0)), atol=1e-15)
    q0 = task.phases[0].joint_target
    options = MujocoOptions()
    plant = plant_model(task.model, spec.scene.surface, spec.task_arm, options, rotation)
    world = MujocoWorld(plant, q0, task.Ts, tuple(task.model.names), options)
    kin = task.model.kinematics(q0, np.zeros(task.model.n))
    nominal = task.surface.pose(kin)
    tool = kin.pose(spec.task_arm)[0]
    true = scene.true_contact(tool, nominal, 0.0)
    np.testing.assert_allclose(world.readout.normal(), true.normal, atol=1e-12)
    tilted = np.degrees(np.arccos(np.clip(nominal.rotation[:, 0] @ true.normal, -1, 1)))
    assert tilted == pytest.approx(10.0, abs=1e-9)  # the normal moved by the error's angle
    # the tool in the true surface: the engine's frame and the kinematic scene's agree
    np.testing.assert_allclose(
        world.readout.tool_in_surface(),
        (
            true.normal @ (tool - nominal.position),
            *((nominal.rotation @ rotation)[:, 1:].T @ (tool - nominal.position)),
        ),
        atol=1e-12,
    )


def test_no_disturbance_leaves_the_nominal_surface():
    task = load(TASKS / "wipe_circle.yaml")
    assert true_surface_rotation(Scene.of(task.task.spec)) is None
