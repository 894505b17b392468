"""A finished run read back from its folder, nothing run again (``api.open_run``)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.api import load, open_run, run, shipped_task
from forcectl.errors import ForcectlError

OVERRIDES = ["phases.wipe.path.circle.turns=0.05", "phases.wipe.force.reference=2.5"]


@pytest.fixture(scope="module")
def finished(tmp_path_factory: pytest.TempPathFactory):
    task = load(shipped_task("wipe_circle"), OVERRIDES)
    return task, run(task, results=tmp_path_factory.mktemp("runs"))


def test_a_finished_run_reads_back_as_it_was_written(finished) -> None:
    task, result = finished
    back = open_run(result.out_dir)
    assert back.metrics == json.loads(json.dumps(result.metrics))  # summary.json
    assert (back.outcome.status, back.outcome.exit_code) == ("completed", 0)
    assert back.overrides == OVERRIDES
    assert back.task_text == shipped_task("wipe_circle").read_text()
    resolved = task.task.spec.model_dump(mode="json")
    assert back.task == {**resolved, "solver": result.task["solver"]}
    assert back.task["phases"][2]["stack"][3][0]["reference"] == 2.5  # --set applied
    f = back.log.column("/force", "measured")
    assert f.size == back.metrics["phases"]["wipe"]["cycles"] + sum(
        p["cycles"] for name, p in back.metrics["phases"].items() if name != "wipe"
    )


def test_a_folder_that_is_not_a_run_is_one_line(tmp_path: Path) -> None:
    with pytest.raises(ForcectlError, match=r"not a run folder: no summary\.json$"):
        open_run(tmp_path)
    (tmp_path / "log.mcap").write_bytes(b"")
    with pytest.raises(ForcectlError, match="forcectl report makes it"):
        open_run(tmp_path)
    (tmp_path / "summary.json").write_text("{")
    with pytest.raises(ForcectlError, match="not a readable summary"):
        open_run(tmp_path)
