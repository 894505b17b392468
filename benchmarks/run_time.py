"""Benchmark: one whole run (set-up, loop, log, report) of a shipped task, wall and CPU time.

Prints figures (it asserts nothing). Run it under an older commit's interpreter as well to
compare the whole run, not only the cycle the controller times:

    python benchmarks/run_time.py [TASK] [TURNS] [--json]

``--json`` prints the figures as one JSON object instead (``benchmarks/page.py`` reads it).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time

from forcectl.api import load, run, shipped_task


def measure(name: str = "wipe_circle", turns: str = "1") -> dict:
    """One whole run of ``tasks/<name>.yaml``: its cycles, wall and CPU time [s]."""
    task = load(shipped_task(name), [f"phases.wipe.path.circle.turns={turns}"])
    with tempfile.TemporaryDirectory() as tmp:
        wall, cpu = time.perf_counter(), time.process_time()
        result = run(task, results=tmp)
        wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
        cycles = len(result.log.column("/solver", "cycle_time"))
    return {"task": name, "turns": float(turns), "cycles": cycles, "wall": wall, "cpu": cpu}


def main() -> None:
    args = [a for a in sys.argv[1:] if a != "--json"]
    r = measure(*args[:2])
    if "--json" in sys.argv[1:]:
        print(json.dumps(r))
        return
    print(
        f"{r['task']}: {r['cycles']} cycles, wall {r['wall']:.2f} s, CPU {r['cpu']:.2f} s "
        f"({1e6 * r['cpu'] / r['cycles']:.0f} µs a cycle, everything included)"
    )


if __name__ == "__main__":
    main()
