"""The first slice of the MuJoCo plant, accepted end to end through ``forcectl run``.

``wipe_circle`` on MuJoCo (drive ideal, frictionless contact calibrated to K_amb) holds
3 N with a steady error under 1 %, and its force error RMS is within 20 % of the
kinematic plant's on the same short wipe, both measured here; the run's summary names
the plant and MuJoCo's version. Bad input (a timestep that does not divide the cycle, out
of range, an unknown plant, MuJoCo absent) is one located line, exit 2, nothing written.
"""

from __future__ import annotations

import json
from importlib.metadata import version
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from forcectl.cli import app
from forcectl.world import mujoco as mujoco_plant
from tests.locations import TASKS

runner = CliRunner()
WIPE = TASKS / "wipe_circle.yaml"
SHORT = ["--set", "phases.wipe.path.circle.turns=0.05"]
needs_mujoco = pytest.mark.skipif(
    not mujoco_plant.available(), reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'"
)


def run(results: Path, *args: str) -> Result:
    return runner.invoke(
        app, ["run", str(WIPE), "--results", str(results), "--no-log-process", "-q", *args]
    )


def summary(results: Path) -> dict:
    (path,) = results.glob("wipe_circle-*/summary.json")
    return json.loads(path.read_text())


@needs_mujoco
def test_wipe_circle_on_mujoco_holds_3_newtons_as_the_kinematic_plant(tmp_path: Path):
    wipes = {}
    for plant in ("kinematic", "mujoco"):
        result = run(tmp_path / plant, *SHORT, "--plant", plant)
        assert result.exit_code == 0, result.output
        wipes[plant] = summary(tmp_path / plant)
    force = {plant: s["phases"]["wipe"]["force"] for plant, s in wipes.items()}
    on_mujoco = force["mujoco"]
    assert abs(on_mujoco["steady_mean"] - 3.0) < 0.01 * 3.0  # steady error under 1 %
    assert on_mujoco["steady_mean_abs_error"] < 0.01 * 3.0
    ratio = on_mujoco["error_rms"] / force["kinematic"]["error_rms"]
    assert 0.8 <= ratio <= 1.2, f"force error RMS {ratio:.3f} of the kinematic plant's"
    made = wipes["mujoco"]["provenance"]
    assert made["mujoco"] == version("mujoco") and "plant=mujoco" in made["overrides"]
    assert "mujoco" not in wipes["kinematic"]["provenance"]


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (
            ["--set", "plant={mujoco: {timestep: 0.0015}}"],
            "wipe_circle.yaml:5: plant.mujoco.timestep: the engine's timestep 0.0015 s must "
            "divide the cycle time 0.004 s",
        ),
        (
            ["--set", "plant={mujoco: {timestep: 0.0000001}}"],
            "wipe_circle.yaml:5: plant.mujoco.timestep: Input should be greater than or "
            "equal to 0.00001",
        ),
        (
            ["--set", "plant={mujoco: {impedance: 1}}"],
            "wipe_circle.yaml:5: plant.mujoco.impedance: Input should be less than or equal",
        ),
        (["--plant", "physics"], "--plant physics: a plant is one of kinematic, mujoco"),
    ],
)
def test_bad_plant_input_is_one_located_line_and_nothing_written(tmp_path, args, message):
    result = run(tmp_path / "r", *args)
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.splitlines()
    assert line.startswith("error: ") and message in line
    assert not (tmp_path / "r").exists()


def test_without_mujoco_the_plant_is_one_line_with_the_install_command(tmp_path, monkeypatch):
    monkeypatch.setattr(mujoco_plant, "available", lambda: False)
    result = run(tmp_path / "r", "--plant", "mujoco")
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.splitlines()
    assert line.endswith("needs MuJoCo, not installed: pip install 'forcectl[mujoco]'")
    assert not (tmp_path / "r").exists()
