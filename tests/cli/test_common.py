"""What every command shares (``forcectl/cli/common.py``): tables in the terminal never cut
a number or a name (rich marks a cut with "…"), and the progress bar's time left."""

from __future__ import annotations

import io
import re
from pathlib import Path
from typing import Any

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from rich.console import Console

from forcectl.cli import common
from forcectl.report.run_report import phase_table

BORDERS = "│┃"


def run_metrics() -> dict[str, Any]:
    """A run's summary as ``print_summary`` reads it: wipe_circle's phases, numbers as
    long as ``fmt`` writes them (3 significant digits: ``3.58e-05``, ``0.000174``)."""
    idle = {"cycles": 650, "force_peak": 0.0, "path_error_max_mm": 3.5775e-05}
    wipe = {
        "duration": 63.0,
        "cycles": 15750,
        "force": {
            "reference": 3.0,
            "lower": 1.0,
            "upper": 5.0,
            "steady_mean": 3.0000000012,
            "steady_mean_abs_error": 2.0712e-09,
            "error_rms": 0.056812,
            "peak": 3.0012,
        },
        "path_error_max_mm": 0.00017391,
    }
    return {
        "phases": {
            "home": {**idle, "duration": 1.656, "path_error_max_mm": None},
            "approach": {**idle, "duration": 2.596},
            "wipe": wipe,
            "retract": {**idle, "duration": 2.7, "force_peak": 3.0, "path_error_max_mm": 3.36e-5},
        },
        "compute_time_us": {"cycle": {"median": 99.2, "p99": 139.9}},
        "checks": {},
        "warnings": [],
    }


def terminal(monkeypatch: pytest.MonkeyPatch, width: int) -> io.StringIO:
    """What the commands print goes to a terminal ``width`` columns wide."""
    screen = io.StringIO()
    console = Console(width=width, file=screen, color_system=None, legacy_windows=False)
    monkeypatch.setattr(common, "console", lambda: console)
    return screen


def cells_on_lines(text: str) -> list[list[str]]:
    """The cells of each line of a rendered table (between its vertical borders)."""
    rows = [line for line in text.splitlines() if line[:1] in BORDERS]
    return [[cell.strip() for cell in re.split(f"[{BORDERS}]", row)[1:-1]] for row in rows]


def columns_read_down(text: str) -> list[str]:
    """Each column of a rendered table read top to bottom, its lines run together without
    spaces: a cell wrapped or folded over lines reads whole again."""
    lines = cells_on_lines(text)
    width = max(len(cells) for cells in lines)
    return [
        "".join(cells[j].replace(" ", "") for cells in lines if len(cells) == width)
        for j in range(width)
    ]


def assert_whole(text: str, cells: list[str], width: int) -> None:
    """Nothing cut, nothing past the terminal's edge, and every cell readable whole."""
    assert "…" not in text, text
    assert max(len(line) for line in text.splitlines()) <= width, text
    columns = columns_read_down(text)
    for cell in cells:
        assert any(cell.replace(" ", "") in column for column in columns), (cell, text)


@pytest.mark.parametrize("width", [80, 60])
def test_a_run_table_keeps_every_phase_name_and_number_whole(monkeypatch, width: int) -> None:
    """At 80 columns rich cut ``approach`` to ``approa…`` and ``3.58e-05`` to ``3.58e-…``;
    now each cell stands whole on its line (at 60 the table is transposed: a row per
    metric, a column per phase), and the headers wrap at their spaces."""
    screen = terminal(monkeypatch, width)
    metrics = run_metrics()
    common.print_summary(metrics, Path("results/wipe_circle-20261222T065304Z"), "", "completed")
    text = screen.getvalue()
    header, rows = phase_table(metrics)
    assert_whole(text, header + [cell for row in rows for cell in row], width)
    on_a_line = {cell for cells in cells_on_lines(text) for cell in cells}
    for row in rows:
        assert set(row) <= on_a_line, (row, text)
    assert {"approach", "3.58e-05", "0.000174", "2.07e-09", "3 (1–5)"} <= on_a_line


def test_a_table_too_wide_for_its_words_folds_its_cells(monkeypatch) -> None:
    """In 40 columns the run table fits neither way: cells fold over lines, none is cut."""
    screen = terminal(monkeypatch, 40)
    metrics = run_metrics()
    common.print_summary(metrics, Path("results/wipe_circle-20261222T065304Z"), "", "completed")
    header, rows = phase_table(metrics)
    assert_whole(screen.getvalue(), header + [cell for row in rows for cell in row], 40)


def test_a_table_that_fits_is_printed_as_it_is(monkeypatch) -> None:
    screen = terminal(monkeypatch, 80)
    common.print_tables([("t", ["a", "b"], [["1", "2"]])], ["a note"], None)
    assert cells_on_lines(screen.getvalue()) == [["a", "b"], ["1", "2"]]
    assert screen.getvalue().splitlines()[-1] == "a note"


words = st.text(alphabet="abcdefghij.-0123456789δ", min_size=1, max_size=12)


@settings(max_examples=60, deadline=None)
@given(
    st.integers(1, 9).flatmap(
        lambda n: st.tuples(
            st.lists(words, min_size=n, max_size=n),
            st.lists(
                st.lists(
                    st.lists(words, min_size=1, max_size=3).map(" ".join), min_size=n, max_size=n
                ),
                min_size=1,
                max_size=4,
            ),
        )
    ),
    st.integers(30, 120),
)
def test_no_table_cuts_a_cell_at_any_width(table: tuple[list[str], list[list[str]]], width: int):
    """At any width that leaves a column of the table, or of its transpose, one character
    inside its borders and padding (4 a column, and 1)."""
    header, rows = table
    assume(width >= 4 * min(len(header), len(rows) + 1) + 1)
    screen = io.StringIO()
    out = Console(width=width, file=screen, color_system=None, legacy_windows=False)
    common.print_table(out, "title", header, rows)
    assert_whole(screen.getvalue(), header + [cell for row in rows for cell in row], width)


def test_the_time_left_is_the_rest_at_the_pace_so_far() -> None:
    from forcectl.cli.solvers import time_left

    assert time_left(10.0, 0.25) == ", about 30 s left"  # 10 s for a quarter
    assert time_left(60.0, 0.2) == ", about 4 min left"
    assert time_left(1.0, 0.5) == "" and time_left(30.0, 0.01) == ""  # pace not known yet
