"""One run of a compiled task into its own folder: log.mcap, summary.json, report.md.

What ``forcectl run`` does, and what every command that runs tasks (compare, bench) calls.
A compiled task may be run several times, one run after the other (its robot model is
updated in place by each run).
"""

from __future__ import annotations

import contextlib
import datetime as dt
import json
from collections.abc import Callable
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from forcectl.errors import ForcectlError
from forcectl.provenance import plant_provenance, provenance
from forcectl.recording.kept import KeptMessages
from forcectl.recording.process import LogProcess
from forcectl.recording.reader import RunLog, read_log
from forcectl.recording.room import DiskFull, DiskRoom, disk_filled, is_no_space, no_space
from forcectl.recording.writer import LogWriter
from forcectl.report.run_report import write_run_report
from forcectl.run import log_process as log_process_program
from forcectl.run.loop import Runner
from forcectl.run.outcome import EXIT_CRASH, Outcome, Progress, RunProgress
from forcectl.run.signals import sigterm_as_interrupt, sigterm_held
from forcectl.solvers import Backend, get_solver
from forcectl.spec.plant import plant_kind
from forcectl.stack import CompiledTask


@dataclass
class RunResult:
    """A run's folder: its outcome, its summary (``metrics``, summary.json), and on first
    use its log and the task as it ran."""

    out_dir: Path
    outcome: Outcome
    metrics: dict[str, Any]

    @cached_property
    def log(self) -> RunLog:
        """The run's log, read on first use (the report was made without reading it)."""
        return read_log(self.out_dir / "log.mcap")

    @property
    def task(self) -> dict[str, Any]:
        """The task as it ran: validated, every default filled in, ``--set`` applied, and
        the solver used (the log's ``config``)."""
        return self.log.task

    @property
    def task_text(self) -> str:
        """The task file's text when it ran (before ``overrides``)."""
        return self.log.metadata.get("task", {}).get("yaml", "")

    @property
    def overrides(self) -> list[str]:
        """The ``--set`` assignments the run was made with."""
        return list(json.loads(self.log.metadata.get("task", {}).get("overrides", "[]") or "[]"))


def open_run(run_dir: str | Path) -> RunResult:
    """A finished run's folder read back, nothing run again: its summary.json, its
    outcome, and (on first use) its log and the task as it ran. A folder without a
    readable summary is a ``ForcectlError`` naming it (``forcectl report RUN_DIR`` makes
    one from the log)."""
    out_dir = Path(run_dir)
    path = out_dir / "summary.json"
    try:
        summary = json.loads(path.read_text())
    except FileNotFoundError:
        hint = (
            " (forcectl report makes it from log.mcap)" if (out_dir / "log.mcap").is_file() else ""
        )
        raise ForcectlError(f"{out_dir}: not a run folder: no summary.json{hint}") from None
    except (OSError, json.JSONDecodeError) as exc:
        raise ForcectlError(f"{path}: not a readable summary ({exc})") from None
    ended = summary.get("outcome", {})
    code = ended.get("exit_code")
    outcome = Outcome(
        str(ended.get("status", "")),
        int(code) if isinstance(code, int) else EXIT_CRASH,
        str(ended.get("message", "")),
        list(summary.get("warnings", [])),
    )
    return RunResult(out_dir, outcome, summary)


def new_run_dir(results: Path, name: str) -> Path:
    """``results/<name>-<UTC time>``; never an existing folder. A results folder that
    cannot be made is a ``ForcectlError`` (one line), not a traceback."""
    stamp = dt.datetime.now(dt.UTC).strftime("%Y%m%dT%H%M%SZ")
    try:
        results.mkdir(parents=True, exist_ok=True)
        for k in range(1, 1000):
            candidate = results / (f"{name}-{stamp}" + (f"-{k}" if k > 1 else ""))
            try:
                candidate.mkdir()
            except FileExistsError:
                continue
            return candidate
    except OSError as exc:
        raise ForcectlError(
            f"cannot write the results in {results}: {exc.strerror or exc}"
        ) from None
    raise ForcectlError(f"too many runs named {name}-{stamp} in {results}")


def run_task(
    task: CompiledTask,
    results: str | Path = "results",
    solver: str | Backend | None = None,
    progress: Progress | None = None,
    should_stop: Callable[[], bool] | None = None,
    record_problems: bool = False,
    time_limit: float | None = None,
    out_dir: Path | None = None,
    log_process: bool = False,
) -> RunResult:
    """Run every phase, write log.mcap, summary.json, report.md and figures into a new
    ``results/<task>-<UTC time>/`` (or into ``out_dir``, which must not exist).

    ``solver`` is a backend name (default: the task's) or a backend object.
    ``record_problems`` also logs every cycle's solver problem on ``/problem`` (for
    ``forcectl compare solvers RUN_DIR``); it costs log size, not cycle time.
    ``time_limit`` [s of simulated time] stops the run as failed once passed. SIGTERM
    stops it as Ctrl-C does (exit code 143); either way the run is finalised.
    ``log_process`` writes the log, then the report, in a process of their own
    (``forcectl.run.log_process``), on another core: the run's wall time is shorter, but
    where the machine's cores are virtual and share the host's (this project's 2-core
    machine), the second process' work stalls the cycle at times (its p99 with and without:
    ``benchmarks/NOTES.md``).
    """
    spec = task.task.spec
    if solver is None or isinstance(solver, str):
        backend = get_solver(solver or spec.solver)
    else:
        backend = solver
    name = task.task.path.stem
    if out_dir is None:
        out_dir = new_run_dir(Path(results), name)
    else:
        try:
            out_dir.mkdir(parents=True)
        except OSError as exc:
            raise ForcectlError(f"cannot make the run folder {out_dir}: {exc.strerror}") from None
    try:
        with contextlib.ExitStack() as hold:  # a SIGTERM held while the results are written
            return _run_into(
                task, out_dir, backend, progress, should_stop, record_problems, time_limit,
                log_process, hold,
            )  # fmt: skip
    except (RuntimeError, OSError, ForcectlError) as exc:  # the SDK's, the log process'
        if isinstance(exc, DiskFull) or not (is_no_space(exc) or disk_filled(out_dir)):
            raise
        raise no_space(out_dir) from None


def _run_into(
    task: CompiledTask,
    out_dir: Path,
    backend: Backend,
    progress: Progress | None,
    should_stop: Callable[[], bool] | None,
    record_problems: bool,
    time_limit: float | None,
    log_process: bool,
    hold: contextlib.ExitStack,
) -> RunResult:
    """``run_task`` once its folder is made and its backend chosen; ``hold`` ends after
    the run's results are written (``sigterm_held`` is entered into it after the loop)."""
    spec = task.task.spec
    name = task.task.path.stem
    log: LogWriter | LogProcess
    if log_process:
        log = LogProcess(out_dir / "log.mcap", log_process_program.PROGRAM)
    else:
        log = LogWriter(out_dir / "log.mcap", KeptMessages())
    model = task.model
    resolved = spec.model_dump(mode="json")
    resolved["solver"] = backend.name
    outcome: Outcome | None = None
    ended = False
    try:
        log.metadata(
            "task",
            {
                "name": name,
                "path": str(task.task.path),
                "yaml": task.task.path.read_text(),
                "overrides": json.dumps(list(task.task.overrides)),
            },
        )
        log.metadata("config", {"resolved": json.dumps(resolved)})
        plant = plant_kind(spec.plant)
        log.metadata("provenance", {**provenance(), **plant_provenance(plant)})
        log.metadata("plant", {"kind": plant, "config": json.dumps(resolved["plant"])})
        truth = task.sensing.true_friction
        if truth is not None:  # the simulator's friction: identify-friction compares with it
            log.metadata(
                "true_friction",
                {
                    "joints": json.dumps(list(truth.joints)),
                    "theta": json.dumps(truth.theta.tolist()),
                },
            )
        log.metadata(
            "robot",
            {
                "name": model.name,
                "urdf": str(model.urdf),
                "limits": json.dumps(
                    {
                        "names": model.names,
                        "lower": model.lower.tolist(),
                        "upper": model.upper.tolist(),
                        "velocity": model.vel_max.tolist(),
                        "acceleration": model.acc_max.tolist(),
                        "torque": model.tau_max.tolist(),
                    }
                ),
            },
        )
        runner = Runner(
            task, log, backend, progress, should_stop, record_problems, time_limit,
            room=DiskRoom(out_dir),
        )  # fmt: skip
        with sigterm_as_interrupt():
            outcome = runner.run()
        ended = True
    finally:
        hold.enter_context(sigterm_held())  # the loop is over: the results first, whole
        status = outcome or Outcome("crashed", 1, "the run stopped before it finished")
        try:
            log.metadata(
                "outcome",
                {
                    "status": status.status,
                    "exit_code": str(status.exit_code),
                    "message": status.message,
                },
            )
        finally:
            if not ended or isinstance(log, LogWriter):  # a crash goes on as it is
                log.close()
    if outcome.detail:
        (out_dir / "error.txt").write_text(outcome.detail)
    if progress is not None:
        last = task.phases[-1]
        progress(RunProgress(runner.t, last.index, last.name, 1.0, "writing the report"))
    if isinstance(log, LogProcess):
        return RunResult(out_dir, outcome, log.close(out_dir))  # the log, then its report
    # the report from the messages as written (nothing read back); ``RunResult.log``, the
    # whole log with any recorded problems, is read when asked for, as with a log process
    return RunResult(out_dir, outcome, write_run_report(out_dir, log.run_log()))
