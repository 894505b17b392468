"""A run's log process, ``python -m forcectl.run.log_process``: it writes the run's
log (``forcectl.recording.process.serve``) and then, when the run has ended by itself, the
run's report from the messages it wrote, with nothing read back; the report's modules and
matplotlib are imported while the run goes, on the other core."""

from __future__ import annotations

import json
import os
import sys
import threading
from pathlib import Path
from typing import Any


def _warm_up() -> None:
    """Import what the report needs while the run goes (matplotlib alone takes a second)."""
    try:
        from forcectl.report.figures import pyplot

        pyplot()
    except Exception:  # the report, if asked for, says what is wrong
        pass


def report(log: Any, run_dir: Path | None, fork: bool = False) -> dict[str, Any] | None:
    """summary.json, report.md, the figures and the Foxglove layout of ``run_dir``; the
    metrics. Nothing without a run folder (a run that crashed). ``fork``: the figures two
    at a time (for a process with no threads at work, as this one is once the log is
    closed and its imports are done)."""
    if run_dir is None:
        return None
    from forcectl.recording import foxglove
    from forcectl.report.document import write_report

    metrics = write_report(run_dir, log, fork)
    (run_dir / foxglove.FILE).write_text(json.dumps(foxglove.layout(), indent=2) + "\n")
    return metrics


def main() -> None:
    # the answer goes on the real standard output; whatever a library prints goes to stderr
    answer = os.fdopen(os.dup(1), "wb")
    os.dup2(2, 1)
    warm = threading.Thread(target=_warm_up, daemon=True)
    warm.start()
    from forcectl.recording.process import serve

    def finish(log: Any, run_dir: Path | None) -> dict[str, Any] | None:
        warm.join()
        return report(log, run_dir, fork=True)

    serve(sys.stdin.buffer, answer, finish)
    answer.close()
    # every file is closed: out without the interpreter's teardown of the run's messages
    # (a tenth of a second the run would wait for)
    os._exit(0)


if __name__ == "__main__":
    main()
