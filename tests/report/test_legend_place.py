"""The legend's place (``report.figures.quiet_place``): where the curves are not, and
never over a phase's name; the place matplotlib's own search (``loc="best"``) would
find is a reference for a curve it can see whole."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from forcectl.report.plotting import PLACES, pyplot, quiet_place


@pytest.fixture
def axes() -> Any:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 3.6))
    yield ax
    plt.close(fig)


def _legend_covers(ax: Any, loc: str) -> int:
    """How many of the line's points the drawn legend at ``loc`` covers (display space)."""
    legend = ax.legend(loc=loc, fontsize=8)
    ax.figure.canvas.draw()
    box = legend.get_window_extent()
    points = ax.transData.transform(np.concatenate([line.get_xydata() for line in ax.get_lines()]))
    inside = (points[:, 0] > box.x0) & (points[:, 0] < box.x1)
    return int(np.count_nonzero(inside & (points[:, 1] > box.y0) & (points[:, 1] < box.y1)))


@pytest.mark.parametrize("shift", [0.0, 2.5, 5.0])
def test_the_legend_covers_no_more_of_the_curves_than_matplotlibs_best(
    axes: Any, shift: float
) -> None:
    """A wave over the upper half, a ramp and a line: the free places move with ``shift``
    (none is left at 5)."""
    t = np.linspace(0, 10, 2000)
    axes.plot(t, 1.0 + 0.3 * np.sin(t + shift), label="wave")
    axes.plot(t, np.clip((t - shift) / 10, 0, 1) - 1.0, label="ramp")
    axes.plot(t, 0.0 * t + 0.4, label="reference")
    place = quiet_place(axes, 3)
    assert place in PLACES
    ours, theirs = _legend_covers(axes, place), _legend_covers(axes, "best")
    if theirs == 0:  # a free place: found too
        assert ours == 0
    else:  # none: about as few points, from a guess of the legend's size
        assert ours <= 2 * theirs


def test_a_step_leaves_one_free_corner(axes: Any) -> None:
    t = np.linspace(0, 10, 2000)
    axes.plot(t, np.where(t < 5, 0.0, 1.0), label="step")
    axes.plot(t, np.where(t < 5, 0.0, 1.0) - 0.02, label="its copy")
    place = quiet_place(axes, 2)
    assert _legend_covers(axes, place) == 0
    assert place in ("upper left", "lower right")


def test_a_phase_name_is_never_covered(axes: Any) -> None:
    t = np.linspace(0, 10, 2000)
    axes.plot(t, 0.0 * t, label="f")  # the middle stays free of curves
    axes.set_ylim(-1, 1)
    for x in (0.0, 8.5):  # names at the top left and the top right
        axes.text(x, 0.99, " approach", transform=axes.get_xaxis_transform(), va="top", fontsize=7)
    place = quiet_place(axes, 1)
    assert not place.startswith("upper")
    legend = axes.legend(loc=place, fontsize=8)
    axes.figure.canvas.draw()
    box = legend.get_window_extent()
    for text in axes.texts:
        assert not box.overlaps(text.get_window_extent())
