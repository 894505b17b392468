"""The shell commands of the manual's pages and of the README, as the docs tests read them.

A fenced ``bash``/``sh``/``shell`` block is a list of command lines (a trailing ``\\``
continues a line, ``#`` starts a comment, ``&&`` chains commands). An HTML comment
``<!-- run: ARGS -->`` on the line before a block marks it as run by the tests: each of its
``forcectl`` commands with ``ARGS`` appended (``<!-- run -->``: as written).
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

from tests.locations import ROOT

DOCS = ROOT / "docs"
GENERATED = {"benchmarks.md"}  # written by benchmarks/page.py, not by hand
_FENCE = re.compile(r"^```(\w*)\s*$")
_RUN = re.compile(r"^<!--\s*run(?::\s*(?P<args>.*?))?\s*-->\s*$")


@dataclass(frozen=True)
class Command:
    """One ``forcectl`` command of a page: its words after ``forcectl``, where it is."""

    words: tuple[str, ...]
    page: str
    line: int
    run_args: tuple[str, ...] | None  # None: not marked to run

    def __str__(self) -> str:
        return f"{self.page}:{self.line}: forcectl {' '.join(self.words)}"


def pages() -> list[Path]:
    """README.md and the hand-written pages of docs/."""
    return [ROOT / "README.md", *sorted(p for p in DOCS.glob("*.md") if p.name not in GENERATED)]


def shell_blocks(path: Path) -> list[tuple[int, list[str], tuple[str, ...] | None]]:
    """(first line number, lines, run args or None) of each shell block of a page."""
    lines = path.read_text().splitlines()
    blocks = []
    i = 0
    while i < len(lines):
        fence = _FENCE.match(lines[i])
        if fence and fence.group(1) in ("bash", "sh", "shell"):
            marker = _RUN.match(lines[i - 1]) if i > 0 else None
            run_args = tuple(shlex.split(marker.group("args") or "")) if marker else None
            end = i + 1
            while not lines[end].startswith("```"):
                end += 1
            blocks.append((i + 2, lines[i + 1 : end], run_args))
            i = end
        i += 1
    return blocks


def commands(path: Path) -> list[Command]:
    """Every ``forcectl`` command in the page's shell blocks."""
    found = []
    for first, lines, run_args in shell_blocks(path):
        logical: list[tuple[int, str]] = []
        pending = ""
        start = first
        for number, line in enumerate(lines, first):
            if not pending:
                start = number
            if line.rstrip().endswith("\\"):
                pending += line.rstrip()[:-1] + " "
                continue
            logical.append((start, pending + line))
            pending = ""
        for number, text in logical:
            words = shlex.split(text, comments=True)
            part: list[str] = []
            for word in [*words, "&&"]:
                if word != "&&":
                    part.append(word)
                    continue
                if part and part[0] == "forcectl":
                    found.append(Command(tuple(part[1:]), path.name, number, run_args))
                part = []
    return found


def all_commands() -> list[Command]:
    return [c for page in pages() for c in commands(page)]
