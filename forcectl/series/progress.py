"""A sweep's progress on stderr: runs done / total with an ETA, and what each worker runs."""

from __future__ import annotations

import time
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any, Protocol

from forcectl.series.runs import RunReport


class SweepProgress(Protocol):
    """Told by the sweep as it goes (in the driver process)."""

    def begin(self, total: int, done: int) -> None:
        """``total`` runs in the sweep, ``done`` of them already (a resumed sweep)."""

    def start(self, label: str) -> None: ...

    def done(self, report: RunReport) -> None: ...


class _Live:
    """One rich progress row: bar, runs done / total, elapsed, the ETA, then per worker
    slot the run it is on."""

    def __init__(self, bar: Any) -> None:
        self.bar = bar
        self.job = bar.add_task("sweep", total=None, detail="")
        self.slots: list[str | None] = []
        self._done = self._skipped = self._total = 0
        self._t0 = time.monotonic()

    def begin(self, total: int, done: int) -> None:
        self._done = self._skipped = done
        self._total = total
        self._t0 = time.monotonic()
        self.bar.update(self.job, total=total, completed=done)

    def start(self, label: str) -> None:
        if None in self.slots:
            self.slots[self.slots.index(None)] = label
        else:
            self.slots.append(label)
        self._show()

    def done(self, report: RunReport) -> None:
        for i, slot in enumerate(self.slots):
            if slot == report.label:
                self.slots[i] = None
                break
        self._done += 1
        self.bar.update(self.job, completed=self._done)
        self._show()

    def _show(self) -> None:
        now = time.monotonic()
        ran = self._done - self._skipped
        eta = "ETA –"
        if ran:  # the mean pace of the runs finished here, over what is left
            left = (now - self._t0) / ran * (self._total - self._done)
            eta = f"ETA {left // 60:.0f}:{left % 60:02.0f}"
        running = [f"w{i + 1}: {slot}" for i, slot in enumerate(self.slots) if slot]
        self.bar.update(self.job, detail="  ".join([eta, *running]))


class _Deferred:
    """The progress row, shown from ``begin`` on: checks that fail before the runs start
    leave stderr to their one-line message."""

    def __init__(self, quiet: bool) -> None:
        self.quiet = quiet
        self.bar: Any = None
        self.live: _Live | None = None

    def begin(self, total: int, done: int) -> None:
        from rich.console import Console
        from rich.progress import (
            BarColumn,
            MofNCompleteColumn,
            Progress,
            TextColumn,
            TimeElapsedColumn,
        )

        self.bar = Progress(
            TextColumn("[bold]{task.description}"),
            BarColumn(),
            MofNCompleteColumn(),
            TimeElapsedColumn(),
            TextColumn("{task.fields[detail]}"),
            console=Console(stderr=True),
            disable=self.quiet,
            transient=True,
        )
        self.bar.start()
        self.live = _Live(self.bar)
        self.live.begin(total, done)

    def start(self, label: str) -> None:
        if self.live is not None:
            self.live.start(label)

    def done(self, report: RunReport) -> None:
        if self.live is not None:
            self.live.done(report)

    def stop(self) -> None:
        if self.bar is not None:
            self.bar.stop()


@contextmanager
def rich_progress(quiet: bool) -> Iterator[SweepProgress]:
    """The progress row on stderr (gone when done, shown once the runs begin); ``quiet``:
    nothing shown."""
    progress = _Deferred(quiet)
    try:
        yield progress
    finally:
        progress.stop()
