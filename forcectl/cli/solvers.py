"""``compare solvers`` and ``bench``: solver backends side by side."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import (
    BackendsOpt,
    PlantOpt,
    QuietOpt,
    ResultsOpt,
    SetOpt,
    app,
    fail,
    names,
    print_tables,
    progress_bar,
)
from forcectl.cli.helptext import HELP_OPTIONS


def time_left(elapsed: float, fraction: float) -> str:
    """``, about 2 min left``: the rest at the pace so far (nothing before 2 % or 2 s,
    when the pace is not known yet)."""
    if fraction < 0.02 or elapsed < 2.0 or fraction >= 1.0:
        return ""
    left = elapsed * (1.0 - fraction) / fraction
    return f", about {left:.0f} s left" if left < 90 else f", about {left / 60:.0f} min left"


compare_app = typer.Typer(
    no_args_is_help=True,
    context_settings=HELP_OPTIONS,
    help="Compare solver backends on a recorded run or a task (solvers), or one task on the "
    "kinematic plant and on MuJoCo with each drive (plants).",
)
app.add_typer(compare_app, name="compare")


@compare_app.command("solvers")
def compare_solvers(
    target: Annotated[
        Path,
        typer.Argument(
            help="A run folder recorded with --record-problems (open loop: the same problems "
            "through every backend), or a task file (closed loop: one run per backend).",
            show_default=False,
            metavar="RUN_DIR|TASK",
        ),
    ],
    backends: BackendsOpt = None,
    set_: SetOpt = None,
    results: ResultsOpt = Path("results"),
    stride: Annotated[
        int | None,
        typer.Option(
            help="Replay every n-th recorded problem (open loop; default 1).",
            show_default=False,
            metavar="N",
        ),
    ] = None,
    plant: PlantOpt = None,
    quiet: QuietOpt = False,
) -> None:
    """Compare backends: solve time, failures, agreement with the reference, or closed-loop
    force and path error; writes results/compare-<UTC time>/."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    started = time.monotonic()
    try:
        with progress_bar(quiet, "compare", 1.0) as show:

            def progress(what: str, value: float) -> None:
                if what.startswith("replay"):
                    show(what, f"{value:.0%}{time_left(time.monotonic() - started, value)}", value)
                else:
                    show(what, f"t = {value:6.2f} s", None)

            result = api.compare_solvers(
                target, names(backends), results, stride, set_ or [], progress, plant
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted; nothing written", 130)
    title = f"{result.out_dir.name}: {result.kind.replace('_', ' ')}"
    # the terminal gets the figures; where each backend first falls behind is in report.md
    header, rows = result.header, result.rows
    if result.kind == "open_loop":
        header, rows = header[:-1], [r[:-1] for r in rows]
    print_tables([(title, header, rows)], result.notes, result.out_dir)
    if result.interrupted:
        raise typer.Exit(130)


@app.command()
def bench(
    tasks: Annotated[
        list[Path] | None,
        typer.Argument(
            help="Task files to record (default: the shipped tasks).",
            show_default=False,
            metavar="TASK",
        ),
    ] = None,
    backends: BackendsOpt = None,
    results: ResultsOpt = Path("results"),
    max_problems: Annotated[
        int,
        typer.Option(help="Recorded problems replayed per task (evenly spaced).", metavar="N"),
    ] = 300,
    repeats: Annotated[
        int, typer.Option(help="Generated stacks per point of a scaling study.", metavar="N")
    ] = 20,
    scaling_only: Annotated[bool, typer.Option(help="Skip the recorded tasks.")] = False,
    quiet: QuietOpt = False,
) -> None:
    """Time every backend side by side on recorded and generated stacks (prints figures,
    asserts nothing); writes results/bench-<UTC time>/ with bench.json, report.md, plots."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        with progress_bar(quiet, "bench", None) as show:

            def progress(what: str, value: float) -> None:
                detail = f"t = {value:6.2f} s" if what.startswith("record") else f"{value:.0%}"
                show(what, detail, None)

            result = api.bench(
                tasks or [],
                names(backends),
                results,
                max_problems=max_problems,
                repeats=repeats,
                scaling_only=scaling_only,
                progress=progress,
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted; nothing written", 130)
    print_tables([(t, h, r) for t, (h, r) in result.tables.items()], result.notes, result.out_dir)
