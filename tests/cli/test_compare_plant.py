"""``forcectl compare solvers TASK --plant``: the closed loop's runs on the plant named,
compare.json and report.md say which; a recorded run's problems have no plant to change
(one line, exit 2), nor has an unknown plant."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.run.session import open_run
from tests.clirun import forcectl
from tests.locations import TASKS

WIPE = TASKS / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.02"


def test_a_recorded_run_has_no_plant_to_change(tmp_path: Path) -> None:
    (tmp_path / "run").mkdir()
    proc = forcectl("compare", "solvers", str(tmp_path / "run"), "--plant", "mujoco", "-q")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: --plant applies to a task file, not to a recorded run"
    ]


@pytest.mark.slow
def test_the_closed_loop_runs_on_mujoco(tmp_path: Path) -> None:
    proc = forcectl(
        "compare", "solvers", str(WIPE), "--plant", "mujoco", "--backends", "hqp,hqp-daqp",
        "--set", SHORT, "--results", str(tmp_path), "-q", timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    (out_dir,) = tmp_path.glob("compare-*")
    data = json.loads((out_dir / "compare.json").read_text())
    assert data["plant"] == "mujoco"
    assert "run once per backend on the mujoco plant" in (out_dir / "report.md").read_text()
    for backend in data["backends"].values():
        assert open_run(backend["run_dir"]).log.metadata["plant"]["kind"] == "mujoco"
