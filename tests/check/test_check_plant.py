"""Baselines on a plant: a baseline's ``plant:`` puts its run there (as ``run --plant``
does), ``check --plant NAME`` runs the baselines on that plant and no other, and the
shipped MuJoCo baselines are the quarter circles of the shipped tasks that MuJoCo runs."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.check.baseline import load_baseline
from forcectl.check.workflow import select_baselines
from forcectl.errors import ForcectlError, SpecError
from forcectl.run.session import open_run
from tests.clirun import forcectl
from tests.locations import TASKS, line_of

from .test_check_cli import BASELINES, copy_baseline

QUARTER = "phases.wipe.path.circle.turns=0.25"


def write(where: Path, text: str) -> Path:
    path = where / "baseline.yaml"
    path.write_text(text)
    return path


def test_the_shipped_mujoco_baselines_are_quarter_circles_on_mujoco() -> None:
    """Every one says its plant; a task's baseline is its quarter circle (a sweep's runs
    its sweep file's points: the stiffness study, a tenth of a turn each)."""
    chosen, _ = select_baselines([BASELINES], "mujoco")
    assert {b.name for b in chosen} >= {"wipe_circle_mujoco", "force_bounds_circle_mujoco"}
    assert "stiffness_sweep_mujoco/K100,estimated" in {b.name for b in chosen}
    for b in chosen:
        assert b.spec.plant == "mujoco", b.path  # the file says its plant
        assert b.plant == "mujoco"
        if b.spec.sweep is not None:
            continue
        assert QUARTER in b.overrides, b.path
        assert b.task.overrides[-1] == "plant=mujoco"


def test_plant_chooses_the_baselines_of_that_plant() -> None:
    mujoco, _ = select_baselines([BASELINES], "mujoco")
    kinematic, skipped = select_baselines([BASELINES], "kinematic")
    every, _ = select_baselines([BASELINES])
    assert {b.name for b in kinematic} & {b.name for b in mujoco} == set()
    assert {b.name for b in every} == {b.name for b in kinematic} | {b.name for b in mujoco}
    assert all(b.plant == "kinematic" for b in [*kinematic, *skipped])
    assert "wipe_circle" in {b.name for b in kinematic}


def test_a_named_baseline_on_another_plant_is_refused() -> None:
    with pytest.raises(ForcectlError, match="a baseline on the kinematic plant; --plant mujoco"):
        select_baselines([BASELINES / "wipe_circle.yaml"], "mujoco")
    with pytest.raises(SpecError, match="--plant physx: a plant is one of kinematic, mujoco"):
        select_baselines([BASELINES], "physx")


def test_a_bad_plant_key_names_its_line(tmp_path: Path) -> None:
    path = write(
        tmp_path,
        f"task: {TASKS}/wipe_circle.yaml\nplant: physx\nmetrics:\n  contact_peak: {{max: 3.03}}\n",
    )
    with pytest.raises(SpecError, match=r"baseline.yaml:2: plant: .*a plant is one of"):
        load_baseline(path)


def test_a_task_the_plant_refuses_is_said_at_the_plant_line(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Waviness compiles on the kinematic plant; a MuJoCo plant that did not build it
    (taken out of what it builds, ``ON_MUJOCO``) refuses it."""
    from forcectl.stack import plant as plant_checks

    monkeypatch.setattr(plant_checks, "ON_MUJOCO", ("orientation_error",))
    path = write(
        tmp_path,
        f"task: {TASKS}/wipe_circle.yaml\noverrides: [{QUARTER}, "
        "'scene.waviness={amplitude: 0.005, k: 2}']\n"
        "plant: mujoco\nmetrics:\n  contact_peak: {max: 3.03}\n",
    )
    line = line_of(path, "plant: mujoco")
    with pytest.raises(SpecError, match=rf"baseline.yaml:{line}: plant: on the mujoco plant: .*"):
        load_baseline(path)


@pytest.mark.slow
def test_check_plant_mujoco_runs_the_mujoco_baseline_on_mujoco(tmp_path: Path) -> None:
    """A folder with a MuJoCo baseline and a kinematic one: --plant mujoco runs the first
    only, on MuJoCo (its log says so), and check.json names the plant."""
    baselines = tmp_path / "baselines"
    baselines.mkdir()
    copy_baseline("wipe_circle_mujoco", baselines)
    copy_baseline("wipe_circle", baselines)
    results = tmp_path / "results"
    proc = forcectl(
        "check", str(baselines), "--plant", "mujoco", "--results", str(results), "-q",
        timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "everything holds" in proc.stdout
    (out_dir,) = results.glob("check-*")
    data = json.loads((out_dir / "check.json").read_text())
    assert data["plant"] == "mujoco"
    assert [(r["label"], r["plant"]) for r in data["runs"]] == [("wipe_circle_mujoco", "mujoco")]
    assert {r["baseline"] for r in data["rows"]} == {"wipe_circle_mujoco"}
    run = open_run(out_dir / "runs" / "wipe_circle_mujoco")
    assert run.log.metadata["plant"]["kind"] == "mujoco"
    assert "plant: mujoco (`--plant mujoco`)" in (out_dir / "report.md").read_text()
