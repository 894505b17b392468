"""Figures in the style of the thesis (Fig. 5.3/5.4, 5.7/5.8), from the log alone."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.parallel import Draw, draw_all
from forcectl.report.plotting import envelope, pyplot, quiet_place, save_with_margins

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
        hx.hist(cycle, bins=60, histtype="stepfilled", color="tab:blue", alpha=0.8)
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
