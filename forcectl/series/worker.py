"""A local worker process's entry point (``spawn``). It imports nothing heavy before it
has limited the BLAS libraries to one thread: with one run per core, their own threads
only compete for the cores (``benchmarks/NOTES.md`` has the figures)."""

from __future__ import annotations

import os
import signal
from multiprocessing.connection import Connection
from typing import Any

THREADS = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")
"""Set to 1 unless the user set them."""


def main(conn: Connection, flag: Any) -> None:
    """Run the requests ``conn`` sends, one at a time, until it sends None or closes;
    SIGINT is the driver's to act on (it sets ``flag``, which every run polls)."""
    for name in THREADS:
        os.environ.setdefault(name, "1")
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    # the driver starts workers with both held back (a mask survives exec): SIGTERM to a
    # worker must still finalise its run
    signal.pthread_sigmask(signal.SIG_UNBLOCK, {signal.SIGINT, signal.SIGTERM})
    from forcectl.series.runs import StopCheck, run_request

    should_stop = StopCheck(lambda: int(flag.value))
    while True:
        try:
            request = conn.recv()
        except (EOFError, OSError):  # the driver is gone
            return
        if request is None:
            return
        report = run_request(request, should_stop)
        try:
            conn.send(report)
        except (BrokenPipeError, EOFError, OSError):  # the driver died (SIGKILL) meanwhile:
            return  # the run's folder is written; a resumed sweep finds it
