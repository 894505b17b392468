"""``reproduce``: the thesis' findings regenerated and checked."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import (
    AddressOpt,
    ExecutorOpt,
    PlantOpt,
    QuietOpt,
    ResultsOpt,
    WorkersOpt,
    app,
    fail,
    print_tables,
)


@app.command()
def reproduce(
    quick: Annotated[
        bool, typer.Option("--quick", help="CI-sized: a quarter of each circle (minutes).")
    ] = False,
    only: Annotated[
        str | None,
        typer.Option(
            help="Comma-separated findings (default: all).", show_default=False, metavar="NAMES"
        ),
    ] = None,
    workers: WorkersOpt = None,
    executor: ExecutorOpt = "local",
    address: AddressOpt = None,
    check: Annotated[
        bool,
        typer.Option("--check", help="Exit 1 when a judged finding does not hold (for CI)."),
    ] = False,
    plant: PlantOpt = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
) -> None:
    """Regenerate the thesis' figure set with sweeps and say whether each finding holds;
    writes results/reproduction-<UTC time>/ with report.md, reproduction.json and a sweep
    folder per study. With --plant mujoco, a finding whose studies need what the MuJoCo
    plant does not do (none of the shipped ones) is not run and is 'not judged', saying
    why. Exit 0: every finding judged or beyond the plant (with --check:
    and every judged one holds, else 1); 3: one could not be judged for another reason (a
    run did not complete); 130/143: interrupted/terminated."""
    from forcectl import api
    from forcectl.errors import ForcectlError
    from forcectl.series.progress import rich_progress

    names = [n.strip() for n in only.split(",") if n.strip()] if only else []
    try:
        with rich_progress(quiet) as progress:
            result = api.reproduce(
                quick, names, workers, executor, address, results, progress, plant
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted; nothing written", 130)
    from forcectl.reproduce.document import SUMMARY_HEADER, summary_rows

    title = f"{result.out_dir.name}: {result.status} ({result.wall_time:.0f} s)"
    notes = [f"{r.finding.name}: {r.problem}" for r in result.results if r.outcome is None]
    print_tables([(title, SUMMARY_HEADER, summary_rows(result.results))], notes, result.out_dir)
    failing = [r for r in result.results if r.outcome is not None and r.outcome.holds is False]
    if check and result.exit_code == 0 and failing:
        which = ", ".join(r.finding.name for r in failing)
        typer.echo(f"error: findings that do not hold: {which}", err=True)
        raise typer.Exit(1)
    raise typer.Exit(result.exit_code)
