"""Shared fixtures: the shipped tasks, each run once per test session."""

from __future__ import annotations

import pytest

from forcectl.api import SHIPPED_TASKS
from tests.locations import TASKS


@pytest.fixture(scope="session")
def shipped_runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, object]:
    """Every shipped task run end to end with its own defaults (a few seconds each).

    Tests that use it are marked ``slow``.
    """
    from forcectl.api import load, run

    results = tmp_path_factory.mktemp("results")
    return {name: run(load(TASKS / f"{name}.yaml"), results=results) for name in SHIPPED_TASKS}


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Mark ``slow`` every test that uses ``shipped_runs``, so none slips into the quick loop
    (``-m "not slow"``) unmarked; tryfirst: before ``-m`` deselects."""
    for item in items:
        if "shipped_runs" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.slow)
