"""Figures drawn two at a time (``forcectl.report.parallel``): the same files and answers as
one at a time, and a child that fails costs nothing but time."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from forcectl.recording.reader import RunLog
from forcectl.report.parallel import Draw, draw_all

LOG = RunLog({})


def _writer(text: str, applies: bool = True) -> Draw:
    def draw(log: RunLog, path: Path) -> bool:
        if applies:
            path.write_text(f"{text} by {os.getpid()}")
        return applies

    return draw


FIGURES = [
    ("a.txt", _writer("a")),
    ("b.txt", _writer("b", applies=False)),
    ("c.txt", _writer("c")),
    ("d.txt", _writer("d")),
    ("e.txt", _writer("e", applies=False)),
]


@pytest.mark.parametrize("fork", [False, True])
def test_every_figure_is_drawn_once_in_order(tmp_path: Path, fork: bool) -> None:
    assert draw_all(LOG, tmp_path, FIGURES, fork) == [True, False, True, True, False]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "c.txt", "d.txt"]
    makers = {p.name: p.read_text().split(" by ")[1] for p in tmp_path.iterdir()}
    here = str(os.getpid())
    if fork:  # the first half in a child, the rest here
        assert makers["a.txt"] != here and makers["c.txt"] == makers["d.txt"] == here
    else:
        assert set(makers.values()) == {here}


def test_a_child_that_fails_has_its_figures_drawn_here(tmp_path: Path) -> None:
    parent = os.getpid()

    def fails_in_a_child(log: RunLog, path: Path) -> bool:
        if os.getpid() != parent:
            raise RuntimeError("only in the child")
        path.write_text("here")
        return True

    figures = [("a.txt", fails_in_a_child), ("b.txt", _writer("b"))]
    assert draw_all(LOG, tmp_path, figures, fork=True) == [True, True]
    assert (tmp_path / "a.txt").read_text() == "here"


def test_an_error_of_a_figure_is_raised_here(tmp_path: Path) -> None:
    def broken(log: RunLog, path: Path) -> bool:
        raise ValueError("the figure broke")

    with pytest.raises(ValueError, match="the figure broke"):
        draw_all(LOG, tmp_path, [("a.txt", broken), ("b.txt", _writer("b"))], fork=True)
