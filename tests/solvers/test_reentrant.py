"""One backend instance, two threads: every answer and its stats as when solved alone.

Each backend keeps its per-solve state (counters, working rows) out of ``self``, so a
single instance can serve several threads. Two problems with different statistics are
solved many times from two threads on one instance, the interpreter switching threads
every few microseconds, and each answer is compared bit for bit with the one solved
sequentially.

ProxSuite's own answers vary in their last bits from call to call, threads or not
(measured: about 1 problem in 12 gives two different ``x`` over 30 identical calls), so
its answers are memoised by input: the first answer to given inputs is returned for
every later call with the same inputs (ProxSuite still runs every time). What is then
compared is the backend's own arithmetic, which is deterministic.
"""

from __future__ import annotations

import hashlib
import os
import sys
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from types import SimpleNamespace
from typing import Any

import numpy as np
import pytest

from forcectl.solvers import hqp_proxsuite
from forcectl.solvers.problem import HierarchicalProblem, Solution
from forcectl.solvers.registry import available_solvers, get_solver
from tests.solvers.problems import random_mixed_problem, robot_like_problem

REPEATS = 25
"""Solves per thread."""


@dataclass(frozen=True)
class Job:
    problem: HierarchicalProblem
    no_polish: bool = False
    """Solve with ``hqp-proxsuite``'s polish refusing every answer (all QPs unverified)."""


def _problem(make: Callable[[np.random.Generator], HierarchicalProblem], seed: int):
    return make(np.random.default_rng(seed))


JOBS: dict[str, tuple[Job, Job]] = {
    # unverified_qps 6 of 6 QPs, against 0 of 2
    "hqp-proxsuite": (
        Job(_problem(random_mixed_problem, 0), no_polish=True),
        Job(_problem(robot_like_problem, 1)),
    ),
    # inaccurate_qps 1 (HIERARCHY_NOT_HONOURED), against 0 (OPTIMAL)
    "cascade-osqp": (Job(_problem(random_mixed_problem, 24)), Job(_problem(robot_like_problem, 0))),
    "hqp-daqp": (Job(_problem(random_mixed_problem, 0)), Job(_problem(robot_like_problem, 0))),
    "nullspace": (Job(_problem(random_mixed_problem, 0)), Job(_problem(robot_like_problem, 0))),
    # first level relaxed (then FAILED), against held hard
    "weighted": (Job(_problem(random_mixed_problem, 0)), Job(_problem(robot_like_problem, 0))),
}


def _key(args: tuple[Any, ...], kwargs: dict[str, Any]) -> str:
    digest = hashlib.sha256()
    for arg in (*args, *sorted(kwargs.items())):
        value = arg[1] if isinstance(arg, tuple) else arg
        digest.update(repr(arg[0] if isinstance(arg, tuple) else "").encode())
        if isinstance(value, np.ndarray):
            digest.update(repr((value.dtype.str, value.shape)).encode())
            digest.update(np.ascontiguousarray(value).tobytes())
        else:
            digest.update(repr(value).encode())
    return digest.hexdigest()


@pytest.fixture
def deterministic_proxsuite(monkeypatch: pytest.MonkeyPatch) -> None:
    proxsuite = pytest.importorskip("proxsuite")
    solve = proxsuite.proxqp.dense.solve
    first: dict[str, SimpleNamespace] = {}
    lock = threading.Lock()

    def memoised(*args: Any, **kwargs: Any) -> SimpleNamespace:
        result = solve(*args, **kwargs)
        fresh = SimpleNamespace(
            x=np.array(result.x),
            z=np.array(result.z),
            info=SimpleNamespace(status=result.info.status, pri_res=result.info.pri_res),
        )
        with lock:
            kept = first.setdefault(_key(args, kwargs), fresh)
        return SimpleNamespace(x=kept.x.copy(), z=kept.z.copy(), info=kept.info)

    monkeypatch.setattr(proxsuite.proxqp.dense, "solve", memoised)


@pytest.fixture
def switchable_polish(monkeypatch: pytest.MonkeyPatch) -> threading.local:
    """``flag.off = True`` in a thread makes ``hqp-proxsuite``'s polish refuse there."""
    flag = threading.local()
    polish = hqp_proxsuite.polish

    def maybe(*args: Any, **kwargs: Any) -> Any:
        return None if getattr(flag, "off", False) else polish(*args, **kwargs)

    monkeypatch.setattr(hqp_proxsuite, "polish", maybe)
    return flag


def _same(got: Solution, expected: Solution) -> bool:
    return (
        got.x.tobytes() == expected.x.tobytes()
        and got.status is expected.status
        and got.stats == expected.stats
        and got.residuals.tobytes() == expected.residuals.tobytes()
    )


@pytest.mark.parametrize("name", available_solvers())
def test_one_instance_solves_in_two_threads_as_alone(
    name: str, deterministic_proxsuite: None, switchable_polish: threading.local
):
    backend = get_solver(name)
    jobs = JOBS[name]

    def run(job: Job, times: int, start: threading.Barrier | None = None) -> list[Solution]:
        switchable_polish.off = job.no_polish
        if start is not None:
            start.wait()
        return [backend.solve(job.problem) for _ in range(times)]

    expected = [run(job, 1)[0] for job in jobs]
    assert expected[0].stats != expected[1].stats, "the two jobs must count differently"
    if name in ("hqp-proxsuite", "cascade-osqp"):  # the counters once kept on the instance
        assert max(e.stats.unverified_qps + e.stats.inaccurate_qps for e in expected) > 0
    stdout = os.fstat(1)
    interval = sys.getswitchinterval()
    sys.setswitchinterval(1e-6)
    try:
        start = threading.Barrier(2)
        with ThreadPoolExecutor(max_workers=2) as pool:
            futures = [pool.submit(run, job, REPEATS, start) for job in jobs]
            answers = [future.result() for future in futures]
    finally:
        sys.setswitchinterval(interval)
    for k, (job_answers, alone) in enumerate(zip(answers, expected, strict=True)):
        differ = [i for i, got in enumerate(job_answers) if not _same(got, alone)]
        assert not differ, (
            f"job {k}: {len(differ)} of {REPEATS} threaded answers differ from the one alone, "
            f"e.g. {job_answers[differ[0]].stats} vs {alone.stats}"
        )
    after = os.fstat(1)  # cascade-osqp silences fd 1 per solve: it must come back
    assert (after.st_dev, after.st_ino) == (stdout.st_dev, stdout.st_ino)
