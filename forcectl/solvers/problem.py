"""The neutral data structures every backend speaks: levels, problems, solutions.

Solvers know nothing of robots or constraints; a constraint knows nothing of solvers.
They meet here.
"""

from __future__ import annotations

import enum
import functools
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import overload

import numpy as np
from numpy.typing import NDArray

from forcectl._kernels import rows_valid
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


def _rows_valid(A: Matrix, lower: Vector, upper: Vector) -> bool:
    """The cheap test that passes every valid level (the caller names what is wrong when it
    fails): matching shapes, lower <= upper row by row (false for NaN, for an empty band),
    no ``+inf`` lower and no ``-inf`` upper, A finite; compiled (``cpp/kernels/levels.hpp``),
    once per problem built."""
    return A.ndim == 2 and rows_valid(A, lower, upper)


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


Stacked = tuple[Matrix, Vector, Vector, NDArray[np.intp]]
"""Every level's rows in one block: ``(A, lower, upper, level index of each row)``."""


class Level:
    """One priority level: rows ``lower <= A x <= upper``.

    ``lower == upper`` marks an equality row, ``±inf`` a one-sided row. Rows are not
    normalised: scaling a row by ``sqrt(Q)`` weights it inside its level (7.14). Checked
    when built (``InvalidLevel``); read-only.
    """

    __slots__ = ("_A", "_eq", "_lower", "_name", "_upper")

    def __init__(self, A: Matrix, lower: Vector, upper: Vector, name: str = "") -> None:
        A = _as_matrix(A)
        lower = _as_vector(lower)
        upper = _as_vector(upper)
        if not _rows_valid(A, lower, upper):
            _check_rows(name, A, lower, upper)
        self._A, self._lower, self._upper, self._name = A, lower, upper, name
        self._eq = lower == upper

    @property
    def A(self) -> Matrix:
        return self._A

    @property
    def lower(self) -> Vector:
        return self._lower

    @property
    def upper(self) -> Vector:
        return self._upper

    @property
    def name(self) -> str:
        return self._name

    @property
    def n_rows(self) -> int:
        return int(self._A.shape[0])

    @property
    def is_equality(self) -> NDArray[np.bool_]:
        """Rows with ``lower == upper``."""
        return self._eq

    def violation(self, x: Vector) -> Vector:
        """Per-row violation of ``lower <= A x <= upper`` in row units (0 inside the band)."""
        y = self._A @ x
        return np.maximum(self._lower - y, 0.0) + np.maximum(y - self._upper, 0.0)

    def __repr__(self) -> str:
        return f"Level({self._name!r}, {self.n_rows} rows x {self._A.shape[1]})"


class _BlockLevel(Level):
    """A level of a block that ``from_stacked`` checked as one: views of the block's rows,
    not checked again."""

    __slots__ = ()

    def __init__(
        self, A: Matrix, lower: Vector, upper: Vector, name: str, eq: NDArray[np.bool_]
    ) -> None:
        self._A, self._lower, self._upper, self._name, self._eq = A, lower, upper, name, eq


class _BlockLevels(Sequence[Level]):
    """The levels of one checked block, level ``i`` rows ``ends[i-1]:ends[i]``: made when
    first read, so that a backend that takes the block (``hqp``, every cycle of a run)
    never pays for them."""

    __slots__ = ("_made", "ends", "names", "stacked")

    def __init__(self, stacked: Stacked, ends: list[int], names: tuple[str, ...]) -> None:
        self.stacked, self.ends, self.names = stacked, ends, names
        self._made: tuple[Level, ...] | None = None

    def _levels(self) -> tuple[Level, ...]:
        if self._made is None:
            A, lower, upper, _ = self.stacked
            eq = lower == upper
            bounds = [0, *self.ends]
            self._made = tuple(
                _BlockLevel(A[a:b], lower[a:b], upper[a:b], name, eq[a:b])
                for name, a, b in zip(self.names, bounds[:-1], bounds[1:], strict=True)
            )
        return self._made

    def __len__(self) -> int:
        return len(self.names)

    @overload
    def __getitem__(self, index: int) -> Level: ...

    @overload
    def __getitem__(self, index: slice) -> tuple[Level, ...]: ...

    def __getitem__(self, index: int | slice) -> Level | tuple[Level, ...]:
        return self._levels()[index]

    def __iter__(self) -> Iterator[Level]:
        return iter(self._levels())


class HierarchicalProblem:
    """An ordered stack of levels over one decision vector; level 0 has the highest priority.

    Read-only: what is derived from it (``stacked()``, ``level_ends``) is computed once.
    """

    __slots__ = ("_ends", "_levels", "_stacked")

    def __init__(self, levels: Sequence[Level]) -> None:
        self._stacked: Stacked | None
        self._ends: list[int] | None
        if isinstance(levels, _BlockLevels):  # from_stacked: checked there, as one block
            self._levels: Sequence[Level] = levels
            self._stacked, self._ends = levels.stacked, levels.ends
            return
        levels = tuple(levels)
        _need_levels(levels)
        n = levels[0].A.shape[1]
        for level in levels:
            if level.A.shape[1] != n:
                raise InvalidLevel(
                    f"level {level.name!r} has {level.A.shape[1]} columns, but the first "
                    f"level has {n}: every level is over the same decision vector"
                )
        self._levels, self._stacked, self._ends = levels, None, None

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
        levels are views of the block made when first read, and ``stacked()`` is the block
        itself.
        """
        A = _as_matrix(A)
        lower, upper = _as_vector(lower), _as_vector(upper)
        bounds = [0, *ends]
        if len(names) != len(ends) or bounds[-1] != A.shape[0]:
            raise InvalidLevel(
                f"from_stacked: {len(ends)} level ends (the last {bounds[-1]}) and "
                f"{len(names)} names for {A.shape[0]} rows"
            )
        if not _rows_valid(A, lower, upper):
            for name, a, b in zip(names, bounds[:-1], bounds[1:], strict=True):
                _check_rows(name, A[a:b], lower[a:b], upper[a:b])
        _need_levels(names)
        stacked = (A, lower, upper, _row_levels(tuple(ends)))
        return cls(_BlockLevels(stacked, list(ends), tuple(names)))

    @property
    def levels(self) -> Sequence[Level]:
        return self._levels

    @property
    def n_variables(self) -> int:
        A = self._stacked[0] if self._stacked is not None else self._levels[0].A
        return int(A.shape[1])

    @property
    def level_ends(self) -> list[int]:
        """One past each level's last row in ``stacked()`` (computed once)."""
        if self._ends is None:
            self._ends = np.cumsum([level.n_rows for level in self._levels]).tolist()
        return list(self._ends)

    def stacked(self) -> Stacked:
        """Every level's rows in one block: ``(A, lower, upper, level index of each row)``.

        Computed once per problem.
        """
        if self._stacked is None:
            levels = self._levels
            A = np.vstack([level.A for level in levels])
            lower = np.concatenate([level.lower for level in levels])
            upper = np.concatenate([level.upper for level in levels])
            index = np.repeat(np.arange(len(levels)), [lv.n_rows for lv in levels])
            self._stacked = (A, lower, upper, index)
        return self._stacked

    def residuals(self, x: Vector) -> Vector:
        """Norm of each level's violation at ``x``, in row units."""
        A, lower, upper, index = self.stacked()
        y = A @ x
        v = np.maximum(lower - y, 0.0) + np.maximum(y - upper, 0.0)
        return np.sqrt(np.bincount(index, weights=v * v, minlength=len(self._levels)))

    def __repr__(self) -> str:
        return f"HierarchicalProblem({list(self._levels)!r})"


class SolveStatus(enum.Enum):
    """How a solve ended."""

    OPTIMAL = "optimal"
    """Every level solved to optimality in strict priority."""
    HIERARCHY_NOT_HONOURED = "hierarchy_not_honoured"
    """A solution came back, but the backend cannot guarantee strict priority for it."""
    FAILED = "failed"
    """Numerical failure; ``x`` is not to be used."""


Extra = int | float | bool
"""The type of a backend's own statistic (``SolveStats.extras``)."""

_NO_EXTRAS: Mapping[str, Extra] = MappingProxyType({})


@dataclass(frozen=True)
class SolveStats:
    """What a backend reports about one solve besides its answer: what every backend can
    count, and its own figures by name (``extras``; each backend's docstring lists its
    own), so that no reader needs to know which backend solved."""

    qp_solves: int = 0
    """QPs solved (0 for a backend that solves none); on failure, those that succeeded."""
    extras: Mapping[str, Extra] = field(default_factory=lambda: _NO_EXTRAS)
    """The backend's own statistics by name (read-only)."""

    def __post_init__(self) -> None:
        if type(self.extras) is not MappingProxyType:  # a copy the caller cannot change
            object.__setattr__(self, "extras", MappingProxyType(dict(self.extras)))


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
    caveat: str | None = None
    """Set by a backend whose answer is usable but not verified: a short phrase saying so
    (e.g. ``hqp-proxsuite``: "answer not verified optimal (used within ProxSuite's
    tolerances)"), for the run to report once; ``None`` for an answer the backend stands by,
    and for a failure (its status says so)."""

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
