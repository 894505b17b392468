"""A phase's stack and its rows every cycle: the levels of constraints, highest priority
first, and the one block of rows over ``u`` they are written into (``Stack.problem``).

The block's layout (where each constraint's rows lie, the compiled constraints' program)
is made on the first cycle and kept for the phase: every constraint has the same number
of rows every cycle of a phase (``Constraint.row_count``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from forcectl._kernels import RowProgram
from forcectl.constraints import Constraint, CycleContext, RowBlock
from forcectl.constraints.compiled import CompiledRows, load_inputs
from forcectl.solvers import HierarchicalProblem


@dataclass(frozen=True)
class CompiledLevel:
    name: str
    constraints: tuple[Constraint, ...]


@dataclass
class Stack:
    """Levels of constraints, highest priority first."""

    levels: list[CompiledLevel]
    _layout: _Layout | None = field(default=None, init=False, repr=False, compare=False)

    def problem(self, ctx: CycleContext) -> HierarchicalProblem:
        """This cycle's rows, every level's stacked in one block (checked once).

        Each constraint writes its rows in place into the phase's block (``write``); the
        problem gets a copy of it, so that it stays valid after the next cycle."""
        layout = self._layout
        if layout is None or layout.n_u != ctx.n_u:
            layout = self._layout = _Layout.of(self.levels, ctx)
        for constraint in layout.profiled:  # a profile's value, the estimate's K̂ this cycle
            constraint.follow(ctx)
        if len(layout.program):  # the compiled constraints, in one call
            load_inputs(layout.program, ctx)
            layout.program.run(layout.A, layout.lower, layout.upper)
        for constraint, out in layout.blocks:
            constraint.write(ctx, out)
        return HierarchicalProblem.from_stacked(
            layout.A.copy(), layout.lower.copy(), layout.upper.copy(), layout.ends, self.names
        )

    @property
    def names(self) -> list[str]:
        return [level.name for level in self.levels]


@dataclass(frozen=True)
class _Layout:
    """A phase's block of rows over ``u``: the compiled constraints' program (whose
    entries read their constraints' parameters every cycle, ``constraints.compiled``), and
    the other constraints' rows in it (their views)."""

    n_u: int
    A: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    program: RowProgram
    blocks: tuple[tuple[Constraint, RowBlock], ...]
    ends: tuple[int, ...]
    profiled: tuple[Constraint, ...]
    """The constraints whose parameters follow a profile (``Constraint.follow``)."""

    @classmethod
    def of(cls, levels: list[CompiledLevel], ctx: CycleContext) -> _Layout:
        counts = [[c.row_count(ctx) for c in level.constraints] for level in levels]
        m = sum(map(sum, counts))
        A, lower, upper = np.zeros((m, ctx.n_u)), np.empty(m), np.empty(m)
        program = RowProgram()
        blocks, ends, end = [], [], 0
        for level, level_counts in zip(levels, counts, strict=True):
            for constraint, rows in zip(level.constraints, level_counts, strict=True):
                if isinstance(constraint, CompiledRows):
                    constraint.add_to(program, end, ctx)
                else:
                    view = slice(end, end + rows)
                    blocks.append((constraint, RowBlock(A[view], lower[view], upper[view])))
                end += rows
            ends.append(end)
        profiled = tuple(c for level in levels for c in level.constraints if c.profiled)
        return cls(ctx.n_u, A, lower, upper, program, tuple(blocks), tuple(ends), profiled)
