"""The scene's waviness on the MuJoCo plant: the engine's contact presses on the true
surface's height under the tool, f = K_amb (x_rel + Δ) along the plate's normal (5.25),
with Δ = A cos(k θ) sin θ about the wave centre (5.24), computed here from the tool's
place on the plate, not by the disturbance's code."""

from __future__ import annotations

import math

import numpy as np
import pytest

from forcectl.api import load
from forcectl.spec.plant import MujocoOptions
from forcectl.world.kinematic.scene import Scene
from forcectl.world.mujoco.world import MujocoWorld, plant_model
from forcectl.world.seam import Command
from tests.locations import TASKS
from tests.world.pressing import CASES, pressing

DEPTH, K_AMB, A = 0.003, 1000.0, 0.001


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize(("k", "center"), [(2, (0.0, -0.02)), (4, (0.0, -0.02)), (3, (0.01, 0.01))])
def test_a_held_press_on_a_wavy_surface_gives_the_spring_on_its_height(robot, k, center):
    name = CASES[robot]
    wavy = f"scene.waviness={{amplitude: {A}, k: {k}, center: [{center[0]}, {center[1]}]}}"
    task = load(TASKS / f"{name}.yaml", [wavy])
    spec = task.task.spec
    heights = Scene.of(spec).disturbances
    surface = pressing(name, K_AMB, DEPTH)
    q0 = task.phases[0].joint_target
    options = MujocoOptions()
    plant = plant_model(task.model, surface, spec.task_arm, options)
    names = tuple(task.model.names)
    world = MujocoWorld(plant, q0, task.Ts, names, options, disturbances=heights)
    still = Command(np.arange(task.model.n), np.zeros(task.model.n))
    for _ in range(25):
        world.apply(still)
    seen = world.observe()
    # the tool's place on the plate (y, z), read from the engine; Δ from (5.24) here
    _, y, z = world.readout.tool_in_surface()
    dy, dz = y - center[0], z - center[1]
    delta = A * math.cos(k * math.atan2(dz, dy)) * dz / math.hypot(dy, dz)
    assert abs(delta) > 0.3 * A  # the check below sees the height
    assert seen.truth.surface_height == pytest.approx(delta, abs=1e-12)
    assert seen.contact.force == pytest.approx(K_AMB * (DEPTH + delta), rel=0.01)
    assert seen.truth.penetration == pytest.approx(DEPTH + delta, abs=1e-9)
