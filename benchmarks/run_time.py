"""Benchmark: one whole run (set-up, loop, log, report) of a shipped task, wall and CPU time.

Prints figures (it asserts nothing). Run it under an older commit's interpreter as well to
compare the whole run, not only the cycle the controller times:

    python benchmarks/run_time.py [TASK] [TURNS]
"""

from __future__ import annotations

import sys
import tempfile
import time

from forcectl.api import load, run, shipped_task


def main() -> None:
    name = sys.argv[1] if len(sys.argv) > 1 else "wipe_circle"
    turns = sys.argv[2] if len(sys.argv) > 2 else "1"
    task = load(shipped_task(name), [f"phases.wipe.path.circle.turns={turns}"])
    with tempfile.TemporaryDirectory() as tmp:
        wall, cpu = time.perf_counter(), time.process_time()
        result = run(task, results=tmp)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        cycles = len(result.log.column("/solver", "cycle_time"))
    print(
        f"{name}: {cycles} cycles, wall {wall:.2f} s, CPU {cpu:.2f} s "
        f"({1e6 * cpu / cycles:.0f} µs a cycle, everything included)"
    )


if __name__ == "__main__":
    main()
