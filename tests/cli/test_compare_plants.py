"""``forcectl compare plants`` as a user runs it, on a short wipe: a row per plant and
drive, the kinematic row as a plain ``forcectl run`` measures it from its log, the report
a citation needs (MuJoCo's version, the task file's hash, the command), figures that are
PNGs, a fault as a row; bad input one line, exit 2, nothing written."""

from __future__ import annotations

import hashlib
import json
import os
import signal
import subprocess
import time
from importlib.metadata import version
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner, Result

from forcectl.cli import app
from forcectl.recording.reader import read_log
from forcectl.spec.plant import DRIVES
from forcectl.world import mujoco as mujoco_plant
from tests.clirun import FORCECTL
from tests.locations import TASKS

pytestmark = pytest.mark.skipif(
    not mujoco_plant.available(), reason="the MuJoCo plant needs pip install 'forcectl[mujoco]'"
)
runner = CliRunner()
WIPE = TASKS / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.02"
PNG = b"\x89PNG\r\n\x1a\n"


def compare(*args: str) -> Result:
    return runner.invoke(app, ["compare", "plants", *args])


@pytest.fixture(scope="module")
def compared(tmp_path_factory: pytest.TempPathFactory) -> tuple[Result, Path]:
    results = tmp_path_factory.mktemp("plants")
    result = compare(str(WIPE), "--set", SHORT, "--results", str(results))
    assert result.exit_code == 0, result.output
    (out,) = results.iterdir()
    return result, out


def test_one_row_per_plant_and_drive(compared):
    result, out = compared
    summary = json.loads((out / "compare.json").read_text())
    labels = ["kinematic", *(f"mujoco/{d}" for d in DRIVES)]
    assert list(summary["plants"]) == labels
    assert [p["outcome"] for p in summary["plants"].values()] == ["completed"] * len(labels)
    table = [line for line in result.stdout.splitlines() if "completed" in line]
    assert [line.split()[1] for line in table] == labels  # "│ kinematic │ completed │ …"
    for label in labels:  # the progress: a line per run as it ends
        assert f"✓ {label}: completed" in result.stderr
    drives = {label: p["options"].get("drive") for label, p in summary["plants"].items()}
    assert drives == {"kinematic": None, **{f"mujoco/{d}": d for d in DRIVES}}


def _force_error_rms(run_dir: Path, phase: str) -> float:
    """The force error's RMS over ``phase``, from the log's /force alone."""
    log = read_log(run_dir / "log.mcap")
    inside = np.array(log.strings("/force", "phase")) == phase
    error = log.column("/force", "measured")[inside] - log.column("/force", "reference")[inside]
    return float(np.sqrt(np.mean(error**2)))


def test_the_kinematic_row_is_a_plain_run_of_the_task(compared, tmp_path):
    _, out = compared
    plain = runner.invoke(app, ["run", str(WIPE), "--set", SHORT, "--results", str(tmp_path), "-q"])
    assert plain.exit_code == 0, plain.output
    (run_dir,) = tmp_path.iterdir()
    kinematic = json.loads((out / "compare.json").read_text())["plants"]["kinematic"]
    assert kinematic["force_error_rms"] == pytest.approx(_force_error_rms(run_dir, "wipe"), 1e-9)
    assert kinematic["phases"]["wipe"]["force_error_rms"] == kinematic["force_error_rms"]


def test_the_physical_plants_peaks_are_their_runs_own(compared):
    """Tracking error and penetration as each run's summary has them (None where not)."""
    _, out = compared
    for plant in json.loads((out / "compare.json").read_text())["plants"].values():
        own = json.loads((out / plant["run_dir"] / "summary.json").read_text())
        for key in ("tracking_error_peak", "penetration_peak"):
            assert plant[key] == own.get(key)


def test_the_report_names_what_a_citation_needs(compared):
    _, out = compared
    summary = json.loads((out / "compare.json").read_text())
    assert summary["provenance"]["mujoco"] == version("mujoco")
    assert summary["provenance"]["forcectl"] == version("forcectl")
    sha = hashlib.sha256(WIPE.read_bytes()).hexdigest()
    assert summary["task"] == {"path": str(WIPE), "sha256": sha, "overrides": [SHORT]}
    assert summary["command"] == f"forcectl compare plants {WIPE} --set {SHORT}"
    report = (out / "report.md").read_text()
    assert sha in report and f"MuJoCo {version('mujoco')}" in report
    assert summary["plants"]["mujoco/servo"]["options"]["drive"] == "servo"


def test_the_figures_are_pngs_and_nothing_else_is_left(compared):
    _, out = compared
    for name in ("force_t.png", "force_s.png"):
        data = (out / name).read_bytes()
        assert data[:8] == PNG and data[12:16] == b"IHDR"
        width, height = int.from_bytes(data[16:20], "big"), int.from_bytes(data[20:24], "big")
        assert width > 500 and height > 300
        assert f"]({name})" in (out / "report.md").read_text()
    assert not list(out.parent.glob(".*"))  # the hidden folder it was filled in is gone


def test_a_fault_on_mujoco_is_a_row(tmp_path):
    """A plate thinner than the contact's depth at 3 N (3 mm at 1000 N/m): MuJoCo's tool
    goes through it, a fault of the run; the comparison goes on and says so (into the
    folder ``--out`` names)."""
    out = tmp_path / "thin_plate"
    result = compare(
        str(WIPE), "--set", SHORT, "--set", "scene.surface.thickness=0.002",
        "--drives", "ideal", "--out", str(out), "-q",
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    assert [p.name for p in tmp_path.iterdir()] == ["thin_plate"]
    assert result.stdout.splitlines()[-1] == f"results: {out}"
    ideal = json.loads((out / "compare.json").read_text())["plants"]["mujoco/ideal"]
    assert ideal["exit_code"] == 3 and "through the surface" in ideal["message"]
    row = next(line for line in result.stdout.splitlines() if "mujoco/ideal" in line)
    assert "fault: the MuJoCo simulation went through the surface" in row


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["no_such_task.yaml"], "no_such_task.yaml: no such task file"),
        ([str(WIPE), "--drives", "ideal,turbo"], "--drives turbo: a drive is one of"),
        (  # a plant option out of its range, at the override's line of the file
            [str(WIPE), "--set", "plant={mujoco: {timestep: 0.0015}}"],
            "plant.mujoco.timestep: the engine's timestep 0.0015 s must divide the cycle",
        ),
        ([str(WIPE), "--set", "phases.wipe.force.delta1=-1"], "wipe_circle.yaml:"),
    ],
)
def test_bad_input_is_one_line_exit_2_and_nothing_written(tmp_path, args, message):
    result = compare(*args, "--results", str(tmp_path / "results"), "-q")
    assert result.exit_code == 2, result.output
    (line,) = result.stderr.splitlines()
    assert line.startswith("error: ") and message in line
    assert not (tmp_path / "results").exists()


def test_ctrl_c_during_a_run_leaves_nothing(tmp_path):
    """SIGINT to the process group, as a terminal's Ctrl-C, once the second plant's run
    has begun (its log in the hidden folder): exit 130, one line, no folder left."""
    proc = subprocess.Popen(
        [str(FORCECTL), "compare", "plants", str(WIPE), "--results", str(tmp_path), "-q"],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
        env={**os.environ, "NO_COLOR": "1"},
    )  # fmt: skip
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob(".*/runs/mujoco-ideal/log.mcap")):
        assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
        time.sleep(0.05)
    os.killpg(proc.pid, signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert err.splitlines()[-1] == "error: interrupted; nothing written"
    assert list(tmp_path.iterdir()) == []
