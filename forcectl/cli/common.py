"""What every command shares: the app, common options, errors, progress and tables."""

from __future__ import annotations

import sys
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Annotated, Any, NoReturn

import typer

from forcectl.cli.helptext import HELP_OPTIONS

app = typer.Typer(
    add_completion=False,
    no_args_is_help=True,
    context_settings=HELP_OPTIONS,
    help="Run declared force-controlled robot tasks (hierarchical QP every cycle).",
)


def _version(show: bool) -> None:
    if show:
        from importlib.metadata import version

        typer.echo(f"forcectl {version('forcectl')}")
        raise typer.Exit()


@app.callback()
def _main(
    version: Annotated[
        bool,
        typer.Option(
            "--version", callback=_version, is_eager=True, help="Print the version and exit."
        ),
    ] = False,
) -> None:
    """Run declared force-controlled robot tasks (hierarchical QP every cycle)."""


TaskArg = Annotated[
    Path, typer.Argument(help="Task file (YAML).", show_default=False, metavar="TASK")
]
SetOpt = Annotated[
    list[str] | None,
    typer.Option(
        "--set",
        help="Override a field: dotted.key=value (repeatable).",
        show_default=False,
        metavar="KEY=VALUE",
    ),
]

WorkersOpt = Annotated[
    int | None,
    typer.Option(
        help="Runs at once (default: the number of cores).", show_default=False, metavar="N"
    ),
]
ExecutorOpt = Annotated[
    str, typer.Option(help="Where the runs execute: one of {executors}.", metavar="NAME")
]
AddressOpt = Annotated[
    str | None,
    typer.Option(
        help="Ray: auto, host:port or ray://host:port (default: a local instance).",
        show_default=False,
        metavar="ADDRESS",
    ),
]
StrictOpt = Annotated[
    bool,
    typer.Option(
        "--strict",
        help="Exit 4 when a run broke a declared limit (summary.json checks: joint "
        "limits, ṡ, force bounds, contact force, the cycle budget), for CI.",
    ),
]
QuietOpt = Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")]
PlantOpt = Annotated[
    str | None,
    typer.Option(
        help="The plant to run on: kinematic or mujoco (default: the task's plant:; a "
        "task's own MuJoCo options are kept).",
        show_default=False,
        metavar="NAME",
    ),
]
ResultsOpt = Annotated[Path, typer.Option(help="Where output folders go.", metavar="DIR")]
BackendsOpt = Annotated[
    str | None,
    typer.Option(
        help="Comma-separated backends, of {solvers} (default: every installed one).",
        show_default=False,
        metavar="NAMES",
    ),
]

EXIT_USAGE = 2


def fail(message: str, code: int = EXIT_USAGE) -> NoReturn:
    typer.echo(f"error: {message}", err=True)
    raise typer.Exit(code)


Show = Callable[[str, str, float | None], None]
"""``show(description, detail, completed)`` updates the progress bar (``completed``: None
keeps it)."""


@contextmanager
def progress_bar(quiet: bool, description: str, total: float | None) -> Iterator[Show]:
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


def console() -> Any:
    """Standard output; when it is not a terminal (a CI log, a pipe), as wide as the
    tables need, so that no cell is cut at 80 columns."""
    from rich.console import Console

    return Console() if sys.stdout.isatty() else Console(width=1000, soft_wrap=True)


def table(title: str, header: list[str], rows: list[list[str]]) -> Any:
    """A rich table of plain text: ``[s]`` and ``[mm]`` in headers are units, not markup.
    A cell too wide for its column folds onto the next line, never cut with rich's "…"
    (``fit_columns`` keeps its words whole where they fit)."""
    from rich.table import Table
    from rich.text import Text

    table = Table(title=Text(title))
    for h in header:
        table.add_column(Text(h), overflow="fold")
    for row in rows:
        table.add_row(*(Text(cell) for cell in row))
    return table


def fit_columns(table: Any, out: Any) -> bool:
    """Column widths for ``table`` on ``out`` (a rich Console) that keep every word whole
    (a number, a phase name, a unit), the widest columns narrowed alike but none below
    its longest word; rich's own squeezing also narrows the widest alike, but below their
    words, and cuts those. False, and the table left as it is, when even the words
    cannot stand side by side."""
    from rich.measure import Measurement

    sizes = [
        [Measurement.get(out, out.options, cell) for cell in (column.header, *column.cells)]
        for column in table.columns
    ]
    words = [max(m.minimum for m in column) for column in sizes]
    lines = [max(m.maximum for m in column) for column in sizes]
    unbounded = out.options.update_width(10 * sum(lines) + 100)  # no clamp to the terminal
    borders_and_padding = Measurement.get(out, unbounded, table).minimum - sum(words)
    room = out.width - borders_and_padding
    if sum(words) > room:
        return False
    if sum(lines) <= room:
        return True

    def widths(level: int) -> list[int]:
        return [max(w, min(n, level)) for w, n in zip(words, lines, strict=True)]

    level = max(lines)
    while sum(widths(level)) > room:
        level -= 1
    for column, width in zip(table.columns, widths(level), strict=True):
        column.width = width
    return True


def print_table(out: Any, title: str, header: list[str], rows: list[list[str]]) -> None:
    """``table`` printed on ``out`` with its words whole (``fit_columns``); where they do
    not fit side by side, transposed (a row per column: a run's phases become columns) if
    that fits, else the one with fewer columns, its cells folded."""
    shown = table(title, header, rows)
    if not fit_columns(shown, out):
        columns = [[h, *(row[i] for row in rows)] for i, h in enumerate(header)]
        transposed = table(title, columns[0], columns[1:])
        if fit_columns(transposed, out) or len(transposed.columns) < len(shown.columns):
            shown = transposed
    out.print(shown)


def print_summary(metrics: dict[str, Any], out_dir: Path, message: str, status: str) -> None:

    from rich.text import Text

    from forcectl.report.checks import failed_checks
    from forcectl.report.contact_estimate import estimate_lines
    from forcectl.report.run_report import check_line, checks_verdict, phase_table, plant_line

    out = console()
    print_table(out, f"{out_dir.name}: {status}", *phase_table(metrics))
    ct = metrics["compute_time_us"]
    out.print(
        "compute per cycle [µs]: "
        + ", ".join(f"{k} median {v['median']:.0f} / p99 {v['p99']:.0f}" for k, v in ct.items())
    )
    if metrics.get("tracking_error_peak") is not None:  # a plant that does not follow exactly
        out.print(plant_line(metrics), markup=False, highlight=False)
    for line in estimate_lines(metrics["phases"]):
        out.print(line, markup=False, highlight=False)
    checks = metrics.get("checks", {})
    failed = failed_checks(metrics)
    if checks and not failed:
        out.print(f"limits: {checks_verdict(checks, False)}", markup=False, highlight=False)
    for name, check in failed.items():
        out.print(Text(check_line(name, check), style="red"))
    for w in metrics["warnings"]:
        out.print(f"[yellow]warning:[/] {w}")
    if status != "completed":
        out.print(f"[red]{status}:[/] {message}")
    out.print(f"results: {out_dir}")


def print_tables(
    tables: list[tuple[str, list[str], list[list[str]]]],
    notes: list[str],
    out_dir: Path | None,
) -> None:

    out = console()
    for title, header, rows in tables:
        print_table(out, title, header, rows)
    for note in notes:
        out.print(note)
    if out_dir is not None:
        out.print(f"results: {out_dir}")


def names(backends: str | None) -> list[str] | None:
    return [b.strip() for b in backends.split(",") if b.strip()] if backends else None
