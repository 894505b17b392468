"""``sweep`` and ``check``: series of runs and regression baselines."""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import (
    AddressOpt,
    ExecutorOpt,
    PlantOpt,
    QuietOpt,
    ResultsOpt,
    SetOpt,
    StrictOpt,
    WorkersOpt,
    app,
    fail,
    print_tables,
    progress_bar,
)


@app.command()
def sweep(
    target: Annotated[
        Path | None,
        typer.Argument(
            help="A task file (with --grid), or a sweep file (forcectl schema --sweep).",
            show_default=False,
            metavar="TASK|SWEEP",
        ),
    ] = None,
    grid: Annotated[
        list[str] | None,
        typer.Option(
            help="An axis: KEY=v1,v2,… (KEY as --set takes it; values read as YAML; "
            "repeatable: the product of the axes).",
            show_default=False,
            metavar="KEY=V1,V2,…",
        ),
    ] = None,
    zip_: Annotated[
        bool, typer.Option("--zip", help="Pair the axes' values (equal lengths) instead.")
    ] = False,
    set_: SetOpt = None,
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    name: Annotated[
        str | None,
        typer.Option(
            help="Named in the folder (default: the file's).", show_default=False, metavar="NAME"
        ),
    ] = None,
    resume: Annotated[
        Path | None,
        typer.Option(
            help="Continue the stopped sweep in this folder (runs with a complete summary "
            "are kept).",
            show_default=False,
            metavar="SWEEP_DIR",
        ),
    ] = None,
    run_unreachable: Annotated[
        bool,
        typer.Option(
            "--run-unreachable",
            help="Also run the points whose path the reach check finds out of reach "
            "(listed as 'unreachable' and skipped by default).",
        ),
    ] = False,
    plant: PlantOpt = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
    strict: StrictOpt = False,
) -> None:
    """Run a task over a grid of parameters, locally or on Ray; writes
    results/sweep-<name>-<UTC time>/ with runs/<point>/, sweep.json, sweep.csv, report.md.
    Exit 0: every run completed; 3: a run did not; 4 (--strict): a run broke a declared
    limit (the table's limits column names them); 130/143: interrupted/terminated."""
    from forcectl import api
    from forcectl.errors import ForcectlError
    from forcectl.run.outcome import strict_exit_code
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
                run_unreachable=run_unreachable,
                plant=plant,
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:  # before the first run: nothing written
        fail("interrupted; nothing written", 130)
    title = f"{result.out_dir.name}: {result.status} ({result.wall_time:.0f} s)"
    print_tables([(title, result.header, result.rows)], result.notes, result.out_dir)
    summaries = [r.metrics for r in result.reports]
    raise typer.Exit(strict_exit_code(result.exit_code, summaries, strict))


@app.command()
def check(
    baselines: Annotated[
        list[Path] | None,
        typer.Argument(
            help="Baseline files, or folders of them (default: results/baselines/, the "
            "files not marked 'default: false').",
            show_default=False,
            metavar="BASELINE",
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
            help="Also write JUnit XML here (one test case per metric).",
            show_default=False,
            metavar="FILE",
        ),
    ] = None,
    markdown: Annotated[
        Path | None,
        typer.Option(
            help="Also write the Markdown summary here (for a CI page).",
            show_default=False,
            metavar="FILE",
        ),
    ] = None,
    workers: Annotated[
        int | None,
        typer.Option(
            help="Runs in parallel (default: the number of cores).", show_default=False, metavar="N"
        ),
    ] = None,
    plant: Annotated[
        str | None,
        typer.Option(
            help="Only the baselines on this plant: kinematic or mujoco (a baseline's "
            "plant: key, else its task's; default: every plant's).",
            show_default=False,
            metavar="NAME",
        ),
    ] = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
    strict: StrictOpt = False,
) -> None:
    """Rerun the baselines' tasks and test their metrics: exit 0 when everything holds, 1 on
    a regression, 2 on bad input, 4 (--strict: a row per declared limit of each run) when
    a run broke a declared limit; writes results/check-<UTC time>/ (runs, check.json,
    report.md)."""
    from forcectl import api
    from forcectl.check.workflow import HEADER
    from forcectl.errors import ForcectlError

    try:  # no bar in a CI log (stderr not a terminal): it would only add blank lines
        with progress_bar(quiet or not sys.stderr.isatty(), "check", None) as show:

            def progress(done: int, total: int, running: list[str]) -> None:
                show(
                    "check", f"{done}/{total} runs done; running: {', '.join(running) or '–'}", None
                )

            result = api.check(
                baselines or [], update, junit, markdown, workers, results, progress, strict, plant
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted", 130)
    notes = [f"FAIL {r.baseline} {r.metric}: {r.message}" for r in result.failures]
    if not strict:  # under --strict they are failures above
        notes += [f"limit not held, {line}" for line in result.limits_not_held]
    notes += [f"not run (default: false): {b.path}" for b in result.skipped]
    notes += [f"updated: {path}" for path in result.updated]
    verdict = f"{len(result.failures)} failed" if result.failures else "everything holds"
    title = f"{result.out_dir.name}: {verdict} ({result.wall_time:.0f} s)"
    print_tables([(title, HEADER, result.table)], notes, result.out_dir)
    raise typer.Exit(result.exit_code)
