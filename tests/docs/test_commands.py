"""The manual's commands run as written (issue 27): every ``forcectl`` command in a shell
block of README.md or docs/*.md names a real command whose ``--help`` parses and lists every
option the command uses; the blocks marked ``<!-- run: ARGS -->`` are run, on the short
variant ``ARGS`` names, and must exit 0 (see ``tests/docs/blocks.py``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import typer.main
from typer.testing import CliRunner

from forcectl.cli import app
from tests.clirun import forcectl
from tests.docs.blocks import Command, all_commands
from tests.locations import ROOT

COMMANDS = all_commands()
ROOT_COMMAND = typer.main.get_command(app)


def resolve(command: Command) -> tuple[list[str], Any, list[str]]:
    """(the subcommand's path, its click command, the words after it)."""
    path: list[str] = []
    current: Any = ROOT_COMMAND
    words = list(command.words)
    # typer's commands and groups (typer may bring a click of its own: no isinstance)
    while words and words[0] in getattr(current, "commands", {}):
        path.append(words[0])
        current = current.commands[words.pop(0)]
    return path, current, words


def option_names(command: Any) -> set[str]:
    names = {"--help", "-h"}
    for param in command.params:
        if param.param_type_name == "option":
            names.update(param.opts)
            names.update(param.secondary_opts)
    return names


def test_the_pages_have_commands_and_some_run() -> None:
    """The parsing of the pages found the commands (a test that found none would pass)."""
    assert len(COMMANDS) > 20
    assert {c.page for c in COMMANDS} >= {"README.md", "getting-started.md", "sweeps.md"}
    assert sum(c.run_args is not None for c in COMMANDS) >= 5


@pytest.mark.parametrize("command", COMMANDS, ids=str)
def test_command_exists_and_its_options_are_in_its_help(command: Command) -> None:
    path, click_command, words = resolve(command)
    if not path:
        assert command.words[0].startswith("-"), f"{command}: no such command"
    result = CliRunner().invoke(app, [*path, "--help"])
    assert result.exit_code == 0, f"{command}: --help failed:\n{result.output}"
    used = {w.split("=", 1)[0] for w in words if w.startswith("-")}
    unknown = used - option_names(click_command)
    assert not unknown, f"{command}: options not in `forcectl {' '.join(path)} --help`: {unknown}"


def _workdir(tmp_path: Path) -> Path:
    """A folder that looks like the checkout (tasks, robots, sweeps, schemas) but writes its
    results into the test's own temporary folder."""
    for name in ("tasks", "robots", "sweeps", "schemas"):
        (tmp_path / name).symlink_to(ROOT / name)
    return tmp_path


@pytest.mark.slow
@pytest.mark.parametrize("command", [c for c in COMMANDS if c.run_args is not None], ids=str)
def test_marked_command_runs(command: Command, tmp_path: Path) -> None:
    args = (*command.words, *(command.run_args or ()))
    result = forcectl(*args, cwd=_workdir(tmp_path), timeout=120)
    assert result.returncode == 0, f"{command}: exit {result.returncode}\n{result.stderr[-2000:]}"
