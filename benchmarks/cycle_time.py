"""Benchmark: per-cycle compute time of the shipped tasks, split model / constraints / solve.

Prints figures (it asserts nothing). Each task runs end to end, recording as usual; the
figures are the runner's own per-cycle timings read back from the log.

    python benchmarks/cycle_time.py [TASK.yaml ...] [--turns 0.25] [--solver hqp-daqp]
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

import numpy as np

from forcectl.api import SHIPPED_TASKS, load, run, shipped_task

DEFAULT = [shipped_task(name) for name in SHIPPED_TASKS]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="*", help="task files (default: the shipped tasks)")
    parser.add_argument("--turns", type=float, default=0.25, help="circle turns per run")
    parser.add_argument("--solver", default=None, help="backend (default: the task's)")
    args = parser.parse_args()
    tasks = [Path(t) for t in args.tasks] or DEFAULT
    print(f"{'task':24s} {'part':12s} {'median':>9s} {'p99':>9s} {'max':>9s}  [µs]")
    with tempfile.TemporaryDirectory() as tmp:
        for path in tasks:
            task = load(path, [f"phases.wipe.path.circle.turns={args.turns}"])
            result = run(task, results=tmp, solver=args.solver)
            for part in ("model", "constraints", "solve", "cycle"):
                x = result.log.column("/solver", f"{part}_time") * 1e6
                print(
                    f"{path.stem:24s} {part:12s} {np.median(x):9.0f} "
                    f"{np.percentile(x, 99):9.0f} {np.max(x):9.0f}"
                )


if __name__ == "__main__":
    main()
