"""Figures of a sweep: every run overlaid (force against time and against the path
abscissa s, as Fig. 5.8–5.17 do), and each chosen metric against each swept parameter."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog
from forcectl.report.plotting import pyplot, save_figure


@dataclass(frozen=True)
class Curve:
    """One run in an overlay."""

    label: str
    log: RunLog


def _colours(n: int) -> list[Any]:
    plt = pyplot()
    cmap = plt.get_cmap("tab10" if n <= 10 else "viridis")
    return [cmap(i if n <= 10 else i / max(n - 1, 1)) for i in range(n)]


def _controlled(log: RunLog) -> np.ndarray:
    """The /force samples of phases with a force reference or bounds."""
    finite = [np.isfinite(log.column("/force", k)) for k in ("reference", "lower", "upper")]
    return np.logical_or.reduce(finite) if finite[0].size else np.zeros(0, dtype=bool)


def _targets(ax: Any, x: np.ndarray, log: RunLog, colour: Any, alone: bool) -> None:
    """The reference (dashed) and bounds (dotted): black and labelled once when every run
    has the same, else in the run's colour."""
    style: dict[str, Any] = {"color": "k" if alone else colour, "lw": 0.7 if alone else 0.6}
    for key, ls in (("reference", "--"), ("lower", ":"), ("upper", ":")):
        values = log.column("/force", key)
        if x.size and np.isfinite(values).any():
            name = {"reference": "reference", "lower": "bounds"}.get(key) if alone else None
            ax.plot(x, values, ls=ls, label=name, **style)


def _same_targets(curves: Sequence[Curve]) -> bool:
    """Whether every run has the same reference and bounds values (a swept reference
    does not)."""

    def values(log: RunLog) -> list[np.ndarray]:
        columns = [log.column("/force", k) for k in ("reference", "lower", "upper")]
        return [np.unique(c[np.isfinite(c)]) for c in columns]

    first = values(curves[0].log)
    return all(
        all(np.array_equal(a, b) for a, b in zip(values(c.log), first, strict=True))
        for c in curves[1:]
    )


def force_time(curves: Sequence[Curve], path: Path) -> None:
    """Measured normal force against time for every run (the true force dotted, where a
    force estimate differs from it), with the references and bounds."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    same = _same_targets(curves)
    for k, (curve, colour) in enumerate(zip(curves, _colours(len(curves)), strict=True)):
        t = curve.log.column("/force", "t")
        measured, true = curve.log.column("/force", "measured"), curve.log.column("/force", "true")
        ax.plot(t, measured, color=colour, lw=1.1, label=curve.label)
        if not np.allclose(true, measured, equal_nan=True):
            ax.plot(t, true, color=colour, lw=0.7, ls="-.")
        if not same or k == 0:
            _targets(ax, t, curve.log, colour, same)
    _finish(ax, "t [s]", "normal force [N]")
    save_figure(fig, path)


def force_s(curves: Sequence[Curve], path: Path) -> None:
    """Measured normal force against the path abscissa s, in the force-controlled phases."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 4))
    same = _same_targets(curves)
    for k, (curve, colour) in enumerate(zip(curves, _colours(len(curves)), strict=True)):
        s = _abscissa(curve.log)
        keep = _controlled(curve.log) & np.isfinite(s)
        x = np.where(keep, s, np.nan)
        ax.plot(x, curve.log.column("/force", "measured"), color=colour, lw=1.1, label=curve.label)
        if not same or k == 0:
            _targets(ax, x, curve.log, colour, same)
    _finish(ax, "s [unit of s]", "normal force [N]")
    save_figure(fig, path)


def _abscissa(log: RunLog) -> np.ndarray:
    """s at every /force sample: from /path of the same phase (NaN outside path phases)."""
    t_force, phases = log.column("/force", "t"), log.strings("/force", "phase")
    t_path, s_path = log.column("/path", "t"), log.column("/path", "s")
    path_phases = np.array(log.strings("/path", "phase"))
    out = np.full(t_force.size, np.nan)
    for phase in sorted(set(phases)):
        rows = np.array([p == phase for p in phases])
        mine = path_phases == phase
        if mine.any():
            out[rows] = np.interp(t_force[rows], t_path[mine], s_path[mine])
    return out


def path_error(curves: Sequence[Curve], path: Path) -> None:
    """Path error against time for every run (log scale)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for curve, colour in zip(curves, _colours(len(curves)), strict=True):
        e = curve.log.column("/tool", "path_error") * 1000
        t = curve.log.column("/tool", "t")
        ax.plot(t, np.where(e > 0, e, np.nan), color=colour, lw=1.0, label=curve.label)
    ax.set_yscale("log")
    _finish(ax, "t [s]", "path error [mm]")
    save_figure(fig, path)


def _finish(ax: Any, xlabel: str, ylabel: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7, ncol=2)
    ax.grid(alpha=0.3)


Overlay = Callable[[Sequence[Curve], Path], None]

OVERLAYS: dict[str, tuple[Overlay, str]] = {
    "force_time": (
        force_time,
        "Measured normal force of every run against time, with its reference and bounds "
        "(cf. Fig. 5.8–5.17); the true force dash-dotted where an estimate differs.",
    ),
    "force_s": (
        force_s,
        "Measured normal force against the path abscissa s in the force-controlled phases "
        "(cf. Fig. 5.8–5.17).",
    ),
    "path_error": (path_error, "Path error of every run against time."),
}
"""The overlays a sweep file may ask for: name -> (figure, caption)."""


@dataclass(frozen=True)
class Series:
    """A metric's values over one swept parameter, for one setting of the others."""

    label: str
    x: list[Any]
    y: list[float]


def metric_figure(
    parameter: str, categories: list[str] | None, panels: dict[str, list[Series]], path: Path
) -> None:
    """One panel per metric against ``parameter``; ``categories``: the tick labels when the
    values are not numbers (then ``x`` holds their positions)."""
    plt = pyplot()
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(7, 2.6 * len(panels)), squeeze=False, sharex=True
    )
    for ax, (metric, series) in zip(axes[:, 0], panels.items(), strict=True):
        for line, colour in zip(series, _colours(len(series)), strict=True):
            ax.plot(line.x, line.y, "o-", color=colour, lw=1.0, ms=4, label=line.label or None)
        ax.set_ylabel(metric.rsplit(".", 1)[-1], fontsize=8)
        ax.set_title(metric, fontsize=8)
        if any(s.label for s in series):
            ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    if categories is not None:
        axes[-1, 0].set_xticks(range(len(categories)), categories, fontsize=7)
    axes[-1, 0].set_xlabel(parameter)
    save_figure(fig, path)
