"""``compare plants``: one task on the kinematic plant and on MuJoCo with each drive."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Annotated

import typer

from forcectl.cli.common import (
    QuietOpt,
    ResultsOpt,
    SetOpt,
    TaskArg,
    fail,
    names,
    print_tables,
    progress_bar,
)
from forcectl.cli.solvers import compare_app

if TYPE_CHECKING:
    from forcectl.compare.plants import PlantRun


def run_line(run: PlantRun) -> str:
    """A finished run, for the terminal: ``✓ mujoco/servo: completed, 8.2 s of simulated
    time in 3.1 s``."""
    outcome = run.result.outcome
    mark = "✓" if outcome.status == "completed" else "✗"
    what = outcome.status if mark == "✓" else f"{outcome.status}: {outcome.message}"
    simulated = run.result.metrics["phases"]
    end = max((p.get("start", 0.0) + p.get("duration", 0.0) for p in simulated.values()), default=0)
    return f"{mark} {run.label}: {what}, {end:.2f} s simulated in {run.wall_time:.1f} s"


@compare_app.command("plants")
def compare_plants(
    task: TaskArg,
    drives: Annotated[
        str | None,
        typer.Option(
            help="Comma-separated MuJoCo drives, of {drives} (default: every one).",
            show_default=False,
            metavar="NAMES",
        ),
    ] = None,
    set_: SetOpt = None,
    results: ResultsOpt = Path("results"),
    out: Annotated[
        Path | None,
        typer.Option(
            help="The output folder itself, new (default: results/compare-plants-<UTC time>/).",
            show_default=False,
            metavar="DIR",
        ),
    ] = None,
    quiet: QuietOpt = False,
) -> None:
    """Run the task on the kinematic plant and on MuJoCo with each drive: force error,
    contact peak, path and joint tracking error, declared limits, wall time, overlays of
    the force; writes results/compare-plants-<UTC time>/ whole or not at all."""
    from forcectl import api
    from forcectl.compare.plants import WRITING
    from forcectl.errors import ForcectlError

    try:
        with progress_bar(quiet, "compare plants", None) as show:

            def progress(what: str, t: float) -> None:
                show(what, "" if what == WRITING else f"t = {t:6.2f} s", None)

            def finished(run: PlantRun) -> None:
                if not quiet:
                    typer.echo(run_line(run), err=True)

            result = api.compare_plants(
                task, names(drives), set_ or [], results, out, progress, finished
            )
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt as stop:
        fail("interrupted; nothing written", getattr(stop, "exit_code", 130))
    print_tables(result.tables, [], result.out_dir)  # a run's fault is in its row
