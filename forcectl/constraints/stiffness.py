"""The contact's stiffness estimated online, for the force rows (4.16–4.19) that ask for it.

A contact that nobody measured: the force rows need its stiffness K, and a wrong one costs
what the thesis shows (5.13–5.16: an under-estimate chatters at small δ1, an over-estimate
is sluggish). ``stiffness: estimate`` lets the rows use an estimate K̂ learnt while in
contact from the measured force f against the tool's depth x along the surface normal
(the spring of 5.6, f = K (x + Δ) with the surface's offset Δ unknown to the controller).

The method: recursive least squares with exponential forgetting on the *increments* of
one cycle, Δf = K Δx, which removes the unknown offset Δ and the force sensor's bias:

    e = Δf − K̂ Δx,   g = P Δx / (λ + P Δx²),   K̂ ← K̂ + g e,   P ← (1 − g Δx) P / λ.

f and x are first low-passed alike (first order, time constant ``smoothing``): a linear
filter keeps Δf = K Δx of a spring, and the increments of a noisy reading are quieter (a
raw increment carries √2 times the reading's noise, a filtered one a √(2/(2 − a)) times,
a = Ts / (τ + Ts): 8× less at the default τ = 5 Ts).

Each sample must be one the spring explains, else it is skipped and nothing is forgotten
(no covariance wind-up while nothing is learnt):

- contact: the force above ``min_force`` in both cycles (a lost contact, a reading in the
  sensorless observer's deadzone, 6.14–6.16, tells nothing of K);
- motion: |Δx| ≥ ``min_motion`` (steady wiping on a flat surface does not move along the
  normal: the estimate holds what the press-in taught it);
- consistency: Δf/Δx within the declared range, widened by ``CONSISTENCY`` (a surface
  that moves under the tool, a step in stiffness at the rim of a soft patch, a wave the
  loop follows: Δf and Δx then disagree with any spring in the range). One whose residual
  is also beyond ``STEP_SIGMAS`` σ is a change of the contact: what was learnt is
  forgotten (the prior's P, the whole range), so that the next samples, the loop's own
  response to the step, teach the new stiffness at once rather than through λⁿ.

The confidence: Var K̂ = P σ², with σ² the forgetting-weighted mean square of the samples'
residuals (at least that of the sensor's ``resolution`` on two readings); the interval
K̂ ± 3σ, within the declared range (the whole range before the first sample). A step in
the true stiffness makes the residuals grow, the interval widen, and the δ1 schedule
(``forcectl.stability.schedule``) slow the loop until the estimate has caught up.
"""

from __future__ import annotations

import enum
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any, Literal, Union

from pydantic import Discriminator, Tag, model_validator

from forcectl.spec.base import Fraction, NonNegative, Positive, Strict

CONSISTENCY = 1.5
"""A sample counts when Δf/Δx lies in the declared range widened by this factor each way."""
SIGMAS = 3.0
"""The confidence interval is K̂ ± SIGMAS σ."""
STEP_SIGMAS = 5.0
"""An inconsistent sample whose residual exceeds this many σ is a change of the contact:
the estimate learns anew (``StiffnessEstimate._relearn``)."""


class EstimateSettings(Strict):
    """How the contact's stiffness is estimated (``stiffness: {estimate: {…}}``)."""

    guess: Positive | None = None
    """The initial estimate K̂₀ [N/m]. Default: the scene's ``surface.stiffness``."""
    range: tuple[Positive, Positive] | None = None
    """[K_low, K_high] [N/m]: where the true stiffness is known to lie; K̂ stays in it and
    the δ1 schedule starts from it. Default: a decade each side of the guess."""
    forgetting: Fraction = 0.95
    """λ of the least squares, per sample learnt from (0 < λ ≤ 1; 1 forgets nothing):
    old samples weigh λⁿ after n new ones."""
    min_motion: Positive = 1e-6
    """The smallest change of the tool's depth in one cycle that is learnt from [m]."""
    min_force: NonNegative = 0.1
    """The force must exceed this in both cycles of a sample [N] (contact, no deadzone)."""
    resolution: Positive = 0.001
    """The force reading's noise [N, standard deviation]: the floor of the residuals'
    spread in the confidence interval."""
    smoothing: NonNegative = 0.02
    """τ [s] of the low-pass both f and x pass before their increments (0: none)."""

    @model_validator(mode="after")
    def _range_holds_guess(self) -> EstimateSettings:
        if self.range is not None:
            low, high = self.range
            if not low < high:
                raise ValueError(f"range: [{low:g}, {high:g}] N/m needs low < high")
            if self.guess is not None and not low <= self.guess <= high:
                raise ValueError(
                    f"guess {self.guess:g} N/m lies outside range [{low:g}, {high:g}] N/m"
                )
        return self


class EstimateSpec(Strict):
    """``stiffness: {estimate: {guess, range, …}}``: K̂ learnt online (this module)."""

    estimate: EstimateSettings


class AutoSettings(Strict):
    """δ1 scheduled online (``delta1: {auto: {bandwidth: …}}``)."""

    bandwidth: Positive | None = None
    """The force loop's bandwidth goal [Hz], F's −3 dB at K̂ = K (4.29); below Nyquist.
    Default: that of δ1 = 0.03 s, the thesis' tuning (5.25 Hz at a 4 ms cycle)."""


class AutoSpec(Strict):
    """``delta1: {auto: {…}}``, or just ``delta1: auto``: scheduled (``stability.schedule``)."""

    auto: AutoSettings


def _form(word: str) -> Callable[[Any], str]:
    """A mapping is the spec, the word its short form, anything else a number (and said
    so if not): one form's errors, not three."""

    def form(value: Any) -> str:
        if isinstance(value, dict | EstimateSpec | AutoSpec):
            return "spec"
        return "word" if value == word else "number"

    return form


StiffnessValue = Annotated[
    Union[  # noqa: UP007
        Annotated[Positive, Tag("number")],
        Annotated[Literal["estimate"], Tag("word")],
        Annotated[EstimateSpec, Tag("spec")],
    ],
    Discriminator(_form("estimate")),
]
"""K [N/m], ``estimate`` or ``{estimate: {…}}``."""
Delta1Value = Annotated[
    Union[  # noqa: UP007
        Annotated[Positive, Tag("number")],
        Annotated[Literal["auto"], Tag("word")],
        Annotated[AutoSpec, Tag("spec")],
    ],
    Discriminator(_form("auto")),
]
"""δ1 [s], ``auto`` or ``{auto: {…}}``."""


def estimate_settings(value: StiffnessValue | None) -> EstimateSettings | None:
    """The estimate's settings a ``stiffness`` asks for (None: a constant or the default)."""
    if value == "estimate":
        return EstimateSettings()
    return value.estimate if isinstance(value, EstimateSpec) else None


def auto_settings(value: Delta1Value) -> AutoSettings | None:
    """The schedule's settings a ``delta1`` asks for (None: a constant)."""
    if value == "auto":
        return AutoSettings()
    return value.auto if isinstance(value, AutoSpec) else None


class Sample(enum.IntEnum):
    """What the last cycle's sample did (logged as its number)."""

    LEARNT = 0
    NO_CONTACT = 1
    NO_MOTION = 2
    INCONSISTENT = 3


@dataclass(frozen=True)
class Resolved:
    """An estimate's settings with its defaults filled in from the task."""

    guess: float
    low: float
    high: float
    forgetting: float
    min_motion: float
    min_force: float
    resolution: float
    smoothing: float
    """a = Ts / (τ + Ts) of the low-pass (1: none)."""

    @classmethod
    def of(cls, settings: EstimateSettings, K_amb: float, Ts: float) -> Resolved:
        """``ValueError`` when the range does not hold the guess."""
        guess = settings.guess if settings.guess is not None else K_amb
        low, high = settings.range if settings.range is not None else (guess / 10, guess * 10)
        if not low <= guess <= high:
            raise ValueError(
                f"the estimate's guess {guess:g} N/m (the scene's stiffness) lies outside "
                f"its range [{low:g}, {high:g}] N/m"
            )
        return cls(
            guess,
            low,
            high,
            settings.forgetting,
            settings.min_motion,
            settings.min_force,
            settings.resolution,
            Ts / (settings.smoothing + Ts),
        )


class StiffnessEstimate:
    """K̂ and its confidence interval, learnt from the increments of (f, x) (the module).

    One per distinct set of settings in a task, shared by the force rows that ask for it,
    in every phase: it learns once a cycle, whichever row asks first (``update``), keeps
    what it learnt across phases, and starts again with each run (``reset``).
    """

    def __init__(self, settings: Resolved) -> None:
        self.settings = settings
        a = settings.smoothing  # Var Δf of two filtered readings (the module)
        self._floor = 2.0 * a * a / (2.0 - a) * settings.resolution**2
        self.version = 0
        """Counts the changes of K̂ or its interval (what depends on them recomputes)."""
        self.reset()

    def reset(self) -> None:
        """Back to the guess, the whole range, nothing learnt (a new run)."""
        self.K = self.settings.guess
        """K̂ [N/m]."""
        self._relearn()
        self.samples = 0
        """Samples learnt from."""
        self.last = Sample.NO_CONTACT
        self._prev: tuple[float, float] | None = None
        """The low-passed (f, x) of the last cycle."""
        self._raw_force = 0.0
        """The last cycle's reading [N] (contact is judged on it, not on the filtered)."""
        self._seen: object = None

    def _relearn(self) -> None:
        """Forget what was learnt, keep K̂ as the guess: the prior's P, the whole range
        (the δ1 schedule slows the loop until the samples narrow it again)."""
        s = self.settings
        # the prior: K̂ ± 3σ₀ spans the range, σ₀² = P₀ · floor
        self.P = ((s.high - s.low) / (2 * SIGMAS)) ** 2 / self._floor
        self.mean_square = self._floor
        """σ²: the residuals' forgetting-weighted mean square [N²]."""
        self.low, self.high = s.low, s.high
        self.version += 1

    def restart(self) -> None:
        """Forget the previous cycle's reading (a phase starts: the next sample is made of
        two cycles of this phase)."""
        self._prev = None
        self._seen = None

    def update(self, stamp: object, force: float, depth: float) -> None:
        """Learn from this cycle's force [N] and depth [m] against the last cycle's; once
        per ``stamp`` (the cycle's context: rows that share the estimate call it in turn)."""
        if stamp is self._seen:
            return
        self._seen = stamp
        s = self.settings
        prev = self._prev
        if prev is None or force <= s.min_force or self._raw_force <= s.min_force:
            self._raw_force = force
            self._prev = (force, depth)  # the filter starts anew
            self.last = Sample.NO_CONTACT
            return
        self._raw_force = force
        a = s.smoothing
        now = (prev[0] + a * (force - prev[0]), prev[1] + a * (depth - prev[1]))
        self._prev = now
        df, dx = now[0] - prev[0], now[1] - prev[1]
        if abs(dx) < s.min_motion:
            self.last = Sample.NO_MOTION
            return
        if not s.low / CONSISTENCY <= df / dx <= s.high * CONSISTENCY:
            # the filter starts anew from the reading, or a step's tail would pass into the
            # samples that follow; a step well beyond the residuals' spread means the
            # contact changed (a patch's rim): learn it anew
            self._prev = (force, depth)
            self.last = Sample.INCONSISTENT
            if abs(df - self.K * dx) > STEP_SIGMAS * math.sqrt(self.mean_square):
                self._relearn()
            return
        lam, P = s.forgetting, self.P
        gain = P * dx / (lam + P * dx * dx)
        K = self.K + gain * (df - self.K * dx)
        self.P = (1.0 - gain * dx) * P / lam
        residual = df - K * dx
        self.mean_square = max(
            self._floor, lam * self.mean_square + (1.0 - lam) * residual * residual
        )
        self.K = min(max(K, s.low), s.high)
        sigma = SIGMAS * math.sqrt(self.P * self.mean_square)
        self.low, self.high = max(s.low, self.K - sigma), min(s.high, self.K + sigma)
        self.samples += 1
        self.last = Sample.LEARNT
        self.version += 1
