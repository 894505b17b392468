"""What the runs of a reproduction gave, and how a finding reads them: the types of a
finding (its studies, its outcome), the evidence (each run's flattened summary and its
log), and the measures taken on a force trace (rise, settling, chatter)."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from forcectl.recording.reader import RunLog

QUICK_TURNS = "phases.wipe.path.circle.turns=0.25"
"""What ``--quick`` adds to a study: a quarter of the circle."""


@dataclass(frozen=True)
class Study:
    """One sweep: a shipped task, fixed overrides, axes ``(key, values, labels)``."""

    name: str
    task: str
    fixed: tuple[str, ...] = ()
    axes: tuple[tuple[str, tuple[Any, ...], tuple[str, ...]], ...] = ()
    quick: tuple[str, ...] = (QUICK_TURNS,)
    """Overrides that make the study CI-sized."""
    mode: str = "product"


@dataclass
class Outcome:
    holds: bool | None
    """None: reported, not judged."""
    measured: list[str]
    note: str = ""
    figures: list[tuple[str, str]] = field(default_factory=list)
    """(path relative to the reproduction folder, caption)."""
    checks: dict[str, bool] = field(default_factory=dict)
    """Each ordering or ratio tested, by name (for tests and the JSON)."""


class Evidence:
    """The runs of the studies: ``metric(study, label, key)``, ``log(study, label)``."""

    def __init__(self, metrics: dict[str, dict[str, dict[str, Any]]], logs: Callable[..., RunLog]):
        self._metrics = metrics
        self._logs = logs

    def metric(self, study: str, label: str, key: str) -> float:
        value = self._metrics.get(study, {}).get(label, {}).get(key)
        return float(value) if isinstance(value, int | float) else math.nan

    def completed(self, study: str, label: str) -> bool:
        return self._metrics.get(study, {}).get(label, {}).get("outcome.status") == "completed"

    def log(self, study: str, label: str) -> RunLog:
        return self._logs(study, label)


Judge = Callable[[Evidence, bool], Outcome]


@dataclass(frozen=True)
class Finding:
    name: str
    title: str
    figures: str
    """The thesis' figures (and tables) it regenerates."""
    claim: str
    studies: tuple[Study, ...]
    judge: Judge


def fmt(x: float, digits: int = 3) -> str:
    return "nan" if not math.isfinite(x) else f"{x:.{digits}g}"


def wipe_force(log: RunLog, phase: str = "wipe") -> tuple[np.ndarray, np.ndarray]:
    """Time [s] and measured force [N] of a phase."""
    mask = np.array(log.strings("/force", "phase")) == phase
    return log.column("/force", "t")[mask], log.column("/force", "measured")[mask]


def chatter(f: np.ndarray, window: int = 125) -> int:
    """Reversals of the force's cycle-to-cycle change over the first ``window`` cycles of
    contact (0.5 s at 4 ms): a period-2 oscillation shows as one a cycle."""
    d = np.diff(f[:window])
    d = d[np.abs(d) > 1e-6]
    return int(np.sum(np.sign(d[1:]) != np.sign(d[:-1])))


def rise_time(t: np.ndarray, f: np.ndarray, target: float) -> float:
    """Time from the first sample until f first covers 90 % of the way to ``target`` [s]."""
    level = f[0] + 0.9 * (target - f[0])
    above = np.nonzero(f >= level)[0]
    return float(t[above[0]] - t[0]) if above.size else math.inf


def settle_time(t: np.ndarray, f: np.ndarray, target: float, band: float) -> float:
    """Time after the first sample until |f − target| stays within ``band`` [s]."""
    outside = np.nonzero(np.abs(f - target) > band)[0]
    if outside.size == 0:
        return 0.0
    if outside[-1] + 1 >= len(t):
        return math.inf
    return float(t[outside[-1] + 1] - t[0])
