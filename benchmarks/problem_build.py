"""Benchmark: the cost of building a cycle's ``HierarchicalProblem`` and reading it.

Prints figures (it asserts nothing). The problem has the shape of ``wipe_circle``'s wipe
phase (24 rows over 8 variables in six levels of 7, 6, 1, 1, 2 and 7 rows: joint limits,
force bounds + CLIK, path limits, force, path tracking, joint velocities), so the sizes are
those a controller builds every cycle; its rows are random (seeded), a band, an equality
or one-sided, and always feasible at a random point. ``--against REV`` times the same calls
on ``forcectl/solvers/problem.py`` of commit REV too, interleaved with today's.

    python benchmarks/problem_build.py [--repeat 9] [--number 20000] [--against REV] [--json]

``--json`` prints the figures as one JSON object instead (``benchmarks/page.py`` reads it).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import subprocess
import sys
import tempfile
import timeit
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

import numpy as np

from forcectl.solvers import get_solver, problem

SIZES = (7, 6, 1, 1, 2, 7)
NAMES = ("joint_limits", "force_bounds+clik", "path_limits", "force", "path_tracking", "qd")


def _wipe_shaped_rows(seed: int = 0) -> tuple[np.ndarray, np.ndarray, np.ndarray, list[int]]:
    rng = np.random.default_rng(seed)
    rows, n = sum(SIZES), 8
    A = rng.standard_normal((rows, n))
    y = A @ rng.standard_normal(n)
    kind = rng.integers(0, 3, rows)  # 0 band, 1 equality, 2 one-sided
    lower = np.where(kind == 1, y, y - rng.uniform(0.1, 1.0, rows))
    upper = np.where(kind == 0, y + rng.uniform(0.1, 1.0, rows), np.where(kind == 1, y, np.inf))
    return A, lower, upper, np.cumsum(SIZES).tolist()


def _module_at(rev: str, folder: Path) -> ModuleType:
    """``forcectl/solvers/problem.py`` as it was at ``rev``, imported under another name."""
    root = Path(__file__).resolve().parents[1]
    text = subprocess.run(
        ["git", "show", f"{rev}:forcectl/solvers/problem.py"],
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    # before the row check moved into the neutral kernels it was hqp's core's, the same test
    text = text.replace(
        "from forcectl.solvers._lexqp import rows_usual",
        "from forcectl._kernels import rows_valid as rows_usual",
    )
    path = folder / f"problem_{rev}.py"
    path.write_text(text)
    spec = importlib.util.spec_from_file_location(path.stem, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[path.stem] = module
    spec.loader.exec_module(module)
    return module


def _cases(m: ModuleType) -> dict[str, Callable[[], object]]:
    """The calls timed, on the problem module ``m``."""
    A, lower, upper, ends = _wipe_shaped_rows()
    names = list(NAMES)
    build = m.HierarchicalProblem.from_stacked
    starts = [0, *ends[:-1]]
    levels = [
        m.Level(A[a:b], lower[a:b], upper[a:b], name)
        for a, b, name in zip(starts, ends, names, strict=True)
    ]
    hqp = get_solver("hqp")

    def block() -> None:  # what the ``hqp`` backend reads every cycle
        p = build(A, lower, upper, ends, names)
        p.stacked()
        p.level_ends  # noqa: B018

    return {
        "from_stacked": lambda: build(A, lower, upper, ends, names),
        "from_stacked + stacked() + level_ends": block,
        # what the other backends read
        "from_stacked + every level": lambda: tuple(build(A, lower, upper, ends, names).levels),
        "Level(A, lower, upper, name), 7 rows": lambda: m.Level(A[:7], lower[:7], upper[:7], "a"),
        "HierarchicalProblem(levels)": lambda: m.HierarchicalProblem(levels),
        "hqp.solve(from_stacked(...))": lambda: hqp.solve(build(A, lower, upper, ends, names)),
    }


def measure(repeat: int, number: int, against: str | None = None) -> dict[str, dict[str, float]]:
    """``{call: {module label: best µs a call}}`` (labels ``now`` and ``against``)."""
    with tempfile.TemporaryDirectory() as tmp:
        modules = {"now": problem}
        if against:
            modules[against] = _module_at(against, Path(tmp))
        cases = {label: _cases(m) for label, m in modules.items()}
        best = {case: dict.fromkeys(modules, float("inf")) for case in cases["now"]}
        for _ in range(repeat):  # interleaved: every module sees the same load
            for case in best:
                for label in modules:
                    t = timeit.timeit(cases[label][case], number=number) / number
                    best[case][label] = min(best[case][label], t * 1e6)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=9, help="timeit repeats (best kept)")
    parser.add_argument("--number", type=int, default=20000, help="calls per repeat")
    parser.add_argument("--against", help="a commit whose problem module is timed too")
    parser.add_argument("--json", action="store_true", help="the figures as JSON")
    args = parser.parse_args()
    best = measure(args.repeat, args.number, args.against)
    if args.json:
        print(json.dumps(best))
        return
    modules = ["now", *([args.against] if args.against else [])]
    print(f"{sum(SIZES)} rows x 8 variables, {len(SIZES)} levels; best of {args.repeat} [µs]")
    print(f"{'call':40s}" + "".join(f"{label:>12s}" for label in modules))
    for case, by_module in best.items():
        print(f"{case:40s}" + "".join(f"{by_module[label]:12.2f}" for label in modules))


if __name__ == "__main__":
    main()
