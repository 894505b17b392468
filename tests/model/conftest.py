"""Robot models for the model tests (finite differences live in ``fdhelp``)."""

from __future__ import annotations

import pytest

from forcectl.model.robot import RobotModel
from forcectl.spec.load import load_robot
from tests.locations import ROBOTS


def build_robot(name: str) -> RobotModel:
    path = ROBOTS / f"{name}.yaml"
    spec, _ = load_robot(path)
    return RobotModel(spec, path.resolve())


@pytest.fixture(scope="session")
def panda() -> RobotModel:
    return build_robot("panda")


@pytest.fixture(scope="session")
def baxter() -> RobotModel:
    return build_robot("baxter")


@pytest.fixture(scope="session", params=["panda", "baxter"])
def robot(request: pytest.FixtureRequest) -> RobotModel:
    """Each shipped robot in turn."""
    return build_robot(request.param)
