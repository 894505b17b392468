"""The API's ``plant=`` and ``compare_plants``, called as a script calls them: each takes
the plant to the workflow (what the CLI's ``--plant`` tests see through the terminal, here
in what the API returns); ``compare_plants`` a row and a ``finished`` call per plant."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl import api
from forcectl.compare.plants import WRITING
from forcectl.errors import SpecError
from forcectl.run.session import open_run
from forcectl.world import mujoco as mujoco_plant
from tests.locations import TASKS

pytestmark = pytest.mark.skipif(
    not mujoco_plant.available(), reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'"
)
WIPE = TASKS / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.02"


def test_compare_plants_one_row_and_one_finished_call_per_plant(tmp_path: Path) -> None:
    seen: list[str] = []
    stages: list[str] = []
    result = api.compare_plants(
        WIPE,
        ["servo"],
        [SHORT],
        results=tmp_path,
        progress=lambda what, _t: stages.append(what),
        finished=lambda run: seen.append(run.label),
    )
    assert seen == ["kinematic", "mujoco/servo"]  # in the order they ran
    assert stages[-1] == WRITING
    assert result.out_dir.parent == tmp_path and result.out_dir.name.startswith("compare-plants-")
    written = json.loads((result.out_dir / "compare.json").read_text())
    assert list(written["plants"]) == list(result.summary["plants"]) == seen
    assert [p["outcome"] for p in written["plants"].values()] == ["completed", "completed"]
    assert written["task"]["overrides"] == [SHORT]


BASELINE = f"""task: {WIPE}
plant: {{plant}}
overrides: [{SHORT}]
metrics:
  phases.wipe.force.peak: {{{{max: 10}}}}
"""


def test_check_on_a_plant_runs_only_the_baselines_on_it(tmp_path: Path) -> None:
    folder = tmp_path / "baselines"
    folder.mkdir()
    for plant in ("kinematic", "mujoco"):
        (folder / f"short_{plant}.yaml").write_text(BASELINE.format(plant=plant))
    result = api.check([folder], workers=1, results=tmp_path / "results", plant="mujoco")
    assert result.exit_code == 0, [r.message for r in result.failures]
    assert (result.plant, result.plants) == ("mujoco", {"short_mujoco": "mujoco"})
    assert {r.baseline for r in result.rows} == {"short_mujoco"}
    run = open_run(result.out_dir / "runs" / "short_mujoco")
    assert run.log.metadata["plant"]["kind"] == "mujoco"


def test_sweep_on_a_plant_records_it_and_runs_there(tmp_path: Path) -> None:
    result = api.sweep(
        WIPE,
        ["phases.wipe.force.delta1=0.03"],
        overrides=[SHORT],
        workers=1,
        results=tmp_path,
        plant="mujoco",
    )
    assert result.exit_code == 0, result.notes
    data = json.loads((result.out_dir / "sweep.json").read_text())
    assert data["plant"] == data["plan"]["plant"] == "mujoco"
    (point,) = data["points"]
    assert open_run(result.out_dir / point["run_dir"]).log.metadata["plant"]["kind"] == "mujoco"


def test_reproduce_takes_the_plant_to_the_findings(tmp_path: Path) -> None:
    """stability is analytical (no run): the plant is checked, then recorded."""
    with pytest.raises(SpecError, match="--plant physx: a plant is one of kinematic, mujoco"):
        api.reproduce(quick=True, only=["stability"], results=tmp_path, plant="physx")
    assert list(tmp_path.iterdir()) == []
    result = api.reproduce(quick=True, only=["stability"], results=tmp_path, plant="mujoco")
    assert result.plant == "mujoco" and result.exit_code == 0
    assert json.loads((result.out_dir / "reproduction.json").read_text())["plant"] == "mujoco"


def test_compare_solvers_takes_the_plant_to_the_closed_loop_and_checks_it_first(
    tmp_path: Path,
) -> None:
    with pytest.raises(SpecError, match="--plant physx: a plant is one of kinematic, mujoco"):
        api.compare_solvers(WIPE, ["hqp"], tmp_path, plant="physx")
    assert list(tmp_path.iterdir()) == []
    result = api.compare_solvers(WIPE, ["hqp"], tmp_path, overrides=[SHORT], plant="mujoco")
    assert json.loads((result.out_dir / "compare.json").read_text())["plant"] == "mujoco"
