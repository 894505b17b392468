"""``forcectl``: each command is a thin call into ``forcectl.api``; heavy imports stay inside
the commands, so ``--help`` is instant. One module per group of commands."""

from __future__ import annotations

import importlib
import sys

from forcectl.cli.common import app, tidy_help

for _group in (
    "tasks",
    "analyze",
    "solvers",
    "series",
    "reproduce",
    "identify",
):  # in the order --help lists them
    importlib.import_module(f"forcectl.cli.{_group}")  # defining a command registers it
tidy_help(app)

__all__ = ["app", "main"]


def main() -> None:  # pragma: no cover
    sys.exit(app())
