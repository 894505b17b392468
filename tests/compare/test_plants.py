"""``forcectl.compare.plants`` and its document, without running a task: which plants, how
each is put on the task, what MuJoCo alone refuses, the output folder written whole or
not at all, and the table cells of a run's checks and outcome."""

from __future__ import annotations

import json

import pytest

from forcectl.compare import plants
from forcectl.compare.plant_document import (
    HEADER,
    limits_cell,
    margin_rows,
    outcome_cell,
    plant_table,
)
from forcectl.errors import ForcectlError
from forcectl.spec.load import load_task
from forcectl.spec.plant import DRIVES, MujocoPlant
from forcectl.world import mujoco as mujoco_plant
from tests.locations import TASKS, line_of

needs_mujoco = pytest.mark.skipif(
    not mujoco_plant.available(), reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'"
)


def test_every_drive_by_default_after_the_kinematic_plant():
    labels = [c.label for c in plants.choose_plants(None)]
    assert labels == ["kinematic", *(f"mujoco/{d}" for d in DRIVES)]
    chosen = plants.choose_plants(["servo", "ideal", "servo"])
    assert [c.label for c in chosen] == ["kinematic", "mujoco/servo", "mujoco/ideal"]


def test_an_unknown_drive_names_the_known_ones():
    with pytest.raises(ForcectlError) as error:
        plants.choose_plants(["ideal", "turbo"])
    assert str(error.value) == f"--drives turbo: a drive is one of {', '.join(DRIVES)}"


def test_a_drive_keeps_the_options_the_task_sets_on_mujoco():
    """The override, loaded as --set loads it, gives MuJoCo with that drive and the task's
    own timestep; the kinematic plant needs one only where the task is on MuJoCo."""
    own = MujocoPlant.model_validate({"mujoco": {"timestep": 0.0005, "drive": "ideal"}})
    choice = plants.PlantChoice("mujoco", "servo")
    (assignment,) = choice.overrides(own)
    plant = load_task(TASKS / "wipe_circle.yaml", [assignment]).spec.plant
    assert isinstance(plant, MujocoPlant)
    assert plant.mujoco.drive == "servo" and plant.mujoco.timestep == 0.0005
    assert plant.mujoco.model_fields_set == {"timestep", "drive"}  # the rest its defaults
    assert plants.KINEMATIC.overrides(own) == ["plant=kinematic"]
    assert plants.KINEMATIC.overrides("kinematic") == []
    assert choice.folder == "mujoco-servo"


@needs_mujoco
def test_every_plant_compiles_with_its_own_plant():
    choices = plants.choose_plants(None)
    tasks = plants.compile_plants(
        TASKS / "wipe_circle.yaml", ["phases.wipe.force.reference=2"], choices
    )
    assert list(tasks) == choices
    for choice, task in tasks.items():
        plant = task.task.spec.plant
        if choice.drive is None:
            assert plant == "kinematic"
        else:
            assert isinstance(plant, MujocoPlant) and plant.mujoco.drive == choice.drive
        assert "phases.wipe.force.reference=2" in task.task.overrides


@needs_mujoco
def test_the_task_s_own_mujoco_options_are_kept_on_every_drive():
    own = "plant={mujoco: {timestep: 0.0005, armature: 0.2}}"
    tasks = plants.compile_plants(TASKS / "wipe_circle.yaml", [own], plants.choose_plants(None))
    assert tasks[plants.KINEMATIC].task.spec.plant == "kinematic"
    for choice, task in tasks.items():
        plant = task.task.spec.plant
        if isinstance(plant, MujocoPlant):
            assert (plant.mujoco.drive, plant.mujoco.timestep, plant.mujoco.armature) == (
                choice.drive, 0.0005, 0.2,
            )  # fmt: skip


@needs_mujoco
def test_a_task_only_mujoco_refuses_says_so_and_why(monkeypatch):
    """A disturbance the MuJoCo plant would not build (waviness, taken out of those it
    builds here) is its refusal, located in the file."""
    from forcectl.stack import plant as plant_checks

    monkeypatch.setattr(plant_checks, "ON_MUJOCO", ("orientation_error",))
    path = TASKS / "wipe_circle.yaml"
    wavy = "scene.waviness={amplitude: 0.005, k: 2}"
    with pytest.raises(ForcectlError) as error:
        plants.compile_plants(path, [wavy], plants.choose_plants(None))
    message = str(error.value)
    assert message.startswith("the MuJoCo plant refuses the task (the kinematic plant runs it): ")
    assert f"{path}:{line_of(path, 'waviness:')}: scene.waviness: " in message
    assert "\n" not in message


@needs_mujoco
def test_the_drives_that_refuse_a_task_are_named():
    """A bandwidth of 50 Hz at a 2 ms step is beyond ω·dt ≤ 0.5 (39.8 Hz) for the drives
    with an inner loop; the drive ideal has none."""
    fast = "plant={mujoco: {timestep: 0.002, bandwidth: 50}}"
    with pytest.raises(ForcectlError) as error:
        plants.compile_plants(TASKS / "wipe_circle.yaml", [fast], plants.choose_plants(None))
    assert str(error.value).startswith(
        "the MuJoCo plant with drives computed_torque, servo refuses the task (the kinematic "
        "plant runs it): "
    )
    assert "plant.mujoco.bandwidth" in str(error.value)
    tasks = plants.compile_plants(
        TASKS / "wipe_circle.yaml", [fast], plants.choose_plants(["ideal"])
    )
    assert [c.label for c in tasks] == ["kinematic", "mujoco/ideal"]


def test_without_mujoco_the_comparison_names_the_install_command(monkeypatch):
    monkeypatch.setattr(mujoco_plant, "available", lambda: False)
    with pytest.raises(ForcectlError, match=r"needs MuJoCo, not installed: pip install"):
        plants.compile_plants(TASKS / "wipe_circle.yaml", [], plants.choose_plants(["ideal"]))


def test_an_output_left_unpublished_leaves_nothing(tmp_path):
    results = tmp_path / "results"
    with pytest.raises(RuntimeError), plants.staged_output(results, None) as (staging, _):
        (staging / "compare.json").write_text("{}")
        raise RuntimeError("a run crashed")
    assert not results.exists()


def test_a_published_output_is_whole_and_nothing_beside_it(tmp_path):
    with plants.staged_output(tmp_path, None) as (staging, publish):
        (staging / "compare.json").write_text("{}")
        assert not list(tmp_path.glob("compare-plants-*"))  # not there while it is filled
        final = publish()
    assert final.name.startswith("compare-plants-") and final.parent == tmp_path
    assert [p.name for p in tmp_path.iterdir()] == [final.name]
    assert json.loads((final / "compare.json").read_text()) == {}


def test_out_names_a_new_folder_in_one_that_exists(tmp_path):
    with pytest.raises(ForcectlError, match="already exists"):
        plants.check_out(tmp_path)
    with pytest.raises(ForcectlError, match="does not exist"):
        plants.check_out(tmp_path / "no" / "out")
    plants.check_out(tmp_path / "out")  # fine


CHECKS = {
    "joint_position": {"status": "pass", "margin": 0.05, "unit": "rad"},
    "joint_torque": {"status": "fail", "margin": -10.0, "unit": "N·m"},
    "force_bounds": {"status": "not applicable", "unit": "N"},
}


def test_limits_held_count_the_applicable_checks_and_name_the_broken():
    assert limits_cell(CHECKS) == "1 of 2 (✗ joint_torque)"
    assert limits_cell({"joint_position": CHECKS["joint_position"]}) == "1 of 1"


def test_margins_side_by_side_per_check():
    plants_ = {"kinematic": {"checks": CHECKS}, "mujoco/servo": {"checks": {}}}
    header, rows = margin_rows(plants_)
    assert header == ["check", "unit", "kinematic", "mujoco/servo"]
    assert rows == [
        ["joint_position", "rad", "0.05", "n/a"],
        ["joint_torque", "N·m", "✗ -10", "n/a"],
        ["force_bounds", "N", "n/a", "n/a"],
    ]


def test_a_fault_is_its_message_in_the_row():
    fault = {"outcome": "failed", "exit_code": 3, "message": "the MuJoCo simulation diverged"}
    assert outcome_cell(fault) == "fault: the MuJoCo simulation diverged"
    assert outcome_cell({"outcome": "completed", "exit_code": 0, "message": ""}) == "completed"


def _plant(sensing: str, **values: float | None) -> dict:
    keys = (
        "force_error_rms", "force_steady_mean_abs_error", "force_true_steady_mean_abs_error",
        "contact_peak", "path_error_max_mm", "tracking_error_peak", "penetration_peak",
        "normal_yield_peak",
    )  # fmt: skip
    return {
        "sensing": sensing, "outcome": "completed", "exit_code": 0, "message": "",
        "checks": CHECKS, "wall_time": 1.5, **dict.fromkeys(keys), **values,
    }  # fmt: skip


def test_an_absent_peak_is_a_dash_and_the_yield_in_millimetres():
    header, rows = plant_table({"kinematic": _plant("ideal", normal_yield_peak=0.0003)})
    assert header == HEADER
    cells = dict(zip(header, rows[0], strict=True))
    assert cells["tracking err [rad]"] == "–" and cells["yield [mm]"] == "0.3"
    assert cells["wall [s]"] == "1.5"


def test_an_estimated_force_says_so_and_the_true_error_follows():
    plants_ = {"mujoco/ideal": _plant("observer", force_steady_mean_abs_error=0.001,
                                      force_true_steady_mean_abs_error=0.002)}  # fmt: skip
    header, rows = plant_table(plants_)
    cells = dict(zip(header, rows[0], strict=True))
    assert cells["est. steady |e| [N]"] == "0.001" and cells["true steady |e| [N]"] == "0.002"
    assert "est. contact peak [N]" in header and "contact peak [N]" not in header
    assert len(header) == len(HEADER) + 1
