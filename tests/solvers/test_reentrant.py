"""One backend instance, two threads: every answer as the backend gives it alone.

Each backend keeps its per-solve state (counters, working rows) out of ``self``, so a single
instance can serve several threads. Every installed backend first solves ``PROBLEMS`` one by
one (``ALONE`` times each); then one shared instance solves them again

* from two threads at once, ``PASSES`` times each, the interpreter switching threads every
  microsecond (a stress test: real threads, the fd-1 silencer of ``cascade-osqp``);
* with one solve stopped at a line of the backend's own methods (a quarter, half and three
  quarters of the way through) while a second thread solves another problem on the same
  instance to the end; then the first goes on (a deterministic interleaving);

and every answer is compared with that problem's answers alone.

Why this fails on the design it replaced: its counters lived on ``self`` (``solve`` set
``self._unverified = 0``, a QP incremented it, the result read it). A solve stopped after its
reset while another runs to the end goes on from the other's count. For each field a backend
reports, two problems on which it differs are each stopped for the other, at three points: a
count kept on ``self`` shows unless the other's total equals the stopped solve's count so far
at every stop, which cannot happen for the old counters (0 on one problem of each pair). The
threads of the stress test must happen to meet inside that window. Checked on a scratch copy
with ``self._unverified`` (``hqp-proxsuite``) and ``self._inaccurate`` (``cascade-osqp``) put
back: the interleaving failed in 10 runs of 10 for both (``random_mixed`` 0, stopped for 159,
came back with ``unverified_qps=1``, alone 0; stopped for 24, with ``inaccurate_qps=1`` and
not OPTIMAL), the stress test in 7 and 8 of them.

Backends whose packages' answers vary from call to call (``VARYING_PACKAGES``) cannot be
compared bit for bit: each answer must then be one of those alone, status and stats exactly
and ``x`` within ``X_NOISE``.
"""

from __future__ import annotations

import functools
import inspect
import os
import sys
import threading
from collections.abc import Callable
from concurrent.futures import Future, ThreadPoolExecutor, wait
from types import FrameType
from typing import Any

import numpy as np
import pytest

from forcectl.solvers.problem import HierarchicalProblem, Solution
from forcectl.solvers.registry import Backend, available_solvers, backend_info, get_solver
from tests.solvers.problems import (
    equality_stack,
    random_mixed_problem,
    robot_like_problem,
    unsatisfiable_problem,
)

FAMILIES: dict[str, Callable[[np.random.Generator], HierarchicalProblem]] = {
    "equality_stack": equality_stack,
    "random_mixed": random_mixed_problem,
    "robot_like": robot_like_problem,
    "unsatisfiable": unsatisfiable_problem,
}

PROBLEMS = (
    ("random_mixed", 0),  # weighted: first level relaxed (then FAILED)
    ("random_mixed", 16),  # hqp-daqp: exit flag 1 (2 on the others)
    ("random_mixed", 24),  # cascade-osqp: one inaccurate QP (HIERARCHY_NOT_HONOURED)
    ("random_mixed", 159),  # hqp-proxsuite: its one unverified QP in seeds 0-199 of every family
    ("robot_like", 0),
    ("robot_like", 1),
    ("equality_stack", 0),  # nullspace: no saturation (OPTIMAL); hqp-proxsuite: no QP
    ("unsatisfiable", 0),
)
"""(family, seed) of the problems solved, chosen so that every statistic (``SolveStats``'
``qp_solves`` and ``extras``) that a shipped backend reports takes at least two values on
them."""

ALONE = 3
"""Solves of each problem one by one, before any interleaving."""

PASSES = 5
"""Times each thread of the stress test solves the whole of ``PROBLEMS``."""

STOPS = (0.25, 0.5, 0.75)
"""Where a solve is stopped for another, as a fraction of the lines it runs in the backend's
methods."""

VARYING_PACKAGES = frozenset({"proxsuite"})
"""Packages whose answers to identical calls can differ: ProxSuite's dense solver (measured
through the backends: over 10 identical solves, ``hqp-proxsuite``'s ``x`` varied on 164 of 800
generated problems, ``weighted``'s on 12; status and stats never). A backend that needs one
(``BackendInfo.packages``) is compared within ``X_NOISE``; every other one bit for bit."""

X_NOISE = 1e-6
"""``||x - x_alone||`` relative to ``1 + ||x_alone||`` within which a varying backend's answer
counts as one of its answers alone. Measured on ``PROBLEMS`` over 2000 solves each: 2.3e-10
worst (``weighted``, random_mixed 24; ``hqp-proxsuite`` 1.9e-12), a 4000x margin. An answer
mixed up with another solve's state answers another problem, and the answers of two problems
of the set are at least 0.59 apart (relative; every backend, FAILED answers aside). Elsewhere
``weighted`` varies far more (1.6e-4 on random_mixed 77, whose weights span 1e8): a problem
like it would need its own bound."""


@functools.cache
def _problems() -> tuple[HierarchicalProblem, ...]:
    return tuple(FAMILIES[family](np.random.default_rng(seed)) for family, seed in PROBLEMS)


@functools.cache
def _alone(name: str) -> tuple[tuple[Solution, ...], ...]:
    """``ALONE`` answers of one instance of ``name`` to each of ``PROBLEMS``, one by one."""
    backend = get_solver(name)
    return tuple(tuple(backend.solve(p) for _ in range(ALONE)) for p in _problems())


def _varies(name: str) -> bool:
    return not VARYING_PACKAGES.isdisjoint(backend_info(name).packages)


def _identical(got: Solution, alone: Solution) -> bool:
    return (
        got.x.tobytes() == alone.x.tobytes()
        and got.status is alone.status
        and got.stats == alone.stats
        and got.residuals.tobytes() == alone.residuals.tobytes()
    )


def _within_noise(got: Solution, alone: Solution, problem: HierarchicalProblem) -> bool:
    dx = float(np.linalg.norm(got.x - alone.x))
    return (
        got.status is alone.status
        and got.stats == alone.stats
        and dx <= X_NOISE * (1.0 + float(np.linalg.norm(alone.x)))
        and np.allclose(got.residuals, problem.residuals(got.x), rtol=1e-12, atol=1e-12)
    )


def _as_alone(name: str, k: int, got: Solution) -> bool:
    """Whether ``got`` is an answer ``name`` gives to problem ``k`` alone."""
    runs = _alone(name)[k]
    if _varies(name):
        return any(_within_noise(got, sol, _problems()[k]) for sol in runs)
    return _identical(got, runs[0])


def _describe(name: str, k: int, got: Solution) -> str:
    alone = _alone(name)[k][0]
    return (
        f"{PROBLEMS[k]}: {got.status.name} {got.stats}; alone {alone.status.name} {alone.stats}, "
        f"||x - x_alone|| = {np.linalg.norm(got.x - alone.x):.1e}"
    )


def _reported_values(name: str) -> dict[str, list[object]]:
    """Per statistic ``name`` reports (``qp_solves`` or an extra, non-zero and not false on
    some problem), its value on each problem alone (``None`` where it is not reported)."""
    per_problem = [
        {"qp_solves": runs[0].stats.qp_solves, **runs[0].stats.extras} for runs in _alone(name)
    ]
    keys = sorted(set().union(*per_problem))
    values = {key: [stats.get(key) for stats in per_problem] for key in keys}
    return {key: v for key, v in values.items() if any(x not in (None, 0, False) for x in v)}


@pytest.mark.parametrize("name", available_solvers())
def test_the_answers_alone_repeat_and_tell_the_problems_apart(name: str):
    """What the comparisons rest on: a backend outside ``VARYING_PACKAGES`` repeats itself bit
    for bit, and every statistic it reports takes two values on ``PROBLEMS``."""
    if not _varies(name):
        differ = [
            PROBLEMS[k]
            for k, runs in enumerate(_alone(name))
            if not all(_identical(sol, runs[0]) for sol in runs[1:])
        ]
        assert not differ, (
            f"{name} answers {differ} differently when solved twice alone: if a package it "
            "needs varies from call to call, add it to VARYING_PACKAGES"
        )
    one_value = [f for f, values in _reported_values(name).items() if len(set(values)) == 1]
    assert not one_value, f"{one_value} the same on every problem: add one where they differ"


@pytest.mark.parametrize("name", available_solvers())
def test_one_instance_solves_in_two_threads_as_alone(name: str):
    """Two threads on one instance, ``PASSES`` times over ``PROBLEMS`` each: every answer is
    one the backend gives alone, and standard output is the same file afterwards."""
    backend = get_solver(name)
    problems = _problems()
    half = len(problems) // 2
    first = list(range(len(problems)))
    orders = (first, first[half:] + first[:half])  # the threads half the set apart
    start = threading.Barrier(2, timeout=60.0)

    def run(order: list[int]) -> list[tuple[int, Solution]]:
        start.wait()
        return [(k, backend.solve(problems[k])) for _ in range(PASSES) for k in order]

    stdout = os.fstat(1)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        with ThreadPoolExecutor(max_workers=2) as pool:
            futures = [pool.submit(run, order) for order in orders]
            answers = [answer for future in futures for answer in future.result()]
    finally:
        sys.setswitchinterval(interval)
    wrong = [(k, got) for k, got in answers if not _as_alone(name, k, got)]
    assert not wrong, (
        f"{len(wrong)} of {len(answers)} threaded answers are none of the ones alone, e.g. "
        + _describe(name, *wrong[0])
    )
    after = os.fstat(1)  # cascade-osqp silences fd 1 during its solves: it must come back
    assert (after.st_dev, after.st_ino) == (stdout.st_dev, stdout.st_ino)


def _stopped_for_another(
    backend: Backend, first: HierarchicalProblem, second: HierarchicalProblem, stop: int
) -> tuple[Solution, int, Future[Solution] | None]:
    """Solve ``first``; at the ``stop``-th line it runs in a method of ``backend``'s class,
    wait while another thread solves ``second`` on ``backend`` to the end.

    Returns ``first``'s answer, the lines it ran, and the other solve (``None`` if ``first``
    ended before line ``stop``; ``stop = 0`` only counts). Lines are seen through
    ``sys.settrace``, set for this thread only. The other solve is waited for 60 s at most
    (a backend holding a lock across its lines would keep it waiting).
    """
    methods = {
        member.__code__
        for cls in type(backend).__mro__
        for member in vars(cls).values()
        if inspect.isfunction(member)
    }
    lines = 0
    other: Future[Solution] | None = None
    pool = ThreadPoolExecutor(max_workers=1)

    def on_line(frame: FrameType, event: str, arg: Any) -> Any:
        nonlocal lines, other
        if event == "line":
            lines += 1
            if lines == stop:
                other = pool.submit(backend.solve, second)
                wait([other], timeout=60.0)
        return on_line

    def on_call(frame: FrameType, event: str, arg: Any) -> Any:
        return on_line if frame.f_code in methods else None

    previous = sys.gettrace()
    sys.settrace(on_call)
    try:
        answer = backend.solve(first)
    finally:
        sys.settrace(previous)
        pool.shutdown(wait=False)
    return answer, lines, other


def _pairs(name: str) -> list[tuple[int, int]]:
    """For each field ``name`` reports, two problems on which it differs, both ways round;
    the first two problems if it reports none."""
    pairs = set()
    for values in _reported_values(name).values():
        a = next((k for k, v in enumerate(values) if v != values[0]), None)
        if a is not None:  # else one value throughout: the test above fails
            pairs |= {(0, a), (a, 0)}
    return sorted(pairs) or [(0, 1), (1, 0)]


@pytest.mark.parametrize("name", available_solvers())
def test_a_solve_stopped_midway_for_another_is_as_alone(name: str):
    """Both answers of each interleaving (``_pairs``, at every fraction of ``STOPS``) are
    ones the backend gives alone."""
    backend = get_solver(name)
    problems = _problems()
    wrong = []
    for a, b in _pairs(name):
        _, lines, _ = _stopped_for_another(backend, problems[a], problems[b], 0)
        for fraction in STOPS:
            stop = max(1, int(fraction * lines))
            got, _, other = _stopped_for_another(backend, problems[a], problems[b], stop)
            assert other is not None, f"{PROBLEMS[a]} ended before line {stop} of {lines}"
            inner = other.result(timeout=0.0)
            wrong += [
                f"{PROBLEMS[a]} stopped at line {stop} of {lines} for {PROBLEMS[b]}, "
                + _describe(name, k, sol)
                for k, sol in ((a, got), (b, inner))
                if not _as_alone(name, k, sol)
            ]
    assert not wrong, f"{len(wrong)} answers are none of the ones alone:\n" + "\n".join(wrong)
