"""Benchmark: what recording costs a cycle (the log's messages, after the cycle's clock).

Times ``Runner._record`` in-process over one run (a quarter circle by default) and prints
the mean per cycle and the run's wall time. It asserts nothing; alternate it with the
code before a change to compare (the machine's noise is ±15 %).

    python benchmarks/recording_time.py [TASK.yaml] [--turns 0.25] [--log-process]

With ``--log-process`` the log is written by a process of its own (``forcectl run``'s
default): what is timed is then what recording costs the run's process. ``--json`` prints
the figures as one JSON object instead (``benchmarks/page.py`` reads it).
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path
from typing import Any

from forcectl.api import load, run, shipped_task
from forcectl.run import loop


def measure(path: Path, turns: float, log_process: bool) -> dict:
    """One run with ``Runner._record`` timed: its mean per cycle [µs], the cycles, the
    run's wall time [s]."""
    if log_process:  # as forcectl run: the log process' imports overlap the run's
        from forcectl.run.log_process import start_early

        start_early()
    task = load(path, [f"phases.wipe.path.circle.turns={turns}"])
    record = loop.Runner._record
    spent = [0.0, 0]

    def timed(self: Any, *a: Any, **k: Any) -> None:
        t = time.perf_counter()
        record(self, *a, **k)
        spent[0] += time.perf_counter() - t
        spent[1] += 1

    loop.Runner._record = timed  # type: ignore[method-assign]
    try:
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.perf_counter()
            run(task, results=tmp, log_process=log_process)
            wall = time.perf_counter() - t0
    finally:
        loop.Runner._record = record  # type: ignore[method-assign]
    return {
        "task": path.stem,
        "log_process": log_process,
        "recording_us": 1e6 * spent[0] / spent[1],
        "cycles": spent[1],
        "wall": wall,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", nargs="?", default=str(shipped_task("wipe_circle")))
    parser.add_argument("--turns", type=float, default=0.25, help="circle turns")
    parser.add_argument("--log-process", action="store_true", help="the log in a process")
    parser.add_argument("--json", action="store_true", help="the figures as JSON")
    args = parser.parse_args()
    r = measure(Path(args.task), args.turns, args.log_process)
    if args.json:
        print(json.dumps(r))
        return
    print(
        f"{Path(args.task).name}{' (log process)' if args.log_process else ''}: recording "
        f"{r['recording_us']:.1f} µs a cycle over {r['cycles']} cycles; "
        f"run wall time {r['wall']:.2f} s"
    )


if __name__ == "__main__":
    main()
