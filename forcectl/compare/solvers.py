"""``forcectl compare solvers``: which backends, and on which problems.

Open loop on a run recorded with ``--record-problems``: its problems replayed through every
backend (``forcectl.compare.replay``); closed loop on a task file: one run per backend
(``forcectl.compare.closed_loop``). ``forcectl.api.compare_solvers`` checks every input
before it makes ``results/compare-<UTC time>/``; ``forcectl.compare.document`` fills it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from forcectl.compare.replay import StackReplay, replay, summarise
from forcectl.errors import ForcectlError
from forcectl.recording.reader import read_log
from forcectl.solvers import available_solvers, get_solver, unavailable_solvers
from forcectl.types import StageProgress


@dataclass
class Comparison:
    out_dir: Path
    kind: str
    """``open_loop`` (recorded problems replayed) or ``closed_loop`` (one run per backend)."""
    summary: dict[str, Any]
    header: list[str]
    rows: list[list[str]]
    notes: list[str]
    """Lines for the terminal under the table (unavailable backends, interrupted runs)."""
    interrupted: bool = False


def resolve_backends(names: Sequence[str] | None) -> list[str]:
    """The backends to compare: the named ones (each must be installed), or all installed."""
    if not names:
        return available_solvers()
    for name in names:
        get_solver(name)  # raises SolverUnavailable with an install hint
    return list(dict.fromkeys(names))


def unavailable_notes(asked: Sequence[str] | None) -> list[str]:
    """When every backend was asked for, say which could not run here and how to get them."""
    if asked:
        return []
    return [f"not available here: {name}: {hint}" for name, hint in unavailable_solvers().items()]


def is_recorded_run(target: Path) -> bool:
    """A run folder or its ``log.mcap`` (open loop); anything else is a task file."""
    return target.is_dir() or target.suffix == ".mcap"


def replay_stage(spent: dict[str, float]) -> str:
    """What the replay is doing, for a progress line: which backend costs the most."""
    total = sum(spent.values())
    if total <= 0.0:
        return "replay"
    slowest = max(spent, key=lambda name: spent[name])
    return f"replay ({slowest}: {spent[slowest] / total:.0%} of the solve time)"


def replay_recorded(
    target: Path, names: Sequence[str], stride: int, progress: StageProgress | None = None
) -> tuple[dict[str, Any], list[StackReplay]]:
    """Replay every ``stride``-th problem recorded in ``target`` (a run folder or its
    ``log.mcap``) through ``names``; returns the open-loop summary and the replays."""
    log_path = target / "log.mcap" if target.is_dir() else target
    log = read_log(log_path)
    recorded = log.problems()
    if not recorded:
        raise ForcectlError(
            f"{log_path}: no /problem channel in this log; record the problems with "
            f"'forcectl run TASK.yaml --record-problems'"
        )
    problems = [(phase, problem) for _, phase, problem in recorded[::stride]]

    def step(done: int, total: int, spent: dict[str, float]) -> None:
        if progress is not None:
            progress(replay_stage(spent), done / total)

    stacks = replay(problems, names, step)
    summary = summarise(stacks)
    summary["source"] = str(log_path)
    summary["cycle_time"] = float(log.task.get("cycle_time", 0.004))
    summary["stride"] = stride
    summary["unavailable"] = unavailable_solvers()
    return summary, stacks
