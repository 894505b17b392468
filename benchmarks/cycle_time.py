"""Benchmark: per-cycle compute time of the shipped tasks, split model / constraints / solve.

Prints figures (it asserts nothing). Each task runs end to end, recording as usual; the
figures are the runner's own per-cycle timings read back from the log.

    python benchmarks/cycle_time.py [TASK.yaml ...] [--turns 0.25] [--solver hqp-daqp] [--json]

``--json`` prints the figures as one JSON list instead (``benchmarks/page.py`` reads it).
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from forcectl.api import SHIPPED_TASKS, load, run, shipped_task

DEFAULT = [shipped_task(name) for name in SHIPPED_TASKS]
PARTS = ("model", "constraints", "solve", "cycle")


def measure(tasks: list[Path], turns: float, solver: str | None = None) -> list[dict]:
    """One run of each task; per task and part, the median, p99 and max [µs] and the
    cycles."""
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in tasks:
            task = load(path, [f"phases.wipe.path.circle.turns={turns}"])
            result = run(task, results=tmp, solver=solver)
            for part in PARTS:
                x = result.log.column("/solver", f"{part}_time") * 1e6
                out.append(
                    {
                        "task": path.stem,
                        "part": part,
                        "median": float(np.median(x)),
                        "p99": float(np.percentile(x, 99)),
                        "max": float(np.max(x)),
                        "cycles": len(x),
                    }
                )
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tasks", nargs="*", help="task files (default: the shipped tasks)")
    parser.add_argument("--turns", type=float, default=0.25, help="circle turns per run")
    parser.add_argument("--solver", default=None, help="backend (default: the task's)")
    parser.add_argument("--json", action="store_true", help="the figures as JSON")
    args = parser.parse_args()
    rows = measure([Path(t) for t in args.tasks] or DEFAULT, args.turns, args.solver)
    if args.json:
        print(json.dumps(rows))
        return
    print(f"{'task':24s} {'part':12s} {'median':>9s} {'p99':>9s} {'max':>9s}  [µs]")
    for r in rows:
        print(f"{r['task']:24s} {r['part']:12s} {r['median']:9.0f} {r['p99']:9.0f} {r['max']:9.0f}")


if __name__ == "__main__":
    main()
