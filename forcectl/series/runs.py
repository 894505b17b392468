"""A series' runs, whichever executor runs them: what is asked (``RunRequest``), what
comes back (``RunReport``), the stop flag a driver shares with its workers, and one run
in a worker (``run_request``). The executors (``forcectl.series.local``,
``forcectl.series.ray_cluster``) and their choice (``forcectl.series.executors``) build on
this module; it imports none of them.
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from forcectl.errors import ForcectlError
from forcectl.run.outcome import EXIT_CRASH, EXIT_INTERRUPTED, EXIT_TERMINATED
from forcectl.run.session import run_task
from forcectl.run.signals import Terminated, sigterm_as_interrupt
from forcectl.series.plant import load_on_plant
from forcectl.stack import compile_task

EXIT_ERROR = 2
"""A run that could not start (its task does not load, its folder cannot be made)."""

STOP_NONE, STOP_INTERRUPT, STOP_TERMINATE = 0, 1, 2
"""The stop flag a driver shares with its workers."""


@dataclass(frozen=True)
class RunRequest:
    label: str
    task: Path
    """The task file."""
    overrides: tuple[str, ...]
    """``--set`` style ``dotted.key=value``."""
    out_dir: Path
    """The run folder to make (it must not exist)."""
    plant: str | None = None
    """``--plant``: the plant to run on (``series.plant``); None: the task's own."""


@dataclass(frozen=True)
class RunReport:
    label: str
    status: str
    """The run's outcome status (completed, failed, interrupted, terminated, crashed),
    ``error`` if it could not start, or ``unreachable`` if the sweep skipped it (its path
    leaves the arm's reach, ``run.reach``)."""
    exit_code: int
    message: str
    metrics: dict[str, Any] | None
    """The run's summary.json, None if it has none."""
    out_dir: Path
    wall_time: float
    """[s]"""

    @classmethod
    def not_run(cls, label: str, out_dir: Path, message: str, status: str = "error") -> RunReport:
        """A run that never started: ``error`` (its task does not load, its folder exists)
        or ``unreachable``; no summary, no time."""
        return cls(label, status, EXIT_ERROR, message, None, out_dir, 0.0)

    @classmethod
    def crashed(
        cls, request: RunRequest, message: str, metrics: dict[str, Any] | None = None
    ) -> RunReport:
        """A run whose worker died or whose files were lost: its time is not known."""
        return cls(
            request.label, "crashed", EXIT_CRASH, message, metrics, request.out_dir, float("nan")
        )


class SeriesInterrupted(KeyboardInterrupt):
    """Ctrl-C or SIGTERM stopped the series; ``reports`` are those received, in request
    order (runs stopped mid-way among them, finalised)."""

    def __init__(self, reports: list[RunReport], terminated: bool) -> None:
        super().__init__("terminated" if terminated else "interrupted")
        self.reports = reports
        self.terminated = terminated


def drive(
    received: dict[int, RunReport],
    count: int,
    run_all: Callable[[], None],
    halt: Callable[[int], None],
    busy: Callable[[], bool],
    collect: Callable[[], None],
) -> list[RunReport]:
    """An executor's series of ``count`` requests, whose reports it puts in ``received``
    (by request index): ``run_all()`` until every one is reported. On Ctrl-C or SIGTERM,
    ``halt(flag)`` tells the runs in flight to stop (``STOP_TERMINATE`` after SIGTERM, so
    that they end as ``terminated``, else ``STOP_INTERRUPT``), ``collect()`` gathers them
    as they finalise while ``busy()`` (a second Ctrl-C does not cut that short), and
    ``SeriesInterrupted`` carries what was received. Returns the reports in request order."""
    with sigterm_as_interrupt():
        try:
            run_all()
        except KeyboardInterrupt as stop:
            terminated = isinstance(stop, Terminated)
            halt(STOP_TERMINATE if terminated else STOP_INTERRUPT)
            while busy():
                try:
                    collect()
                except KeyboardInterrupt:
                    continue
            raise SeriesInterrupted([received[i] for i in sorted(received)], terminated) from None
    return [received[i] for i in range(count)]


OnStart = Callable[[str], None]
OnDone = Callable[[RunReport], None]


class Executor(Protocol):
    """An executor that is ready (connected): ``run`` may be called more than once."""

    workers: int
    """How many runs go on at once."""

    def run(
        self,
        requests: Sequence[RunRequest],
        on_start: OnStart | None = None,
        on_done: OnDone | None = None,
    ) -> list[RunReport]: ...


@contextmanager
def signals_deferred() -> Iterator[None]:
    """SIGINT and SIGTERM held back while inside, delivered on leaving: a report received
    is always recorded before a stop is acted on (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held = {signal.SIGINT, signal.SIGTERM}
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, previous)


def default_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not on Linux
        return os.cpu_count() or 1


class StopCheck:
    """``should_stop`` for a run: True once the driver asks to stop (the run ends as
    ``interrupted``); raises ``Terminated`` when the driver itself got SIGTERM, so the run
    ends as ``terminated``, as a run sent SIGTERM does. ``poll`` reads the shared flag;
    it is called at most every ``interval`` [s]."""

    def __init__(self, poll: Callable[[], int], interval: float = 0.0) -> None:
        self.poll = poll
        self.interval = interval
        self._next = 0.0
        self._flag = STOP_NONE

    def __call__(self) -> bool:
        if self.interval > 0.0:
            now = time.monotonic()
            if now >= self._next:
                self._next = now + self.interval
                self._flag = self.poll()
        else:
            self._flag = self.poll()
        if self._flag == STOP_TERMINATE:
            raise Terminated
        return self._flag == STOP_INTERRUPT


def read_summary(out_dir: Path) -> dict[str, Any] | None:
    """A run folder's summary.json, None when it has none or it cannot be read."""
    try:
        data = json.loads((out_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    return data if isinstance(data, dict) else None


def run_request(request: RunRequest, should_stop: Callable[[], bool]) -> RunReport:
    """Load, override, compile and run one request in this process, on its plant (the
    worker's job)."""
    start = time.perf_counter()

    def report(status: str, code: int, message: str) -> RunReport:
        summary = read_summary(request.out_dir)
        wall = time.perf_counter() - start
        return RunReport(request.label, status, code, message, summary, request.out_dir, wall)

    try:
        task = compile_task(load_on_plant(request.task, request.overrides, request.plant))
        if should_stop():
            return report("interrupted", EXIT_INTERRUPTED, "the series stopped before this run")
        result = run_task(task, out_dir=request.out_dir, should_stop=should_stop)
    except ForcectlError as exc:
        return report("error", EXIT_ERROR, str(exc))
    except KeyboardInterrupt as exc:  # stopped while loading, outside the run loop
        if isinstance(exc, Terminated):
            return report("terminated", EXIT_TERMINATED, "terminated before the run started")
        return report("interrupted", EXIT_INTERRUPTED, "interrupted before the run started")
    except Exception as exc:
        detail = traceback.format_exc()
        if request.out_dir.is_dir():
            (request.out_dir / "error.txt").write_text(detail)
        return report("crashed", EXIT_CRASH, f"internal error: {type(exc).__name__}: {exc}")
    outcome = result.outcome
    return report(outcome.status, outcome.exit_code, outcome.message)
