"""Figures of ``forcectl compare plants``: the true normal force of every plant's run,
against time and against the path parameter s, one line per plant/drive."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from forcectl.compare.closed_loop import BackendRun
from forcectl.compare.figures import contact_time
from forcectl.recording.reader import RunLog
from forcectl.report.metrics import TRANSIENT
from forcectl.report.plotting import pyplot, save_figure
from forcectl.run.session import RunResult
from forcectl.spec.plant import DRIVES


class PlantRun(Protocol):
    """What the figures and the document read of one plant's run of the task
    (``compare.plants.PlantRun``, which runs it)."""

    @property
    def label(self) -> str:
        """``kinematic``, ``mujoco/servo``: its name in tables, figures and JSON."""
        ...

    @property
    def kind(self) -> str:
        """The plant, of ``spec.plant.PLANTS``."""
        ...

    @property
    def drive(self) -> str | None:
        """MuJoCo's drive, of ``spec.plant.DRIVES``; None on the kinematic plant."""
        ...

    @property
    def result(self) -> RunResult: ...

    @property
    def wall_time(self) -> float:
        """[s], the run and its report."""
        ...


ZOOM = (-0.05, 0.6)
"""The contact's panel: from before to after the kinematic run's first contact [s]."""


def _style(run: PlantRun) -> dict[str, Any]:
    """The kinematic plant a wide grey line under the others (the drive ``ideal`` lands
    on it to rounding), each drive its colour by its place in ``DRIVES``."""
    drive = run.drive
    if drive is None:
        return {"color": "0.55", "lw": 3.0, "zorder": 1}
    return {"color": f"C{DRIVES.index(drive) % 10}", "lw": 1.1, "zorder": 2}


def _force_phases(log: RunLog) -> list[str]:
    """The phases with a force reference or bounds, in order."""
    phases = np.array(log.strings("/force", "phase"))
    targeted = np.isfinite(log.column("/force", "reference")) | np.isfinite(
        log.column("/force", "lower")
    )
    return list(dict.fromkeys(phases[targeted].tolist()))


def _targets(ax: Any, t: np.ndarray, log: RunLog) -> None:
    """The force reference (dashed) and bounds (dotted) of one run, in black."""
    ax.plot(t, log.column("/force", "reference"), color="k", lw=0.7, ls="--", label="reference")
    ax.plot(t, log.column("/force", "lower"), color="k", lw=0.5, ls=":", label="bounds")
    ax.plot(t, log.column("/force", "upper"), color="k", lw=0.5, ls=":")


def _force_range(runs: Sequence[PlantRun], window: tuple[float, float]) -> tuple[float, float]:
    """The plants' true forces in ``window`` [s], with a tenth of their span around: the
    bounds, further out, leave the contact's rise the whole panel."""
    seen = [0.0]
    for run in runs:
        t, f = run.result.log.column("/force", "t"), run.result.log.column("/force", "true")
        inside = f[(t >= window[0]) & (t <= window[1]) & np.isfinite(f)]
        seen += inside.tolist()
    low, high = min(seen), max(seen)
    pad = 0.1 * (high - low or 1.0)
    return low - pad, high + pad


def force_against_time(runs: Sequence[PlantRun], path: Path) -> None:
    """True normal force [N] of every plant against t: the whole run, and the first
    contact of the kinematic run enlarged, where the drives differ most."""
    plt = pyplot()
    fig, (whole, contact) = plt.subplots(2, 1, figsize=(9, 6.4))
    first = runs[0].result.log
    t_contact = contact_time(BackendRun(runs[0].label, runs[0].result))
    for ax in (whole, contact):
        for run in runs:
            log = run.result.log
            ax.plot(
                log.column("/force", "t"),
                log.column("/force", "true"),
                label=run.label,
                **_style(run),
            )
        _targets(ax, first.column("/force", "t"), first)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("true normal force [N]")
        ax.grid(alpha=0.3)
    window = (t_contact + ZOOM[0], t_contact + ZOOM[1])
    contact.set_xlim(*window)
    contact.set_ylim(*_force_range(runs, window))
    contact.set_title(
        f"the first contact (t = {t_contact:.3f} s on the kinematic plant)", fontsize=9
    )
    whole.set_title("the whole run", fontsize=9)
    whole.legend(fontsize=8)
    save_figure(fig, path)


def _along_s(log: RunLog, phase: str) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """In ``phase``, per force sample: s (interpolated in time), the true force, its
    reference, and whether the phase's transient is over (``report.metrics.TRANSIENT``)."""
    in_force = np.array(log.strings("/force", "phase")) == phase
    in_path = np.array(log.strings("/path", "phase")) == phase
    t = log.column("/force", "t")[in_force]
    s = np.interp(t, log.column("/path", "t")[in_path], log.column("/path", "s")[in_path])
    steady = t - t[0] >= TRANSIENT if t.size else np.zeros(0, dtype=bool)
    true, ref = log.column("/force", "true")[in_force], log.column("/force", "reference")[in_force]
    return s, true, ref, steady


def force_against_s(runs: Sequence[PlantRun], path: Path) -> bool:
    """True normal force [N] against the path parameter s in each phase that controls
    the force along a path, and under it the error f − f_ref once the phase's transient
    is over (where the drives part, by far less than the force's scale); False, and
    nothing drawn, if no phase does."""
    first = runs[0].result.log
    with_path = set(first.strings("/path", "phase"))
    phases = [p for p in _force_phases(first) if p in with_path]
    if not phases:
        return False
    plt = pyplot()
    fig, axes = plt.subplots(2 * len(phases), 1, figsize=(9, 6.4 * len(phases)), squeeze=False)
    for k, phase in enumerate(phases):
        force, error = axes[2 * k, 0], axes[2 * k + 1, 0]
        for run in runs:
            log = run.result.log
            if phase not in set(log.strings("/path", "phase")):
                continue  # the run ended before it
            s, f, ref, steady = _along_s(log, phase)
            force.plot(s, f, label=run.label, **_style(run))
            error.plot(s[steady], (f - ref)[steady], label=run.label, **_style(run))
        s, _, ref, _ = _along_s(first, phase)
        force.plot(s, ref, color="k", lw=0.7, ls="--", label="reference")
        force.set_title(f"phase '{phase}'", fontsize=9)
        force.set_ylabel("true normal force [N]")
        error.axhline(0.0, color="k", lw=0.7, ls="--")
        error.set_title(
            f"phase '{phase}' after its first {TRANSIENT:g} s: the force error", fontsize=9
        )
        error.set_ylabel("f − f_ref [N]")
        for ax in (force, error):
            ax.set_xlabel("path parameter s (m along a segment, rad around a circle)")
            ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    save_figure(fig, path)
    return True
