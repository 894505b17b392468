"""Dynamic path-speed limit from the force error (8.1–8.8): slow down where the force is off.

Placed right below the force reference (ch. 8): an upper bound on ṡ that falls with the
absolute force error, ``ṡ/ṡ_max <= 1 − α |e_f| / f_ref`` (8.1), made a bound on s̈ by
Grönwall's lemma with time constant δs (8.2–8.3):

    δs s̈ <= ṡ_max − ṡ − α (ṡ_max / f_ref) (|e_f| + δs d|e_f|/dt)      (8.5–8.7)

The error is that of the force filtered by the first-order filter (8.8),
``f_filt ← (1 − λ) f_filt + λ f``, so the bound moves smoothly. d|e_f|/dt is the backward
difference of |e_f| over one cycle: it is zero when |e_f| is zero twice in a row, as the
thesis asks (|e_f| is not differentiable at 0). (8.2) writes the term as δs|ė_f|; Grönwall's
lemma applied to (8.1) gives the rate of |e_f|, which is what is used here.

f_ref, ṡ_max and s̈_max are those of the phase: the force reference and the path limits
declared above this constraint in the stack.
"""

from __future__ import annotations

from typing import Any, Literal

import numpy as np

from forcectl.constraints.base import (
    CompileEnv,
    Constraint,
    ConstraintSpec,
    CycleContext,
    Needs,
    RowBlock,
    SpecProblem,
    register,
    require_path,
)
from forcectl.spec.base import Fraction, Positive


class DynamicVelocityLimitSpec(ConstraintSpec):
    """Path-speed limit that falls with the force error (8.1–8.8), right below ``force``."""

    type: Literal["dynamic_velocity_limit"] = "dynamic_velocity_limit"
    alpha: Positive = 2.5
    """α: how strongly the relative force error lowers ṡ's bound (8.1); 2.5 in (8.12)."""
    filter: Fraction = 0.01
    """λ of the force filter (8.8), in (0, 1]; 0.01 in (8.13)."""
    delta_s: Positive | None = None
    """δs [s] of (8.2); default ṡ_max / s̈_max (8.4) of the phase's path limits."""


@register
class DynamicVelocityLimit(Constraint):
    """``δs s̈ <= b_s`` (8.5–8.7), with the filtered force error of (8.8)."""

    name = "dynamic_velocity_limit"
    Spec = DynamicVelocityLimitSpec
    needs = frozenset({Needs.PATH})

    def __init__(
        self, f_ref: float, sd_max: float, delta_s: float, alpha: float, filter: float
    ) -> None:
        who = type(self).__name__
        if not (np.isfinite(f_ref) and f_ref != 0):
            raise ValueError(f"{who}: f_ref must be finite and non-zero, got {f_ref}")
        for arg, value in (("sd_max", sd_max), ("delta_s", delta_s), ("alpha", alpha)):
            if not value > 0:
                raise ValueError(f"{who}: {arg} must be positive, got {value}")
        if not 0 < filter <= 1:
            raise ValueError(f"{who}: filter (λ) must be in (0, 1], got {filter}")
        self.f_ref = f_ref
        self.sd_max = sd_max
        self.delta_s = delta_s
        self.alpha = alpha
        self.lam = filter
        self.reset()

    @classmethod
    def from_spec(cls, spec: Any, env: CompileEnv) -> DynamicVelocityLimit:
        target = env.force_target
        if target is None or target.reference is None:
            raise SpecProblem(
                None, "needs a force reference ('force') above it in this phase's stack (8.1)"
            )
        if target.reference == 0:
            raise SpecProblem(None, "the force reference above it is 0 N: (8.1) divides by f_ref")
        if env.speed_limits is None:
            raise SpecProblem(None, "needs 'path_limits' above it in this phase's stack (ṡ_max)")
        sd_max, sdd_max = env.speed_limits
        delta_s = spec.delta_s if spec.delta_s is not None else sd_max / sdd_max  # (8.4)
        return cls(target.reference, sd_max, delta_s, spec.alpha, spec.filter)

    def reset(self) -> None:
        self.f_filtered: float | None = None
        self._abs_error: float | None = None

    def row_count(self, ctx: CycleContext) -> int:
        return 1

    def write(self, ctx: CycleContext, out: RowBlock) -> None:
        path = require_path(ctx, self.name)
        f = ctx.force
        lam = self.lam
        self.f_filtered = f if self.f_filtered is None else (1 - lam) * self.f_filtered + lam * f
        abs_error = abs(self.f_ref - self.f_filtered)  # (8.8)
        previous = self._abs_error if self._abs_error is not None else abs_error
        rate = (abs_error - previous) / ctx.Ts  # d|e_f|/dt; 0 when |e_f| = 0 twice in a row
        self._abs_error = abs_error
        relative = self.alpha * self.sd_max / abs(self.f_ref)
        b = self.sd_max - path.sd - relative * (abs_error + self.delta_s * rate)  # (8.7)
        out.A[0, ctx.n_joints] = self.delta_s  # (8.6), on s̈ of the first path
        out.lower[0] = -np.inf
        out.upper[0] = b

    def describe(self) -> str:
        return f"{self.name}(α={self.alpha:g})"
