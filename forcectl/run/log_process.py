"""A run's log process, ``python -m forcectl.run.log_process``: it writes the run's
log (``forcectl.recording.process.serve``) and then, when the run has ended by itself, the
run's report from the messages it wrote, with nothing read back; the report's modules and
matplotlib are imported while the run goes, on the other core."""

from __future__ import annotations

import importlib
import os
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from forcectl.recording.cycle_row import CycleRow


PROGRAM = "forcectl.run.log_process"
"""What ``LogProcess`` starts: ``python -m`` this module."""


def start_early() -> None:
    """The next run's log process, started before the run's own imports (``forcectl
    run``): it has imported what the torques need when the run's first rows come."""
    from forcectl.recording.process import start_spare

    start_spare(PROGRAM)


def _warm_up() -> None:
    """Import what the rows' torques and the report need while the run starts and goes:
    the robot model first (its first rows wait for it), then matplotlib (a second)."""
    try:
        importlib.import_module("forcectl.run.motor_torques")  # first: the rows wait for it
        import numpy.ma  # noqa: F401  (numpy's median imports it on first use)

        import forcectl.report.run_report  # noqa: F401  (its metrics and figures)
        from forcectl.report.plotting import pyplot

        pyplot()
    except Exception:  # the report, if asked for, says what is wrong
        pass


def main() -> None:
    # the answer goes on the real standard output; whatever a library prints goes to stderr
    answer = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    warm = threading.Thread(target=_warm_up, daemon=True)
    warm.start()
    from forcectl.recording.process import serve

    def finish(log: Any, run_dir: Path | None) -> dict[str, Any] | None:
        """The run's report (none for a run that crashed), its figures two at a time: no
        thread of this process is at work by then."""
        if run_dir is None:
            return None
        warm.join()
        from forcectl.report.run_report import write_run_report

        return write_run_report(run_dir, log, fork=True)

    def torques(recipe: bytes) -> Callable[[CycleRow], None]:
        from forcectl.run.motor_torques import MotorTorques

        return MotorTorques.from_recipe(recipe).fill_alone

    _held = serve(sys.stdin.buffer, answer, finish, torques)  # the run's messages, never freed
    answer.close()
    # every file is closed: out without freeing the run's messages or the interpreter's
    # teardown, each a tenth of a second the run would wait for
    os._exit(0)


if __name__ == "__main__":
    main()
