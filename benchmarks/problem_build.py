"""Benchmark: the cost of building a cycle's ``HierarchicalProblem`` and reading it.

Prints figures (it asserts nothing). The problem has the shape of ``wipe_circle``'s wipe
phase (24 rows over 8 variables in six levels of 7, 6, 1, 1, 2 and 7 rows: joint limits,
force bounds + CLIK, path limits, force, path tracking, joint velocities), so the sizes are
those a controller builds every cycle; its rows are random (seeded), a band, an equality
or one-sided, and always feasible at a random point.

    python benchmarks/problem_build.py [--repeat 7] [--number 20000]
"""

from __future__ import annotations

import argparse
import timeit

import numpy as np

from forcectl.solvers import HierarchicalProblem, Level, get_solver

SIZES = (7, 6, 1, 1, 2, 7)
NAMES = ("joint_limits", "force_bounds+clik", "path_limits", "force", "path_tracking", "qd")


def _wipe_shaped_problem(seed: int = 0) -> HierarchicalProblem:
    rng = np.random.default_rng(seed)
    rows, n = sum(SIZES), 8
    A = rng.standard_normal((rows, n))
    y = A @ rng.standard_normal(n)
    kind = rng.integers(0, 3, rows)  # 0 band, 1 equality, 2 one-sided
    lower = np.where(kind == 1, y, y - rng.uniform(0.1, 1.0, rows))
    upper = np.where(kind == 0, y + rng.uniform(0.1, 1.0, rows), np.where(kind == 1, y, np.inf))
    ends = np.cumsum(SIZES).tolist()
    return HierarchicalProblem.from_stacked(A, lower, upper, ends, list(NAMES))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=7, help="timeit repeats (best kept)")
    parser.add_argument("--number", type=int, default=20000, help="calls per repeat")
    args = parser.parse_args()
    problem = _wipe_shaped_problem()
    A, lower, upper, _ = problem.stacked()
    ends, names = problem.level_ends, [level.name for level in problem.levels]
    first = problem.levels[0]
    hqp = get_solver("hqp")

    def build() -> HierarchicalProblem:
        return HierarchicalProblem.from_stacked(A, lower, upper, ends, names)

    def block() -> None:  # what the ``hqp`` backend reads every cycle
        p = build()
        p.stacked()
        p.level_ends  # noqa: B018

    cases = {
        "from_stacked": build,
        "from_stacked + stacked() + level_ends": block,
        "from_stacked + levels": lambda: tuple(build().levels),  # what the other backends read
        "Level(A, lower, upper, name)": lambda: Level(first.A, first.lower, first.upper, "a"),
        "HierarchicalProblem(levels)": lambda: HierarchicalProblem(problem.levels),
        "hqp.solve(from_stacked(...))": lambda: hqp.solve(build()),
    }
    print(f"problem: {A.shape[0]} rows x {A.shape[1]} variables, {len(ends)} levels")
    print(f"{'case':40s} {'best':>8s} {'median':>8s}  [µs per call]")
    for label, call in cases.items():
        times = timeit.repeat(call, repeat=args.repeat, number=args.number)
        per_call = sorted(t / args.number * 1e6 for t in times)
        print(f"{label:40s} {per_call[0]:8.2f} {per_call[len(per_call) // 2]:8.2f}")


if __name__ == "__main__":
    main()
