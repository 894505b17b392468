"""Figures of ``forcectl compare solvers``: timing histograms, agreement, overlays."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from forcectl.compare.closed_loop import BackendRun
from forcectl.compare.replay import StackReplay
from forcectl.report.plotting import pyplot, save_figure
from forcectl.solvers import backend_info


def timing_histogram(times_us: dict[str, np.ndarray], path: Path, what: str) -> None:
    """One histogram per backend on a shared logarithmic time axis."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(8, 3.6))
    finite = [t[np.isfinite(t) & (t > 0)] for t in times_us.values()]
    everything = np.concatenate(finite) if finite else np.zeros(0)
    if everything.size:
        bins = np.geomspace(everything.min() * 0.9, everything.max() * 1.1, 60)
        for (name, _), t in zip(times_us.items(), finite, strict=True):
            if t.size:
                label = f"{name} (median {np.median(t):.0f} µs)"
                color = backend_info(name).color
                ax.hist(t, bins=bins, histtype="step", lw=1.5, color=color, label=label)
        ax.set_xscale("log")
        ax.legend(fontsize=8)
    ax.set_xlabel(f"{what} [µs]")
    ax.set_ylabel("count")
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def agreement_figure(stacks: Sequence[StackReplay], path: Path, tol: float) -> None:
    """Per phase and level, the largest excess of each backend's residual over the
    reference's; levels never above the reference get no bar."""
    plt = pyplot()
    fig, axes = plt.subplots(len(stacks), 1, figsize=(9, 2.4 * len(stacks)), squeeze=False)
    for ax, stack in zip(axes[:, 0], stacks, strict=True):
        names = list(stack.backends)
        width = 0.8 / max(len(names), 1)
        levels = np.arange(len(stack.level_names))
        for j, name in enumerate(names):
            excess = np.array(stack.backends[name].excess).reshape(-1, len(stack.level_names))
            worst = np.array([np.nanmax(c) if np.isfinite(c).any() else np.nan for c in excess.T])
            shown = np.where(np.isfinite(worst) & (worst > 0), worst, np.nan)
            ax.bar(levels + j * width, shown, width, color=backend_info(name).color, label=name)
        ax.axhline(tol, color="k", lw=0.8, ls=":")
        ax.set_yscale("log")
        ax.set_ylim(bottom=1e-12)
        labels = [name.replace(")+", ")+\n") for name in stack.level_names]  # one per line
        ax.set_xticks(levels + 0.4 - width / 2, labels, fontsize=7)
        ax.set_title(
            f"phase '{stack.phase}': largest residual excess over the reference", fontsize=9
        )
        ax.set_ylabel("row units")
        ax.grid(alpha=0.3, axis="y")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0, 1, 1 - 0.35 / fig.get_figheight()))  # 0.35 in: the legend
    fig.legend(handles, labels, loc="upper center", ncol=max(len(labels), 1), fontsize=7)
    fig.savefig(path, dpi=110)  # the legend above the panels, never over a bar
    pyplot().close(fig)


def contact_time(run: BackendRun) -> float:
    """When the run's tool first touches (true force > 0) [s]; 0 if it never does."""
    f = run.log.column("/force", "true")
    touched = np.nonzero(f > 0)[0]
    return float(run.log.column("/force", "t")[touched[0]]) if touched.size else 0.0


def force_overlay(runs: Sequence[BackendRun], path: Path) -> None:
    """True normal force of every backend against the time since its own first contact:
    the backends reach the surface at different times (a slower approach, a stall), and
    what is compared is the force control from contact on."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.8))
    for k, run in enumerate(runs):
        t = run.log.column("/force", "t") - contact_time(run)
        ax.plot(
            t,
            run.log.column("/force", "true"),
            lw=1.1,
            color=backend_info(run.backend).color,
            label=run.backend,
        )
        first = k == 0
        ax.plot(
            t,
            run.log.column("/force", "reference"),
            color="k",
            lw=0.7,
            ls="--",
            label="reference" if first else None,
        )
        ax.plot(
            t,
            run.log.column("/force", "lower"),
            color="k",
            lw=0.5,
            ls=":",
            label="bounds" if first else None,
        )
        ax.plot(t, run.log.column("/force", "upper"), color="k", lw=0.5, ls=":")
    _finish_overlay(ax, "true normal force [N]")
    ax.set_xlabel("t − t_contact [s] (each run's first contact at 0)")
    save_figure(fig, path)


def path_error_overlay(runs: Sequence[BackendRun], path: Path) -> None:
    """Path error against time for every backend (log scale)."""
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9, 3.4))
    for run in runs:
        e = run.log.column("/tool", "path_error") * 1000
        ax.plot(
            run.log.column("/tool", "t"),
            np.where(e > 0, e, np.nan),
            lw=1.0,
            color=backend_info(run.backend).color,
            label=run.backend,
        )
    ax.set_yscale("log")
    _finish_overlay(ax, "path error [mm]")
    save_figure(fig, path)


def _finish_overlay(ax: Any, ylabel: str) -> None:
    ax.set_xlabel("t [s]")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
