"""A run's quantities against time, its phases shaded and named: the axes most figures of
a run's report share (``figures``)."""

from __future__ import annotations

from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.plotting import envelope, quiet_place

MIN_LABELLED_SPAN = 0.04
"""With many phases, only those wider than this fraction of the time axis are named."""


def phase_spans(ax: Any, t: np.ndarray, phases: list[str]) -> None:
    """Shade alternate phases; name each at the top, staggered so short phases stay legible
    (with more than 8, the narrow ones go unnamed rather than overlap)."""
    if not t.size:
        return
    start = 0
    colors = ["#f2f2f2", "#ffffff"]
    k = 0
    total = max(float(t[-1] - t[0]), 1e-9)
    crowded = len(set(phases)) > 8
    for i in range(1, len(phases) + 1):
        if i == len(phases) or phases[i] != phases[start]:
            ax.axvspan(t[start], t[i - 1], color=colors[k % 2], zorder=0, lw=0)
            narrow = (t[i - 1] - t[start]) / total < MIN_LABELLED_SPAN
            if not (crowded and narrow):
                ax.text(
                    t[start],
                    0.99 - 0.07 * (k % 3),
                    f" {phases[start]}",
                    transform=ax.get_xaxis_transform(),
                    va="top",
                    fontsize=7,
                    color="0.35",
                    clip_on=True,
                )
            k += 1
            start = i


Series = tuple[np.ndarray, dict[str, Any]]


def time_axes(
    ax: Any,
    log: RunLog,
    topic: str,
    series: list[Series],
    ylabel: str,
    window: tuple[float, float] | None = None,
) -> None:
    """The series against the topic's time, phases shaded; ``window``: only that span of
    time (a zoom, drawn at full resolution)."""
    t = log.column(topic, "t")
    phase_spans(ax, t, log.strings(topic, "phase"))
    inside = slice(None)
    if window is not None:
        inside = slice(*np.searchsorted(t, window))
        ax.set_xlim(*window)
    for values, style in series:
        if values.size:
            tw, vw = t[inside], values[inside]
            keep = envelope(tw.size, vw)
            ax.plot(tw[keep], vw[keep], **style)
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    if ax.get_legend_handles_labels()[0]:  # a run stopped before any path has nothing to list
        ax.legend(loc=quiet_place(ax, len(ax.get_legend_handles_labels()[0])), fontsize=8)
    ax.grid(alpha=0.3)
