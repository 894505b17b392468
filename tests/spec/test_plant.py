"""``plant:`` in the task file: its forms, its validation as located errors, the checks
the compiler makes of a MuJoCo plant's task, and ``--plant`` (``api.load(plant=…)``)."""

from __future__ import annotations

import re

import pytest

from forcectl import api
from forcectl.errors import SpecError
from forcectl.spec.load import load_task
from forcectl.spec.plant import MujocoOptions, MujocoPlant, plant_kind
from forcectl.world import mujoco as mujoco_plant
from tests.locations import ROBOTS, TASKS, line_of

WIPE = TASKS / "wipe_circle.yaml"
PLANT_LINE = "wipe_circle.yaml:5: plant"  # --set keys the file lacks: the top mapping's line


def plant_of(*overrides: str):
    return load_task(WIPE, list(overrides)).spec.plant


def test_the_forms_of_a_plant():
    assert plant_of() == "kinematic" and plant_kind(plant_of()) == "kinematic"
    assert plant_of("plant=mujoco") == MujocoPlant(mujoco=MujocoOptions())
    mujoco = plant_of("plant={mujoco: {timestep: 0.0005, impedance: 0.05}}")
    assert isinstance(mujoco, MujocoPlant) and plant_kind(mujoco) == "mujoco"
    assert (mujoco.mujoco.timestep, mujoco.mujoco.impedance) == (0.0005, 0.05)
    assert mujoco.mujoco.drive == "ideal" and mujoco.mujoco.armature == 0.1


@pytest.mark.parametrize(
    ("value", "message"),
    [
        (
            "{mujoco: {timestep: 0.0015}}",
            "plant.mujoco.timestep: the engine's timestep 0.0015 s must divide the cycle "
            "time 0.004 s into 2 steps or more (the nearest below: 0.004 s / 3 = 0.00133333 s)",
        ),
        ("{mujoco: {timestep: 0.004}}", "into 2 steps or more"),
        ("{mujoco: {timestep: 0.000001}}", "greater than or equal to 0.00001"),
        ("{mujoco: {timestep: -0.001}}", "greater than or equal to 0.00001"),
        ("{mujoco: {impedance: 1.5}}", "plant.mujoco.impedance: Input should be less than"),
        ("{mujoco: {impedance: 0}}", "plant.mujoco.impedance: Input should be greater than"),
        ("{mujoco: {contact_damping: -1}}", "plant.mujoco.contact_damping: Input should be"),
        ("{mujoco: {armature: .nan}}", "plant.mujoco.armature"),
        ("{mujoco: {drive: position}}", "plant.mujoco.drive: Input should be 'ideal'"),
        ("{mujoco: {drive: servo, bandwidth: 0}}", "plant.mujoco.bandwidth: Input should be"),
        ("{mujoco: {drive: servo, damping_ratio: 5}}", "plant.mujoco.damping_ratio: Input"),
        (  # ω dt = 2π 100 Hz × 1 ms = 0.63 > 0.5: the explicit gains' stability margin
            "{mujoco: {drive: servo, bandwidth: 100}}",
            "plant.mujoco.bandwidth: the servo drive's bandwidth 100 Hz is too high for the "
            "engine's timestep 0.001 s at damping ratio 1: at most 79.5 Hz",
        ),
        (  # 2ζω dt = 2 × 2 × 2π 50 Hz × 1 ms = 1.26 > 1
            "{mujoco: {drive: computed_torque, bandwidth: 50, damping_ratio: 2}}",
            "at most 39.7 Hz",
        ),
        ("{mujoco: {stiffness: 3}}", "plant.mujoco.stiffness: unknown key"),
        ("physics", "plant: a plant is 'kinematic' or 'mujoco'"),
    ],
)
def test_a_bad_plant_is_a_located_error(value: str, message: str):
    with pytest.raises(SpecError) as error:
        load_task(WIPE, [f"plant={value}"])
    assert PLANT_LINE in str(error.value) and message in str(error.value)


def test_a_bandwidth_too_high_for_one_timestep_is_right_for_a_smaller_one():
    """The drive's limit is ω dt ≤ 0.5: 100 Hz takes a timestep of 0.5 ms (ω dt = 0.31),
    and the ideal drive, which has no gains, takes any bandwidth."""
    plant = plant_of("plant={mujoco: {drive: servo, bandwidth: 100, timestep: 0.0005}}")
    assert (plant.mujoco.drive, plant.mujoco.bandwidth) == ("servo", 100.0)
    assert plant_of("plant={mujoco: {bandwidth: 500}}").mujoco.drive == "ideal"


def test_a_timestep_that_divides_another_cycle_time():
    """The check is against the task's own cycle time."""
    plant = plant_of("cycle_time=0.003", "plant={mujoco: {timestep: 0.0015}}")
    assert plant.mujoco.timestep == 0.0015
    with pytest.raises(SpecError, match=r"cycle time 0\.003 s"):
        load_task(WIPE, ["cycle_time=0.003", "plant={mujoco: {timestep: 0.002}}"])


def test_without_mujoco_the_plant_names_its_install_command(monkeypatch):
    monkeypatch.setattr(mujoco_plant, "available", lambda: False)
    with pytest.raises(SpecError) as error:
        api.load(WIPE, ["plant=mujoco"])
    text = str(error.value)
    assert "\n" not in text and PLANT_LINE in text
    assert "pip install 'forcectl[mujoco]'" in text
    api.load(WIPE, ["phases.wipe.path.circle.turns=0.05"])  # the kinematic plant needs none


needs_mujoco = pytest.mark.skipif(
    not mujoco_plant.available(), reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'"
)


@needs_mujoco
def test_a_disturbance_the_mujoco_plant_does_not_build_is_refused(monkeypatch):
    """Every shipped disturbance is built on MuJoCo; one that is not (waviness, taken out of
    the built ones here) is one line at its key in the file."""
    from forcectl.stack import plant as plant_checks

    path = TASKS / "wipe_circle.yaml"
    wavy = "scene.waviness={amplitude: 0.005, k: 2}"
    tilted = "scene.orientation_error={z_deg: -10}"
    api.load(path, [wavy, tilted, "plant=mujoco"])  # both built
    monkeypatch.setattr(plant_checks, "ON_MUJOCO", ("orientation_error",))
    line = line_of(path, "waviness:")
    with pytest.raises(SpecError, match=rf"wipe_circle.yaml:{line}: scene.waviness: waviness "):
        api.load(path, [wavy, "plant=mujoco"])


@needs_mujoco
def test_observer_sensing_is_built_on_the_mujoco_plant():
    """The engine's motors' torques feed the observer: the sensorless task compiles."""
    task = api.load(TASKS / "wipe_circle_sensorless.yaml", plant="mujoco")
    assert task.sensing.needs_torques and task.task.spec.plant.mujoco.drive == "ideal"


@needs_mujoco
def test_plant_sets_the_kind_and_keeps_a_tasks_own_options():
    options = "plant={mujoco: {timestep: 0.0005}}"
    kept = api.load(WIPE, [options], plant="mujoco").task
    assert kept.spec.plant.mujoco.timestep == 0.0005 and kept.overrides == (options,)
    switched = api.load(WIPE, [options], plant="kinematic").task
    assert switched.spec.plant == "kinematic"
    assert switched.overrides == (options, "plant=kinematic")
    assert api.load(WIPE, plant="mujoco").task.overrides == ("plant=mujoco",)
    with pytest.raises(SpecError, match="--plant physics: a plant is one of kinematic, mujoco"):
        api.load(WIPE, plant="physics")


@needs_mujoco
def test_a_robot_without_inertias_is_refused_at_its_robot_files_urdf(tmp_path):
    """Pinocchio takes a URDF whose links have no ``<inertial>``; MuJoCo does not: the
    task is refused before it runs, at the robot file's ``urdf`` line."""
    from forcectl.model.robot import resolve_urdf
    from forcectl.spec.load import load_robot

    spec, _ = load_robot(ROBOTS / "panda.yaml")
    urdf = resolve_urdf(spec, ROBOTS / "panda.yaml").read_text()
    bare = tmp_path / "panda_bare.urdf"
    bare.write_text(re.sub(r"<inertial>.*?</inertial>", "", urdf, flags=re.S))
    robot = tmp_path / "panda_bare.yaml"
    text = (ROBOTS / "panda.yaml").read_text()
    text = re.sub(r"urdf:\n(  .*\n)+", f"urdf: {{path: {bare}}}\n", text)
    robot.write_text(text)
    task = tmp_path / "task.yaml"
    source = (TASKS / "wipe_circle_panda.yaml").read_text()
    task.write_text(source.replace("../robots/panda.yaml", str(robot)))
    api.load(task)  # the kinematic plant takes it
    with pytest.raises(SpecError) as error:
        api.load(task, ["plant=mujoco"])
    line = line_of(robot, "urdf:")
    assert f"panda_bare.yaml:{line}: urdf: MuJoCo needs a mass and an inertia" in str(error.value)
    assert "'panda_joint1'" in str(error.value)
