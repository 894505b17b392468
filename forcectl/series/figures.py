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
    style: dict[str, Any] = {
        "color": "k" if alone else colour,
        "lw": 0.7 if alone else 0.6,
        "zorder": 2,  # under the runs: a run that tracks it exactly stays visible
    }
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
        ax.plot(t, measured, color=colour, zorder=3 + k, **_overlaid(k, len(curves)),
                label=curve.label)  # fmt: skip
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
        measured = curve.log.column("/force", "measured")
        ax.plot(x, measured, color=colour, zorder=3 + k, **_overlaid(k, len(curves)),
                label=curve.label)  # fmt: skip
        if not same or k == 0:
            _targets(ax, x, curve.log, colour, same)
    _finish(ax, _abscissa_label(curves), "normal force [N]")
    save_figure(fig, path)


def _abscissa_label(curves: Sequence[Curve]) -> str:
    """s's unit in the force-controlled phases: m along segments, rad around circles."""
    kinds = set()
    for curve in curves:
        controlled = set(np.array(curve.log.strings("/force", "phase"))[_controlled(curve.log)])
        for phase in curve.log.task.get("phases", []):
            if phase.get("name") in controlled and phase.get("path"):
                kinds.add("rad" if phase["path"].get("circle") else "m")
    if len(kinds) == 1:
        unit = kinds.pop()
        return f"s [{unit}]" + (" (the circle's angle over its k)" if unit == "rad" else "")
    return "s [m along a segment, rad around a circle]"


def _overlaid(k: int, n: int) -> dict[str, Any]:
    """Run ``k`` of ``n`` overlaid: the first drawn widest, each later one narrower on top
    of it, so a run that lies on another (or on the reference) still shows at its edges."""
    return {"lw": 2.6 - 1.6 * k / max(n - 1, 1) if n > 1 else 1.2, "alpha": 0.9}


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


UNITS = (
    ("_mm", "mm"), ("_us", "µs"), ("_time", "s"), ("duration", "s"), ("start", "s"),
    ("_ratio", "–"), ("position_min_margin", "rad"), ("velocity_min_margin", "rad/s"),
    ("acceleration_min_margin", "rad/s²"), ("cycles", "cycles"), ("within_bounds", "–"),
    ("solver_status", "cycles"), ("sd_", "unit of s per s"), ("reversals", "count"),
    ("stiffness_estimate.final_error", "K̂/K − 1"), ("catch_up", "s"), ("stiffness_estimate", "N/m"),
)  # fmt: skip
"""A summary key's unit by a part of its name, first match; forces otherwise [N]."""

FORCE_KEYS = ("force", "contact_peak", "error")

PARAMETERS = {
    "delta1": "δ1 [s]", "delta2": "δ2 [s]", "stiffness": "K [N/m]", "reference": "f_ref [N]",
    "lower": "f_lb [N]", "upper": "f_ub [N]", "sd_max": "ṡ_max", "sdd_max": "s̈_max",
    "amplitude": "A [m]", "radius": "r [m]", "turns": "turns", "kp": "Kp", "kd": "Kd",
    "qp": "Qp", "qv": "Qv", "z_deg": "θ_z [deg]", "cycle_time": "Ts [s]", "k": "k",
    "alpha": "α", "delta_s": "δs [s]", "filter": "λ", "fraction": "fraction of τ_max",
}  # fmt: skip
"""A swept key's name as the thesis writes it, by its last part."""


def metric_label(key: str) -> str:
    """A summary key as a y label: its last part and its unit."""
    name = key.rsplit(".", 1)[-1]
    unit = next((u for part, u in UNITS if part in key), None)
    if unit is None and any(part in key for part in FORCE_KEYS):
        unit = "N"
    return f"{name.replace('_', ' ')} [{unit}]" if unit else name.replace("_", " ")


def parameter_label(key: str) -> str:
    """A swept key as an x label: the thesis' symbol and unit, the key beneath."""
    name = key.rsplit(".", 1)[-1]
    symbol = PARAMETERS.get(name)
    return f"{symbol}\n({key})" if symbol else key


def _spans_decades(values: list[Any]) -> bool:
    """Positive numbers a factor of 10 or more apart (0.03, 0.1, 0.3): a log axis."""
    numbers = [v for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    return bool(numbers) and min(numbers) > 0 and max(numbers) >= 10 * min(numbers)


def metric_figure(
    parameter: str, categories: list[str] | None, panels: dict[str, list[Series]], path: Path
) -> None:
    """One panel per metric against ``parameter``; ``categories``: the tick labels when the
    values are not numbers (then ``x`` holds their positions). Values a decade or more
    apart go on a log axis, ticked at the swept values."""
    plt = pyplot()
    fig, axes = plt.subplots(
        len(panels), 1, figsize=(7, 2.6 * len(panels)), squeeze=False, sharex=True
    )
    xs = sorted({x for series in panels.values() for line in series for x in line.x})
    for ax, (metric, series) in zip(axes[:, 0], panels.items(), strict=True):
        for line, colour in zip(series, _colours(len(series)), strict=True):
            ax.plot(line.x, line.y, "o-", color=colour, lw=1.0, ms=4, label=line.label or None)
        ax.set_ylabel(metric_label(metric), fontsize=8)
        ax.set_title(metric, fontsize=8)
        if any(s.label for s in series):
            ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    bottom = axes[-1, 0]
    if categories is not None:
        bottom.set_xticks(range(len(categories)), categories, fontsize=7)
    elif _spans_decades(xs):
        bottom.set_xscale("log")
        bottom.set_xticks(xs, [f"{x:g}" for x in xs], fontsize=7)
        bottom.minorticks_off()
    bottom.set_xlabel(parameter_label(parameter))
    save_figure(fig, path)
