"""``forcectl``: each command is a thin call into ``forcectl.api``; heavy imports stay inside."""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Annotated, Any

import typer

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    help="Run declared force-controlled robot tasks (hierarchical QP every cycle).",
)

TaskArg = Annotated[Path, typer.Argument(help="Task file (YAML).", show_default=False)]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set", help="Override a field: dotted.key=value (repeatable).", show_default=False
    ),
]

EXIT_USAGE = 2


def _fail(message: str, code: int = EXIT_USAGE) -> None:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


@app.command()
def run(
    task: TaskArg = Path("tasks/wipe_circle.yaml"),
    set_: SetOpt = None,
    results: Annotated[Path, typer.Option(help="Where run folders go.")] = Path("results"),
    solver: Annotated[
        str | None, typer.Option(help="Solver backend (default: the task's).")
    ] = None,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
) -> None:
    """Run a task; writes results/<task>-<UTC time>/ with log.mcap, summary.json, report.md."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        compiled = api.load(task, set_ or [])
        if solver is not None:
            from forcectl.solvers import get_solver

            get_solver(solver)
    except ForcectlError as exc:
        _fail(str(exc))
    console = Console(stderr=True)
    n_phases = len(compiled.phases)
    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("phase {task.completed:.0f}/{task.total:.0f}"),
        TextColumn("t = {task.fields[t]:6.2f} s"),
        TimeElapsedColumn(),
        console=console,
        disable=quiet,
        transient=True,
    ) as bar:
        job = bar.add_task(compiled.phases[0].name, total=n_phases, t=0.0)

        def progress(t: float, index: int, name: str) -> None:
            bar.update(job, completed=index + 1, description=name, t=t)

        result = api.run(compiled, results, solver=solver, progress=progress)
    _print_summary(result.metrics, result.out_dir, result.outcome.message, result.outcome.status)
    raise typer.Exit(result.outcome.exit_code)


def _print_summary(metrics: dict[str, Any], out_dir: Path, message: str, status: str) -> None:
    from rich.console import Console
    from rich.table import Table

    from forcectl.report.document import PHASE_HEADER, phase_rows

    console = Console()
    table = Table(*PHASE_HEADER, title=f"{out_dir.name}: {status}")
    for row in phase_rows(metrics):
        table.add_row(*row)
    console.print(table)
    ct = metrics["compute_time"]
    console.print(
        "compute per cycle [µs]: "
        + ", ".join(
            f"{k} median {v['median'] * 1e6:.0f} / p99 {v['p99'] * 1e6:.0f}" for k, v in ct.items()
        )
    )
    for w in metrics["warnings"]:
        console.print(f"[yellow]warning:[/] {w}")
    if status != "completed":
        console.print(f"[red]{status}:[/] {message}")
    console.print(f"results: {out_dir}")


@app.command()
def validate(task: TaskArg, set_: SetOpt = None) -> None:
    """Check a task file (schema, robot, limits, force-loop stability) without running it."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        compiled = api.load(task, set_ or [])
    except ForcectlError as exc:
        _fail(str(exc))
    typer.echo(
        f"{task}: ok ({len(compiled.phases)} phases: "
        + ", ".join(p.name for p in compiled.phases)
        + ")"
    )


@app.command()
def schema() -> None:
    """Print the JSON Schema of task files (for editor completion)."""
    from forcectl.spec.task import TaskSpec

    typer.echo(json.dumps(TaskSpec.model_json_schema(), indent=2))


@app.command()
def report(run_dir: Annotated[Path, typer.Argument(help="A run folder with log.mcap.")]) -> None:
    """Rebuild summary.json, report.md and figures of a run from its log alone."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        metrics = api.rebuild_report(run_dir)
    except ForcectlError as exc:
        _fail(str(exc))
    outcome = metrics["outcome"]
    _print_summary(metrics, run_dir, outcome.get("message", ""), outcome.get("status", ""))


def main() -> None:  # pragma: no cover
    sys.exit(app())
