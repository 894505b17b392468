"""A soft patch on the MuJoCo plant: before each engine step the contact's ``solref`` is set
to the stiffness under the tool, so that a static press reads K_patch × penetration within
the patch, K_amb × penetration out of it and the linear blend on its rim, the stiffness
expected here from the patch's geometry (radius 2 cm about a centre placed from the tool),
the force within 1 % as the plain press's (``test_press``). The truth's penetration is the
tool's depth, whatever the stiffness."""

from __future__ import annotations

import numpy as np
import pytest

from forcectl.api import load
from forcectl.spec.plant import MujocoOptions
from forcectl.spec.scene import SceneSpec
from forcectl.world.kinematic.scene import Scene
from forcectl.world.mujoco.world import MujocoWorld, plant_model
from forcectl.world.seam import Command
from tests.locations import TASKS
from tests.world.pressing import CASES, TOOL_Z_TO_NORMAL, pressing

K_AMB, K_PATCH, DEPTH = 1000.0, 300.0, 0.003


def pressed_world(name: str, patch: dict | None, **scene: object) -> MujocoWorld:
    """The task's home posture DEPTH into its surface at the surface origin, a scene with
    ``patch`` (and any other disturbance) about it, held still for 0.1 s."""
    task = load(TASKS / f"{name}.yaml")
    surface = pressing(name, K_AMB, DEPTH)
    disturbances = {"soft_patch": patch, **scene} if patch is not None else scene
    spec = SceneSpec.model_validate({"surface": surface, **disturbances})
    options = MujocoOptions()
    world = MujocoWorld(
        plant_model(task.model, surface, task.task.spec.task_arm, options),
        task.phases[0].joint_target,
        task.Ts,
        tuple(task.model.names),
        options,
        disturbances=Scene(spec).disturbances,
    )
    still = Command(np.arange(task.model.n), np.zeros(task.model.n))
    for _ in range(25):
        world.apply(still)
    return world


@pytest.mark.parametrize("robot", sorted(CASES))
@pytest.mark.parametrize(
    ("centre", "edge", "K"),
    [
        ((0.01, 0.0), 0.0, K_PATCH),  # the tool 1 cm from the centre: inside
        ((0.0, -0.012), 0.0, K_PATCH),
        ((0.0, 0.05), 0.0, K_AMB),  # 5 cm away: outside
        ((0.0, -0.022), 0.01, K_AMB + 0.3 * (K_PATCH - K_AMB)),  # 0.3 of the way in
        ((0.019, 0.0), 0.01, K_PATCH + 0.4 * (K_AMB - K_PATCH)),  # 0.4 of the way out
    ],
    ids=["inside", "inside-z", "outside", "rim-0.3", "rim-0.6"],
)
def test_a_static_press_reads_the_local_spring(robot: str, centre, edge: float, K: float):
    patch = {"stiffness": K_PATCH, "center": list(centre), "radius": 0.02, "edge": edge}
    world = pressed_world(CASES[robot], patch)
    seen = world.observe()
    assert seen.contact is not None and seen.truth is not None
    assert seen.contact.force == pytest.approx(K * DEPTH, rel=0.01)  # (5.6) with K there
    assert seen.truth.penetration == pytest.approx(DEPTH, abs=1e-9)  # the tool's depth
    assert world.surface is not None
    assert world.surface.stiffness == pytest.approx(K, rel=1e-6)


@pytest.mark.parametrize("robot", sorted(CASES))
def test_the_patch_scales_the_calibrated_spring(robot: str):
    """The pair's solref[0] is the calibration's −K_amb (1 − d) w times K/K_amb, its damper
    the calibration's; out of the patch the calibration exactly."""
    inside = pressed_world(CASES[robot], {"stiffness": K_PATCH, "center": [0.0, 0.0]})
    outside = pressed_world(CASES[robot], {"stiffness": K_PATCH, "center": [0.1, 0.1]})
    plain = pressed_world(CASES[robot], None)
    calibrated = plain.plant.model.pair_solref[0]
    np.testing.assert_array_equal(outside.plant.model.pair_solref[0], calibrated)
    solref = inside.plant.model.pair_solref[0]
    assert solref[0] == pytest.approx(calibrated[0] * K_PATCH / K_AMB, rel=1e-12)
    assert solref[1] == calibrated[1]
    assert plain.drive.before_step is None  # no disturbance: nothing done per step


def test_a_patch_on_a_wavy_surface_presses_its_stiffness_on_the_height():
    """Both at once: the face moved to Δ (5.25), the spring K_patch: f = K_patch (p + Δ)."""
    world = pressed_world(
        "wipe_circle_panda",
        {"stiffness": K_PATCH, "center": [0.0, 0.0]},
        waviness={"amplitude": 0.001, "k": 2, "center": [0.0, -0.02]},
    )
    seen = world.observe()
    delta = seen.truth.surface_height
    assert abs(delta) > 3e-4  # the height is in the check
    assert seen.contact.force == pytest.approx(K_PATCH * (DEPTH + delta), rel=0.01)
    assert seen.truth.penetration == pytest.approx(DEPTH + delta, abs=1e-9)


def test_the_contact_follows_the_patch_under_a_moving_tool():
    """The tool pressed 3 mm in and moved along the surface's y at 5 mm/s (20 µm a cycle)
    out of a step patch whose rim it starts 0.5 mm from: at every cycle the force is the
    spring of the side of the rim the tool is on, K × the tool's depth (the cycles within
    10 µm of the rim left out: K is set one engine step, 5 µm, behind)."""
    name, centre, radius = "wipe_circle_panda", (-0.0195, 0.0), 0.02
    world = pressed_world(name, {"stiffness": K_PATCH, "center": list(centre), "radius": radius})
    task = load(TASKS / f"{name}.yaml")
    model, arm, joints = task.model, task.task.spec.task_arm, np.arange(task.model.n)
    q = task.phases[0].joint_target
    model.update(q, np.zeros(model.n))
    along_y = model.tool_pose(arm)[1] @ TOOL_Z_TO_NORMAL[:, 1]  # the surface's y, in world
    qd = np.linalg.pinv(model.tool_jacobian(arm)[:3]) @ (0.005 * along_y)
    world.apply(Command(joints, qd / task.Ts))  # to 5 mm/s in a cycle, then coast
    sides = {K_PATCH: 0, K_AMB: 0}
    for _ in range(50):
        world.apply(Command(joints, np.zeros(model.n)))
        seen = world.observe()
        _, y, z = world.readout.tool_in_surface()
        rho = float(np.hypot(y - centre[0], z - centre[1]))
        if abs(rho - radius) < 1e-5:
            continue
        K = K_PATCH if rho <= radius else K_AMB
        assert seen.contact.force == pytest.approx(K * seen.truth.penetration, rel=0.01)
        sides[K] += 1
    assert sides[K_PATCH] >= 20 and sides[K_AMB] >= 20  # both sides of the rim seen
