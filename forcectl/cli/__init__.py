"""``forcectl``: each command is a thin call into ``forcectl.api``; heavy imports stay inside
the commands, so ``--help`` is instant. One module per group of commands."""

from __future__ import annotations

import atexit
import importlib
import os
import sys

from forcectl.cli.common import app
from forcectl.cli.helptext import tidy_help

for _group in (
    "tasks",
    "analyze",
    "solvers",
    "plants",
    "series",
    "reproduce",
    "identify",
):  # in the order --help lists them
    importlib.import_module(f"forcectl.cli.{_group}")  # defining a command registers it
tidy_help(app)

__all__ = ["app", "main"]


def main() -> None:  # pragma: no cover
    """The installed program: the command, what it registered to do at exit (Ray's
    shutdown, say), and out without the interpreter's teardown, which frees every object
    one by one (a tenth of a second after a run, for nothing: every file is closed)."""
    try:
        app()
        code: object = 0
    except SystemExit as stop:
        code = stop.code
    if code is not None and not isinstance(code, int):  # sys.exit's rule for a message
        print(code, file=sys.stderr)
        code = 1
    atexit._run_exitfuncs()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(code or 0)
