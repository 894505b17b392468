"""The plant a series' runs are on (``--plant`` of ``sweep``, ``check``, ``reproduce``):
the rule of ``forcectl run --plant`` (``api.load``), for a task file and its overrides
loaded in a driver or a worker. ``plant=NAME`` comes after the overrides, unless the
task's plant is of that kind already, whose options are then kept.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

from forcectl.errors import SpecError
from forcectl.spec.load import LoadedTask, load_task
from forcectl.spec.plant import PLANTS, plant_kind


def check_plant_name(plant: str | None) -> None:
    """A ``SpecError`` (one line, before anything runs) for a plant that is not one of
    ``PLANTS``; None (the task's own plant) passes."""
    if plant is not None and plant not in PLANTS:
        raise SpecError(f"--plant {plant}: a plant is one of {', '.join(PLANTS)}")


def load_on_plant(path: Path, overrides: Sequence[str], plant: str | None) -> LoadedTask:
    """``path`` with ``overrides``, on ``plant`` (None: the task's own, as it says)."""
    loaded = load_task(path, overrides)
    if plant is not None and plant_kind(loaded.spec.plant) != plant:
        check_plant_name(plant)
        loaded = load_task(path, [*overrides, f"plant={plant}"])
    return loaded


def plant_of(task: LoadedTask) -> str:
    """The kind of plant ``task`` runs on: ``kinematic`` or ``mujoco``."""
    return plant_kind(task.spec.plant)
