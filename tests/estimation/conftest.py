"""Shared fixtures of the estimation tests: Baxter's dynamics."""

from __future__ import annotations

import pytest

from forcectl.model.dynamics import RobotDynamics
from forcectl.model.robot import RobotModel
from forcectl.spec.load import load_robot
from tests.locations import ROBOTS


@pytest.fixture(scope="session")
def baxter_dynamics() -> RobotDynamics:
    path = ROBOTS / "baxter.yaml"
    spec, _ = load_robot(path)
    return RobotDynamics(RobotModel(spec, path.resolve()))
