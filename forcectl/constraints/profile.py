"""Force profiles: a force reference or bound that follows the time since its phase began,
or the path abscissa s, instead of one constant (issue: contacts nobody measured).

A profile is written where a number would be, as a one-key mapping:

    reference: {ramp: {start: 1, end: 3, duration: 2}}          # linear, over 2 s
    reference: {smooth_step: {start: 1, end: 3, duration: 0.5, at: 4}}
    upper: {table: {of: s, points: [[0, 5], [3.14, 8], [6.28, 5]]}}

``ramp`` goes linearly from ``start`` to ``end`` over ``duration`` [s] beginning ``at`` [s]
after the phase starts; ``smooth_step`` does so along 3u² − 2u³ (no step in ḟ_ref either);
``table`` is piecewise linear over ``of`` (``time`` [s] since the phase began, or ``s``,
the path abscissa), held at its first and last value outside its points. Every profile is
continuous (bumpless): the force rows (4.16–4.19) follow it each cycle, and the only change
in q̈ is what the profile's own slope asks; a table whose abscissae repeat (a jump) is
refused.
"""

from __future__ import annotations

import itertools
from typing import Annotated, Any, Literal, Union

import numpy as np
from pydantic import Discriminator, Field, Tag, model_validator

from forcectl.spec.base import Finite, NonNegative, Positive, Strict


class StepSpec(Strict):
    """From ``start`` to ``end`` [N] over ``duration`` [s], ``at`` [s] after the phase begins."""

    start: Finite
    """The value before and when it begins [N]."""
    end: Finite
    """The value when it has ended and after [N]."""
    duration: Positive
    """How long the change takes [s]."""
    at: NonNegative = 0.0
    """When it begins, after the phase starts [s]."""


class TableSpec(Strict):
    """Piecewise linear through ``points`` ``[x, f]`` over ``of``; held outside them."""

    of: Literal["time", "s"] = "time"
    """The abscissa: ``time`` since the phase began [s], or the path's ``s`` (m along a
    segment, rad around a circle)."""
    points: list[tuple[Finite, Finite]] = Field(min_length=2)
    """``[x, f]`` pairs [·, N], x strictly increasing (equal x would be a jump)."""

    @model_validator(mode="after")
    def _increasing(self) -> TableSpec:
        xs = [x for x, _ in self.points]
        for a, b in itertools.pairwise(xs):
            if not b > a:
                raise ValueError(
                    f"points: x = {b:g} after x = {a:g}: the abscissae must increase strictly "
                    "(a profile is bumpless: a repeated x would be a jump)"
                )
        return self


class ProfileSpec(Strict):
    """One of ``ramp``, ``smooth_step``, ``table``."""

    ramp: StepSpec | None = None
    """Linear from start to end."""
    smooth_step: StepSpec | None = None
    """Along 3u² − 2u³ from start to end: its slope starts and ends at 0."""
    table: TableSpec | None = None
    """Piecewise linear through points."""

    @model_validator(mode="after")
    def _one(self) -> ProfileSpec:
        given = [k for k in ("ramp", "smooth_step", "table") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(
                "a profile is one of ramp, smooth_step, table"
                + (f", not {' and '.join(given)}" if given else "")
            )
        return self


def _value_form(value: Any) -> str:
    """A mapping is a profile; anything else is read as a number (and said so if not)."""
    return "profile" if isinstance(value, dict | ProfileSpec) else "number"


ForceValue = Annotated[
    Union[Annotated[Finite, Tag("number")], Annotated[ProfileSpec, Tag("profile")]],  # noqa: UP007
    Discriminator(_value_form),
]
"""A force reference or bound [N]: a number, or a profile (whose own errors are said)."""


class Profile:
    """A compiled profile: ``value(time, s)`` [N], ``time`` since the phase began [s]."""

    def __init__(self, spec: ProfileSpec) -> None:
        self.spec = spec
        if spec.table is not None:
            self.of = spec.table.of
            self._x = np.array([x for x, _ in spec.table.points], dtype=float)
            self._f = np.array([f for _, f in spec.table.points], dtype=float)
        else:
            step = spec.ramp or spec.smooth_step
            assert step is not None
            self.of = "time"
            self._x = np.array([step.at, step.at + step.duration])
            self._f = np.array([step.start, step.end])
        self.smooth = spec.smooth_step is not None

    def value(self, time: float, s: float) -> float:
        x = time if self.of == "time" else s
        x0, x1 = float(self._x[0]), float(self._x[-1])
        if self.smooth:
            u = min(1.0, max(0.0, (x - x0) / (x1 - x0)))
            f0, f1 = float(self._f[0]), float(self._f[1])
            return f0 + (f1 - f0) * u * u * (3.0 - 2.0 * u)
        return float(np.interp(x, self._x, self._f))

    def describe(self) -> str:
        """Its kind and values, for a level's name: ``ramp 1→3``, ``table of s 5→8→5``."""
        kind = next(k for k in ("ramp", "smooth_step", "table") if getattr(self.spec, k))
        values = "→".join(f"{f:g}" for f in self._f)
        return f"{kind}{' of s' if self.of == 's' else ''} {values}"

    @property
    def first(self) -> float:
        """The value where the profile begins [N]."""
        return float(self._f[0])

    @property
    def span(self) -> tuple[float, float]:
        """Its smallest and largest value [N]."""
        return float(self._f.min()), float(self._f.max())

    def breakpoints(self) -> np.ndarray:
        """Where it changes slope, over its abscissa (a step: sampled, it is curved)."""
        if self.smooth:
            return np.linspace(float(self._x[0]), float(self._x[-1]), 33)
        return self._x.copy()


def constant_or_profile(value: float | ProfileSpec) -> tuple[float, Profile | None]:
    """A spec's value as (its value at the phase's start [N], its profile or None)."""
    if isinstance(value, ProfileSpec):
        profile = Profile(value)
        return profile.first, profile
    return float(value), None


def _span(v: float | Profile) -> tuple[float, float]:
    return v.span if isinstance(v, Profile) else (float(v), float(v))


def _at(v: float | Profile, x: float) -> float:
    return v.value(x, x) if isinstance(v, Profile) else float(v)


def ordered_everywhere(lower: float | Profile, upper: float | Profile) -> str | None:
    """Why ``lower ≤ upper`` fails somewhere (None: it holds everywhere): at every breakpoint
    of either when they share their abscissa (between breakpoints both are linear), else
    between their extremes."""
    profiles = [v for v in (lower, upper) if isinstance(v, Profile)]
    if len({p.of for p in profiles}) > 1:
        if _span(lower)[1] > _span(upper)[0]:
            return (
                f"lower reaches {_span(lower)[1]:g} N and upper falls to {_span(upper)[0]:g} N, "
                "over different abscissae (time and s)"
            )
        return None
    for x in np.concatenate([p.breakpoints() for p in profiles] or [np.zeros(1)]):
        lo, up = _at(lower, float(x)), _at(upper, float(x))
        if lo > up:
            return f"lower = {lo:g} N exceeds upper = {up:g} N at {float(x):g}"
    return None
