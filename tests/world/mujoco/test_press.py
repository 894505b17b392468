"""A static press: the tool held at a commanded penetration feels K_amb × penetration (5.6).

The surface is placed from the posture's own tool pose (its normal along the tool's z
axis, its face ``depth`` before the tool point), the robot held there at rest by the drive;
after 0.1 s the engine's contact force is compared with the thesis' spring. Both
anchorings: fixed in the world (Panda: only the tool's body moves in the contact) and
carried by the other arm (Baxter: the contact's inverse weight sums both arms' bodies).
"""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.spec.plant import MujocoOptions
from forcectl.world.mujoco.world import MujocoWorld, plant_model
from forcectl.world.seam import Command
from tests.locations import TASKS
from tests.world.pressing import CASES, pressing


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize("stiffness", [500.0, 1000.0, 5000.0])
def test_a_held_penetration_gives_the_spring_force(robot: str, stiffness: float):
    depth = 0.003
    task = load(TASKS / f"{CASES[robot]}.yaml")
    surface = pressing(CASES[robot], stiffness, depth)
    arm = task.task.spec.task_arm
    q = task.phases[0].joint_target
    world = MujocoWorld(
        plant_model(task.model, surface, arm, MujocoOptions()),
        q,
        task.Ts,
        tuple(task.model.names),
    )
    assert world.readout.tool_in_surface()[0] == pytest.approx(depth, abs=1e-12)
    still = Command(np.arange(task.model.n), np.zeros(task.model.n))
    for _ in range(25):
        world.apply(still)
    seen = world.observe()
    assert seen.contact is not None and seen.truth is not None
    expected = stiffness * depth  # (5.6)
    assert seen.contact.force == pytest.approx(expected, rel=0.01)
    assert seen.truth.contact.force == seen.contact.force
    np.testing.assert_allclose(seen.contact.normal, world.readout.normal())
    # held: the drive keeps the robot where it was put, the contact's reaction included
    np.testing.assert_allclose(world.engine_state().q, q, atol=1e-12)


@pytest.mark.parametrize("impedance", [0.01, 0.05])
def test_the_contact_damper_adds_its_force_to_the_spring(impedance: float):
    """``contact_damping`` B: pressing in at ṗ = 1 cm/s, the contact's force is
    K_amb p + B ṗ (inverse dynamics at q̈ = 0, so no apparent mass acts)."""
    import mujoco

    task = load(TASKS / "wipe_circle_panda.yaml")
    q, model = task.phases[0].joint_target, task.model
    surface = pressing("wipe_circle_panda", 1000.0, 0.003)
    options = MujocoOptions(contact_damping=50.0, impedance=impedance)
    world = MujocoWorld(plant_model(model, surface, "arm", options), q, task.Ts, tuple(model.names))
    model.update(q, np.zeros(model.n))
    qd = np.linalg.pinv(model.tool_jacobian("arm")[:3]) @ (0.01 * world.readout.normal())
    m, d = world.plant.model, world.data
    d.qvel[world.plant.dof] = qd
    mujoco.mj_forward(m, d)
    d.qacc[:] = 0.0
    mujoco.mj_inverse(m, d)
    assert world.readout.contact().force == pytest.approx(1000.0 * 0.003 + 50.0 * 0.01, rel=1e-6)
