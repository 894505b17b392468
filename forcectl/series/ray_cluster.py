"""The Ray executor: each run a Ray task; nothing assumes a shared file system.

The driver sends a task its input files as bytes (the task file, the robot file, the
friction files and a URDF given as a plain path: the files a task reads), the worker
stages them in a temporary folder, runs there, and sends the run folder's files back as
bytes; the driver writes them into the request's run folder, ``summary.json`` last, so
a folder without a summary is one that did not arrive whole. The URDFs of packages
(``example-robot-data``) come from the worker's own installation, as forcectl does.

``--address``: none starts a local Ray instance for the series (and stops it after);
``auto`` joins the instance ``ray start`` left running here; ``host:port`` a cluster's
head, ``ray://host:port`` through the Ray client. An address is checked with a bounded
TCP connect first, because Ray itself waits minutes for a head that is not there.
"""

from __future__ import annotations

import logging
import os
import shutil
import socket
import tempfile
from collections import deque
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import replace
from pathlib import Path
from typing import Any

from forcectl.errors import ForcectlError
from forcectl.series.runs import (
    EXIT_CRASH,
    STOP_NONE,
    OnDone,
    OnStart,
    RunReport,
    RunRequest,
    StopCheck,
    default_workers,
    drive,
    run_request,
    signals_deferred,
)
from forcectl.spec.load import LoadedTask, load_task

INSTALL = "pip install 'forcectl[ray]'"
CONNECT_TIMEOUT = 5.0
"""[s] the longest wait for a Ray address to answer."""
CLIENT_PORT = 10001
"""Ray client's default port (``ray://host`` without one)."""
STOP_POLL = 0.25
"""[s] how often a running task asks whether the driver stopped the series."""
WAIT = 0.5
"""[s] the driver's longest wait between checks of the tasks in flight."""


class _StopFlag:
    """The stop flag the driver shares with its Ray tasks (a Ray actor)."""

    def __init__(self) -> None:
        self.value = STOP_NONE

    def set(self, value: int) -> None:
        self.value = value

    def get(self) -> int:
        return self.value


def task_inputs(task: LoadedTask) -> tuple[dict[str, bytes], str]:
    """The files ``task`` reads, as ``{path relative to their common folder: bytes}``, and
    the task file's path in that mapping."""
    paths = {task.path.resolve(), task.robot_path.resolve()}
    if task.robot.urdf.package is None:
        paths.add((task.robot_path.parent / task.robot.urdf.path).resolve())
    sensing = task.spec.sensing
    for declared in (sensing.true_friction, sensing.friction):
        if declared is not None:
            paths.add((task.path.parent / declared).resolve())
    default_friction = task.robot_path.parent / f"{task.robot.name}_friction.yaml"
    if default_friction.is_file():
        paths.add(default_friction.resolve())
    present = sorted(p for p in paths if p.is_file())
    root = Path(os.path.commonpath([p.parent for p in present]))
    files = {p.relative_to(root).as_posix(): p.read_bytes() for p in present}
    return files, task.path.resolve().relative_to(root).as_posix()


def _run_remote(
    request: RunRequest, inputs: dict[str, bytes], task_file: str, flag: Any
) -> tuple[RunReport, dict[str, bytes]]:
    """A Ray task: stage the inputs, run, and return the report and the run folder's
    files (``{relative path: bytes}``)."""
    import ray

    should_stop = StopCheck(lambda: int(ray.get(flag.get.remote())), STOP_POLL)
    with tempfile.TemporaryDirectory(prefix="forcectl-") as tmp:
        staged = Path(tmp) / "inputs"
        for name, data in inputs.items():
            (staged / name).parent.mkdir(parents=True, exist_ok=True)
            (staged / name).write_bytes(data)
        run_dir = Path(tmp) / "runs" / request.out_dir.name
        report = run_request(
            replace(request, task=staged / task_file, out_dir=run_dir), should_stop
        )
        files = {}
        if run_dir.is_dir():
            files = {
                p.relative_to(run_dir).as_posix(): p.read_bytes()
                for p in sorted(run_dir.rglob("*"))
                if p.is_file()
            }
    return replace(report, out_dir=request.out_dir), files


def _write_run(out_dir: Path, files: dict[str, bytes]) -> None:
    """The run folder from the bytes a task returned; ``summary.json`` last."""
    shutil.rmtree(out_dir, ignore_errors=True)  # a write cut short by Ctrl-C: ours
    out_dir.mkdir(parents=True)
    for name in sorted(files, key=lambda n: n == "summary.json"):
        (out_dir / name).parent.mkdir(parents=True, exist_ok=True)
        (out_dir / name).write_bytes(files[name])


def check_reachable(address: str) -> None:
    """A ``ForcectlError`` within ``CONNECT_TIMEOUT`` when nothing answers at ``address``."""
    if address == "auto":  # the instance Ray's own files name, which may be long gone
        try:
            from ray._private.services import canonicalize_bootstrap_address_or_die
        except ImportError:  # pragma: no cover - Ray moved it: Ray's own wait then
            return
        try:
            found = canonicalize_bootstrap_address_or_die("auto")
        except ConnectionError:
            raise ForcectlError(
                "--address auto: no Ray instance runs here (start one with 'ray start --head')"
            ) from None
        _answers(found, address)
        return
    hostport = address.removeprefix("ray://")
    host, _, port_text = hostport.rpartition(":")
    if not host:
        host, port_text = hostport, str(CLIENT_PORT) if address.startswith("ray://") else ""
    if not port_text.isdigit():
        raise ForcectlError(f"--address {address!r}: expected auto, host:port or ray://host:port")
    _answers(f"{host}:{port_text}", address)


def _answers(hostport: str, address: str) -> None:
    host, _, port = hostport.rpartition(":")
    try:
        with socket.create_connection((host.strip("[]"), int(port)), CONNECT_TIMEOUT):
            pass
    except OSError as exc:
        why = exc.strerror or type(exc).__name__
        where = address if address == hostport else f"{address} ({hostport})"
        raise ForcectlError(
            f"cannot reach Ray at {where}: {why} (waited at most {CONNECT_TIMEOUT:g} s)"
        ) from None


class RayExecutor:
    """Runs as Ray tasks, ``workers`` at once (default: the cluster's CPUs)."""

    def __init__(self, ray: Any, workers: int) -> None:
        self._ray = ray
        self.workers = workers

    @classmethod
    @contextmanager
    def connect(cls, workers: int | None, address: str | None) -> Iterator[RayExecutor]:
        """Use the Ray this process is connected to, or connect (start a local instance
        when ``address`` is None) and disconnect afterwards."""
        try:
            import ray
        except ImportError:
            raise ForcectlError(f"Ray is not installed: {INSTALL}") from None
        started = False
        if not ray.is_initialized():
            if address is None:
                options: dict[str, Any] = {  # a new instance, even where one runs
                    "address": "local",
                    "num_cpus": workers or default_workers(),
                    "include_dashboard": False,
                }
            else:
                check_reachable(address)
                options = {"address": address}
            try:
                ray.init(**options, log_to_driver=False, logging_level=logging.WARNING)
            except KeyboardInterrupt:  # Ctrl-C while it starts: leave nothing running
                ray.shutdown()
                raise
            except (ConnectionError, RuntimeError, ValueError) as exc:
                first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
                raise ForcectlError(
                    f"cannot connect to Ray at {address or 'local'}: {first}"
                ) from None
            started = True
        try:
            cpus = int(ray.cluster_resources().get("CPU", 1))
            yield cls(ray, workers or max(cpus, 1))
        finally:
            if started:
                ray.shutdown()

    def run(
        self,
        requests: Sequence[RunRequest],
        on_start: OnStart | None = None,
        on_done: OnDone | None = None,
    ) -> list[RunReport]:
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=0)(_run_remote)
        flag = ray.remote(num_cpus=0)(_StopFlag).remote()
        reports: dict[int, RunReport] = {}
        pending = deque(range(len(requests)))
        in_flight: dict[Any, int] = {}
        stopped = False

        def done(index: int, report: RunReport) -> None:
            reports[index] = report
            if on_done is not None:
                on_done(report)

        def submit() -> None:
            with signals_deferred():
                submit_more()

        def submit_more() -> None:
            while pending and not stopped and len(in_flight) < self.workers:
                index = pending.popleft()
                request = requests[index]
                if request.out_dir.exists():
                    error = f"the run folder {request.out_dir} exists"
                    done(index, RunReport.not_run(request.label, request.out_dir, error))
                    continue
                try:
                    files, task_file = task_inputs(load_task(request.task, request.overrides))
                except (ForcectlError, OSError) as exc:
                    done(index, RunReport.not_run(request.label, request.out_dir, str(exc)))
                    continue
                in_flight[remote.remote(request, files, task_file, flag)] = index
                if on_start is not None:
                    on_start(request.label)

        def collect(timeout: float | None) -> None:
            ready, _ = ray.wait(list(in_flight), num_returns=1, timeout=timeout)
            with signals_deferred():
                for ref in ready:
                    receive(ref)

        def receive(ref: Any) -> None:
            index = in_flight[ref]
            request = requests[index]
            try:
                report, files = ray.get(ref)
                _write_run(request.out_dir, files)
            except OSError as exc:
                message = f"the run's files cannot be written here: {exc}"
                report = replace(report, status="crashed", exit_code=EXIT_CRASH, message=message)
            except ray.exceptions.RayError as exc:
                first = str(exc).strip().splitlines()[0] if str(exc).strip() else ""
                report = RunReport.crashed(
                    request, f"the Ray task failed: {type(exc).__name__}: {first}"
                )
            del in_flight[ref]
            done(index, report)

        def run_all() -> None:
            submit()
            while in_flight:
                collect(WAIT)
                submit()

        def halt(value: int) -> None:
            nonlocal stopped
            stopped = True
            flag.set.remote(value)

        # stopped, the runs stop within STOP_POLL and finalise
        return drive(
            reports, len(requests), run_all, halt, lambda: bool(in_flight), lambda: collect(None)
        )
