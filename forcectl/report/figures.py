"""Figures in the style of the thesis (Fig. 5.3/5.4, 5.7/5.8), from the log alone."""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.parallel import Draw, draw_all


def pyplot() -> Any:
    """matplotlib.pyplot on the Agg backend (no screen needed), imported on first use."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


MIN_LABELLED_SPAN = 0.04
"""With many phases, only those wider than this fraction of the time axis are named."""


def _phase_spans(ax: Any, t: np.ndarray, phases: list[str]) -> None:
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


def _time_axes(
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
    _phase_spans(ax, t, log.strings(topic, "phase"))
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
    measured (``tight_layout`` draws every text once more, a third of a figure's time)."""
    w, h = fig.get_size_inches()
    fig.subplots_adjust(
        left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
        wspace=wspace, hspace=hspace,
    )  # fmt: skip
    fig.savefig(path, dpi=110)
    pyplot().close(fig)


def _force_series(log: RunLog) -> list[Series]:
    measured = log.column("/force", "measured")
    true = log.column("/force", "true")
    series: list[Series] = [(measured, {"color": "tab:blue", "lw": 1.2, "label": "measured f"})]
    if not np.allclose(true, measured, equal_nan=True):
        series.append((true, {"color": "tab:green", "lw": 0.8, "label": "true f"}))
    series += [
        (log.column("/force", "reference"), {"color": "tab:red", "lw": 1.0, "label": "reference"}),
        (
            log.column("/force", "lower"),
            {"color": "tab:red", "lw": 0.8, "ls": "--", "label": "bounds"},
        ),
        (log.column("/force", "upper"), {"color": "tab:red", "lw": 0.8, "ls": "--"}),
    ]
    return series


def _contact_window(log: RunLog) -> tuple[float, float] | None:
    """From just before the first contact to 1.5 s after it."""
    t = log.column("/force", "t")
    hit = np.nonzero(log.column("/force", "true") > 0.0)[0]
    if not hit.size:
        return None
    t0 = float(t[hit[0]])
    return t0 - 0.2, t0 + 1.5


def force_figure(log: RunLog, path: Path) -> None:
    """Normal force with reference and bounds (Fig. 5.4, 5.8), and a zoom on the contact."""
    plt = pyplot()
    window = _contact_window(log)
    if window is None:
        fig, ax = plt.subplots(figsize=(8, 3.6))
        _time_axes(ax, log, "/force", _force_series(log), "normal force [N]")
    else:
        fig, (ax, zoom) = plt.subplots(
            1, 2, figsize=(11, 3.6), gridspec_kw={"width_ratios": [2, 1]}
        )
        _time_axes(ax, log, "/force", _force_series(log), "normal force [N]")
        _time_axes(zoom, log, "/force", _force_series(log), "normal force [N]", window)
        zoom.set_title("contact transient", fontsize=9)
    save_with_margins(fig, path)


def _force_controlled(log: RunLog) -> np.ndarray:
    """Per /tool message: whether its phase has a force reference or bounds (from /force)."""
    phases = log.strings("/force", "phase")
    target = np.isfinite(log.column("/force", "reference")) | np.isfinite(
        log.column("/force", "lower")
    )
    controlled = {p for p, flag in zip(phases, target, strict=True) if flag}
    return np.array([p in controlled for p in log.strings("/tool", "phase")], dtype=bool)


def normal_position_figure(log: RunLog, path: Path) -> None:
    """Tool position along the surface normal (Fig. 5.3, 5.7): its reference where a phase
    controls the position; in force-controlled phases, where nothing tracks x, the
    penetration with the force it means at the scene's K_amb (5.6), zoomed."""
    plt = pyplot()
    pos = log.matrix("/tool", "position")
    ref = log.matrix("/tool", "position_ref")
    forced = _force_controlled(log) if pos.size else np.zeros(0, dtype=bool)
    on_path = np.isfinite(ref[:, 0]) if ref.size else np.zeros(0, dtype=bool)
    series: list[Series] = []
    if pos.size and ref.size:
        # path phases only: in joint moves the surface frame is still being placed
        x = np.where(on_path, pos[:, 0], np.nan) * 1000
        x_ref = np.where(on_path & ~forced, ref[:, 0], np.nan) * 1000
        series.append((x, {"color": "tab:blue", "lw": 1.2, "label": "tool x (normal)"}))
        series.append((x_ref, {"color": "tab:red", "lw": 1.0, "label": "position reference"}))
    if not forced.any():
        fig, ax = plt.subplots(figsize=(8, 3.6))
        _time_axes(ax, log, "/tool", series, "position along the normal [mm]\n(> 0: inside)")
        save_with_margins(fig, path)
        return
    fig, (ax, zoom) = plt.subplots(1, 2, figsize=(11, 3.6), gridspec_kw={"width_ratios": [2, 1]})
    _time_axes(ax, log, "/tool", series, "position along the normal [mm]\n(> 0: inside)")
    t = log.column("/tool", "t")
    depth = np.where(forced, pos[:, 0], np.nan) * 1000
    keep = envelope(t.size, depth)
    zoom.plot(t[keep], depth[keep], color="tab:blue", lw=1.2)
    zoom.axhline(0.0, color="0.5", lw=0.8, ls=":")
    zoom.set_xlim(float(np.min(t[forced])), float(np.max(t[forced])))
    zoom.set_xlabel("t [s]")
    zoom.set_ylabel("penetration [mm]")
    zoom.set_title("force-controlled phases: no position reference", fontsize=9)
    zoom.grid(alpha=0.3)
    stiffness = log.task.get("scene", {}).get("surface", {}).get("stiffness")
    if stiffness:  # the right axis reads the same curve as K_amb · x (5.6)
        k = float(stiffness) / 1000.0  # N per mm
        right = zoom.secondary_yaxis("right", functions=(lambda x: k * x, lambda f: f / k))
        right.set_ylabel(f"K_amb · x [N] (K_amb = {float(stiffness):g} N/m)")
    save_with_margins(fig, path, right=0.95 if stiffness else 0.2)


def path_speed_figure(log: RunLog, path: Path) -> None:
    """ṡ against the planner's ṡ_ref and ṡ_max per path phase, and ṡ − ṡ_ref below (the
    three curves lie on top of each other where ṡ follows the plan at full speed)."""
    plt = pyplot()
    sd, sd_ref = log.column("/path", "sd"), log.column("/path", "sd_ref")
    series: list[Series] = [
        (
            log.column("/path", "sd_max"),
            {"color": "tab:red", "lw": 1.0, "ls": "--", "label": "ṡ_max"},
        ),
        (sd_ref, {"color": "tab:orange", "lw": 2.5, "alpha": 0.6, "label": "planner ṡ_ref"}),
        (sd, {"color": "tab:blue", "lw": 1.0, "label": "ṡ"}),
    ]
    fig, (ax, err) = plt.subplots(
        2, 1, figsize=(8, 4.4), sharex=True, gridspec_kw={"height_ratios": [3, 1]}
    )
    _time_axes(ax, log, "/path", series, "ṡ [m/s on segments,\nrad/s on circles]")
    ax.set_xlabel("")
    _time_axes(err, log, "/path", [(sd - sd_ref, {"color": "tab:blue", "lw": 1.0})], "ṡ − ṡ_ref")
    save_with_margins(fig, path)


def compute_time_figure(log: RunLog, path: Path, budget: float) -> None:
    """Per-cycle compute time split into model / constraints / solve, and its histogram."""
    plt = pyplot()
    t = log.column("/solver", "t")
    parts = {k: log.column("/solver", f"{k}_time") * 1e6 for k in ("model", "constraints", "solve")}
    cycle = log.column("/solver", "cycle_time") * 1e6
    fig, (ax, hx) = plt.subplots(1, 2, figsize=(10, 3.4), gridspec_kw={"width_ratios": [3, 1]})
    if t.size:
        ax.stackplot(t, *parts.values(), labels=list(parts), alpha=0.8)
        top = max(float(np.percentile(cycle, 99.9)) * 1.3, 1.0)
        if budget * 1e6 <= top:
            ax.axhline(budget * 1e6, color="tab:red", ls="--", lw=1.0, label="cycle budget")
        ax.set_ylim(0, top)
        ax.set_title(
            f"median {np.median(cycle):.0f} µs, p99 {np.percentile(cycle, 99):.0f} µs "
            f"(budget {budget * 1e6:.0f} µs)",
            fontsize=9,
        )
        hx.hist(cycle, bins=60, color="tab:blue", alpha=0.8)
        hx.axvline(float(np.median(cycle)), color="k", lw=1, label="median")
        hx.axvline(float(np.percentile(cycle, 99)), color="tab:orange", lw=1, label="p99")
        hx.legend(fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("compute time [µs]")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    hx.set_xlabel("cycle time [µs]")
    save_with_margins(fig, path)


def tangential_force_figure(log: RunLog, path: Path) -> bool:
    """Estimated force along the surface's y and z (cf. Fig. 7.4, 7.7); False if none."""
    tangential = log.matrix("/force", "tangential")
    if not tangential.size or not np.isfinite(tangential).any():
        return False
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 3.2))
    series: list[Series] = [
        (tangential[:, 0], {"color": "tab:olive", "lw": 1.0, "label": "f_y (estimate)"}),
        (tangential[:, 1], {"color": "tab:green", "lw": 1.0, "label": "f_z (estimate)"}),
    ]
    _time_axes(ax, log, "/force", series, "tangential force [N]")
    save_with_margins(fig, path)
    return True


def _has_force(log: RunLog) -> bool:
    f = np.concatenate([log.column("/force", "measured"), log.column("/force", "true")])
    return bool(np.any(np.abs(f[np.isfinite(f)]) > 0))


def _has_path(log: RunLog) -> bool:
    return bool(log.column("/path", "t").size)


def all_figures(
    log: RunLog,
    out_dir: Path,
    budget: float,
    fork: bool = False,
    meanwhile: Callable[[], None] | None = None,
) -> list[tuple[str, str]]:
    """Write the figures that apply to the run (no force, no path: no such figure);
    returns (file name, caption) pairs. ``fork``: two at a time, ``meanwhile`` done while
    the first are drawn (``report.parallel``)."""

    def when(applies: Callable[[RunLog], bool], draw: Callable[[RunLog, Path], None]) -> Draw:
        def drawn(log: RunLog, path: Path) -> bool:
            if not applies(log):
                return False
            draw(log, path)
            return True

        return drawn

    def compute_time(log: RunLog, path: Path) -> bool:
        compute_time_figure(log, path, budget)
        return True

    figures: list[tuple[str, str, Draw]] = [
        (
            "force.png",
            "Normal force with reference and bounds (cf. Fig. 5.4, 5.8); with sensing: "
            "observer, the estimate the controller used and the true force.",
            when(_has_force, force_figure),
        ),
        (
            "normal_position.png",
            "Tool position along the surface normal, with its reference where a phase controls "
            "it; in force-controlled phases, the penetration and the force it means at K_amb "
            "(cf. Fig. 5.3, 5.7).",
            when(_has_path, normal_position_figure),
        ),
        (
            "path_speed.png",
            "Path speed ṡ against the planner's ṡ_ref and ṡ_max, and ṡ − ṡ_ref.",
            when(_has_path, path_speed_figure),
        ),
        (
            "force_tangential.png",
            "Estimated tangential force in the surface frame (cf. Fig. 7.4, 7.7).",
            tangential_force_figure,
        ),
        (
            "compute_time.png",
            "Compute time per cycle: model, constraints (incl. planner), solve.",
            compute_time,
        ),
    ]
    drawn = draw_all(log, out_dir, [(name, draw) for name, _, draw in figures], fork, meanwhile)
    return [(name, text) for (name, text, _), done in zip(figures, drawn, strict=True) if done]
