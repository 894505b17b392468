"""What the backends that solve a stack one level at a time share (``hqp-proxsuite``,
``cascade-osqp``): the rows the levels above leave for the ones below, and what a solve
counts of its QPs."""

from __future__ import annotations

import time

import numpy as np

from forcectl.solvers.problem import HierarchicalProblem, Solution, SolveStats
from forcectl.types import Matrix, Vector


class RowStack:
    """Full-space rows ``lower <= C x <= upper`` gathered from the levels above."""

    def __init__(self, n: int) -> None:
        self.C = np.zeros((0, n))
        self.lower = np.zeros(0)
        self.upper = np.zeros(0)

    def add(self, C: Matrix, lower: Vector, upper: Vector) -> None:
        if C.shape[0]:
            self.C = np.vstack([self.C, C])
            self.lower = np.concatenate([self.lower, lower])
            self.upper = np.concatenate([self.upper, upper])


class QPTally:
    """What one solve counts (per solve, so that one backend instance can serve several
    threads): the QPs it solved, and how many of them gave an answer that is usable but not
    exact (``inexact``; the backend's docstring says which, under its own name)."""

    def __init__(self) -> None:
        self.qps = 0
        self.inexact = 0

    def stats(self, inexact_name: str) -> SolveStats:
        """The stats of a solve that ended: ``qp_solves`` and ``inexact`` by its name."""
        return SolveStats(self.qps, {inexact_name: self.inexact})

    def failed(self, problem: HierarchicalProblem, start: float) -> Solution:
        """``Solution.failed`` of a solve begun at ``start`` (``perf_counter``), with the
        QPs that succeeded."""
        return Solution.failed(problem, time.perf_counter() - start, SolveStats(self.qps))
