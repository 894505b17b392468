"""``analyze stability``: the force loop predicted before a run (4.20–4.30)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Annotated

import typer

from forcectl.cli.common import ResultsOpt, SetOpt, app, fail, print_tables

analyze_app = typer.Typer(
    no_args_is_help=True, help="Analyse a task's force loops before running it."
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
        typer.Argument(help="A task file: each force constraint's loop.", show_default=False),
    ] = None,
    G: Annotated[
        float | None, typer.Option("--G", help="δ1/Ts, instead of a task.", show_default=False)
    ] = None,
    R: Annotated[
        float | None, typer.Option("--R", help="K/K_amb, instead of a task.", show_default=False)
    ] = None,
    ts: Annotated[float, typer.Option("--ts", help="Cycle time Ts [s] with --G/--R.")] = 0.004,
    kamb: Annotated[
        float, typer.Option("--kamb", help="Contact stiffness K_amb [N/m] with --G/--R.")
    ] = 1000.0,
    kamb_range: Annotated[
        str | None,
        typer.Option(
            "--kamb-range",
            help="LO:HI [N/m]: the contact stiffness the advice must hold for "
            "(default ×0.5 to ×2 of K_amb).",
            show_default=False,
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
            task, G, R, ts, kamb, _range(kamb_range), set_ or [], results
        )
    except ForcectlError as exc:
        fail(str(exc))
    if as_json:
        typer.echo(json.dumps({**result.data, "out_dir": str(result.out_dir)}, indent=2))
        return
    notes = [f"{v.loop.name}: {advice(v)}" for v in result.verdicts]
    print_tables([("force loop (4.27–4.30)", result.header, result.rows)], notes, result.out_dir)
