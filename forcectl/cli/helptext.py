"""How ``--help`` reads: ``-h`` too; placeholders in capitals, as click and man pages write
them (``forcectl validate [OPTIONS] TASK``, ``[TASK]``, ``--results DIR``), in place of
typer's ``{task}``, ``[task]`` and ``<path>``; no type after a flag; the choices of
``--solver``, ``--executor`` and ``--drives`` from their registries; help text shown as
written.

Typer (0.29) has no setting for the placeholders or the flags: ``display_type_rich`` of
its ``TyperOption`` and ``TyperArgument`` and the latter's ``get_usage_pieces`` are
patched here (typer documents neither). ``tests/cli/test_help.py`` fails when typer
changes under them.
"""

from __future__ import annotations

import functools
import inspect
import re
from collections.abc import Callable, Sequence
from typing import Any

import typer
import typer.core

HELP_OPTIONS: dict[str, Any] = {"help_option_names": ["-h", "--help"]}
"""The context settings of the app and its groups (the commands inherit them)."""


def _solvers() -> Sequence[str]:
    from forcectl.solvers.registry import known_solvers

    return known_solvers()


def _executors() -> Sequence[str]:
    from forcectl.series.executors import EXECUTORS

    return EXECUTORS


def _drives() -> Sequence[str]:
    from forcectl.spec.plant import DRIVES

    return DRIVES


CHOICES: dict[str, Callable[[], Sequence[str]]] = {
    "{solvers}": _solvers,
    "{executors}": _executors,
    "{drives}": _drives,
}
"""A placeholder in an option's help, and the names it stands for: read from their
registry only when the help is shown (the solvers' imports numpy, and ``--help`` stays
instant)."""


def _placeholder_only(
    display: Callable[[Any, Any], str | None],
) -> Callable[[Any, Any], str | None]:
    """typer's rich help prints a type after every parameter (``--quiet <bool>``, ``task
    <path>``): a flag takes no value, so it gets none, and an argument is named by its
    placeholder alone (an option's placeholder is its type already)."""

    @functools.wraps(display)
    def shown(param: Any, ctx: Any) -> str | None:
        if getattr(param, "is_flag", False):
            return None
        if isinstance(param, typer.core.TyperArgument) and param.metavar is not None:
            return None
        return display(param, ctx)

    return shown


def _usage_pieces(argument: Any, ctx: Any) -> list[str]:
    """An argument in the usage line: ``TASK``, ``[TASK]`` when optional, ``[TASK]...``
    when repeatable (click's own convention; typer writes ``{task}``)."""
    name = argument.metavar or argument.name.upper()
    if not argument.required:
        name = f"[{name}]"
    return [name + ("..." if argument.nargs != 1 else "")]


for _cls in (typer.core.TyperOption, typer.core.TyperArgument):
    if hasattr(_cls, "display_type_rich"):
        _cls.display_type_rich = _placeholder_only(_cls.display_type_rich)  # type: ignore[method-assign,assignment]
typer.core.TyperArgument.get_usage_pieces = _usage_pieces  # type: ignore[method-assign,assignment]


class Command(typer.core.TyperCommand):
    """A command whose options' help names the ``CHOICES`` it has placeholders for, and
    is shown as written: typer reads help as rich markup, where the unit ``[s]`` is
    strike-through."""

    def format_help(self, ctx: Any, formatter: Any) -> None:
        from rich.markup import escape

        if not getattr(self, "_help_resolved", False):
            for param in self.params:
                text = getattr(param, "help", None)
                if text:
                    for placeholder, names in CHOICES.items():
                        if placeholder in text:
                            text = text.replace(placeholder, ", ".join(names()))
                    param.help = escape(text)  # type: ignore[attr-defined]
            self._help_resolved = True
        super().format_help(ctx, formatter)


def unwrap(text: str | None) -> str | None:
    """A docstring as one line per paragraph: the terminal wraps help text itself, so the
    source's line breaks must not show."""
    if text is None:
        return None
    paragraphs = re.split(r"\n\s*\n", inspect.cleandoc(text))
    return "\n\n".join(" ".join(line.strip() for line in p.splitlines()) for p in paragraphs)


def tidy_help(typer_app: typer.Typer) -> None:
    """Every command a ``Command``, its help from its docstring, unwrapped (``unwrap``) and
    shown as written; groups too."""
    from rich.markup import escape

    for info in typer_app.registered_commands:
        info.cls = Command
        if info.help is None and info.callback is not None:
            doc = unwrap(info.callback.__doc__)
            info.help = escape(doc) if doc is not None else None
    for group in typer_app.registered_groups:
        if group.typer_instance is not None:
            tidy_help(group.typer_instance)
