"""SIGTERM stops a run as Ctrl-C does: schedulers, CI time-outs, container stops and Ray's
cancellation send it, and the run must still be braked, logged and reported."""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator
from types import FrameType


class Terminated(KeyboardInterrupt):
    """The process received SIGTERM."""


def _raise_terminated(signum: int, frame: FrameType | None) -> None:
    raise Terminated


@contextlib.contextmanager
def sigterm_as_interrupt() -> Iterator[None]:
    """While inside, SIGTERM raises ``Terminated`` (a ``KeyboardInterrupt``) in the main
    thread; elsewhere (a worker thread) it changes nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous)


@contextlib.contextmanager
def sigterm_held() -> Iterator[None]:
    """Inside, a SIGTERM waits and is delivered when the block ends (to whatever handles
    it then): around a run's finalisation, so that a signal that comes while its log,
    summary and report are written (the loop already over) finds them whole. The signal
    is caught and raised again, not blocked: a process-directed signal goes to any thread
    that does not block it, and a run's process has more than one (two at its start, a
    library's; pytest-xdist's worker more), which took it at once. In the main thread
    only (elsewhere it changes nothing)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: pending.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, previous if previous is not None else signal.SIG_DFL)
        if pending:
            signal.raise_signal(signal.SIGTERM)
