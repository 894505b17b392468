"""``run``, ``validate``, ``schema``, ``report``: one task or one run folder."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import (
    EXIT_USAGE,
    PlantOpt,
    QuietOpt,
    ResultsOpt,
    SetOpt,
    StrictOpt,
    TaskArg,
    app,
    fail,
    print_summary,
    print_tables,
    progress_bar,
)

DEFAULT_TASK = "wipe_circle"
"""What ``run`` runs when given no task: ``tasks/wipe_circle.yaml`` here, else in the
checkout forcectl was installed from (``api.shipped_task``)."""


@app.command()
def run(
    task: Annotated[
        Path | None,
        typer.Argument(
            help=f"Task file (YAML); default: tasks/{DEFAULT_TASK}.yaml here, else in the "
            "checkout forcectl was installed from (said when used).",
            show_default=False,
            metavar="TASK",
        ),
    ] = None,
    set_: SetOpt = None,
    results: ResultsOpt = Path("results"),
    solver: Annotated[
        str | None,
        typer.Option(
            help="Solver backend: one of {solvers} (default: the task's).",
            show_default=False,
            metavar="NAME",
        ),
    ] = None,
    plant: PlantOpt = None,
    quiet: QuietOpt = False,
    record_problems: Annotated[
        bool,
        typer.Option(
            "--record-problems",
            help="Also log every cycle's solver problem (for 'forcectl compare solvers RUN_DIR').",
        ),
    ] = False,
    log_process: Annotated[
        bool,
        typer.Option(
            "--log-process/--no-log-process",
            help="Write the log and the report in a second process, on another core: a "
            "shorter run (where virtual cores share a busy host, a longer p99 cycle).",
        ),
    ] = True,
    strict: StrictOpt = False,
) -> None:
    """Run a task; writes results/<task>-<UTC time>/ with log.mcap, summary.json, report.md.
    Exit 0 done; 2 bad input; 3 a fault at run time; 4 (--strict) a declared limit not
    held; 130 Ctrl-C; 143 SIGTERM."""
    if log_process:  # its imports overlap the run's own
        from forcectl.run.log_process import start_early

        start_early()
    from forcectl import api
    from forcectl.errors import ForcectlError
    from forcectl.run.outcome import RunProgress, strict_exit_code

    if task is None:
        task = api.shipped_task(DEFAULT_TASK)
        if not task.is_file():
            fail(
                f"no task given, and no tasks/{DEFAULT_TASK}.yaml here or in a checkout of "
                "forcectl: name a task file, 'forcectl run TASK.yaml' (the shipped tasks "
                "are in the tasks/ folder of forcectl's repository)"
            )
        typer.echo(f"no task given: running the default, {task}", err=True)
    try:
        compiled = api.load(task, set_ or [], plant)
        backend = api.backend(solver or compiled.task.spec.solver)
    except ForcectlError as exc:
        fail(str(exc))
    for warning in [*compiled.warnings, api.reach(compiled)]:
        if warning is not None:
            typer.echo(f"warning: {warning}", err=True)
    n_phases = len(compiled.phases)
    with progress_bar(quiet, compiled.phases[0].name, n_phases) as show:

        def progress(where: RunProgress) -> None:
            done = where.phase_index + (where.fraction or 0.0)
            if where.stage != "simulating":
                show(where.stage, f"t = {where.t:.2f} s simulated", n_phases)
                return
            share = f" {100 * where.fraction:3.0f} %" if where.fraction is not None else ""
            show(
                where.phase,
                f"phase {where.phase_index + 1}/{n_phases}{share}  t = {where.t:6.2f} s",
                done,
            )

        try:
            result = api.run(
                compiled,
                results,
                backend,
                progress=progress,
                record_problems=record_problems,
                log_process=log_process,
            )
        except ForcectlError as exc:  # the results folder cannot be written (2), its disk
            fail(str(exc), getattr(exc, "exit_code", EXIT_USAGE))  # filled (3: a fault)
    print_summary(result.metrics, result.out_dir, result.outcome.message, result.outcome.status)
    raise typer.Exit(strict_exit_code(result.outcome.exit_code, [result.metrics], strict))


@app.command()
def validate(task: TaskArg, set_: SetOpt = None) -> None:
    """Check a task file (schema, robot, limits, force-loop stability, paths within reach)
    without running it; prints each force loop's poles and tuning advice (4.27–4.29)."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        compiled = api.load(task, set_ or [])
    except ForcectlError as exc:
        fail(str(exc))
    for warning in [*compiled.warnings, api.reach(compiled)]:
        if warning is not None:
            typer.echo(f"warning: {warning}", err=True)
    for line in [*compiled.notes, *api.force_loops(compiled)]:
        typer.echo(line)
    typer.echo(
        f"{task}: ok ({len(compiled.phases)} phases: "
        + ", ".join(p.name for p in compiled.phases)
        + ")"
    )


@app.command()
def schema(
    sweep: Annotated[
        bool, typer.Option("--sweep", help="The schema of sweep files instead.")
    ] = False,
) -> None:
    """Print the JSON Schema of task files, or of sweep files (for editor completion)."""
    from forcectl import api

    typer.echo(json.dumps(api.sweep_schema() if sweep else api.task_schema(), indent=2))


@app.command()
def report(
    run_dir: Annotated[Path, typer.Argument(help="A run folder with log.mcap.", metavar="RUN_DIR")],
) -> None:
    """Rebuild summary.json, report.md and figures of a run from its log alone."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        metrics = api.rebuild_report(run_dir)
    except ForcectlError as exc:
        fail(str(exc))
    outcome = metrics["outcome"]
    print_summary(metrics, run_dir, outcome.get("message", ""), outcome.get("status", ""))


@app.command()
def robot(
    robot_file: Annotated[
        Path, typer.Argument(help="A robot file (YAML).", show_default=False, metavar="ROBOT")
    ],
) -> None:
    """Check a robot file: its joints and their limits (position, velocity, acceleration,
    effort), tool frames, and what its URDF lacks. Exit 0 (with warnings), 2 if it does
    not load."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        found = api.check_robot(robot_file)
    except ForcectlError as exc:
        fail(str(exc))
    print_tables([(f"{robot_file}", found.header, found.rows)], found.notes, None)
    for warning in found.warnings:
        typer.echo(f"warning: {warning}", err=True)
