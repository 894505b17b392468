"""``forcectl sweep --plant``: every point on the plant named, as ``run --plant`` puts one
run there (``plant=NAME`` after the overrides, a task's own MuJoCo options kept), the
plant recorded in sweep.json, its report and each run's log; an unknown plant is one line,
exit 2, nothing written; a resumed sweep keeps its plant."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.errors import SpecError
from forcectl.run.session import open_run
from forcectl.series.plan import plan_from_json, plan_to_json
from forcectl.series.plant import load_on_plant, plant_of
from forcectl.series.sweep import plan_sweep
from forcectl.spec.plant import MujocoPlant
from tests.clirun import forcectl
from tests.locations import TASKS

WIPE = TASKS / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.02"
DELTA1 = "phases.wipe.force.delta1"


def test_the_plant_comes_after_the_overrides_unless_the_task_is_on_it() -> None:
    assert plant_of(load_on_plant(WIPE, [], None)) == "kinematic"
    on = load_on_plant(WIPE, [SHORT], "mujoco")
    assert plant_of(on) == "mujoco"
    assert on.overrides[-1] == "plant=mujoco"  # what the run's provenance lists
    own = load_on_plant(WIPE, ["plant={mujoco: {timestep: 0.0005}}"], "mujoco")
    assert isinstance(own.spec.plant, MujocoPlant)
    assert own.spec.plant.mujoco.timestep == 0.0005  # the task's own options kept
    assert plant_of(load_on_plant(WIPE, ["plant=mujoco"], "kinematic")) == "kinematic"


def test_an_unknown_plant_is_refused_before_anything() -> None:
    with pytest.raises(SpecError, match="--plant physx: a plant is one of kinematic, mujoco"):
        plan_sweep(WIPE, [f"{DELTA1}=0.03"], plant="physx")


def test_a_resumed_plan_keeps_its_plant() -> None:
    plan = plan_sweep(WIPE, [f"{DELTA1}=0.03,0.1"], plant="mujoco")
    stored = json.loads(json.dumps(plan_to_json(plan)))
    assert stored["plant"] == "mujoco"
    assert plan_from_json(stored, "sweep.json").plant == "mujoco"
    del stored["plant"]  # a sweep.json written before --plant: the task's own
    assert plan_from_json(stored, "sweep.json").plant is None


def test_resume_takes_the_plant_from_the_sweep(tmp_path: Path) -> None:
    proc = forcectl("sweep", "--resume", str(tmp_path), "--plant", "mujoco", "-q")
    assert proc.returncode == 2
    assert "drop TASK, --grid, --zip, --set, --name and --plant" in proc.stderr


def test_a_point_the_plant_refuses_names_the_point(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On a MuJoCo plant that did not build waviness (taken out of what it builds,
    ``ON_MUJOCO``; in this process), the wavy point fails up front."""
    from typer.testing import CliRunner

    from forcectl.cli import app
    from forcectl.stack import plant as plant_checks

    monkeypatch.setattr(plant_checks, "ON_MUJOCO", ("orientation_error",))
    result = CliRunner().invoke(
        app,
        ["sweep", str(WIPE), "--grid", "scene.waviness=null,{amplitude: 0.005, k: 2}",
         "--plant", "mujoco", "--set", SHORT, "--results", str(tmp_path), "-q"],
    )  # fmt: skip
    assert result.exit_code == 2, result.output
    (line,) = result.output.strip().splitlines()
    assert "point 'waviness=amplitude-0.005-k-2'" in line
    assert "waviness is not built on the MuJoCo plant yet" in line
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_every_run_of_the_sweep_is_on_mujoco(tmp_path: Path) -> None:
    """Two short points on MuJoCo: sweep.json, report.md and each run's log say so."""
    proc = forcectl(
        "sweep", str(WIPE), "--grid", f"{DELTA1}=0.03,0.1", "--set", SHORT,
        "--plant", "mujoco", "--results", str(tmp_path), "-q", timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (out_dir,) = tmp_path.glob("sweep-*")
    data = json.loads((out_dir / "sweep.json").read_text())
    assert data["plant"] == "mujoco"
    assert data["plan"]["plant"] == "mujoco"
    assert "plant: mujoco (`--plant`, every point)" in (out_dir / "report.md").read_text()
    assert [p["status"] for p in data["points"]] == ["completed", "completed"]
    for point in data["points"]:
        run = open_run(out_dir / point["run_dir"])
        assert run.log.metadata["plant"]["kind"] == "mujoco"
        assert "mujoco" in run.log.metadata["provenance"]  # MuJoCo's version
        assert run.overrides[-1] == "plant=mujoco"
