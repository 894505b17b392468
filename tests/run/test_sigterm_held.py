"""``sigterm_held``: a SIGTERM that comes while a run's results are written waits for
them, then is delivered (to whatever handles it then)."""

from __future__ import annotations

import os
import signal
import threading
import time

from forcectl.run.signals import sigterm_held


def test_a_sigterm_inside_waits_for_the_end_of_the_block():
    seen: list[str] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: seen.append("delivered"))
    try:
        with sigterm_held():
            os.kill(os.getpid(), signal.SIGTERM)
            seen.append("written")  # the results, while the signal waits
        assert seen == ["written", "delivered"]
    finally:
        signal.signal(signal.SIGTERM, previous)


def test_it_holds_in_a_process_with_threads_of_its_own():
    """A process-directed SIGTERM goes to any thread that does not block it: with a
    second thread alive (a log writer's, a test runner's) the signal must still wait."""
    stop = threading.Event()
    worker = threading.Thread(target=stop.wait, daemon=True)
    worker.start()
    seen: list[str] = []
    previous = signal.signal(signal.SIGTERM, lambda signum, frame: seen.append("delivered"))
    try:
        with sigterm_held():
            os.kill(os.getpid(), signal.SIGTERM)
            time.sleep(0.05)  # time for another thread to take it, were it not held
            seen.append("written")
        assert seen == ["written", "delivered"]
    finally:
        signal.signal(signal.SIGTERM, previous)
        stop.set()
        worker.join()
