"""A report leaves out what does not apply to its run, and lists every phase.

A task of two joint moves to the same posture: the second ends before its first cycle
(already at its target), no phase touches anything or follows a path.
"""

from __future__ import annotations

import json

import pytest
import yaml

from forcectl.api import load, run
from tests.locations import TASKS


@pytest.fixture(scope="module")
def joint_moves_only(tmp_path_factory):
    task = yaml.safe_load((TASKS / "wipe_circle.yaml").read_text())
    task["robot"] = str((TASKS / task["robot"]).resolve())
    home = task["phases"][0]
    task["phases"] = [home, {**home, "name": "again"}]
    folder = tmp_path_factory.mktemp("task")
    path = folder / "moves.yaml"
    path.write_text(yaml.safe_dump(task))
    return run(load(path), results=folder / "results")


def test_figures_that_do_not_apply_are_left_out(joint_moves_only):
    out = joint_moves_only.out_dir
    assert not (out / "path_speed.png").exists()  # no path phase
    assert not (out / "path_plane.png").exists()
    assert not (out / "normal_position.png").exists()
    assert not (out / "force.png").exists()  # nothing touched, ideal sensing: no force
    report = (out / "report.md").read_text()
    assert "path_speed.png" not in report and "force.png" not in report
    assert (out / "compute_time.png").is_file()
    assert "contact peak: no phase controls the force" in report


def test_a_phase_without_a_cycle_is_listed_and_the_exit_code_is_a_number(joint_moves_only):
    summary = json.loads((joint_moves_only.out_dir / "summary.json").read_text())
    assert list(summary["phases"]) == ["home", "again"]
    assert summary["phases"]["again"] == {"duration": 0.0, "cycles": 0}
    assert summary["outcome"]["exit_code"] == 0
    report = (joint_moves_only.out_dir / "report.md").read_text()
    assert "| again (no cycle) | 0 |" in report
