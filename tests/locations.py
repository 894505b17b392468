"""Where the repository's shipped files are, for every test."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASKS = ROOT / "tasks"
ROBOTS = ROOT / "robots"
CORPUS = Path(__file__).resolve().parent / "corpus"


def line_of(path: Path, text: str) -> int:
    """The (1-based) number of the first line of ``path`` that contains ``text``."""
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if text in line:
            return number
    raise ValueError(f"{path} has no line with {text!r}")
