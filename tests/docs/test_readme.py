"""The README is a front door (issue 27): at most 200 lines, its first two commands the
set-up CI uses, its figure committed; no dated measurement or commit hash in it or in the
hand-written pages (figures that date belong on the generated benchmark page)."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from tests.docs.blocks import pages, shell_blocks
from tests.locations import ROOT

README = ROOT / "README.md"
CI = ROOT / ".ci" / "run"
DATE = re.compile(r"\b20\d\d-[01]\d-[0-3]\d\b")
# a commit hash: 7 to 40 hex digits with at least one letter and one digit (so neither a
# plain number such as 20261214 nor a word such as "deadline" is one)
HASH = re.compile(r"\b(?=[0-9a-f]*[a-f])(?=[0-9a-f]*\d)[0-9a-f]{7,40}\b")


def _ci_lines() -> set[str]:
    return {
        " ".join(w for w in line.split() if w != "--quiet")
        for line in CI.read_text().splitlines()
        if line and not line.startswith("#")
    }


def test_readme_is_at_most_200_lines() -> None:
    assert len(README.read_text().splitlines()) <= 200


def test_readme_first_two_commands_are_the_set_up_ci_uses() -> None:
    first, second = (" ".join(lines) for _, lines, _ in shell_blocks(README)[:2])
    # install + the default run, verbatim (a fresh clone's first command)
    assert first == (
        "python3 -m venv .venv && . .venv/bin/activate && pip install -e . && "
        "forcectl run tasks/wipe_circle.yaml"
    )
    # install the tested versions + the tests: each step is a line of .ci/run
    steps = second.split(" && ")
    assert steps[0] == "python3 -m venv .venv" and "pytest" in steps[-1]
    ci = _ci_lines()
    missing = [step for step in steps if step not in ci]
    assert not missing, f"README steps not in .ci/run: {missing}"
    assert "pip install -c constraints.txt -e '.[dev]'" in steps
    assert first.split(" && ")[:2] == steps[:2]


def test_readme_figure_is_committed() -> None:
    images = re.findall(r"!\[[^\]]*\]\(([^)]+\.png)\)", README.read_text())
    assert images, "the README shows no figure"
    for image in images:
        assert (ROOT / image).is_file(), image


@pytest.mark.parametrize("page", pages(), ids=lambda p: str(p.relative_to(ROOT)))
def test_no_dated_measurement_or_commit_hash(page: Path) -> None:
    for number, line in enumerate(page.read_text().splitlines(), 1):
        assert not DATE.search(line), f"{page.name}:{number}: a date: {line.strip()}"
        assert not HASH.search(line), f"{page.name}:{number}: a commit hash: {line.strip()}"


def test_the_pattern_catches_what_the_issue_named() -> None:
    """The patterns catch the README's old dated measurements, and pass run folders' names."""
    assert DATE.search("(2026-12-19, second stop)")
    assert all(HASH.search(h) for h in ("67da3af", "c4c9891", "0b1a616", "ba08127"))
    assert not HASH.search("results/wipe_circle-20261214T201500Z")
    assert not HASH.search("deadbeefs and a decade")


PAGES_OF_THE_ISSUE = [
    "getting-started.md",
    "tasks.md",
    "reference.md",
    "sweeps.md",
    "check.md",
    "stability.md",
    "reproduce.md",
    "sensorless.md",
    "solvers.md",
    "log-format.md",
    "robots.md",
    "api.md",
    "architecture.md",
    "benchmarks.md",
    "mujoco.md",
]


def test_every_page_the_issue_names_is_in_the_nav() -> None:
    nav = (ROOT / "mkdocs.yml").read_text()
    for page in PAGES_OF_THE_ISSUE:
        assert f": {page}" in nav, page
        assert page == "reference.md" or (ROOT / "docs" / page).is_file(), page
