"""``forcectl``: each command is a thin call into ``forcectl.api``; heavy imports stay inside."""

from __future__ import annotations

import json
import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, NoReturn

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

QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")]
ResultsOpt = Annotated[Path, typer.Option(help="Where output folders go.")]
BackendsOpt = Annotated[
    str | None,
    typer.Option(
        help="Comma-separated backends (default: every installed one).", show_default=False
    ),
]

EXIT_USAGE = 2


def _fail(message: str, code: int = EXIT_USAGE) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


Show = Callable[[str, str, float | None], None]
"""``show(description, detail, completed)`` updates the progress bar (``completed``: None
keeps it)."""


@contextmanager
def _progress_bar(quiet: bool, description: str, total: float | None) -> Iterator[Show]:
    """The one progress bar on stderr (gone when done); ``total`` None: no known end."""
    from rich.console import Console
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    with Progress(
        TextColumn("[bold]{task.description}"),
        BarColumn(),
        TextColumn("{task.fields[detail]}"),
        TimeElapsedColumn(),
        console=Console(stderr=True),
        disable=quiet,
        transient=True,
    ) as bar:
        job = bar.add_task(description, total=total, detail="")

        def show(what: str, detail: str, completed: float | None = None) -> None:
            bar.update(job, description=what, detail=detail, completed=completed)

        yield show


@app.command()
def run(
    task: TaskArg = Path("tasks/wipe_circle.yaml"),
    set_: SetOpt = None,
    results: ResultsOpt = Path("results"),
    solver: Annotated[
        str | None, typer.Option(help="Solver backend (default: the task's).")
    ] = None,
    quiet: QuietOpt = False,
    record_problems: Annotated[
        bool,
        typer.Option(
            "--record-problems",
            help="Also log every cycle's solver problem (for 'forcectl compare solvers RUN_DIR').",
        ),
    ] = False,
) -> None:
    """Run a task; writes results/<task>-<UTC time>/ with log.mcap, summary.json, report.md."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        compiled = api.load(task, set_ or [])
        backend = api.backend(solver or compiled.task.spec.solver)
    except ForcectlError as exc:
        _fail(str(exc))
    for warning in compiled.warnings:
        typer.echo(f"warning: {warning}", err=True)
    n_phases = len(compiled.phases)
    with _progress_bar(quiet, compiled.phases[0].name, n_phases) as show:

        def progress(t: float, index: int, name: str) -> None:
            show(name, f"phase {index + 1}/{n_phases}  t = {t:6.2f} s", index + 1)

        try:
            result = api.run(
                compiled, results, backend, progress=progress, record_problems=record_problems
            )
        except ForcectlError as exc:  # the results folder cannot be written
            _fail(str(exc))
    _print_summary(result.metrics, result.out_dir, result.outcome.message, result.outcome.status)
    raise typer.Exit(result.outcome.exit_code)


def _console() -> Any:
    """Standard output; when it is not a terminal (a CI log, a pipe), as wide as the
    tables need, so that no cell is cut at 80 columns."""
    from rich.console import Console

    return Console() if sys.stdout.isatty() else Console(width=1000, soft_wrap=True)


def _table(title: str, header: list[str], rows: list[list[str]]) -> Any:
    """A rich table of plain text: ``[s]`` and ``[mm]`` in headers are units, not markup."""
    from rich.table import Table
    from rich.text import Text

    table = Table(title=Text(title))
    for h in header:
        table.add_column(Text(h))
    for row in rows:
        table.add_row(*(Text(cell) for cell in row))
    return table


def _print_summary(metrics: dict[str, Any], out_dir: Path, message: str, status: str) -> None:

    from forcectl.report.document import PHASE_HEADER, phase_rows

    console = _console()
    console.print(_table(f"{out_dir.name}: {status}", PHASE_HEADER, phase_rows(metrics)))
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
    for warning in compiled.warnings:
        typer.echo(f"warning: {warning}", err=True)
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


compare_app = typer.Typer(no_args_is_help=True, help="Compare solver backends on a task.")
app.add_typer(compare_app, name="compare")


def _print_tables(
    tables: list[tuple[str, list[str], list[list[str]]]], notes: list[str], out_dir: Path
) -> None:

    console = _console()
    for title, header, rows in tables:
        console.print(_table(title, header, rows))
    for note in notes:
        console.print(note)
    console.print(f"results: {out_dir}")


def _names(backends: str | None) -> list[str] | None:
    return [b.strip() for b in backends.split(",") if b.strip()] if backends else None


@compare_app.command("solvers")
def compare_solvers(
    target: Annotated[
        Path,
        typer.Argument(
            help="A run folder recorded with --record-problems (open loop: the same problems "
            "through every backend), or a task file (closed loop: one run per backend).",
            show_default=False,
        ),
    ],
    backends: BackendsOpt = None,
    set_: SetOpt = None,
    results: ResultsOpt = Path("results"),
    stride: Annotated[
        int | None,
        typer.Option(
            help="Replay every n-th recorded problem (open loop; default 1).", show_default=False
        ),
    ] = None,
    quiet: QuietOpt = False,
) -> None:
    """Compare backends: solve time, failures, agreement with the reference, or closed-loop
    force and path error; writes results/compare-<UTC time>/."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        with _progress_bar(quiet, "compare", 1.0) as show:

            def progress(what: str, value: float) -> None:
                if what == "replay":
                    show("replay", f"{value:.0%}", value)
                else:
                    show(what, f"t = {value:6.2f} s", None)

            result = api.compare_solvers(
                target, _names(backends), results, stride, overrides=set_ or [], progress=progress
            )
    except ForcectlError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        _fail("interrupted; nothing written", 130)
    title = f"{result.out_dir.name}: {result.kind.replace('_', ' ')}"
    # the terminal gets the figures; where each backend first falls behind is in report.md
    header, rows = result.header, result.rows
    if result.kind == "open_loop":
        header, rows = header[:-1], [r[:-1] for r in rows]
    _print_tables([(title, header, rows)], result.notes, result.out_dir)
    if result.interrupted:
        raise typer.Exit(130)


@app.command()
def bench(
    tasks: Annotated[
        list[Path] | None,
        typer.Argument(
            help="Task files to record (default: the shipped tasks).", show_default=False
        ),
    ] = None,
    backends: BackendsOpt = None,
    results: ResultsOpt = Path("results"),
    max_problems: Annotated[
        int, typer.Option(help="Recorded problems replayed per task (evenly spaced).")
    ] = 300,
    repeats: Annotated[
        int, typer.Option(help="Generated stacks per point of a scaling study.")
    ] = 20,
    scaling_only: Annotated[bool, typer.Option(help="Skip the recorded tasks.")] = False,
    quiet: QuietOpt = False,
) -> None:
    """Time every backend side by side on recorded and generated stacks (prints figures,
    asserts nothing); writes results/bench-<UTC time>/ with bench.json, report.md, plots."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        with _progress_bar(quiet, "bench", None) as show:

            def progress(what: str, value: float) -> None:
                detail = f"t = {value:6.2f} s" if what.startswith("record") else f"{value:.0%}"
                show(what, detail, None)

            result = api.bench(
                tasks or [],
                _names(backends),
                results,
                max_problems=max_problems,
                repeats=repeats,
                scaling_only=scaling_only,
                progress=progress,
            )
    except ForcectlError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        _fail("interrupted; nothing written", 130)
    _print_tables([(t, h, r) for t, (h, r) in result.tables.items()], result.notes, result.out_dir)


@app.command()
def sweep(
    target: Annotated[
        Path | None,
        typer.Argument(
            help="A task file (with --grid), or a sweep file (forcectl schema --sweep).",
            show_default=False,
        ),
    ] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option(
            help="An axis: KEY=v1,v2,… (KEY as --set takes it; values read as YAML; "
            "repeatable: the product of the axes).",
            show_default=False,
        ),
    ] = None,
    zip_: Annotated[
        bool, typer.Option("--zip", help="Pair the axes' values (equal lengths) instead.")
    ] = False,
    set_: SetOpt = None,
    workers: Annotated[
        int | None,
        typer.Option(help="Runs at once (default: the number of cores).", show_default=False),
    ] = None,
    executor: Annotated[str, typer.Option(help="local (processes) or ray.")] = "local",
    address: Annotated[
        str | None,
        typer.Option(
            help="Ray: auto, host:port or ray://host:port (default: a local instance).",
            show_default=False,
        ),
    ] = None,
    name: Annotated[
        str | None,
        typer.Option(help="Named in the folder (default: the file's).", show_default=False),
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option(
            help="Continue the stopped sweep in this folder (runs with a complete summary "
            "are kept).",
            show_default=False,
        ),
    ] = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
) -> None:
    """Run a task over a grid of parameters, locally or on Ray; writes
    results/sweep-<name>-<UTC time>/ with runs/<label>/, sweep.json, sweep.csv, report.md.
    Exit 0: every run completed; 3: a run did not; 130/143: interrupted/terminated."""
    from forcectl import api
    from forcectl.errors import ForcectlError
    from forcectl.series.progress import rich_progress

    try:
        with rich_progress(quiet) as progress:
            result = api.sweep(
                target,
                grid or [],
                zip_,
                set_ or [],
                workers=workers,
                executor=executor,
                address=address,
                name=name,
                resume=resume,
                results=results,
                progress=progress,
            )
    except ForcectlError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:  # before the first run: nothing written
        _fail("interrupted; nothing written", 130)
    title = f"{result.out_dir.name}: {result.status} ({result.wall_time:.0f} s)"
    _print_tables([(title, result.header, result.rows)], result.notes, result.out_dir)
    raise typer.Exit(result.exit_code)


@app.command("identify-friction")
def identify_friction(
    log: Annotated[
        Path,
        typer.Argument(help="A forcectl log (log.mcap, or its run folder), or a ROS 2 bag (MCAP)."),
    ],
    robot: Annotated[
        Path | None,
        typer.Option(
            help="Robot file (default: the one the log's task names).", show_default=False
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            help="Also write the friction file here (e.g. robots/x_friction.yaml).",
            show_default=False,
        ),
    ] = None,
    topic: Annotated[
        str | None,
        typer.Option(
            help="The sensor_msgs/msg/JointState topic of a ROS 2 bag.", show_default=False
        ),
    ] = None,
    results: ResultsOpt = Path("results"),
) -> None:
    """Fit the friction model (6.11–6.12) per joint to logged unloaded motions; writes a
    friction file with the 2σ of (6.13), and results/identify-<UTC time>/ with a report."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        result = api.identify_friction(log, robot, out, topic, results)
    except ForcectlError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        _fail("interrupted; nothing written", 130)
    notes = [f"weighted deadzone (6.16): {100 * result.identification.fit.deadzone:.4f} %"]
    if result.friction_file is not None:
        notes.append(f"friction file: {result.friction_file}")
    table = ("friction (6.11), Table 7.1 layout", result.header, result.rows)
    _print_tables([table], notes, result.out_dir)


@app.command()
def check(
    baselines: Annotated[
        list[Path] | None,
        typer.Argument(
            help="Baseline files, or folders of them (default: results/baselines/, the "
            "files not marked 'default: false').",
            show_default=False,
        ),
    ] = None,
    update: Annotated[
        bool,
        typer.Option(
            "--update",
            help="Store this run's values in the baseline files (after a reviewed change); "
            "tolerances, bounds and comments are kept.",
        ),
    ] = False,
    junit: Annotated[
        Path | None,
        typer.Option(
            help="Also write JUnit XML here (one test case per metric).", show_default=False
        ),
    ] = None,
    markdown: Annotated[
        Path | None,
        typer.Option(
            help="Also write the Markdown summary here (for a CI page).", show_default=False
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(help="Runs in parallel (default: the number of cores).", show_default=False),
    ] = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
) -> None:
    """Rerun the baselines' tasks and test their metrics: exit 0 when everything holds, 1 on
    a regression, 2 on bad input; writes results/check-<UTC time>/ (runs, check.json,
    report.md)."""
    from forcectl import api
    from forcectl.errors import ForcectlError
    from forcectl.series.check import HEADER

    try:  # no bar in a CI log (stderr not a terminal): it would only add blank lines
        with _progress_bar(quiet or not sys.stderr.isatty(), "check", None) as show:

            def progress(done: int, total: int, running: list[str]) -> None:
                show(
                    "check", f"{done}/{total} runs done; running: {', '.join(running) or '–'}", None
                )

            result = api.check(baselines or [], update, junit, markdown, workers, results, progress)
    except ForcectlError as exc:
        _fail(str(exc))
    except KeyboardInterrupt:
        _fail("interrupted", 130)
    notes = [f"FAIL {r.baseline} {r.metric}: {r.message}" for r in result.failures]
    notes += [f"not run (default: false): {b.path}" for b in result.skipped]
    notes += [f"updated: {path}" for path in result.updated]
    verdict = f"{len(result.failures)} failed" if result.failures else "everything holds"
    title = f"{result.out_dir.name}: {verdict} ({result.wall_time:.0f} s)"
    _print_tables([(title, HEADER, result.table)], notes, result.out_dir)
    raise typer.Exit(result.exit_code)


def main() -> None:  # pragma: no cover
    sys.exit(app())
