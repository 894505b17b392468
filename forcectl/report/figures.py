"""Figures in the style of the thesis (Fig. 5.3/5.4, 5.7/5.8), from the log alone."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _phase_spans(ax: Any, t: np.ndarray, phases: list[str]) -> None:
    if not t.size:
        return
    start = 0
    colors = ["#f2f2f2", "#ffffff"]
    for i in range(1, len(phases) + 1):
        if i == len(phases) or phases[i] != phases[start]:
            ax.axvspan(t[start], t[i - 1], color=colors[len(ax.patches) % 2], zorder=0)
            ax.text(
                t[start],
                1.0,
                f" {phases[start]}",
                transform=ax.get_xaxis_transform(),
                va="top",
                fontsize=7,
                color="0.4",
            )
            start = i


def force_figure(log: RunLog, path: Path) -> None:
    """Normal force with reference and bounds (Fig. 5.4, 5.8)."""
    plt = _plt()
    t = log.column("/force", "t")
    fig, ax = plt.subplots(figsize=(8, 3.6))
    _phase_spans(ax, t, log.strings("/force", "phase"))
    ax.plot(t, log.column("/force", "measured"), color="tab:blue", lw=1.2, label="measured f")
    true = log.column("/force", "true")
    if not np.allclose(true, log.column("/force", "measured"), equal_nan=True):
        ax.plot(t, true, color="tab:green", lw=0.8, label="true f")
    ax.plot(t, log.column("/force", "reference"), color="tab:red", lw=1.0, label="reference")
    ax.plot(t, log.column("/force", "lower"), color="tab:red", lw=0.8, ls="--", label="bounds")
    ax.plot(t, log.column("/force", "upper"), color="tab:red", lw=0.8, ls="--")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("normal force [N]")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def normal_position_figure(log: RunLog, path: Path) -> None:
    """Tool position along the surface normal and its reference (Fig. 5.3, 5.7)."""
    plt = _plt()
    t = log.column("/tool", "t")
    pos = log.matrix("/tool", "position")
    ref = log.matrix("/tool", "position_ref")
    fig, ax = plt.subplots(figsize=(8, 3.6))
    _phase_spans(ax, t, log.strings("/tool", "phase"))
    if pos.size:
        ax.plot(t, pos[:, 0] * 1000, color="tab:blue", lw=1.2, label="tool x (normal)")
    if ref.size:
        ax.plot(t, ref[:, 0] * 1000, color="tab:red", lw=1.0, label="reference")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("position along the normal [mm]\n(> 0: inside the surface)")
    ax.legend(loc="lower right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def path_speed_figure(log: RunLog, path: Path) -> None:
    """ṡ against ṡ_max per path phase."""
    plt = _plt()
    t = log.column("/path", "t")
    fig, ax = plt.subplots(figsize=(8, 3.2))
    _phase_spans(ax, t, log.strings("/path", "phase"))
    ax.plot(t, log.column("/path", "sd"), color="tab:blue", lw=1.2, label="ṡ")
    ax.plot(t, log.column("/path", "sd_ref"), color="tab:orange", lw=0.8, label="planner ṡ_ref")
    ax.plot(t, log.column("/path", "sd_max"), color="tab:red", lw=1.0, ls="--", label="ṡ_max")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("ṡ [unit of s / s]")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def compute_time_figure(log: RunLog, path: Path, budget: float) -> None:
    """Per-cycle compute time split into model / constraints / solve, and its histogram."""
    plt = _plt()
    t = log.column("/solver", "t")
    parts = {k: log.column("/solver", f"{k}_time") * 1e6 for k in ("model", "constraints", "solve")}
    cycle = log.column("/solver", "cycle_time") * 1e6
    fig, (ax, hx) = plt.subplots(1, 2, figsize=(10, 3.4), gridspec_kw={"width_ratios": [3, 1]})
    if t.size:
        ax.stackplot(t, *parts.values(), labels=list(parts), alpha=0.8)
        ax.axhline(
            budget * 1e6, color="tab:red", ls="--", lw=1.0, label=f"cycle {budget * 1e3:g} ms"
        )
        ax.set_ylim(0, max(float(np.percentile(cycle, 99.9)) * 1.3, 1.0))
        hx.hist(cycle, bins=60, color="tab:blue", alpha=0.8)
        hx.axvline(float(np.median(cycle)), color="k", lw=1, label="median")
        hx.axvline(float(np.percentile(cycle, 99)), color="tab:orange", lw=1, label="p99")
        hx.legend(fontsize=8)
    ax.set_xlabel("t [s]")
    ax.set_ylabel("compute time [µs]")
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(alpha=0.3)
    hx.set_xlabel("cycle time [µs]")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def all_figures(log: RunLog, out_dir: Path, budget: float) -> list[tuple[str, str]]:
    """Write every figure; returns (file name, caption) pairs."""
    figures = [
        ("force.png", "Normal force with reference and bounds (cf. Fig. 5.4, 5.8).", force_figure),
        (
            "normal_position.png",
            "Tool position along the surface normal and its reference (cf. Fig. 5.3, 5.7).",
            normal_position_figure,
        ),
        ("path_speed.png", "Path speed ṡ against ṡ_max.", path_speed_figure),
    ]
    out = []
    for name, caption, fn in figures:
        fn(log, out_dir / name)
        out.append((name, caption))
    compute_time_figure(log, out_dir / "compute_time.png", budget)
    out.append(
        ("compute_time.png", "Compute time per cycle: model, constraints (incl. planner), solve.")
    )
    return out
