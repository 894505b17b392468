"""What every constraint sees each cycle, and the rows it returns over ``u = [qdd; sdd]``."""

from __future__ import annotations

import abc
import functools
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from forcectl.model.frames import NormalKinematics, ToolState
from forcectl.types import Matrix, Vector


class PathCurve(Protocol):
    """A geometric path g(s) in its frame, with G = ∂g/∂s and ∂G/∂s (4.49–4.51)."""

    @property
    def s_end(self) -> float: ...

    def g(self, s: float) -> Vector: ...

    def G(self, s: float) -> Vector: ...

    def dG(self, s: float) -> Vector: ...


@dataclass(frozen=True)
class Rows:
    """``lower <= A u <= upper``; ``lower == upper`` marks equalities, ±inf one-sided rows."""

    A: Matrix
    lower: Vector
    upper: Vector

    @classmethod
    def equality(cls, A: Matrix, b: Vector) -> Rows:
        b = np.atleast_1d(np.asarray(b, dtype=float))
        return cls(np.atleast_2d(A), b, b.copy())


@dataclass(frozen=True)
class PathState:
    """The path abscissa now and the planner's next reference (§1 of the digest)."""

    path: PathCurve
    s: float
    sd: float
    s_ref: float
    """Planner's s[k+1]."""
    sd_ref: float
    """Planner's ṡ[k+1]."""
    orientation_ref: Vector
    """Constant XZX orientation reference Φ [rad] (5.16)."""


@dataclass(frozen=True)
class JointTarget:
    """The joint-space planner's next state for a joint move."""

    q_ref: Vector
    qd_ref: Vector


@dataclass(frozen=True)
class CycleContext:
    """One cycle's state, restricted to the phase's active joints (robot-file order)."""

    Ts: float
    q: Vector
    qd: Vector
    q_lower: Vector
    q_upper: Vector
    qd_max: Vector
    qdd_max: Vector
    n_paths: int = 0
    path: PathState | None = None
    tool: ToolState | None = None
    normal: NormalKinematics | None = None
    force: float = 0.0
    """Measured (or estimated) normal force f_mis [N]."""
    joint_target: JointTarget | None = None

    @property
    def n_joints(self) -> int:
        return int(self.q.shape[0])

    @property
    def n_u(self) -> int:
        return self.n_joints + self.n_paths


class ContextError(RuntimeError):
    """A constraint needs something the phase does not provide (a compile-time bug)."""


class Constraint(abc.ABC):
    """A small object turning a cycle's state into rows over ``u``."""

    name: str = "constraint"

    @abc.abstractmethod
    def rows(self, ctx: CycleContext) -> Rows: ...

    def describe(self) -> str:
        return self.name


@functools.lru_cache(maxsize=64)
def identity_rows(n_joints: int, n_paths: int, scale: float = 1.0) -> Matrix:
    """``scale · [I 0]`` over ``u = [qdd; sdd]`` (shared, read-only: built once per shape)."""
    A = np.hstack([scale * np.eye(n_joints), np.zeros((n_joints, n_paths))])
    A.setflags(write=False)
    return A


def joint_rows(ctx: CycleContext, A_joints: Matrix) -> Matrix:
    """Pad joint-space rows with zero columns for the path accelerations."""
    return np.hstack([A_joints, np.zeros((A_joints.shape[0], ctx.n_paths))])


def require_path(ctx: CycleContext, who: str) -> PathState:
    if ctx.path is None or ctx.tool is None:
        raise ContextError(f"{who} needs a path phase")
    return ctx.path
