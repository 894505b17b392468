"""Open-loop comparison: the same recorded problems through every backend.

Fair timing: every backend sees the very same problems, in interleaved rounds (problem by
problem, the backends in a rotating order) in one process, so drifts of the machine's
speed fall on all of them alike.

Agreement is measured against the product's semantic reference, ``hqp-proxsuite``
(strict priority, slack in row units, least-norm tie-break; every QP it uses is checked
against its optimality conditions). Per level, the excess of a backend's residual over the
reference's is compared *lexicographically*: the first level whose residual differs by
more than ``tol·(1 + r_ref)`` is where the backend leaves the reference's hierarchy, and
the levels below it are not comparable any more (a different point of a higher level
changes what the lower ones can reach). Also reported: the largest ``|u − u_ref|``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from forcectl.report.metrics import summary_stats
from forcectl.solvers import Backend, HierarchicalProblem, Solution, SolveStatus, get_solver

REFERENCE = "hqp-proxsuite"
"""The backend whose answers define agreement."""

AGREE_TOL = 1e-6
"""Residual differences below ``AGREE_TOL·(1 + r_ref)`` [row units] count as equal."""


NOT_COMPARED = -2
"""``first_deviation`` of a problem the reference or the backend did not solve."""


@dataclass
class BackendReplay:
    """One backend's answers to the replayed problems of one stack (phase)."""

    name: str
    times: list[float] = field(default_factory=list)
    statuses: list[str] = field(default_factory=list)
    excess: list[np.ndarray] = field(default_factory=list)
    """Per problem, ``residuals − reference residuals`` per level, NaN below the first
    deviating level (not comparable) and where no comparison was possible."""
    u_diff: list[float] = field(default_factory=list)
    first_deviation: list[int] = field(default_factory=list)
    """Per problem, the first level that differs from the reference; -1: none."""
    worse: list[bool] = field(default_factory=list)
    """Per problem, whether the backend's residual at ``first_deviation`` is the larger
    (it left the hierarchy). False there means smaller: the reference was not optimal, or
    the backend gave up less than ``AGREE_TOL`` at a higher level to gain it (a non-strict
    backend can); False also when there is no deviation."""

    def record(self, solution: Solution, reference: Solution | None) -> None:
        self.times.append(solution.solve_time)
        self.statuses.append(solution.status.value)
        if reference is None or not solution.ok:
            self.excess.append(np.full(solution.residuals.shape, np.nan))
            self.u_diff.append(np.nan)
            self.first_deviation.append(NOT_COMPARED)
            self.worse.append(False)
            return
        diff = solution.residuals - reference.residuals
        far = np.abs(diff) > AGREE_TOL * (1.0 + reference.residuals)
        first = int(np.argmax(far)) if far.any() else -1
        if first >= 0:
            diff = np.where(np.arange(diff.size) <= first, diff, np.nan)
        self.excess.append(diff)
        self.u_diff.append(float(np.max(np.abs(solution.x - reference.x), initial=0.0)))
        self.first_deviation.append(first)
        self.worse.append(first >= 0 and bool(diff[first] > 0))


@dataclass
class StackReplay:
    """The replay of one phase's problems (one stack, so one list of levels)."""

    phase: str
    level_names: list[str]
    backends: dict[str, BackendReplay]
    reference_failures: int = 0

    @property
    def problems(self) -> int:
        first = next(iter(self.backends.values()))
        return len(first.times)


ReplayProgress = Callable[[int, int, dict[str, float]], None]
"""(problems done, problems in all, each backend's solve time so far [s])."""


def replay(
    problems: Sequence[tuple[str, HierarchicalProblem]],
    backends: Sequence[str],
    progress: ReplayProgress | None = None,
) -> list[StackReplay]:
    """Solve every ``(phase, problem)`` with every backend (interleaved rounds), measured
    against ``REFERENCE``; one ``StackReplay`` per phase, in order of appearance."""
    names = list(backends)
    solvers: dict[str, Backend] = {name: get_solver(name) for name in names}
    reference_solver = solvers.get(REFERENCE) or get_solver(REFERENCE)
    stacks: dict[str, StackReplay] = {}
    spent = dict.fromkeys(names, 0.0)
    for i, (phase, problem) in enumerate(problems):
        stack = stacks.get(phase)
        if stack is None:
            stack = StackReplay(
                phase,
                [level.name for level in problem.levels],
                {name: BackendReplay(name) for name in names},
            )
            stacks[phase] = stack
        answers: dict[str, Solution] = {}
        shift = i % len(names)
        for name in names[shift:] + names[:shift]:  # rotating order
            answers[name] = solvers[name].solve(problem)
        reference: Solution | None = answers.get(REFERENCE) or reference_solver.solve(problem)
        if reference is None or reference.status is not SolveStatus.OPTIMAL:
            stack.reference_failures += 1
            reference = None
        for name in names:
            stack.backends[name].record(answers[name], reference)
            spent[name] += answers[name].solve_time
        if progress is not None:
            progress(i + 1, len(problems), spent)
    return list(stacks.values())


def summarise_backend(r: BackendReplay, level_names: Sequence[str]) -> dict[str, Any]:
    """Time median / p99 / max [s], status counts and agreement figures of one backend."""
    first = np.array(r.first_deviation, dtype=int)
    worse = np.array(r.worse, dtype=bool)
    excess = np.array(r.excess).reshape(len(r.excess), len(level_names))
    levels = []
    for k, level in enumerate(level_names):
        column = excess[:, k]
        finite = column[np.isfinite(column)]
        here = first == k
        levels.append(
            {
                "level": level,
                "max_excess": float(finite.max()) if finite.size else None,
                "first_deviation": int(np.count_nonzero(here)),
                "first_worse": int(np.count_nonzero(here & worse)),
                "first_better": int(np.count_nonzero(here & ~worse)),
            }
        )
    return {**_figures([r]), "levels": levels}


def _figures(replays: Sequence[BackendReplay]) -> dict[str, Any]:
    """Time, statuses and agreement counts of one backend over some replays, pooled."""
    times = np.concatenate([np.array(r.times, dtype=float) for r in replays])
    statuses: dict[str, int] = {}
    for r in replays:
        for status in r.statuses:
            statuses[status] = statuses.get(status, 0) + 1
    first = np.concatenate([np.array(r.first_deviation, dtype=int) for r in replays])
    worse = np.concatenate([np.array(r.worse, dtype=bool) for r in replays])
    u = np.concatenate([np.array(r.u_diff, dtype=float) for r in replays])
    u = u[np.isfinite(u)]
    deviated = first >= 0
    return {
        "time": summary_stats(times),
        "statuses": dict(sorted(statuses.items())),
        "failures": statuses.get(SolveStatus.FAILED.value, 0),
        "compared": int(np.count_nonzero(first != NOT_COMPARED)),
        "agree": int(np.count_nonzero(first == -1)),
        "worse": int(np.count_nonzero(deviated & worse)),
        "better": int(np.count_nonzero(deviated & ~worse)),
        "max_u_diff": float(u.max()) if u.size else None,
    }


def summarise(stacks: Sequence[StackReplay]) -> dict[str, Any]:
    """``compare.json``'s open-loop part: per phase and backend, and all phases pooled."""
    names = list(stacks[0].backends) if stacks else []
    pooled = {name: _figures([s.backends[name] for s in stacks]) for name in names}
    return {
        "reference": REFERENCE,
        "agree_tol": AGREE_TOL,
        "problems": int(sum(s.problems for s in stacks)),
        "reference_failures": int(sum(s.reference_failures for s in stacks)),
        "backends": pooled,
        "phases": [
            {
                "phase": s.phase,
                "problems": s.problems,
                "reference_failures": s.reference_failures,
                "levels": s.level_names,
                "backends": {
                    name: summarise_backend(r, s.level_names) for name, r in s.backends.items()
                },
            }
            for s in stacks
        ],
    }
