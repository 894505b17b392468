"""The acceptance of ``forcectl sweep`` (issue 10), as a user runs it: a 2-point sweep of
``wipe_circle`` over δ1 with waviness and a short path gives a table in which the smaller
δ1 has the smaller steady force error, with local processes and with Ray, and the two
tables are identical apart from timings; a sweep killed by SIGTERM resumes to the same
table; Ctrl-C stops it with every run in flight finalised.

Why the smaller δ1 must have the smaller steady error: with the force loop of (4.16-4.19)
the error decays as exp(-t/δ1); on a wavy surface (5.24) the reference moves under the
tool, and a loop 10x slower lags the waviness 10x more.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import signal
import subprocess
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from forcectl.series.document import is_timing
from tests.clirun import FORCECTL, forcectl
from tests.locations import TASKS

DELTA1 = "phases.wipe.force.delta1"
STEADY = "phases.wipe.force.steady_mean_abs_error"
SWEEP = [
    str(TASKS / "wipe_circle.yaml"),
    "--grid",
    f"{DELTA1}=0.03,0.3",
    "--set",
    "scene.waviness={amplitude: 0.005, k: 2}",
    "--set",
    "phases.wipe.path.circle.turns=0.05",
]
LABELS = ["delta1=0.03", "delta1=0.3"]

pytestmark = pytest.mark.slow


def table(out_dir: Path) -> list[dict[str, str]]:
    """sweep.csv without its timing columns."""
    with (out_dir / "sweep.csv").open() as f:
        return [{k: v for k, v in row.items() if not is_timing(k)} for row in csv.DictReader(f)]


def only_folder(results: Path) -> Path:
    (out_dir,) = results.iterdir()
    return out_dir


@pytest.fixture(scope="module")
def local_sweep(tmp_path_factory: pytest.TempPathFactory) -> Path:
    results = tmp_path_factory.mktemp("local")
    done = forcectl("sweep", *SWEEP, "--workers", "2", "--results", str(results), timeout=180)
    assert done.returncode == 0, done.stderr
    assert "delta1=0.03" in done.stdout and "completed" in done.stdout
    return only_folder(results)


def test_the_smaller_delta1_has_the_smaller_steady_error(local_sweep: Path) -> None:
    rows = table(local_sweep)
    assert [r["label"] for r in rows] == LABELS
    assert [r[DELTA1] for r in rows] == ["0.03", "0.3"]
    assert [r["status"] for r in rows] == ["completed", "completed"]
    fast, slow = (float(r[STEADY]) for r in rows)
    assert fast < slow


def test_the_output_folder(local_sweep: Path) -> None:
    assert local_sweep.name.startswith("sweep-wipe_circle-")
    for label in LABELS:  # ordinary run folders
        run = local_sweep / "runs" / label
        assert {"log.mcap", "summary.json", "report.md", "force.png"} <= {
            p.name for p in run.iterdir()
        }
    record = json.loads((local_sweep / "sweep.json").read_text())
    assert record["status"] == "completed"
    assert record["timing_fields"] == ["wall_time", "compute_time_us.*", "checks.cycle_budget.*"]
    points = record["points"]
    assert [(p["label"], p["params"], p["status"], p["exit_code"]) for p in points] == [
        ("delta1=0.03", {DELTA1: 0.03}, "completed", 0),
        ("delta1=0.3", {DELTA1: 0.3}, "completed", 0),
    ]
    summary = json.loads((local_sweep / "runs" / LABELS[0] / "summary.json").read_text())
    assert (
        points[0]["metrics"][STEADY] == summary["phases"]["wipe"]["force"]["steady_mean_abs_error"]
    )
    report = (local_sweep / "report.md").read_text()
    for figure in ("force_time.png", "force_s.png", "metrics_delta1.png"):
        assert f"]({figure})" in report and (local_sweep / figure).stat().st_size > 10_000
    assert f"| run | delta1 | status | {STEADY} |" in report


@pytest.fixture(scope="module")
def ray_address() -> Iterator[str]:
    """A local Ray instance started here (2 CPUs), stopped after the module."""
    import logging

    import ray  # in the dev extra: the suite runs it

    context = ray.init(
        address="local", num_cpus=2, include_dashboard=False, logging_level=logging.ERROR
    )
    try:
        yield context.address_info["gcs_address"]
    finally:
        ray.shutdown()


def test_ray_gives_the_same_table(local_sweep: Path, ray_address: str, tmp_path: Path) -> None:
    """Another driver (the CLI) joins the instance: the runs are Ray tasks and their folders
    come back as bytes; every field but the timings equals the local executor's."""
    ray_options = ["--executor", "ray", "--address", ray_address]
    done = forcectl("sweep", *SWEEP, *ray_options, "--results", str(tmp_path), "-q", timeout=180)
    assert done.returncode == 0, done.stderr
    out_dir = only_folder(tmp_path)
    assert json.loads((out_dir / "sweep.json").read_text())["executor"]["kind"] == "ray"
    assert table(out_dir) == table(local_sweep)
    for label in LABELS:
        assert (out_dir / "runs" / label / "log.mcap").stat().st_size > 100_000


def start_sweep(results: Path, *extra: str) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [str(FORCECTL), "sweep", *SWEEP, "--results", str(results), "-q", *extra],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env={**os.environ, "NO_COLOR": "1"},
        start_new_session=True,  # its own process group, as a terminal's job
    )


def wait_for(results: Path, pattern: str, count: int = 1, timeout: float = 120) -> None:
    deadline = time.monotonic() + timeout
    while len(list(results.glob(pattern))) < count:
        assert time.monotonic() < deadline, f"no {pattern} in {results}"
        time.sleep(0.1)


def test_a_terminated_sweep_resumes_to_the_same_table(local_sweep: Path, tmp_path: Path) -> None:
    """One worker: SIGTERM to the driver once the first run is done, the second running.
    The second is finalised as terminated, the tables say so (exit 143); --resume keeps
    the first (its files untouched), reruns the second, and ends with the table of the
    uninterrupted sweep (which had two workers)."""
    proc = start_sweep(tmp_path, "--workers", "1")
    wait_for(tmp_path, "*/runs/delta1=0.03/summary.json")
    wait_for(tmp_path, "*/runs/delta1=0.3/log.mcap")
    # at once: the run has just opened its log, and its loop reads the stop within its
    # first cycles (half a second later, a run this short had once ended already, in CI)
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    out_dir = only_folder(tmp_path)
    stopped = json.loads((out_dir / "sweep.json").read_text())
    assert stopped["status"] == "terminated"
    assert [p["status"] for p in stopped["points"]] == ["completed", "terminated"]
    second = json.loads((out_dir / "runs" / LABELS[1] / "summary.json").read_text())
    assert second["outcome"]["status"] == "terminated"  # finalised, not cut
    assert "--resume" in (out_dir / "report.md").read_text()
    first_log = out_dir / "runs" / LABELS[0] / "log.mcap"
    before = first_log.stat().st_mtime_ns

    done = forcectl("sweep", "--resume", str(out_dir), "-q", timeout=180)
    assert done.returncode == 0, done.stderr
    assert first_log.stat().st_mtime_ns == before
    assert json.loads((out_dir / "sweep.json").read_text())["status"] == "completed"
    assert table(out_dir) == table(local_sweep)


def test_ctrl_c_finalises_the_runs_in_flight(tmp_path: Path) -> None:
    """SIGINT to the whole process group, as a terminal's Ctrl-C: the workers leave it to
    the driver, which stops both runs; each is finalised (summary, outcome interrupted),
    the tables are written, exit 130."""
    # runs long enough (half a circle) that none can end before the signal on a busy machine
    proc = start_sweep(tmp_path, "--workers", "2", "--set", "phases.wipe.path.circle.turns=0.5")
    wait_for(tmp_path, "*/runs/*/log.mcap", count=2)
    time.sleep(0.5)
    os.killpg(proc.pid, signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, err
    assert "Traceback" not in err
    out_dir = only_folder(tmp_path)
    assert json.loads((out_dir / "sweep.json").read_text())["status"] == "interrupted"
    assert [r["status"] for r in table(out_dir)] == ["interrupted", "interrupted"]
    for label in LABELS:
        summary = json.loads((out_dir / "runs" / label / "summary.json").read_text())
        assert summary["outcome"]["status"] == "interrupted"
    assert "interrupted" in out


def test_an_unreachable_point_is_listed_not_run(tmp_path: Path) -> None:
    """A 12 cm circle leaves the Baxter arm's reach (run.reach): the sweep skips it up
    front, lists it with the reason, and runs the other point."""
    done = forcectl(
        "sweep",
        str(TASKS / "wipe_circle.yaml"),
        "--grid",
        "phases.wipe.path.circle.radius=0.05,0.12",
        "--set",
        "phases.wipe.path.circle.turns=0.3",
        "--workers",
        "1",
        "--results",
        str(tmp_path),
        timeout=180,
    )
    assert done.returncode == 3, done.stderr
    out_dir = only_folder(tmp_path)
    points = {p["label"]: p for p in json.loads((out_dir / "sweep.json").read_text())["points"]}
    assert points["radius=0.05"]["status"] == "completed"
    skipped = points["radius=0.12"]
    assert skipped["status"] == "unreachable" and skipped["run_dir"] is None
    assert "phase 'wipe'" in skipped["message"] and "reach" in skipped["message"]
    assert not (out_dir / "runs" / "radius=0.12").exists()
    assert "radius=0.12: unreachable" in done.stdout


def test_a_resumed_two_axis_sweep_finds_its_runs_in_their_folders(tmp_path: Path) -> None:
    """Two axes make labels with a comma (``delta1=0.03,turns=0.02``), which stay the
    labels of the tables; the runs go to ``runs/delta1=0.03_turns=0.02``. A run whose
    folder is gone (its worker killed before it wrote anything) is rerun on --resume, and
    the other is found there and kept as it is."""
    turns = "phases.wipe.path.circle.turns"
    grids = ["--grid", f"{DELTA1}=0.03", "--grid", f"{turns}=0.02,0.03"]
    first = forcectl(
        "sweep", str(TASKS / "wipe_circle.yaml"), *grids, "--results", str(tmp_path), timeout=180
    )
    assert first.returncode == 0, first.stderr
    out_dir = only_folder(tmp_path)
    folders = ["delta1=0.03_turns=0.02", "delta1=0.03_turns=0.03"]
    assert sorted(p.name for p in (out_dir / "runs").iterdir()) == folders
    points = json.loads((out_dir / "sweep.json").read_text())["points"]
    assert [(p["label"], p["run_dir"]) for p in points] == [
        ("delta1=0.03,turns=0.02", f"runs/{folders[0]}"),
        ("delta1=0.03,turns=0.03", f"runs/{folders[1]}"),
    ]
    kept_log = out_dir / "runs" / folders[0] / "log.mcap"
    before = kept_log.stat().st_mtime_ns
    shutil.rmtree(out_dir / "runs" / folders[1])

    done = forcectl("sweep", "--resume", str(out_dir), "-q", timeout=180)
    assert done.returncode == 0, done.stderr
    assert kept_log.stat().st_mtime_ns == before
    assert (out_dir / "runs" / folders[1] / "summary.json").is_file()
    assert [r["status"] for r in table(out_dir)] == ["completed", "completed"]
