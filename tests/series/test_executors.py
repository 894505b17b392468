"""The executors' contract: reports in request order, a run that cannot start or whose
worker dies is reported and the series goes on, the stop flag, Ray's inputs."""

from __future__ import annotations

import json
import multiprocessing
import os
import signal
import sys
from pathlib import Path

import pytest

from forcectl.errors import ForcectlError
from forcectl.run.signals import Terminated
from forcectl.series import ray_cluster
from forcectl.series.executors import execute, open_executor
from forcectl.series.ray_cluster import check_reachable, task_inputs
from forcectl.series.runs import (
    STOP_INTERRUPT,
    STOP_NONE,
    STOP_TERMINATE,
    RunReport,
    RunRequest,
    StopCheck,
)
from forcectl.series.sweep import _kept
from forcectl.spec.load import load_task
from tests.locations import ROBOTS, TASKS
from tests.series.connect_waits import record_connect_waits

WIPE = TASKS / "wipe_circle.yaml"
BAD = ("phases.wipe.force.delta1=-1",)


def test_a_run_that_cannot_start_is_reported_and_the_series_goes_on(tmp_path: Path) -> None:
    """Two requests that fail at load time on one worker: both reported, in order, as
    ``error`` with the loader's message; the folders are never made."""
    requests = [
        RunRequest("bad", WIPE, BAD, tmp_path / "bad"),
        RunRequest("missing", tmp_path / "nowhere.yaml", (), tmp_path / "missing"),
    ]
    started: list[str] = []
    done: list[str] = []
    reports = execute(
        requests, workers=1, on_start=started.append, on_done=lambda r: done.append(r.label)
    )
    assert [r.label for r in reports] == ["bad", "missing"] == started == done
    assert [(r.status, r.exit_code, r.metrics) for r in reports] == [("error", 2, None)] * 2
    assert "force.delta1: Input should be greater than 0" in reports[0].message
    assert reports[1].message == f"{tmp_path / 'nowhere.yaml'}: file not found"
    assert not (tmp_path / "bad").exists()


def test_a_worker_that_dies_costs_only_its_run(tmp_path: Path) -> None:
    """The worker of the first run is killed as it starts (SIGKILL, by its pid): that run is
    reported crashed with the signal, and the next request still runs, on a new worker."""
    killed: list[int] = []

    def kill_the_worker(label: str) -> None:
        if not killed:
            (worker,) = multiprocessing.active_children()
            killed.append(worker.pid or 0)
            os.kill(worker.pid or 0, signal.SIGKILL)

    requests = [
        RunRequest("first", WIPE, (), tmp_path / "first"),
        RunRequest("second", WIPE, BAD, tmp_path / "second"),
    ]
    first, second = execute(requests, workers=1, on_start=kill_the_worker)
    assert (first.status, first.exit_code) == ("crashed", 1)
    assert first.message.startswith("the worker process died (signal 9)")
    assert (second.status, second.exit_code) == ("error", 2)
    assert killed


def test_the_stop_flag() -> None:
    flag = [STOP_NONE]
    check = StopCheck(lambda: flag[0])
    assert check() is False
    flag[0] = STOP_INTERRUPT
    assert check() is True
    flag[0] = STOP_TERMINATE
    with pytest.raises(Terminated):  # the run ends as 'terminated', as on SIGTERM
        check()


def test_the_stop_flag_is_polled_at_most_every_interval() -> None:
    calls: list[int] = []
    check = StopCheck(lambda: calls.append(1) or STOP_NONE, interval=60.0)
    for _ in range(100):
        check()
    assert len(calls) == 1


def test_ray_gets_every_file_a_task_reads() -> None:
    """The sensorless task reads the task, the robot and its friction file; they travel
    under their paths relative to a common folder."""
    files, task_file = task_inputs(load_task(TASKS / "wipe_circle_sensorless.yaml"))
    assert task_file == "tasks/wipe_circle_sensorless.yaml"
    assert set(files) == {task_file, "robots/baxter.yaml", "robots/baxter_friction.yaml"}
    assert files["robots/baxter.yaml"] == (ROBOTS / "baxter.yaml").read_bytes()


def test_ray_not_installed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    message = r"Ray is not installed: pip install 'forcectl\[ray\]'"
    with pytest.raises(ForcectlError, match=message), open_executor("ray"):
        pass


@pytest.mark.parametrize("address", ["127.0.0.1:1", "ray://127.0.0.1:1", "ray://127.0.0.1"])
def test_an_address_nobody_answers(address: str) -> None:
    with pytest.raises(ForcectlError, match=f"cannot reach Ray at {address}"):
        check_reachable(address)


def test_auto_names_a_head_that_is_gone(monkeypatch: pytest.MonkeyPatch) -> None:
    """``auto`` resolves as Ray does (here through RAY_ADDRESS) and is then checked, once,
    waiting at most ``CONNECT_TIMEOUT``: Ray itself would wait minutes for a dead head."""
    monkeypatch.setenv("RAY_ADDRESS", "127.0.0.1:1")
    waits = record_connect_waits(monkeypatch)
    with pytest.raises(ForcectlError, match=r"cannot reach Ray at auto \(.*:1\): "):
        check_reachable("auto")
    assert waits == [ray_cluster.CONNECT_TIMEOUT]


def test_a_resumed_sweep_keeps_only_runs_that_ended_by_themselves(tmp_path: Path) -> None:
    """Completed and failed runs are kept (with their wall time); a run stopped from
    outside, or a folder without a summary (its worker was killed), is removed."""
    from forcectl.series.plan import Point

    outcomes = {"done": "completed", "fault": "failed", "stopped": "terminated"}
    for label, status in outcomes.items():
        (tmp_path / "runs" / label).mkdir(parents=True)
        summary = {"outcome": {"status": status, "exit_code": "0", "message": status}}
        (tmp_path / "runs" / label / "summary.json").write_text(json.dumps(summary))
    (tmp_path / "runs" / "cut").mkdir()
    (tmp_path / "runs" / "cut" / "log.mcap").write_bytes(b"\x89MCAP0\r\n")
    points = [Point(label, {}, ()) for label in [*outcomes, "cut", "never"]]
    stored = {"points": [{"label": "done", "wall_time": 3.5}]}
    kept = _kept(points, tmp_path, stored)
    assert sorted(kept) == ["done", "fault"]
    assert isinstance(kept["done"], RunReport) and kept["done"].wall_time == 3.5
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["done", "fault"]


def test_a_resumed_sweep_finds_its_runs_in_the_folders_of_their_labels(tmp_path: Path) -> None:
    """A label such as ``flat,δ1 0.03 s`` runs in ``runs/flat_delta1_0.03_s``: resuming
    looks there, and keeps the run under its label."""
    from forcectl.series.plan import Point

    done, cut = Point("flat,δ1 0.03 s", {}, ()), Point("flat,δ1 0.3 s", {}, ())
    for point, status in ((done, "completed"), (cut, "interrupted")):
        (tmp_path / "runs" / point.folder).mkdir(parents=True)
        summary = {"outcome": {"status": status, "exit_code": 0, "message": ""}}
        (tmp_path / "runs" / point.folder / "summary.json").write_text(json.dumps(summary))
    kept = _kept([done, cut], tmp_path, {"points": [{"label": done.label, "wall_time": 2.0}]})
    assert list(kept) == ["flat,δ1 0.03 s"]
    assert kept[done.label].out_dir == tmp_path / "runs" / "flat_delta1_0.03_s"
    assert kept[done.label].wall_time == 2.0
    assert [p.name for p in (tmp_path / "runs").iterdir()] == ["flat_delta1_0.03_s"]
