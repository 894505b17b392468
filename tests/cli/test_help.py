"""How ``--help`` reads (``forcectl/cli/helptext.py``), for every command: ``-h`` too,
placeholders in capitals (``TASK``, ``[TASK]``, ``--results DIR``) and never typer's
``{task}``, ``[task]``, ``<path>`` or ``<list[Path]>``, the choices of ``--solver`` and
``--executor`` from their registries, help text as written, and instant."""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Iterator

import click
import pytest
import typer.core
import typer.main
from typer.testing import CliRunner

from forcectl.cli import app, helptext
from forcectl.cli.common import EXIT_USAGE
from forcectl.run import outcome
from forcectl.series.executors import EXECUTORS
from forcectl.solvers.registry import known_solvers

PLACEHOLDER = re.compile(r"[A-Z][A-Z0-9_]*(?:[=:|,][A-Z][A-Z0-9_]*)*(?:,…)?")
"""``TASK``, ``RUN_DIR``, ``KEY=VALUE``, ``KEY=V1,V2,…``, ``LO:HI``, ``TASK|SWEEP``."""
TYPER_TYPE = re.compile(r"<(?:path|str|int|float|bool|list\[\w+\])>")
"""What typer prints for a parameter's type: ``<path>``, ``<str>``, ``<list[Path]>`` (not
the ``<task>`` of ``results/<task>-<UTC time>/`` in a command's text)."""


def commands() -> Iterator[tuple[list[str], click.Command]]:
    """Every command and group of the app, with the words that call it."""

    def walk(words: list[str], command: click.Command) -> Iterator[tuple[list[str], click.Command]]:
        yield words, command
        for name, sub in getattr(command, "commands", {}).items():
            yield from walk([*words, name], sub)

    yield from walk([], typer.main.get_command(app))


COMMANDS = list(commands())
IDS = [" ".join(words) or "forcectl" for words, _ in COMMANDS]


def help_of(*words: str, width: int = 80) -> str:
    result = CliRunner().invoke(app, list(words), env={"COLUMNS": str(width)}, prog_name="forcectl")
    assert result.exit_code == 0, result.output
    return result.stdout


def test_typer_is_patched_where_this_module_says() -> None:
    """``helptext`` patches what typer does not document: this fails when typer renames
    or stops using it, and then the patches must follow typer or go."""
    for cls in (typer.core.TyperOption, typer.core.TyperArgument):
        assert hasattr(cls.display_type_rich, "__wrapped__"), f"{cls.__name__} not patched"
    assert typer.core.TyperArgument.get_usage_pieces is helptext._usage_pieces
    shown = help_of("run", "--help", width=120)
    assert "Usage: forcectl run [OPTIONS] [TASK]" in shown
    assert "<bool>" not in shown and "<path>" not in shown
    assert re.search(r"--results +DIR ", shown)


@pytest.mark.parametrize(("words", "command"), COMMANDS, ids=IDS)
def test_every_value_has_a_placeholder_in_capitals(words: list[str], command: click.Command):
    for param in command.params:
        if getattr(param, "hidden", False) or getattr(param, "is_flag", False):
            continue
        assert param.metavar is not None, f"{IDS[COMMANDS.index((words, command))]}: {param.name}"
        assert PLACEHOLDER.fullmatch(param.metavar), param.metavar


@pytest.mark.parametrize("words", [words for words, _ in COMMANDS], ids=IDS)
def test_help_is_minus_h_too_and_writes_no_typer_types(words: list[str]) -> None:
    shown = help_of(*words, "--help")
    assert help_of(*words, "-h") == shown
    assert not TYPER_TYPE.search(shown), TYPER_TYPE.search(shown)
    usage = next(line for line in shown.splitlines() if "Usage:" in line)
    assert not re.search(r"[{\[][a-z_]+[}\]]", usage), usage


def test_solver_and_executor_list_their_registries() -> None:
    for words in (["run"], ["sweep"], ["reproduce"], ["compare", "solvers"], ["bench"]):
        text = " ".join(help_of(*words, "--help", width=400).split())
        if "--solver" in text or "--backends" in text:
            assert ", ".join(known_solvers()) in text, words
        if "--executor" in text:
            assert "one of " + ", ".join(EXECUTORS) in text, words


def test_help_text_is_shown_as_written() -> None:
    """typer reads help as rich markup, where ``[s]`` is strike-through."""
    assert "Cycle time Ts [s] with --g/--r." in help_of("analyze", "stability", "--help")


def test_run_states_every_exit_code_it_has() -> None:
    text = " ".join(help_of("run", "--help", width=400).split())
    codes = (
        outcome.EXIT_OK,
        EXIT_USAGE,
        outcome.EXIT_FAULT,
        outcome.EXIT_LIMIT_NOT_HELD,
        outcome.EXIT_INTERRUPTED,
        outcome.EXIT_TERMINATED,
    )
    stated = re.search(r"Exit (.*?)\.", text)
    assert stated is not None, text
    assert [int(n) for n in re.findall(r"\b\d+\b", stated.group(1))] == list(codes)


def test_identify_friction_takes_quiet_like_the_others(tmp_path) -> None:
    result = CliRunner().invoke(app, ["identify-friction", str(tmp_path / "none.mcap"), "-q"])
    assert result.exit_code == EXIT_USAGE
    assert "No such option" not in result.output
    assert result.stderr.startswith("error: ")


@pytest.mark.parametrize(
    ("words", "not_imported"),
    [([], "numpy"), (["run"], "forcectl.run.session"), (["sweep"], "forcectl.series.runs")],
)
def test_help_imports_nothing_heavy(words: list[str], not_imported: str) -> None:
    """The solver names are read when ``--help`` shows them, and the executors' without
    importing the runs."""
    script = (
        "import sys\nfrom forcectl.cli import app\n"
        f"try:\n    app({[*words, '--help']!r})\nexcept SystemExit:\n    pass\n"
        f"print({not_imported!r} in sys.modules)"
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert done.stdout.splitlines()[-1] == "False", done.stderr
