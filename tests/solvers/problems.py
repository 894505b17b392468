"""Seeded random generators of hierarchical problems, shared by every backend's tests.

Every generator takes a ``numpy.random.Generator`` and returns a ``HierarchicalProblem``;
nothing here knows the expected answer (that comes from ``reference`` or a closed form).
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from forcectl.solvers.problem import HierarchicalProblem, Level, Matrix, Vector

N_ROBOT = 8
"""7 joint accelerations and one extra variable (e.g. a force slack ``sdd``)."""

Block = tuple[Matrix, Vector, Vector]
BlockMaker = Callable[[np.random.Generator, int, list[Level]], Block]


def _random_rows(rng: np.random.Generator, k: int, n: int, rank: int | None = None) -> Matrix:
    if rank is None or rank >= min(k, n):
        return rng.standard_normal((k, n))
    return rng.standard_normal((k, rank)) @ rng.standard_normal((rank, n))


def _target(rng: np.random.Generator, A: Matrix) -> Vector:
    """Row values at a random point of norm ~2, so ``x = 0`` rarely satisfies a block."""
    return A @ (2.0 * rng.standard_normal(A.shape[1]))


def equality_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    k = int(rng.integers(1, 4))
    A = _random_rows(rng, k, n)
    b = _target(rng, A)
    return A, b, b.copy()


def rank_deficient_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """3–5 rows of rank 1–2 with a target outside the range (unsatisfiable in the level)."""
    k = int(rng.integers(3, 6))
    A = _random_rows(rng, k, n, rank=int(rng.integers(1, 3)))
    if rng.random() < 0.5:
        b = rng.standard_normal(k)
        return A, b, b.copy()
    c = rng.standard_normal(k)
    hw = rng.uniform(0.05, 0.5, k)
    return A, c - hw, c + hw


def box_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """Two-sided rows, some turned one-sided by a ±inf side."""
    k = int(rng.integers(1, 5))
    A = _random_rows(rng, k, n)
    c = _target(rng, A)
    hw = rng.uniform(0.05, 1.0, k)
    lower, upper = c - hw, c + hw
    side = rng.random(k)
    lower[side < 0.2] = -np.inf
    upper[side > 0.8] = np.inf
    return A, lower, upper


def one_sided_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    k = int(rng.integers(1, 4))
    A = _random_rows(rng, k, n)
    t = _target(rng, A)
    if rng.random() < 0.5:
        return A, t, np.full(k, np.inf)
    return A, np.full(k, -np.inf), t


def free_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """Rows with both sides infinite: never violated."""
    k = int(rng.integers(1, 3))
    return _random_rows(rng, k, n), np.full(k, -np.inf), np.full(k, np.inf)


def conflict_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """Rows on one direction that cannot all hold: the level must compromise."""
    a = rng.standard_normal(n)
    t = float(rng.normal())
    gap = float(rng.uniform(0.2, 2.0))
    kind = rng.integers(3)
    if kind == 0:  # two equalities
        return np.vstack([a, a]), np.array([t, t + gap]), np.array([t, t + gap])
    if kind == 1:  # upper bound below a lower bound
        return np.vstack([a, 2.0 * a]), np.array([-np.inf, 2 * (t + gap)]), np.array([t, np.inf])
    # box against an equality
    return np.vstack([a, a]), np.array([t - 0.1, t + gap]), np.array([t + 0.1, t + gap])


def joint_box_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """Tight bounds on a few single variables (joint-acceleration limits)."""
    idx = rng.choice(n, size=int(rng.integers(2, n + 1)), replace=False)
    A = np.eye(n)[idx]
    lim = rng.uniform(0.1, 1.0, idx.size)
    return A, -lim, lim


def against_higher_block(rng: np.random.Generator, n: int, higher: list[Level]) -> Block:
    """Rows of a higher level with a target it forbids: unsatisfiable under priority."""
    candidates = [lv for lv in higher if lv.n_rows]
    if not candidates:
        return conflict_block(rng, n, higher)
    src = candidates[int(rng.integers(len(candidates)))]
    rows = rng.choice(src.n_rows, size=int(rng.integers(1, src.n_rows + 1)), replace=False)
    A = src.A[rows] * rng.uniform(0.5, 2.0, (rows.size, 1))
    b = rng.normal(0.0, 3.0, rows.size)
    if rng.random() < 0.5:
        return A, b, b.copy()
    return A, b, np.full(rows.size, np.inf)


BLOCKS: dict[str, BlockMaker] = {
    "equality": equality_block,
    "rank_deficient": rank_deficient_block,
    "box": box_block,
    "one_sided": one_sided_block,
    "free": free_block,
    "conflict": conflict_block,
    "joint_box": joint_box_block,
    "against_higher": against_higher_block,
}


def _level_from_blocks(blocks: list[Block], n: int, name: str) -> Level:
    if not blocks:
        return Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), name=name)
    return Level(
        np.vstack([b[0] for b in blocks]),
        np.concatenate([b[1] for b in blocks]),
        np.concatenate([b[2] for b in blocks]),
        name=name,
    )


def random_mixed_problem(rng: np.random.Generator, n: int = N_ROBOT) -> HierarchicalProblem:
    """4–6 levels mixing every block kind; ~1 in 8 levels is empty."""
    levels: list[Level] = []
    names = list(BLOCKS)
    for i in range(int(rng.integers(4, 7))):
        if rng.random() < 0.12:
            levels.append(_level_from_blocks([], n, f"L{i}-empty"))
            continue
        kinds = list(rng.choice(names, size=int(rng.integers(1, 4))))
        blocks = [BLOCKS[k](rng, n, levels) for k in kinds]
        levels.append(_level_from_blocks(blocks, n, f"L{i}-" + "+".join(kinds)))
    return HierarchicalProblem(levels)


def robot_like_problem(rng: np.random.Generator) -> HierarchicalProblem:
    """A force-control-shaped stack over 7 joint accelerations + 1 extra variable.

    0: joint-acceleration box and ``sdd >= 0``; 1: 2–3 contact/force equalities (with
    ``sdd``); 2: a 6-row task, infeasible together with level 1 in general; 3: empty;
    4: a posture equality on the joints; 5: damping ``x = 0`` on everything.
    """
    n = N_ROBOT
    lim = rng.uniform(0.5, 3.0, 7)
    L0 = Level(
        np.eye(n),
        np.concatenate([-lim, [0.0]]),
        np.concatenate([lim, [np.inf]]),
        name="limits",
    )
    k = int(rng.integers(2, 4))
    Af = rng.standard_normal((k, n))
    bf = rng.normal(0.0, 2.0, k)
    L1 = Level(Af, bf, bf, name="force")
    At = np.hstack([rng.standard_normal((6, 7)), np.zeros((6, 1))])
    bt = rng.normal(0.0, 2.0, 6)
    L2 = Level(At, bt, bt, name="task")
    L3 = Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), name="empty")
    post = rng.normal(0.0, 1.0, 7)
    L4 = Level(np.hstack([np.eye(7), np.zeros((7, 1))]), post, post, name="posture")
    L5 = Level(np.eye(n), np.zeros(n), np.zeros(n), name="damping")
    return HierarchicalProblem([L0, L1, L2, L3, L4, L5])


def equality_stack(rng: np.random.Generator, n: int = N_ROBOT) -> HierarchicalProblem:
    """Equality-only levels, some rank-deficient, totalling more rows than ``n``."""
    levels = []
    for i in range(int(rng.integers(2, 6))):
        k = int(rng.integers(0, 5))
        if k == 0:
            levels.append(Level(np.zeros((0, n)), np.zeros(0), np.zeros(0), name=f"E{i}"))
            continue
        rank = int(rng.integers(1, k + 1)) if rng.random() < 0.4 else None
        A = _random_rows(rng, k, n, rank)
        b = rng.normal(0.0, 2.0, k)
        levels.append(Level(A, b, b.copy(), name=f"E{i}"))
    return HierarchicalProblem(levels)


def unsatisfiable_problem(rng: np.random.Generator, n: int = N_ROBOT) -> HierarchicalProblem:
    """Every level below the first is at odds with it or with itself."""
    A0 = rng.standard_normal((3, n))
    c0 = _target(rng, A0)
    L0 = Level(A0, c0 - 0.1, c0 + 0.1, name="band")
    A1 = A0[:2] * 2.0
    b1 = 2.0 * c0[:2] + 5.0
    L1 = Level(A1, b1, np.full(2, np.inf), name="beyond band")
    a = rng.standard_normal(n)
    L2 = Level(np.vstack([a, a]), np.array([-np.inf, 1.0]), np.array([-1.0, np.inf]), name="self")
    A3 = rng.standard_normal((n + 2, n))
    b3 = rng.normal(0.0, 2.0, n + 2)
    L3 = Level(A3, b3, b3, name="overdetermined")
    return HierarchicalProblem([L0, L1, L2, L3])


def equality_stack_as_pairs(problem: HierarchicalProblem) -> list[tuple[Matrix, Vector]]:
    """``(A, b)`` per level of an equality-only problem, for the closed form."""
    assert all(np.all(lv.is_equality) for lv in problem.levels)
    return [(lv.A, lv.lower) for lv in problem.levels]


# --- the problem a backend with other row semantics answers ---------------------------------


def row_normalised(problem: HierarchicalProblem) -> HierarchicalProblem:
    """``hqp-daqp``'s view of ``problem``: every row and its bounds divided by the row's norm.

    All-zero rows are left as they are (there is nothing to normalise).
    """
    levels = []
    for level in problem.levels:
        norm = np.linalg.norm(level.A, axis=1)
        s = np.where(norm > 0.0, norm, 1.0)
        levels.append(Level(level.A / s[:, None], level.lower / s, level.upper / s, level.name))
    return HierarchicalProblem(levels)


def expected_problem(name: str, problem: HierarchicalProblem) -> HierarchicalProblem:
    """The problem whose strict answer ``name`` promises: row-normalised for ``hqp-daqp``."""
    return row_normalised(problem) if name == "hqp-daqp" else problem
