"""``--plant`` with a name that is no plant, on every command that takes it: one line, the
plants named, exit 2, nothing written (``run``'s own: ``tests/e2e/test_mujoco_plant.py``)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.clirun import forcectl
from tests.locations import TASKS

WIPE = str(TASKS / "wipe_circle.yaml")


@pytest.mark.parametrize(
    "command",
    [
        ["check"],
        ["sweep", WIPE, "--grid", "phases.wipe.force.delta1=0.03"],
        ["compare", "solvers", WIPE, "--backends", "hqp"],
        ["reproduce", "--only", "stability"],
    ],
    ids=["check", "sweep", "compare solvers", "reproduce"],
)
def test_an_unknown_plant_is_one_line_exit_2_nothing_written(tmp_path: Path, command):
    proc = forcectl(*command, "--plant", "physx", "--results", str(tmp_path), "-q")
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: --plant physx: a plant is one of kinematic, mujoco"
    ]
    assert list(tmp_path.iterdir()) == []
