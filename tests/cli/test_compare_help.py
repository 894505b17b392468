"""``forcectl compare --help`` names both comparisons, and ``compare plants --drives``
lists the drives from ``spec.plant.DRIVES`` (helptext's ``{drives}``)."""

from __future__ import annotations

from typer.testing import CliRunner

from forcectl.cli import app
from forcectl.spec.plant import DRIVES


def help_of(*words: str) -> str:
    result = CliRunner().invoke(app, [*words, "--help"], env={"COLUMNS": "400"})
    assert result.exit_code == 0, result.output
    return " ".join(result.stdout.split())


def test_the_compare_group_says_both_subcommands() -> None:
    text = help_of("compare")
    assert "Compare solver backends on a recorded run or a task (solvers)" in text
    assert "on MuJoCo with each drive (plants)" in text


def test_drives_lists_the_drives() -> None:
    assert f"Comma-separated MuJoCo drives, of {', '.join(DRIVES)} " in help_of("compare", "plants")
