"""Shared fixtures: the shipped tasks, each run once per test session."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
TASKS = ROOT / "tasks"
SHIPPED = ["wipe_circle", "force_bounds_circle", "wipe_circle_panda"]


@pytest.fixture(scope="session")
def shipped_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    """Every shipped task run end to end with its own defaults (a few seconds each)."""
    from forcectl.api import load, run

    results = tmp_path_factory.mktemp("results")
    return {name: run(load(TASKS / f"{name}.yaml"), results=results) for name in SHIPPED}
