"""``identify-friction``: friction parameters and deadzones from logged motions."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import (
    QuietOpt,
    ResultsOpt,
    app,
    fail,
    print_tables,
    progress_bar,
)


@app.command("identify-friction")
def identify_friction(
    log: Annotated[
        Path,
        typer.Argument(
            help="A forcectl log (log.mcap, or its run folder), or a ROS 2 bag (MCAP).",
            metavar="LOG",
        ),
    ],
    robot: Annotated[
        Path | None,
        typer.Option(
            help="Robot file (default: the one the log's task names).",
            show_default=False,
            metavar="ROBOT",
        ),
    ] = None,
    out: Annotated[
        Path | None,
        typer.Option(
            help="Also write the friction file here (e.g. robots/x_friction.yaml).",
            show_default=False,
            metavar="FILE",
        ),
    ] = None,
    topic: Annotated[
        str | None,
        typer.Option(
            help="The sensor_msgs/msg/JointState topic of a ROS 2 bag.",
            show_default=False,
            metavar="TOPIC",
        ),
    ] = None,
    results: ResultsOpt = Path("results"),
    quiet: QuietOpt = False,
) -> None:
    """Fit the friction model (6.11–6.12) per joint to logged unloaded motions; writes a
    friction file with the 2σ of (6.13), and results/identify-<UTC time>/ with a report."""
    from forcectl import api
    from forcectl.errors import ForcectlError

    try:
        with progress_bar(quiet, "identify-friction", None):  # reading the log, then fitting
            result = api.identify_friction(log, robot, out, topic, results)
    except ForcectlError as exc:
        fail(str(exc))
    except KeyboardInterrupt:
        fail("interrupted; nothing written", 130)
    notes = [f"weighted deadzone (6.16): {100 * result.identification.fit.deadzone:.4f} %"]
    if result.identification.log_note:  # a cut or damaged log: fitted to what it holds
        notes.append(f"fitted to part of the log only: {result.identification.log_note}")
    if result.friction_file is not None:
        notes.append(f"friction file: {result.friction_file}")
    table = ("friction (6.11), Table 7.1 layout", result.header, result.rows)
    print_tables([table], notes, result.out_dir)
