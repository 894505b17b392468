"""The local executor: one spawned worker process per slot, one run at a time each.

A worker process is started fresh (``spawn``: no state forked from the driver), imports
forcectl once and then runs request after request. The driver hands a worker its next
request only when it is free, so "started" means running. A worker that dies (killed,
out of memory) costs only its own run, reported as crashed; its slot gets a new process.
Workers ignore SIGINT: Ctrl-C reaches the whole process group, and it is the driver that
decides, through a shared flag every run polls each cycle, that the runs stop and
finalise.
"""

from __future__ import annotations

import contextlib
import multiprocessing as mp
import signal
import threading
from collections import deque
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Any

from forcectl.series import worker
from forcectl.series.runs import (
    STOP_NONE,
    OnDone,
    OnStart,
    RunReport,
    RunRequest,
    drive,
    read_summary,
    signals_deferred,
)

JOIN_TIMEOUT = 10.0
"""[s] a worker gets to exit after the series before it is terminated."""


@contextmanager
def _sigint_ignored() -> Iterator[None]:
    """SIGINT ignored while inside (main thread only; elsewhere nothing changes)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)


@dataclass
class _Slot:
    process: BaseProcess
    conn: Connection
    index: int | None = None
    """The request it is running."""


class LocalExecutor:
    """Runs on this machine in ``workers`` processes."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._ctx = mp.get_context("spawn")

    def run(
        self,
        requests: Sequence[RunRequest],
        on_start: OnStart | None = None,
        on_done: OnDone | None = None,
    ) -> list[RunReport]:
        flag = self._ctx.Value("b", STOP_NONE, lock=False)
        reports: dict[int, RunReport] = {}
        pending = deque(range(len(requests)))
        slots: list[_Slot] = []

        def finish(slot: _Slot, report: RunReport) -> None:
            assert slot.index is not None
            reports[slot.index] = report
            slot.index = None
            if on_done is not None:
                on_done(report)

        def feed(slot: _Slot) -> None:
            if pending and flag.value == STOP_NONE:
                slot.index = pending.popleft()
                slot.conn.send(requests[slot.index])
                if on_start is not None:
                    on_start(requests[slot.index].label)

        def step() -> None:
            """Wait for a report or a dead worker; hand the free slot its next request."""
            busy = [s for s in slots if s.index is not None]
            ready = wait([s.conn for s in busy] + [s.process.sentinel for s in busy])
            with signals_deferred():
                for slot in busy:
                    report = None
                    if slot.conn in ready or slot.conn.poll():
                        try:
                            report = slot.conn.recv()
                        except (EOFError, OSError):  # died as it answered
                            slot.process.join()
                    if report is None and not slot.process.is_alive():  # died in the run
                        report = self._died(slot, requests)
                        if pending and flag.value == STOP_NONE:
                            slot.conn.close()
                            slots[slots.index(slot)] = replacement = self._start(flag)
                            replacement.index, slot = slot.index, replacement
                    if report is not None:
                        finish(slot, report)
                        feed(slot)

        def busy() -> bool:
            return any(s.index is not None for s in slots)

        def run_all() -> None:
            for _ in range(min(self.workers, len(requests))):
                with signals_deferred():
                    slots.append(self._start(flag))
                    feed(slots[-1])
            while busy():
                step()

        def halt(value: int) -> None:
            flag.value = value

        try:
            return drive(reports, len(requests), run_all, halt, busy, step)
        finally:
            self._stop(slots)

    def _start(self, flag: Any) -> _Slot:
        driver_end, worker_end = self._ctx.Pipe()
        process = self._ctx.Process(
            target=worker.main, args=(worker_end, flag), name="forcectl-worker", daemon=True
        )
        with _sigint_ignored():  # inherited through exec: a Ctrl-C while it starts up
            process.start()
        worker_end.close()
        return _Slot(process, driver_end)

    @staticmethod
    def _died(slot: _Slot, requests: Sequence[RunRequest]) -> RunReport:
        assert slot.index is not None
        request = requests[slot.index]
        code = slot.process.exitcode
        how = f"signal {-code}" if code is not None and code < 0 else f"exit code {code}"
        message = f"the worker process died ({how})"
        return RunReport.crashed(request, message, read_summary(request.out_dir))

    @staticmethod
    def _stop(slots: list[_Slot]) -> None:
        for slot in slots:
            with contextlib.suppress(OSError):  # already gone
                slot.conn.send(None)
        for slot in slots:
            slot.process.join(JOIN_TIMEOUT)
            if slot.process.is_alive():
                slot.process.terminate()
                slot.process.join()
            slot.conn.close()
