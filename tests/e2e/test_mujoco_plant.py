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


@needs_mujoco
def test_on_a_servo_the_run_completes_and_reports_the_tracking_error(tmp_path: Path):
    """An industrial position-controlled arm (drive servo, 25 Hz): the joints lag the
    reference and the tool yields under the contact; the run still holds the force (the
    force loop presses the reference deeper), and the summary, the report and a figure
    say how far the joints were from the reference and what that cost along the normal."""
    result = run(tmp_path, *SHORT, "--set", "plant={mujoco: {drive: servo}}")
    assert result.exit_code == 0, result.output
    done = summary(tmp_path)
    assert done["plant"]["config"]["mujoco"]["drive"] == "servo"
    assert 1e-5 < done["tracking_error_peak"] < 0.01  # rad: it lags, by little
    assert done["phases"]["wipe"]["tracking_error_peak"] > 1e-5
    # shallower than commanded in contact; K_amb (1000 N/m) times it, said with it
    assert 1e-6 < done["normal_yield_peak"] < 0.003
    assert done["normal_yield_force_peak"] == pytest.approx(1000 * done["normal_yield_peak"])
    assert abs(done["phases"]["wipe"]["force"]["steady_mean"] - 3.0) < 0.03
    (run_dir,) = tmp_path.glob("wipe_circle-*")
    report = (run_dir / "report.md").read_text()
    assert "plant: mujoco (drive servo, 25 Hz" in report and "joint tracking error peak" in report
    assert (run_dir / "plant_tracking.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "joint tracking error peak" in result.output


@needs_mujoco
def test_sensorless_on_mujoco_the_observer_reads_the_engines_motors(tmp_path: Path):
    """sensing: observer on MuJoCo: the momentum observer (6.6–6.10) estimates the force
    from the engine's motor torques, the true friction acting on the joints; the estimate
    follows the engine's contact force."""
    task = TASKS / "wipe_circle_sensorless.yaml"
    result = runner.invoke(
        app,
        ["run", str(task), "--results", str(tmp_path), "--no-log-process", "-q", *SHORT,
         "--plant", "mujoco"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    (path,) = tmp_path.glob("wipe_circle_sensorless-*/summary.json")
    wipe = json.loads(path.read_text())["phases"]["wipe"]["force"]
    assert wipe["estimate_error_rms"] < 0.3  # N; 0.090 N on the whole wipe (README)
    assert abs(wipe["true_steady_mean"] - 3.0) < 0.1
