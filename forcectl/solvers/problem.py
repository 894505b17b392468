"""The neutral data structures every backend speaks: levels, problems, solutions.

Solvers know nothing of robots or constraints; a constraint knows nothing of solvers.
They meet here.
"""

from __future__ import annotations

import enum
import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from forcectl.solvers._lexqp import rows_usual
from forcectl.types import Matrix, Vector

__all__ = [
    "HierarchicalProblem",
    "InvalidLevel",
    "Level",
    "Matrix",
    "QPFailure",
    "Solution",
    "SolveStats",
    "SolveStatus",
    "Vector",
]


class InvalidLevel(ValueError):
    """A level that no backend can take: NaN, ``lower > upper``, a ``+inf`` lower or ``-inf``
    upper bound, a non-finite entry of ``A``, or shapes that do not match. Raised when the
    level is built, so that every backend refuses the same input the same way."""


def _first(bad: NDArray[np.bool_]) -> int:
    return int(np.flatnonzero(bad)[0])


def _check_rows(name: str, A: Matrix, lower: Vector, upper: Vector) -> None:
    """Raise ``InvalidLevel`` naming the level, the first bad row and its values."""
    where = f"level {name!r}" if name else "level"
    if A.ndim != 2:
        raise InvalidLevel(f"{where}: A must be a matrix, got {A.ndim} dimensions")
    for label, bound in (("lower", lower), ("upper", upper)):
        if bound.shape[0] != A.shape[0]:
            raise InvalidLevel(
                f"{where}: A has {A.shape[0]} rows but {label} has {bound.shape[0]} values"
            )
    bad_a = ~np.isfinite(A)
    if bad_a.any():
        row, col = np.argwhere(bad_a)[0]
        raise InvalidLevel(
            f"{where}, row {row}: A[{row}, {col}] = {A[row, col]} (every entry must be finite)"
        )
    for label, bound in (("lower", lower), ("upper", upper)):
        if np.isnan(bound).any():
            row = _first(np.isnan(bound))
            raise InvalidLevel(f"{where}, row {row}: {label} is NaN (use ±inf for no bound)")
    if (lower == np.inf).any():
        row = _first(lower == np.inf)
        raise InvalidLevel(f"{where}, row {row}: lower = +inf (no x can meet it)")
    if (upper == -np.inf).any():
        row = _first(upper == -np.inf)
        raise InvalidLevel(f"{where}, row {row}: upper = -inf (no x can meet it)")
    if (lower > upper).any():
        row = _first(lower > upper)
        raise InvalidLevel(
            f"{where}, row {row}: lower {lower[row]:g} > upper {upper[row]:g} (an empty band)"
        )


def _usual(A: Matrix, lower: Vector, upper: Vector) -> bool:
    """The cheap test that passes every valid level, in compiled code (1 µs; six numpy
    reductions took 7): matching shapes, ``lower <= upper`` (false for NaN and for an
    empty band), no ``+inf`` lower or ``-inf`` upper, A finite."""
    return A.ndim == 2 and bool(rows_usual(A, lower, upper))


def _need_levels(levels: Sequence[object]) -> None:
    if not levels:
        raise ValueError("HierarchicalProblem needs at least one level")


@functools.lru_cache(maxsize=256)
def _row_levels(ends: tuple[int, ...]) -> NDArray[np.intp]:
    """The level index of each row of a stacked block (read-only: shared by every cycle
    whose levels have the same sizes)."""
    index = np.repeat(np.arange(len(ends)), np.diff(np.asarray((0, *ends))))
    index.setflags(write=False)
    return index


def _as_matrix(a: object) -> Matrix:
    if type(a) is np.ndarray and a.dtype == np.float64 and a.ndim == 2:
        return a
    return np.atleast_2d(np.asarray(a, dtype=float))


def _as_vector(a: object) -> Vector:
    if type(a) is np.ndarray and a.dtype == np.float64 and a.ndim == 1:
        return a
    return np.asarray(a, dtype=float).reshape(-1)


@dataclass(frozen=True)
class Level:
    """One priority level: rows ``lower <= A x <= upper``.

    ``lower == upper`` marks an equality row, ``±inf`` a one-sided row. Rows are not
    normalised: scaling a row by ``sqrt(Q)`` weights it inside its level (7.14).
    """

    A: Matrix
    lower: Vector
    upper: Vector
    name: str = ""

    def __post_init__(self) -> None:
        A = _as_matrix(self.A)
        lower = _as_vector(self.lower)
        upper = _as_vector(self.upper)
        if not _usual(A, lower, upper):
            _check_rows(self.name, A, lower, upper)
        object.__setattr__(self, "A", A)
        object.__setattr__(self, "lower", lower)
        object.__setattr__(self, "upper", upper)
        object.__setattr__(self, "_eq", lower == upper)

    @property
    def n_rows(self) -> int:
        return int(self.A.shape[0])

    @property
    def is_equality(self) -> NDArray[np.bool_]:
        """Rows with ``lower == upper``."""
        eq: NDArray[np.bool_] = self._eq  # type: ignore[attr-defined]
        return eq

    def violation(self, x: Vector) -> Vector:
        """Per-row violation of ``lower <= A x <= upper`` in row units (0 inside the band)."""
        y = self.A @ x
        return np.maximum(self.lower - y, 0.0) + np.maximum(y - self.upper, 0.0)


@dataclass(frozen=True)
class HierarchicalProblem:
    """An ordered stack of levels over one decision vector; level 0 has the highest priority."""

    levels: Sequence[Level]

    def __post_init__(self) -> None:
        levels = tuple(self.levels)
        _need_levels(levels)
        n = levels[0].A.shape[1]
        for level in levels:
            if level.A.shape[1] != n:
                raise InvalidLevel(
                    f"level {level.name!r} has {level.A.shape[1]} columns, but the first "
                    f"level has {n}: every level is over the same decision vector"
                )
        object.__setattr__(self, "levels", levels)

    @classmethod
    def from_stacked(
        cls,
        A: Matrix,
        lower: Vector,
        upper: Vector,
        ends: Sequence[int],
        names: Sequence[str],
    ) -> HierarchicalProblem:
        """The problem whose level ``i`` is rows ``ends[i-1]:ends[i]`` of one stacked block.

        What a controller builds every cycle: one check of the whole block instead of one
        per level (a bad row still raises ``InvalidLevel`` naming its level and row), the
        levels are views of the block, and ``stacked()`` is the block itself.
        """
        A = _as_matrix(A)
        lower, upper = _as_vector(lower), _as_vector(upper)
        bounds = [0, *ends]
        if len(names) != len(ends) or bounds[-1] != A.shape[0]:
            raise InvalidLevel(
                f"from_stacked: {len(ends)} level ends (the last {bounds[-1]}) and "
                f"{len(names)} names for {A.shape[0]} rows"
            )
        if not _usual(A, lower, upper):
            for name, a, b in zip(names, bounds[:-1], bounds[1:], strict=True):
                _check_rows(name, A[a:b], lower[a:b], upper[a:b])
        _need_levels(names)
        problem = object.__new__(cls)
        # ``levels`` is made from the block when first read (``__getattr__``): a backend
        # that takes the block (``hqp``, every cycle of a run) never needs them
        problem.__dict__.update(
            _stacked=(A, lower, upper, _row_levels(tuple(ends))),
            _ends=list(ends),
            _names=tuple(names),
        )
        return problem

    def __getattr__(self, name: str) -> object:
        """``levels`` of a problem made by ``from_stacked``: views of its block (checked
        there as one block), so every level has A's columns."""
        names = self.__dict__.get("_names")
        if name != "levels" or names is None:
            raise AttributeError(name)
        A, lower, upper, _ = self.__dict__["_stacked"]
        eq = lower == upper
        bounds = [0, *self.__dict__["_ends"]]
        levels = []
        for level_name, a, b in zip(names, bounds[:-1], bounds[1:], strict=True):
            level = object.__new__(Level)
            level.__dict__.update(
                A=A[a:b], lower=lower[a:b], upper=upper[a:b], name=level_name, _eq=eq[a:b]
            )
            levels.append(level)
        self.__dict__["levels"] = tuple(levels)
        return self.__dict__["levels"]

    @property
    def n_variables(self) -> int:
        stacked = self.__dict__.get("_stacked")
        A = stacked[0] if stacked is not None else self.levels[0].A
        return int(A.shape[1])

    @property
    def level_ends(self) -> list[int]:
        """One past each level's last row in ``stacked()`` (computed once)."""
        ends = self.__dict__.get("_ends")
        if ends is None:
            ends = np.cumsum([level.n_rows for level in self.levels]).tolist()
            object.__setattr__(self, "_ends", ends)
        return list(ends)

    def stacked(self) -> tuple[Matrix, Vector, Vector, NDArray[np.intp]]:
        """Every level's rows in one block: ``(A, lower, upper, level index of each row)``.

        Computed once per problem (the problem is immutable).
        """
        cached = self.__dict__.get("_stacked")
        if cached is None:
            A = np.vstack([level.A for level in self.levels])
            lower = np.concatenate([level.lower for level in self.levels])
            upper = np.concatenate([level.upper for level in self.levels])
            index = np.repeat(np.arange(len(self.levels)), [lv.n_rows for lv in self.levels])
            cached = (A, lower, upper, index)
            object.__setattr__(self, "_stacked", cached)
        return cached

    def residuals(self, x: Vector) -> Vector:
        """Norm of each level's violation at ``x``, in row units."""
        A, lower, upper, index = self.stacked()
        y = A @ x
        v = np.maximum(lower - y, 0.0) + np.maximum(y - upper, 0.0)
        return np.sqrt(np.bincount(index, weights=v * v, minlength=len(self.levels)))


class SolveStatus(enum.Enum):
    """How a solve ended."""

    OPTIMAL = "optimal"
    """Every level solved to optimality in strict priority."""
    HIERARCHY_NOT_HONOURED = "hierarchy_not_honoured"
    """A solution came back, but the backend cannot guarantee strict priority for it."""
    FAILED = "failed"
    """Numerical failure; ``x`` is not to be used."""


@dataclass(frozen=True)
class SolveStats:
    """What a backend reports about one solve besides its answer.

    Each backend fills the fields that apply to it; the others keep their defaults (zero,
    ``None``, ``False``), so a field reads the same whichever backend solved.
    """

    qp_solves: int = 0
    """QPs solved (``hqp-proxsuite``, ``cascade-osqp``); on failure, those that succeeded."""
    unverified_qps: int = 0
    """``hqp-proxsuite``: QPs whose answer no polish verified, used within ProxSuite's
    tolerances."""
    inaccurate_qps: int = 0
    """``cascade-osqp``: QPs that stopped ``solved inaccurate`` or at the iteration limit."""
    saturations: int = 0
    """``nullspace``: inequality rows pinned at a bound."""
    violated_rows: int = 0
    """``nullspace``: inequality rows broken at the answer."""
    first_level_relaxed: bool = False
    """``weighted``: the hard first level could not be met and was solved as a soft one."""
    exit_flag: int | None = None
    """``hqp-daqp``: DAQP's exit flag (``None`` when DAQP was not called)."""
    iterations: int = 0
    """``hqp-daqp``: DAQP's iterations."""
    levels_solved: int = 0
    """``hqp``: levels (the least-norm step counted as one) not already met at the point
    from the levels above, so solved by the active-set method."""


class QPFailure(Exception):
    """A QP inside a backend failed; the backend's ``solve`` returns ``Solution.failed``.

    Never leaves a backend.
    """


@dataclass(frozen=True)
class Solution:
    """A backend's answer. ``x`` is always finite: on failure it is zeros and status says so."""

    x: Vector
    status: SolveStatus
    residuals: Vector
    """Each level's violation norm at ``x``: ``problem.residuals(x)``, to rounding (a
    backend may compute it in its own code)."""
    solve_time: float
    """Wall time of the solve [s]."""
    stats: SolveStats = SolveStats()

    @property
    def ok(self) -> bool:
        return self.status is not SolveStatus.FAILED

    @classmethod
    def failed(
        cls, problem: HierarchicalProblem, solve_time: float, stats: SolveStats | None = None
    ) -> Solution:
        """The answer of a numerical failure: zeros, never NaN."""
        x = np.zeros(problem.n_variables)
        stats = SolveStats() if stats is None else stats
        return cls(x, SolveStatus.FAILED, problem.residuals(x), solve_time, stats)
