"""``forcectl robot``: a robot file's joints and limits, read back against the URDF itself
(parsed here with the standard library), and what the URDF lacks."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import pytest
import yaml

from forcectl.api import check_robot
from forcectl.model.robot import resolve_urdf
from forcectl.spec.robot import RobotSpec
from tests.clirun import forcectl
from tests.locations import CORPUS, ROBOTS


def approx(x: float):
    return pytest.approx(x, rel=1e-3)  # the table prints 4 significant digits


def _urdf_limits(robot_file):
    spec = RobotSpec.model_validate(yaml.safe_load(robot_file.read_text()))
    root = ET.parse(resolve_urdf(spec, robot_file)).getroot()
    out = {}
    for joint in root.iter("joint"):
        limit = joint.find("limit")
        if limit is not None:
            out[joint.get("name")] = {k: float(v) for k, v in limit.attrib.items()}
    return spec, out


def test_the_ur5_table_is_the_urdf_and_the_robot_file():
    path = ROBOTS / "ur5.yaml"
    spec, urdf = _urdf_limits(path)
    found = check_robot(path)
    arm = spec.arms["arm"]
    assert [r[1] for r in found.rows] == arm.joints
    for row, name, acc in zip(found.rows, arm.joints, arm.acceleration_limits, strict=True):
        limit = urdf[name]
        assert float(row[2]) == approx(limit["lower"])
        assert float(row[3]) == approx(limit["upper"])
        assert float(row[4]) == approx(limit["velocity"])
        assert float(row[5]) == approx(acc)
        assert float(row[6]) == approx(limit["effort"])
    assert any("no ur5_friction.yaml" in n for n in found.notes)
    assert not found.warnings


def test_baxter_has_its_friction_file_and_the_cli_prints_the_table():
    proc = forcectl("robot", str(ROBOTS / "baxter.yaml"))
    assert proc.returncode == 0, proc.stderr
    assert "left_s0" in proc.stdout and "right_w2" in proc.stdout
    assert "friction file for sensing: observer" in proc.stdout
    assert "results:" not in proc.stdout


def test_a_robot_file_that_does_not_load_is_one_line():
    proc = forcectl("robot", str(CORPUS / "robots" / "urdf_package_missing.yaml"))
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1 and "not installed" in proc.stderr
