"""What every command shares (``forcectl/cli/common.py``), where it leans on typer."""

from __future__ import annotations

import typer.core
from typer.testing import CliRunner

from forcectl.cli import app


def test_flags_show_no_type_in_help():
    """``common`` patches typer's ``TyperOption.display_type_rich`` (not documented by
    typer) so that a flag shows no ``<bool>``: this fails when typer renames or stops using
    it, and then the patch must follow typer or go."""
    assert hasattr(typer.core.TyperOption.display_type_rich, "__wrapped__"), "not patched"
    result = CliRunner().invoke(app, ["run", "--help"], env={"COLUMNS": "120"})
    assert result.exit_code == 0, result.output
    assert "--quiet" in result.stdout and "--help" in result.stdout
    assert "<bool>" not in result.stdout
    assert "<path>" in result.stdout  # an option that takes a value keeps its type


def test_the_time_left_is_the_rest_at_the_pace_so_far() -> None:
    from forcectl.cli.solvers import time_left

    assert time_left(10.0, 0.25) == ", about 30 s left"  # 10 s for a quarter
    assert time_left(60.0, 0.2) == ", about 4 min left"
    assert time_left(1.0, 0.5) == "" and time_left(30.0, 0.01) == ""  # pace not known yet
