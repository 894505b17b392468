"""Generated stacks for the scaling study: robot-like, seeded, of a chosen shape.

A stack over ``n`` variables with ``p`` task levels and ``m`` task rows in all:

* on top, acceleration bounds on every variable (``n`` box rows, as joint limits are);
* the ``p`` task levels below share the ``m`` rows as evenly as possible; each row is an
  equality with probability 1/2, else a one-sided inequality. Targets come from random
  points, so the levels conflict with each other and with the bounds, as tasks on a real
  arm do.

Rows have unit norm, so that slack in row units (``hqp-proxsuite``) and slack of the
normalised row (``hqp-daqp``) are the same measure and agreement with the reference says
whether a backend is right, not whether it weighs rows the same way.

Nothing here knows an answer; the bench only times the backends on these problems.
"""

from __future__ import annotations

import numpy as np

from forcectl.solvers import HierarchicalProblem, Level


def generated_stack(
    rng: np.random.Generator, n_variables: int, task_levels: int, total_rows: int
) -> HierarchicalProblem:
    """Bounds on top, then ``task_levels`` levels sharing ``total_rows`` task rows."""
    if task_levels < 1 or n_variables < 1 or total_rows < task_levels:
        raise ValueError(
            f"generated_stack: need task_levels >= 1, n_variables >= 1 and at least one row "
            f"a level; got {task_levels} levels, {n_variables} variables, {total_rows} rows"
        )
    n = n_variables
    bound = rng.uniform(0.5, 2.0, n)
    levels = [Level(np.eye(n), -bound, bound, "bounds")]
    sizes = np.full(task_levels, total_rows // task_levels)
    sizes[: total_rows % task_levels] += 1
    for k, rows in enumerate(sizes, start=1):
        A = rng.standard_normal((int(rows), n))
        A /= np.linalg.norm(A, axis=1, keepdims=True)  # unit rows: see the module docstring
        target = A @ (3.0 * rng.standard_normal(n))  # mostly beyond the bounds: conflicts
        equality = rng.random(int(rows)) < 0.5
        lower = np.where(equality, target, -np.inf)
        upper = target.copy()
        levels.append(Level(A, lower, upper, f"task{k}"))
    return HierarchicalProblem(levels)
