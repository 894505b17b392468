"""Where the runs of a series execute: local worker processes, or Ray tasks (chosen here;
what both take and give back is ``forcectl.series.runs``).

Both executors take the same ``RunRequest`` (a task file, ``--set`` overrides, the run
folder to make) and give back the same ``RunReport``; a worker loads, overrides and
compiles its point itself and runs it into an ordinary run folder. A run that fails or
crashes is reported, never raised. Ctrl-C or SIGTERM to the driver stops the series: the
runs in flight are told to stop, finalise their logs (outcome ``interrupted``, or
``terminated`` after SIGTERM) and are reported, and ``SeriesInterrupted`` (a
``KeyboardInterrupt``) carries every report received.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from contextlib import AbstractContextManager, contextmanager
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from forcectl.errors import ForcectlError

if TYPE_CHECKING:  # the runs import the whole run: not for the CLI's help (EXECUTORS)
    from forcectl.series.runs import Executor, OnDone, OnStart, RunReport, RunRequest

EXECUTORS = ("local", "ray")


@dataclass(frozen=True)
class ExecutorChoice:
    """The executor a series asks for: ``kind`` (``local`` or ``ray``), ``workers`` at once
    (default: the cores, or the cluster's CPUs) and Ray's ``address`` (default a local
    instance)."""

    kind: str = "local"
    workers: int | None = None
    address: str | None = None

    def open(self) -> AbstractContextManager[Executor]:
        """``open_executor`` with this choice."""
        return open_executor(self.kind, self.workers, self.address)

    def record(self, ready: Executor) -> dict[str, Any]:
        """What a series' record says of its executor (``ready``: the one opened)."""
        return {"kind": self.kind, "workers": ready.workers, "address": self.address}


@contextmanager
def open_executor(
    executor: str = "local", workers: int | None = None, address: str | None = None
) -> Iterator[Executor]:
    """Check and connect an executor before anything is written (a ``ForcectlError``, one
    line, when Ray is missing or its address unreachable); disconnect afterwards."""
    if executor not in EXECUTORS:
        raise ForcectlError(f"--executor {executor!r}: expected one of {', '.join(EXECUTORS)}")
    if workers is not None and workers < 1:
        raise ForcectlError(f"--workers must be >= 1, got {workers}")
    if executor == "local":
        if address is not None:
            raise ForcectlError("--address applies to --executor ray")
        from forcectl.series.local import LocalExecutor
        from forcectl.series.runs import default_workers

        yield LocalExecutor(workers or default_workers())
        return
    from forcectl.series.ray_cluster import RayExecutor

    with RayExecutor.connect(workers, address) as ray_executor:
        yield ray_executor


def execute(
    requests: Sequence[RunRequest],
    workers: int | None = None,
    executor: str = "local",
    address: str | None = None,
    on_start: OnStart | None = None,
    on_done: OnDone | None = None,
) -> list[RunReport]:
    """Run every request (``workers`` at once, default the number of cores) and return the
    reports in request order; ``on_start(label)`` and ``on_done(report)`` are called in
    this process as runs start and end. Raises ``SeriesInterrupted`` on Ctrl-C/SIGTERM."""
    with open_executor(executor, workers, address) as ready:
        return ready.run(requests, on_start, on_done)
