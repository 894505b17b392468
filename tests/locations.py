"""Where the repository's shipped files are, for every test."""

from __future__ import annotations

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TASKS = ROOT / "tasks"
ROBOTS = ROOT / "robots"
CORPUS = Path(__file__).resolve().parent / "corpus"
