"""Closed-loop comparison: the same task run once per backend, the runs side by side.

Each backend closes the loop with its own answers, so differences compound: a backend that
trades force error for path error (``weighted``) or breaks a limit (``nullspace``) shows it
in the force, the path error and the limit margins. Compute time is the runner's own
per-cycle measure.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from forcectl.compare.replay import REFERENCE
from forcectl.recording.reader import RunLog
from forcectl.run.outcome import RunProgress
from forcectl.run.session import RunResult, run_task
from forcectl.stack import CompiledTask
from forcectl.types import StageProgress as Progress


@dataclass
class BackendRun:
    backend: str
    result: RunResult

    @property
    def log(self) -> RunLog:
        return self.result.log


TIME_LIMIT_FACTOR = 2.0
"""Runs of other backends stop at this multiple of the reference run's duration (+5 s)."""


def run_each(
    task: CompiledTask,
    backends: Sequence[str],
    out_dir: Path,
    progress: Progress | None = None,
) -> list[BackendRun]:
    """Run ``task`` once per backend into ``out_dir/runs/``, the reference backend first;
    an interrupted run (Ctrl-C) ends the series.

    A backend that stalls (a non-strict one may never finish a path) would otherwise run
    to every phase's timeout: the others are stopped, as failed, at
    ``TIME_LIMIT_FACTOR`` times the reference's simulated duration plus 5 s.
    """
    order = sorted(backends, key=lambda name: name != REFERENCE)
    limit: float | None = None
    runs: dict[str, BackendRun] = {}
    for name in order:

        def step(where: RunProgress, name: str = name) -> None:
            if progress is not None:
                progress(name, where.t)

        result = run_task(task, out_dir / "runs", solver=name, progress=step, time_limit=limit)
        runs[name] = BackendRun(name, result)
        if result.outcome.status == "interrupted":  # Ctrl-C stops the comparison, not one run
            break
        if name == REFERENCE and result.outcome.status == "completed":
            duration = float(result.log.column("/solver", "t")[-1])
            limit = TIME_LIMIT_FACTOR * duration + 5.0
    return [runs[name] for name in backends if name in runs]


def _solver_statuses(log: RunLog) -> dict[str, int]:
    statuses = log.strings("/solver", "status")
    return {s: statuses.count(s) for s in sorted(set(statuses))}


def summarise_run(run: BackendRun) -> dict[str, Any]:
    """The figures ``compare`` puts side by side for one backend's run."""
    m = run.result.metrics
    phases = {}
    for name, phase in m["phases"].items():
        force = phase.get("force", {})
        phases[name] = {
            "force_error_rms": force.get("error_rms"),
            "force_steady_mean_abs_error": force.get("steady_mean_abs_error"),
            "force_steady_within_bounds": force.get("steady_within_bounds"),
            "path_error_max_mm": phase.get("path_error_max_mm"),
            "duration": phase["duration"],
        }
    return {
        "run_dir": str(run.result.out_dir),
        "outcome": run.result.outcome.status,
        "message": run.result.outcome.message,
        "warnings": list(run.result.outcome.warnings),
        "solver_statuses": _solver_statuses(run.log),
        "phases": phases,
        "limits": m.get("limits", {}),
        # [s], as every time in compare.json (summary.json's are µs)
        "solve_time": {k: v / 1e6 for k, v in m["compute_time_us"]["solve"].items()},
        "cycle_time": {k: v / 1e6 for k, v in m["compute_time_us"]["cycle"].items()},
        "cycle_budget": float(run.log.task.get("cycle_time", 0.004)),
    }
