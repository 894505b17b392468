"""``forcectl bench``: backends timed side by side on recorded and on generated stacks.

Both parts go through ``forcectl.compare.replay.replay``: every backend solves the same
problems in interleaved rounds in one process, and every answer is checked against the
reference, so a fast backend that is wrong shows it next to its time.

1. **Recorded**: the tasks run once with ``record_problems``; up to
   ``max_problems`` of each log's problems, evenly spaced, are replayed.
2. **Scaling**: generated stacks (``forcectl.bench.stacks``) with 1…10 task levels (below
   a level of bounds) at a fixed number of rows, and with 8, 15 and 29 variables (one arm,
   two arms, more) at a fixed number of levels. The thesis claims a hierarchical
   solver's cost is nearly independent of the number of levels while a cascade grows
   with it (§3.3); this measures it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from forcectl.bench.stacks import generated_stack
from forcectl.compare.replay import StackReplay, replay
from forcectl.run.outcome import RunProgress
from forcectl.run.session import run_task
from forcectl.solvers import HierarchicalProblem
from forcectl.stack import CompiledTask
from forcectl.types import StageProgress as Progress

LEVELS = tuple(range(1, 11))
LEVEL_STUDY_VARIABLES = 15
LEVEL_STUDY_ROWS = 30
VARIABLES = (8, 15, 29)
VARIABLE_STUDY_LEVELS = 5


@dataclass
class Recorded:
    task: str
    run_dir: Path
    outcome: str
    """The recording run's outcome; a run that did not complete gave fewer problems."""
    stacks: list[StackReplay]


def recorded(
    tasks: Sequence[CompiledTask],
    backends: Sequence[str],
    out_dir: Path,
    max_problems: int,
    progress: Progress | None = None,
) -> list[Recorded]:
    """Record each task's problems in ``out_dir/runs`` and replay a spread of them."""
    out = []
    for task in tasks:
        name = task.task.path.stem

        def step(where: RunProgress, name: str = name) -> None:
            if progress is not None:
                progress(f"record {name}", where.t)

        result = run_task(task, out_dir / "runs", progress=step, record_problems=True)
        problems = [(phase, problem) for _, phase, problem in result.log.problems()]
        if len(problems) > max_problems:
            keep = np.unique(np.linspace(0, len(problems) - 1, max_problems).astype(int))
            problems = [problems[i] for i in keep]

        def replayed(done: int, total: int, _spent: object, name: str = name) -> None:
            if progress is not None:
                progress(f"replay {name}", done / total)

        stacks = replay(problems, backends, replayed)
        out.append(Recorded(name, result.out_dir, result.outcome.status, stacks))
    return out


def _study(
    label: str,
    shapes: Sequence[tuple[str, int, int, int]],
    backends: Sequence[str],
    repeats: int,
    seed: int,
    progress: Progress | None,
) -> list[StackReplay]:
    """``shapes``: ``(name, n_variables, task_levels, total_rows)``; ``repeats`` stacks each."""
    rng = np.random.default_rng(seed)
    problems: list[tuple[str, HierarchicalProblem]] = [
        (name, generated_stack(rng, n, p, rows))
        for name, n, p, rows in shapes
        for _ in range(repeats)
    ]

    def step(done: int, total: int, _spent: object) -> None:
        if progress is not None:
            progress(label, done / total)

    return replay(problems, backends, step)


def scaling_levels(
    backends: Sequence[str], repeats: int, seed: int = 1, progress: Progress | None = None
) -> list[StackReplay]:
    """Time against the number of task levels (sharing a fixed row count, bounds above)."""
    shapes = [(f"levels={p}", LEVEL_STUDY_VARIABLES, p, LEVEL_STUDY_ROWS) for p in LEVELS]
    return _study("scaling: levels", shapes, backends, repeats, seed, progress)


def scaling_variables(
    backends: Sequence[str], repeats: int, seed: int = 2, progress: Progress | None = None
) -> list[StackReplay]:
    """Time against the number of variables (rows grow with it: two task rows a variable)."""
    shapes = [(f"variables={n}", n, VARIABLE_STUDY_LEVELS, 2 * n) for n in VARIABLES]
    return _study("scaling: variables", shapes, backends, repeats, seed, progress)
