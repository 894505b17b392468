"""``forcectl analyze stability``: the force loops to analyse and what is said of each.

A loop comes from ``G`` and ``R`` given directly, or from every force constraint of a task
(δ1, δ2, K of the constraint, Ts of the task, K_amb of the scene). Each is analysed by
``forcectl.stability.force_loop`` (4.27–4.30), and a tuning is recommended for a contact
stiffness known only to lie in a range (default ×0.5 to ×2 of the declared K_amb).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from forcectl.constraints.force import ForceRow
from forcectl.errors import ForcectlError
from forcectl.stability.force_loop import LoopAnalysis, Tuning, recommend, well_behaved
from forcectl.stability.poles import loop_poles
from forcectl.stack import CompiledTask

DEFAULT_RANGE = (0.5, 2.0)
"""K_amb uncertainty as factors of the declared value, when none is given."""
RAMP_RATE = 0.001
"""Surface speed of the ramp disturbance the report quotes [m/s] (1 mm/s)."""


@dataclass(frozen=True)
class Loop:
    """One force loop to analyse, and where it comes from."""

    name: str
    """``phase 'wipe': force`` for a task's constraint, ``G = 25, R = 1`` for a given one."""
    Ts: float
    """[s]"""
    delta1: float
    """[s]"""
    delta2: float
    """[s]"""
    K: float
    """Estimated stiffness [N/m]."""
    K_amb: float
    """Declared contact stiffness [N/m]."""

    @property
    def G(self) -> float:
        return self.delta1 / self.Ts

    @property
    def R(self) -> float:
        return self.K / self.K_amb

    @property
    def thesis_form(self) -> bool:
        """δ2 = Ts: the case of (4.26–4.30)."""
        return abs(self.delta2 - self.Ts) <= 1e-12 * self.Ts


@dataclass(frozen=True)
class Verdict:
    loop: Loop
    analysis: LoopAnalysis
    K_amb_range: tuple[float, float]
    """[N/m]"""
    robust: bool
    """Well behaved (stable, real poles, monotone step) over the whole range as it is."""
    with_K: Tuning | None
    """The smallest δ1 for the loop's own K over the range (None: no δ1 does)."""
    free: Tuning | None
    """δ1 and K with the highest worst bandwidth over the range."""

    @property
    def poles(self) -> np.ndarray:
        if self.loop.thesis_form:
            return self.analysis.poles
        lp = self.loop
        return loop_poles(lp.Ts, lp.delta1, lp.delta2, lp.K, lp.K_amb)

    @property
    def stable(self) -> bool:
        return bool(np.max(np.abs(self.poles)) < 1.0 - 1e-9)

    @property
    def real(self) -> bool:
        return bool(np.all(np.abs(self.poles.imag) <= 1e-12))


def given_loop(G: float, R: float, Ts: float, K_amb: float) -> Loop:
    return Loop("(given)", Ts, G * Ts, Ts, R * K_amb, K_amb)


def choose_loops(
    task: CompiledTask | None, G: float | None, R: float | None, Ts: float, K_amb: float
) -> tuple[list[Loop], str]:
    """The loops to analyse, and what they come from (for the report): every force
    constraint of ``task``, or the one loop ``G``, ``R`` (with ``Ts`` [s], ``K_amb`` [N/m])."""
    if task is not None:
        if G is not None or R is not None:
            raise ForcectlError("give a task file or --g and --r, not both")
        overrides = task.task.overrides
        return task_loops(task), f"`{task.task.path}`" + "".join(
            f", `--set {o}`" for o in overrides
        )
    if G is None or R is None:
        raise ForcectlError("give a task file, or both --g (δ1/Ts) and --r (K/K_amb)")
    if not (G > 0 and R > 0 and Ts > 0 and K_amb > 0):
        raise ForcectlError("--g, --r, --ts and --kamb must be positive")
    source = f"G = {G:g}, R = {R:g}, Ts = {Ts:g} s, K_amb = {K_amb:g} N/m"
    return [given_loop(G, R, Ts, K_amb)], source


def loop_lines(task: CompiledTask) -> list[str]:
    """``summary_line`` of every force constraint of the task (none: an empty list)."""
    try:
        loops = task_loops(task)
    except ForcectlError:
        return []
    judged: dict[tuple[float, ...], Verdict] = {}
    lines = []
    for loop in loops:
        key = (loop.Ts, loop.delta1, loop.delta2, loop.K, loop.K_amb)
        if key not in judged:
            judged[key] = judge(loop)
        lines.append(summary_line(replace(judged[key], loop=loop)))
    return lines


def _online(row: ForceRow) -> str:
    """What of the row is learnt or scheduled during the run: its analysis here is of
    the values it starts with (``constraints.stiffness``, ``stability.schedule``)."""
    if row.estimate is None:
        return ""
    learnt = f"K estimated online from {row.stiffness:g} N/m"
    if row.schedule is None:
        return f" ({learnt}; the analysis is of that start)"
    return f" ({learnt}, δ1 scheduled from {row.delta1:.3g} s; the analysis is of that start)"


def task_loops(task: CompiledTask) -> list[Loop]:
    """Every force constraint of the task (``ForcectlError`` if it has none)."""
    Ts = task.Ts
    K_amb = task.task.spec.scene.surface.stiffness
    loops = [
        Loop(
            f"phase {phase.name!r}: {c.describe()}{_online(c)}",
            Ts,
            c.delta1,
            c.delta2,
            c.stiffness,
            K_amb,
        )
        for phase in task.phases
        for c in phase.constraints
        if isinstance(c, ForceRow)
    ]
    if not loops:
        raise ForcectlError(
            f"{task.task.path}: the task has no force constraint (force, force_bounds): "
            "nothing to analyse; give --g and --r instead"
        )
    return loops


def judge(loop: Loop, K_amb_range: tuple[float, float] | None = None) -> Verdict:
    """Analyse ``loop`` and recommend a tuning over ``K_amb_range`` [N/m]."""
    lo, hi = K_amb_range or (DEFAULT_RANGE[0] * loop.K_amb, DEFAULT_RANGE[1] * loop.K_amb)
    if not 0 < lo <= hi:
        raise ForcectlError(f"--kamb-range: expected 0 < LO <= HI [N/m], got {lo:g}:{hi:g}")
    analysis = LoopAnalysis.of(loop.G, loop.R, loop.Ts, loop.K_amb)
    ratios = loop.K / np.geomspace(hi, lo, 9)
    robust = loop.thesis_form and all(well_behaved(loop.G, float(r)) for r in ratios)
    return Verdict(
        loop,
        analysis,
        (lo, hi),
        robust,
        recommend(loop.Ts, (lo, hi), K=loop.K),
        recommend(loop.Ts, (lo, hi)),
    )


def poles_text(poles: np.ndarray) -> str:
    def one(p: complex) -> str:
        if abs(p.imag) <= 1e-12:
            return f"{p.real:.4g}"
        return f"{p.real:.4g}{'+' if p.imag >= 0 else '−'}{abs(p.imag):.4g}j"

    return ", ".join(one(complex(p)) for p in sorted(poles, key=lambda p: -abs(p)))


def bandwidth_text(verdict: Verdict) -> str:
    """F's −3 dB frequency as a phrase."""
    a = verdict.analysis
    if not verdict.loop.thesis_form:
        return "n/a (δ2 ≠ Ts: 4.29 assumes δ2 = Ts)"
    if not verdict.stable:
        return "n/a (unstable)"
    return f"above Nyquist ({a.nyquist:g} Hz)" if a.bandwidth is None else f"{a.bandwidth:.3g} Hz"


def seconds_text(t: float) -> str:
    return f"{1000 * t:.3g} ms" if t < 1.0 else f"{t:.3g} s"


def advice(verdict: Verdict) -> str:
    """One sentence: does the loop stay well behaved over the range, and what to choose."""
    lo, hi = verdict.K_amb_range
    where = f"for K_amb in {lo:g}–{hi:g} N/m"
    if verdict.robust:
        head = f"{where} it stays stable, with real poles and no overshoot"
    else:
        head = f"{where} it does not stay stable with real poles and no overshoot"
    parts = [head]
    tune = verdict.with_K
    if tune is not None:
        parts.append(
            f"with K = {verdict.loop.K:g} N/m the smallest δ1 that does is "
            f"{seconds_text(tune.delta1)} (bandwidth {_range_text(tune)})"
        )
    free = verdict.free
    if free is not None:
        parts.append(
            f"the fastest such pair is δ1 = {seconds_text(free.delta1)} with "
            f"K = {free.K:.4g} N/m (bandwidth {_range_text(free)})"
        )
    return "; ".join(parts)


def _range_text(tuning: Tuning) -> str:
    stiff, soft = (("> Nyquist" if b is None else f"{b:.3g} Hz") for b in tuning.bandwidth_range)
    return f"{stiff} at the stiffest contact, {soft} at the softest"


def summary_line(verdict: Verdict) -> str:
    """What ``forcectl validate`` prints per force constraint."""
    loop = verdict.loop
    return (
        f"force loop {loop.name}: G = {loop.G:.4g}, R = {loop.R:.4g}: poles "
        f"{poles_text(verdict.poles)} ({state_text(verdict)}); F bandwidth "
        f"{bandwidth_text(verdict)}; {advice(verdict)}"
    )


def state_text(verdict: Verdict) -> str:
    state = "stable" if verdict.stable else "UNSTABLE"
    return state + (", real poles" if verdict.real else ", complex poles")
