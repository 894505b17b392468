"""A tool with mass on the MuJoCo plant (``tool_mass``): a body of its own behind a wrist
force sensor; the measured force is the sensor's, compensated for the tool's weight and
inertia. Checked against the contact's own force (``mj_contactForce``, the truth) and
against Newton on the tool: the raw sensor carries m (a − g), which the test computes from
the task's gravity, not from the readout's code."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.spec.plant import MujocoOptions
from forcectl.world.mujoco.world import MujocoWorld, plant_model
from forcectl.world.seam import Command
from tests.locations import TASKS
from tests.world.pressing import CASES, pressing

MASS = 0.5


def tool_world(robot: str, pressed: bool, drive: str = "ideal"):
    name = CASES[robot]
    task = load(TASKS / f"{name}.yaml")
    spec = task.task.spec
    surface = pressing(name, 1000.0, 0.003) if pressed else spec.scene.surface
    options = MujocoOptions(tool_mass=MASS, drive=drive)
    plant = plant_model(task.model, surface, spec.task_arm, options)
    q0 = task.phases[0].joint_target
    return MujocoWorld(plant, q0, task.Ts, tuple(task.model.names), options), task


def raw_on_normal(world: MujocoWorld) -> float:
    """The raw sensor (the arm's force on the tool) along the normal, in the world."""
    p, d = world.plant, world.data
    R = d.site_xmat[p.tool_sites[p.task_arm]].reshape(3, 3)
    return float((R @ d.sensordata[p.force_sensor : p.force_sensor + 3]) @ world.readout.normal())


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize("drive", ["ideal", "servo"])
def test_held_in_a_press_the_sensor_reads_the_contact_not_the_weight(robot: str, drive: str):
    world, task = tool_world(robot, pressed=True, drive=drive)
    still = Command(np.arange(task.model.n), np.zeros(task.model.n))
    for _ in range(250):
        world.apply(still)
    seen = world.observe()
    f = seen.truth.contact.force
    assert f > 2.0  # pressed
    assert seen.contact is not seen.truth.contact  # a sensor's reading, not the truth
    assert seen.contact.force == pytest.approx(f, abs=1e-5)
    # at rest the arm holds the tool against the contact and its weight:
    # F_arm = −F_c − m g, F_c = −f n  =>  F_arm · n = f − m g · n
    weight_on_normal = MASS * task.model.model.gravity.linear @ world.readout.normal()
    if robot == "panda":  # its plate faces up: the weight is along the normal
        assert abs(weight_on_normal) == pytest.approx(MASS * 9.81, rel=1e-3)
    assert raw_on_normal(world) == pytest.approx(f - weight_on_normal, abs=1e-4)


@pytest.mark.parametrize("robot", sorted(CASES))
def test_in_free_motion_the_compensated_sensor_reads_no_force(robot: str):
    """Accelerating the tool out of contact: the raw sensor carries m (a − g), which
    changes with the motion; the compensated reading stays 0 (to the sensor's µN)."""
    world, task = tool_world(robot, pressed=False)
    n = task.model.n
    raws = []
    for k in range(100):
        qdd = 0.5 * np.sin(2 * np.pi * k * task.Ts + np.arange(n))
        world.apply(Command(np.arange(n), qdd))
        seen = world.observe()
        assert seen.truth.contact.force == 0.0
        assert abs(seen.contact.force) <= 1e-6
        raws.append(raw_on_normal(world))
    assert np.ptp(raws) > 1e-3  # the tool's inertia shows in the raw sensor
