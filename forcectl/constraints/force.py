"""Force reference and force bounds along the surface normal (4.9–4.19)."""

from __future__ import annotations

import numpy as np

from forcectl.constraints.base import Constraint, ContextError, CycleContext, Rows, joint_rows


class _ForceRow(Constraint):
    """Shared maths of (4.16): ``δ2 δ1 K J_Δ qdd = f* − f_mis − K (δ2 J_Δ + δ2 δ1 J̇_Δ + δ1 J_Δ) q̇``.

    ``K`` [N/m] is the *estimated* stiffness, independent of the true K_amb of the scene;
    ``δ1``, ``δ2`` [s] are the time constants of (4.14).
    """

    def __init__(self, delta1: float, delta2: float, stiffness: float) -> None:
        for arg, value in (("delta1", delta1), ("delta2", delta2), ("stiffness", stiffness)):
            if not value > 0:
                raise ValueError(f"{type(self).__name__}: {arg} must be positive, got {value}")
        self.delta1 = delta1
        self.delta2 = delta2
        self.stiffness = stiffness

    def _row(self, ctx: CycleContext, target: float) -> tuple[np.ndarray, float]:
        normal = ctx.normal
        if normal is None:
            raise ContextError(f"{self.name} needs the surface normal kinematics")
        d1, d2, K = self.delta1, self.delta2, self.stiffness
        A = d2 * d1 * K * normal.J  # (4.18)
        Jqd = float(normal.J @ ctx.qd)
        # J̇_Δ q̇ is the normal bias acceleration (frame still, 4.7)
        b = target - ctx.force - K * (d2 * Jqd + d2 * d1 * normal.bias + d1 * Jqd)  # (4.19)
        return A, b


class ForceReference(_ForceRow):
    """Equality ``f = f_ref`` (4.9, 4.16)."""

    name = "force"

    def __init__(self, reference: float, delta1: float, delta2: float, stiffness: float) -> None:
        super().__init__(delta1, delta2, stiffness)
        if not np.isfinite(reference):
            raise ValueError(f"ForceReference: reference must be finite, got {reference}")
        self.reference = reference

    def rows(self, ctx: CycleContext) -> Rows:
        A, b = self._row(ctx, self.reference)
        return Rows.equality(joint_rows(ctx, A[None, :]), np.array([b]))

    def describe(self) -> str:
        return f"force({self.reference:g} N)"


class ForceBounds(_ForceRow):
    """Inequality ``f_lb <= f <= f_ub`` (4.9); converges by Grönwall's lemma (§4.1.2)."""

    name = "force_bounds"

    def __init__(
        self, lower: float, upper: float, delta1: float, delta2: float, stiffness: float
    ) -> None:
        super().__init__(delta1, delta2, stiffness)
        if not (np.isfinite(lower) and np.isfinite(upper)):
            raise ValueError(f"ForceBounds: bounds must be finite, got {lower}, {upper}")
        if lower > upper:
            raise ValueError(f"ForceBounds: lower = {lower} N is greater than upper = {upper} N")
        self.lower = lower
        self.upper = upper

    def rows(self, ctx: CycleContext) -> Rows:
        A, b_lo = self._row(ctx, self.lower)
        _, b_hi = self._row(ctx, self.upper)
        return Rows(joint_rows(ctx, A[None, :]), np.array([b_lo]), np.array([b_hi]))

    def describe(self) -> str:
        return f"force_bounds({self.lower:g}..{self.upper:g} N)"
