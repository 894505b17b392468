"""The engine's model against Pinocchio, the controller's model it is generated from.

The reference is Pinocchio's own functions on the reduced model (``updateFramePlacements``,
``crba``, ``rnea`` with q̈ = 0), called here, not forcectl's kinematics; the engine's
values are MuJoCo's (``site_xpos``/``site_xmat``, ``mj_fullM``, ``qfrc_bias``) after
``mj_forward``. Pinocchio has no armature: the engine's mass matrix is M + diag(armature).
"""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin
import pytest

from forcectl.errors import SpecError
from forcectl.model.robot import RobotModel
from forcectl.spec.load import load_robot
from forcectl.spec.scene import SurfaceSpec
from forcectl.world.mujoco.contact import ContactSpring, inverse_weight
from forcectl.world.mujoco.model import ModelOptions, PlantModel, build_model
from tests.locations import ROBOTS

FIXED = SurfaceSpec(pose={"position": [0.5, 0.0, 0.1], "rpy_deg": [0, 90, 0]})
HELD = SurfaceSpec(held_by="right", offset=(0.01, -0.02, 0.03), rpy_deg=(10, -20, 30))
ROBOT_CASES = {"baxter": ("left", HELD), "panda": ("arm", FIXED), "ur5": ("arm", FIXED)}
STATES = 40


def robot(name: str) -> RobotModel:
    path = ROBOTS / f"{name}.yaml"
    spec, _ = load_robot(path)
    return RobotModel(spec, Path(path))


def built(name: str, armature: float) -> tuple[RobotModel, PlantModel]:
    model = robot(name)
    arm, surface = ROBOT_CASES[name]
    options = ModelOptions(armature=armature)
    return model, build_model(model, surface, arm, ContactSpring(1000.0), options)


def states(model: RobotModel, seed: int = 0):
    rng = np.random.default_rng(seed)
    for _ in range(STATES):
        yield rng.uniform(model.lower, model.upper), rng.normal(scale=1.5, size=model.n)


def at(plant: PlantModel, q: np.ndarray, qd: np.ndarray) -> mujoco.MjData:
    data = mujoco.MjData(plant.model)
    data.qpos[plant.qpos] = q
    data.qvel[plant.dof] = qd
    mujoco.mj_forward(plant.model, data)
    return data


@pytest.mark.parametrize("name", sorted(ROBOT_CASES))
@pytest.mark.parametrize("armature", [0.0, 0.1])
def test_tool_pose_mass_matrix_and_bias_forces_are_pinocchios(name: str, armature: float):
    model, plant = built(name, armature)
    pm = model.model
    pd = pm.createData()
    cols = plant.dof  # the engine's dof of each robot-file joint
    worst = np.zeros(4)
    for q, qd in states(model):
        data = at(plant, q, qd)
        qp, vp = model.to_pin(q), model.to_pin(qd)
        pin.framesForwardKinematics(pm, pd, qp)
        for arm_name, arm in model.arms.items():
            site, frame = plant.tool_sites[arm_name], pd.oMf[arm.tool_frame]
            worst[0] = max(worst[0], np.abs(data.site_xpos[site] - frame.translation).max())
            R = data.site_xmat[site].reshape(3, 3)
            worst[1] = max(worst[1], np.abs(R - frame.rotation).max())
        M = np.zeros((plant.model.nv, plant.model.nv))
        mujoco.mj_fullM(plant.model, data, M)
        M_pin = model.from_pin(model.from_pin(pin.crba(pm, pd, qp)).T).T
        expected = M_pin + armature * np.eye(model.n)
        worst[2] = max(worst[2], np.abs(M[np.ix_(cols, cols)] - expected).max())
        bias = model.from_pin(pin.rnea(pm, pd, qp, vp, np.zeros(model.n)))
        worst[3] = max(worst[3], np.abs(data.qfrc_bias[cols] - bias).max())
    assert worst.max() <= 1e-9, f"position, rotation, M, bias: {worst}"


@pytest.mark.parametrize("name", sorted(ROBOT_CASES))
def test_the_joint_limits_are_the_robot_files_in_radians(name: str):
    """Each joint's range in the engine is its position limits in the robot file (as
    Pinocchio reads them), not those numbers taken as degrees (MjSpec's default unit)."""
    model, plant = built(name, 0.1)
    pm = model.model
    ranges = plant.model.jnt_range[[plant.model.dof_jntid[d] for d in plant.dof]]
    expected = np.column_stack(
        [model.from_pin(pm.lowerPositionLimit), model.from_pin(pm.upperPositionLimit)]
    )
    np.testing.assert_allclose(ranges, expected, rtol=1e-12)
    assert plant.model.jnt_limited[plant.model.dof_jntid[plant.dof]].all()


@pytest.mark.parametrize("name", sorted(ROBOT_CASES))
def test_the_surface_box_and_the_tool_tip_stand_where_forcectl_places_them(name: str):
    """The box's frame is the surface frame of ``forcectl.model.surface.Surface`` (x the
    normal, into the surface; its face at x = 0, the box 2 × thickness deep) at every
    posture, fixed or carried by the holding arm; each tool-tip sphere's tip, along the
    tool's z axis, is the tool point."""
    from forcectl.model.surface import Surface

    model, plant = built(name, 0.1)
    _, spec = ROBOT_CASES[name]
    surface = Surface(spec)
    g = plant.surface_geom
    radius = ModelOptions().tool_radius
    for q, qd in states(model, seed=1):
        data = at(plant, q, qd)
        pose = surface.pose(model.kinematics(q, qd))
        R = data.geom_xmat[g].reshape(3, 3)
        np.testing.assert_allclose(R, pose.rotation, atol=1e-12)
        face = data.geom_xpos[g] - spec.thickness * R[:, 0]
        np.testing.assert_allclose(face, pose.position, atol=1e-12)
        np.testing.assert_allclose(
            plant.model.geom_size[g], [spec.thickness, spec.extent, spec.extent]
        )
        for arm_name in model.arms:
            tip = mujoco.mj_name2id(plant.model, mujoco.mjtObj.mjOBJ_GEOM, f"{arm_name}_tool_tip")
            site = plant.tool_sites[arm_name]
            z = data.site_xmat[site].reshape(3, 3)[:, 2]
            np.testing.assert_allclose(
                data.geom_xpos[tip] + radius * z, data.site_xpos[site], atol=1e-12
            )


def test_the_only_contact_is_the_task_tools_with_the_surface():
    """No geom collides by type (contype = conaffinity = 0); one explicit pair, the task
    arm's tip against the surface, frictionless, its two bodies' inverse weights summed."""
    _, plant = built("baxter", 0.1)
    m = plant.model
    assert not m.geom_contype.any() and not m.geom_conaffinity.any()
    assert m.npair == 1
    assert {m.pair_geom1[0], m.pair_geom2[0]} == {plant.tool_geom, plant.surface_geom}
    assert m.pair_dim[0] == 1
    left = m.body_invweight0[m.geom_bodyid[plant.tool_geom], 0]
    right = m.body_invweight0[m.geom_bodyid[plant.surface_geom], 0]
    assert left > 0 and right > 0  # the held surface moves: its body counts
    assert inverse_weight(m) == pytest.approx(left + right, rel=1e-15)


def test_a_robot_without_inertias_is_refused_naming_its_joints():
    model = robot("panda")
    for j in (2, 5):
        model.model.inertias[j] = pin.Inertia.Zero()
    with pytest.raises(SpecError, match=r"mass and an inertia.*panda_joint2', 'panda_joint5"):
        build_model(model, FIXED, "arm", ContactSpring(1000.0))
