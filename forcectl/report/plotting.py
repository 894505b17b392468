"""matplotlib for every command's figures: pyplot on Agg, a long curve's envelope, a
legend's place, and writing a figure (laid out by matplotlib, or with set margins)."""

from __future__ import annotations

import math
import warnings
from pathlib import Path
from typing import Any

import numpy as np


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (no screen needed), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


ENVELOPE_BINS = 1500
"""A curve of more samples than four per bin is drawn as its envelope over this many bins
along the axis (each bin's first, lowest, highest and last sample): about two bins a pixel
column at the figures' width, so the picture is the same while the drawing, and the
legend's search for a free place, see a fraction of a 70 s run's 17,500 points."""


def envelope(n: int, y: np.ndarray, bins: int = ENVELOPE_BINS) -> np.ndarray:
    """Indices (sorted) of the samples that draw ``y[:n]`` as its per-bin envelope; all of
    them when there are few. Non-finite samples are kept where a bin has nothing else
    (a gap in the curve stays a gap)."""
    if n <= 4 * bins:
        return np.arange(n)
    k = -(-n // bins)  # samples a bin
    padded = np.full(bins * k, np.nan)
    padded[:n] = y[:n]
    rows = padded.reshape(bins, k)
    finite = np.isfinite(rows)
    low = np.where(finite, rows, np.inf).argmin(axis=1)
    high = np.where(finite, rows, -np.inf).argmax(axis=1)
    base = np.arange(bins) * k
    picks = np.concatenate([base, base + low, base + high, np.minimum(base + k, n) - 1])
    return np.unique(picks[picks < n])


PLACES = (
    "upper right", "upper left", "lower right", "lower left", "center right", "center left",
    "lower center", "upper center", "center",
)  # fmt: skip
"""Where a legend may go, in the order of preference on a tie."""


def quiet_place(ax: Any, entries: int) -> str:
    """The place in ``PLACES`` where a legend of ``entries`` lines (fontsize 8) covers the
    fewest of the axes' curve points and none of its phase names (the axes' texts, at the
    phase's start, a fraction of the axes' height from its top). matplotlib's
    ``loc="best"`` measures the real legend against every vertex: a fifth of the figures'
    time, where this guesses its size and counts points."""
    fig_w, fig_h = ax.figure.get_size_inches()
    box = ax.get_position()
    width, height = box.width * fig_w, box.height * fig_h  # the axes [in]
    w, h = min(1.5 / width, 0.6), min((0.15 + 0.18 * entries) / height, 0.9)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    lines = [line.get_xydata() for line in ax.get_lines()]
    xy = np.concatenate(lines) if lines else np.zeros((0, 2))
    u = (xy[:, 0] - x0) / ((x1 - x0) or 1.0)
    v = (xy[:, 1] - y0) / ((y1 - y0) or 1.0)
    names = [  # each phase name's box: (left, right, bottom, top) in axes fractions
        (u0, u0 + 0.06 * len(text.get_text()) / width, v0 - 0.12 / height, v0)
        for text in ax.texts
        for u0, v0 in [((text.get_position()[0] - x0) / ((x1 - x0) or 1.0), text.get_position()[1])]
    ]
    pad = 0.02
    best, fewest = PLACES[0], math.inf
    for place in PLACES:
        vertical, _, horizontal = place.partition(" ") if " " in place else ("center", "", "center")
        left = {"left": pad, "right": 1 - pad - w}.get(horizontal, (1 - w) / 2)
        bottom = {"lower": pad, "upper": 1 - pad - h}.get(vertical, (1 - h) / 2)
        right, top = left + w, bottom + h
        covered = int(np.count_nonzero((u > left) & (u < right) & (v > bottom) & (v < top)))
        covered += sum(
            1000 for a, b, c, d in names if a < right and b > left and c < top and d > bottom
        )
        if covered < fewest:
            best, fewest = place, covered
    return best


def save_figure(fig: Any, path: Path) -> None:
    """Lay out, write at 110 dpi, close. matplotlib's layout warnings (a legend too wide to
    fit beside the axes) would reach the user's terminal: the figure is written anyway."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)
        fig.tight_layout()
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def save_with_margins(
    fig: Any,
    path: Path,
    left: float = 0.9,
    right: float = 0.2,
    bottom: float = 0.5,
    top: float = 0.3,
    wspace: float = 0.17,
    hspace: float = 0.1,
) -> None:
    """Write at 110 dpi with these margins [in] and gaps (fractions of an axes), then
    close: the run's figures have labels of known size, so their layout is set rather than
    measured (``tight_layout`` draws every text once more)."""
    w, h = fig.get_size_inches()
    fig.subplots_adjust(
        left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
        wspace=wspace, hspace=hspace,
    )  # fmt: skip
    fig.savefig(path, dpi=110)
    pyplot().close(fig)
