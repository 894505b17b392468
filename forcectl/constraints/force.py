"""Force reference and force bounds along the surface normal (4.9–4.19)."""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
from pydantic import model_validator

from forcectl._kernels import ForceParams, RowProgram
from forcectl.constraints.base import (
    CompileEnv,
    ConstraintSpec,
    ContextError,
    CycleContext,
    ForceTarget,
    Needs,
    register,
)
from forcectl.constraints.compiled import CompiledRows, Param
from forcectl.constraints.force_gains import THESIS_DELTA1, loop_parameters, worst_radius
from forcectl.constraints.profile import (
    ForceValue,
    Profile,
    constant_or_profile,
    ordered_everywhere,
)
from forcectl.constraints.stiffness import (
    Delta1Value,
    StiffnessEstimate,
    StiffnessValue,
    auto_settings,
    estimate_settings,
)
from forcectl.spec.base import Positive
from forcectl.stability.schedule import Delta1Schedule


class _ForceSpecBase(ConstraintSpec):
    delta1: Delta1Value = THESIS_DELTA1
    """Dominant time constant δ1 [s] of (4.14); must exceed the cycle time (4.28). Or
    ``auto`` / ``{auto: {bandwidth: Hz}}``: scheduled every cycle inside the force loop's
    well-behaved region for the stiffness estimate's interval (``stability.schedule``;
    needs ``stiffness: estimate``)."""
    delta2: Positive | None = None
    """Second time constant δ2 [s]; defaults to the cycle time, as in (4.26)."""
    stiffness: StiffnessValue | None = None
    """Estimated contact stiffness K [N/m]; defaults to the scene's K_amb (R = 1). Or
    ``estimate`` / ``{estimate: {guess, range, …}}``: learnt online while in contact
    (``constraints.stiffness``)."""

    @model_validator(mode="after")
    def _auto_needs_estimate(self) -> _ForceSpecBase:
        if auto_settings(self.delta1) is not None and estimate_settings(self.stiffness) is None:
            raise ValueError(
                "delta1: auto schedules δ1 for the stiffness estimate's interval; it needs "
                "stiffness: estimate"
            )
        return self


class ForceSpec(_ForceSpecBase):
    """Force reference ``f = f_ref`` along the surface normal (4.16–4.19)."""

    type: Literal["force"] = "force"
    reference: ForceValue
    """f_ref [N]: a number, or a profile over the phase's time or the path's s
    (``{ramp: …}``, ``{smooth_step: …}``, ``{table: …}``: ``constraints.profile``)."""


class ForceBoundsSpec(_ForceSpecBase):
    """Force bounds ``f_lb <= f <= f_ub`` along the surface normal (4.16–4.19)."""

    type: Literal["force_bounds"] = "force_bounds"
    lower: ForceValue
    """f_lb [N]: a number, or a profile (as ``force``'s reference)."""
    upper: ForceValue
    """f_ub [N]: a number, or a profile."""

    @model_validator(mode="after")
    def _ordered(self) -> ForceBoundsSpec:
        lower, upper = constant_or_profile(self.lower), constant_or_profile(self.upper)
        why = ordered_everywhere(lower[1] or lower[0], upper[1] or upper[0])
        if why is not None:
            raise ValueError(why)
        return self


class ForceRow(CompiledRows):
    """Shared maths of (4.16): ``δ2 δ1 K J_Δ qdd = f* − f_mis − K (δ2 J_Δ + δ2 δ1 J̇_Δ + δ1 J_Δ) q̇``.

    ``K`` [N/m] is the *estimated* stiffness, independent of the true K_amb of the scene;
    ``δ1``, ``δ2`` [s] are the time constants of (4.14). The parameters live in a
    ``ForceParams``, which the row's kernel reads every cycle (``compiled.Param``); a value
    set later is checked as the constructor checks it, not for the loop's stability (4.27),
    which the compiler checks on the task file's values.
    """

    needs = frozenset({Needs.PATH})
    params: ForceParams
    delta1 = Param(positive=True)
    delta2 = Param(positive=True)
    stiffness = Param(positive=True)

    def __init__(
        self,
        delta1: float,
        delta2: float,
        stiffness: float,
        estimate: StiffnessEstimate | None = None,
        schedule: Delta1Schedule | None = None,
    ) -> None:
        for arg, value in (("delta1", delta1), ("delta2", delta2), ("stiffness", stiffness)):
            if not value > 0:
                raise ValueError(f"{type(self).__name__}: {arg} must be positive, got {value}")
        if schedule is not None and estimate is None:
            raise ValueError(f"{type(self).__name__}: a δ1 schedule needs a stiffness estimate")
        self.params = ForceParams()
        self.delta1 = delta1
        self.delta2 = delta2
        self.stiffness = stiffness
        self.estimate = estimate
        """The online estimate K̂ the row uses (None: the constant ``stiffness``)."""
        self.schedule = schedule
        """δ1 scheduled for the estimate's interval (None: the constant ``delta1``)."""
        self.pole_radius = math.nan
        """The worst pole radius of (4.27) over the estimate's interval at this δ1 (the
        estimate's rows; NaN until it has been computed)."""
        self._version = -1

    def reset(self) -> None:
        """A phase starts: the estimate's next sample is of two of its cycles, and the
        rows take up the estimate anew."""
        if self.estimate is not None:
            self.estimate.restart()
            self._version = -1

    def follow(self, ctx: CycleContext) -> None:
        """The estimate learns from this cycle (once, whichever row asks first); when K̂
        or its interval changed, the row takes K̂ and the schedule's δ1 (4.27)."""
        estimate = self.estimate
        if estimate is None:
            return
        if ctx.normal is None:
            raise ContextError(f"{self.name} needs the surface normal kinematics")
        estimate.update(ctx, ctx.force, ctx.normal.depth)
        if estimate.version == self._version:
            return
        self._version = estimate.version
        self.stiffness = estimate.K
        if self.schedule is not None:
            # the arm's normal acceleration at most, every active joint at its limit
            reach = float(np.abs(ctx.normal.J) @ ctx.qdd_max)
            scheduled = self.schedule.at(
                estimate.K, estimate.low, estimate.high, self.step_size(), reach
            )
            self.delta1 = scheduled.delta1
            self.pole_radius = scheduled.pole_radius
        else:
            self.pole_radius = worst_radius(
                ctx.Ts, self.delta1, self.delta2, estimate.K, estimate.low, estimate.high
            )

    def held_path_rows(self) -> tuple[int, ...]:
        """The force holds the tool on the surface: the normal, x of a surface-frame path."""
        return (0,)

    def step_size(self) -> float:
        """The force change [N] the row may ask from no contact (the δ1 schedule's reach)."""
        return 0.0

    def row_count(self, ctx: CycleContext) -> int:
        return 1

    def add_to(self, program: RowProgram, row: int, ctx: CycleContext) -> None:
        """The row of (4.16–4.19) asking ``params.lower <= f <= params.upper``; J̇_Δ q̇ is
        the normal's bias acceleration (frame still, 4.7)."""
        if ctx.normal is None:
            raise ContextError(f"{self.name} needs the surface normal kinematics")
        program.add_force(row, self.params)


@register
class ForceReference(ForceRow):
    """Equality ``f = f_ref`` (4.9, 4.16)."""

    name = "force"
    Spec = ForceSpec

    def __init__(
        self,
        reference: float,
        delta1: float,
        delta2: float,
        stiffness: float,
        estimate: StiffnessEstimate | None = None,
        schedule: Delta1Schedule | None = None,
        profile: Profile | None = None,
    ) -> None:
        super().__init__(delta1, delta2, stiffness, estimate, schedule)
        self.reference = reference
        self.profile = profile
        """f_ref's profile (None: the constant ``reference``)."""
        self.moving_target = profile is not None
        self.profiled = self.moving_target or estimate is not None

    def follow(self, ctx: CycleContext) -> None:
        super().follow(ctx)
        if self.profile is not None:
            s = ctx.path.s if ctx.path is not None else 0.0
            self.reference = self.profile.value(ctx.phase_time, s)

    @property
    def reference(self) -> float:
        """f_ref [N]: both bounds of the row (``params.lower == params.upper``)."""
        return self.params.lower

    @reference.setter
    def reference(self, value: float) -> None:
        if not np.isfinite(value):
            raise ValueError(f"ForceReference: reference must be finite, got {value}")
        self.params.lower = self.params.upper = value

    @classmethod
    def from_spec(cls, spec: Any, env: CompileEnv) -> ForceReference:
        reference, profile = constant_or_profile(spec.reference)
        return cls(reference, *loop_parameters(spec, env), profile=profile)

    def step_size(self) -> float:
        """|f_ref|, the largest of its profile's."""
        if self.profile is not None:
            return max(abs(v) for v in self.profile.span)
        return abs(self.reference)

    def describe(self) -> str:
        if self.profile is not None:
            return f"force({self.profile.describe()} N)"
        return f"force({self.reference:g} N)"

    def force_target(self) -> ForceTarget:
        return ForceTarget(reference=self.reference)


@register
class ForceBounds(ForceRow):
    """Inequality ``f_lb <= f <= f_ub`` (4.9); converges by Grönwall's lemma (§4.1.2)."""

    name = "force_bounds"
    Spec = ForceBoundsSpec
    lower = Param(check=lambda self, value: _ordered(value, self.params.upper))
    """f_lb [N]."""
    upper = Param(check=lambda self, value: _ordered(self.params.lower, value))
    """f_ub [N]."""

    def __init__(
        self,
        lower: float,
        upper: float,
        delta1: float,
        delta2: float,
        stiffness: float,
        estimate: StiffnessEstimate | None = None,
        schedule: Delta1Schedule | None = None,
        profiles: tuple[Profile | None, Profile | None] = (None, None),
    ) -> None:
        super().__init__(delta1, delta2, stiffness, estimate, schedule)
        if not (np.isfinite(lower) and np.isfinite(upper)):
            raise ValueError(f"ForceBounds: bounds must be finite, got {lower}, {upper}")
        _ordered(lower, upper)
        self.lower = lower
        self.upper = upper
        self.profiles = profiles
        """f_lb's and f_ub's profiles (None: constant); ordered everywhere (the spec)."""
        self.moving_target = any(p is not None for p in profiles)
        self.profiled = self.moving_target or estimate is not None

    def follow(self, ctx: CycleContext) -> None:
        super().follow(ctx)
        s = ctx.path.s if ctx.path is not None else 0.0
        lower, upper = self.profiles
        # the row's params directly: both move at once, in order at every x (the spec)
        if lower is not None:
            self.params.lower = lower.value(ctx.phase_time, s)
        if upper is not None:
            self.params.upper = upper.value(ctx.phase_time, s)

    @classmethod
    def from_spec(cls, spec: Any, env: CompileEnv) -> ForceBounds:
        (lower, lower_p), (upper, upper_p) = (
            constant_or_profile(spec.lower),
            constant_or_profile(spec.upper),
        )
        loop = loop_parameters(spec, env)
        return cls(lower, upper, *loop, profiles=(lower_p, upper_p))

    def step_size(self) -> float:
        """|f_lb| (its profile's largest): what the bounds ask of a contact that starts."""
        profile = self.profiles[0]
        return max(abs(v) for v in profile.span) if profile is not None else abs(self.lower)

    def describe(self) -> str:
        lower, upper = (
            p.describe() if p is not None else f"{v:g}"
            for p, v in zip(self.profiles, (self.lower, self.upper), strict=True)
        )
        return f"force_bounds({lower}..{upper} N)"

    def force_target(self) -> ForceTarget:
        return ForceTarget(lower=self.lower, upper=self.upper)


def _ordered(lower: float, upper: float) -> None:
    """Bounds in order (an unset one, NaN, compares as in order)."""
    if lower > upper:
        raise ValueError(f"ForceBounds: lower = {lower} N is greater than upper = {upper} N")
