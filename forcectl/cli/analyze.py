"""``analyze stability``: the force loop predicted before a run (4.20–4.30)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import ResultsOpt, SetOpt, app, fail, print_tables
from forcectl.cli.helptext import HELP_OPTIONS

analyze_app = typer.Typer(
    no_args_is_help=True,
    context_settings=HELP_OPTIONS,
    help="Analyse a task's force loops before running it.",
)
app.add_typer(analyze_app, name="analyze")


def _range(text: str | None) -> tuple[float, float] | None:
    if text is None:
        return None
    try:
        lo, hi = (float(v) for v in text.split(":"))
    except ValueError:
        fail(f"--kamb-range {text!r}: expected LO:HI in N/m, e.g. 500:2000")
    return lo, hi


@analyze_app.command()
def stability(
    task: Annotated[
        Path | None,
        typer.Argument(
            help="A task file: each force constraint's loop.", show_default=False, metavar="TASK"
        ),
    ] = None,
    g: Annotated[
        float | None,
        typer.Option("--g", help="G = δ1/Ts, instead of a task.", show_default=False, metavar="G"),
    ] = None,
    r: Annotated[
        float | None,
        typer.Option(
            "--r", help="R = K/K_amb, instead of a task.", show_default=False, metavar="R"
        ),
    ] = None,
    # --G and --R, their names before, hidden: scripts that use them keep working
    g_before: Annotated[float | None, typer.Option("--G", hidden=True)] = None,
    r_before: Annotated[float | None, typer.Option("--R", hidden=True)] = None,
    ts: Annotated[
        float, typer.Option("--ts", help="Cycle time Ts [s] with --g/--r.", metavar="SECONDS")
    ] = 0.004,
    kamb: Annotated[
        float,
        typer.Option("--kamb", help="Contact stiffness K_amb [N/m] with --g/--r.", metavar="K_AMB"),
    ] = 1000.0,
    kamb_range: Annotated[
        str | None,
        typer.Option(
            "--kamb-range",
            help="LO:HI [N/m]: the contact stiffness the advice must hold for "
            "(default ×0.5 to ×2 of K_amb).",
            show_default=False,
            metavar="LO:HI",
        ),
    ] = None,
    set_: SetOpt = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print stability.json instead of the table.")
    ] = False,
    results: ResultsOpt = Path("results"),
) -> None:
    """Poles of (4.27), bandwidth of F (4.29), S's response to steps and ramps (4.30), and
    δ1, K that stay stable with real poles over a K_amb range; writes
    results/stability-<UTC time>/ with report.md, stability.json and Fig. 4.2–4.6."""
    from forcectl import api
    from forcectl.analyze.workflow import advice
    from forcectl.errors import ForcectlError

    try:
        result = api.analyze_stability(
            task,
            g if g is not None else g_before,
            r if r is not None else r_before,
            ts,
            kamb,
            _range(kamb_range),
            set_ or [],
            results,
        )
    except ForcectlError as exc:
        fail(str(exc))
    if as_json:
        typer.echo(json.dumps({**result.data, "out_dir": str(result.out_dir)}, indent=2))
        return
    notes = [f"{v.loop.name}: {advice(v)}" for v in result.verdicts]
    print_tables([("force loop (4.27–4.30)", result.header, result.rows)], notes, result.out_dir)
