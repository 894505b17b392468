"""The force rows' loop parameters, as a task file gives them: δ1, δ2 and K with their
defaults, checked for the loop's stability (4.27–4.28), learnt online
(``stiffness: estimate``, ``constraints.stiffness``) and scheduled (``delta1: auto``,
``stability.schedule``); and the worst pole radius over an estimate's interval."""

from __future__ import annotations

from typing import Any

import numpy as np

from forcectl.constraints.base import CompileEnv, SpecProblem
from forcectl.constraints.stiffness import (
    Resolved,
    StiffnessEstimate,
    auto_settings,
    estimate_settings,
)
from forcectl.stability.force_loop import bandwidth
from forcectl.stability.poles import force_loop_poles, loop_poles
from forcectl.stability.schedule import Delta1Schedule, pole_radius

THESIS_DELTA1 = 0.03
"""δ1 of the thesis' tuning [s] (5.26): its bandwidth is ``delta1: auto``'s default goal."""


def check_force_loop(delta1: float, delta2: float, K: float, K_amb: float, Ts: float) -> None:
    """Reject time constants that make the force loop unstable or marginal (``SpecProblem``).

    Poles of (4.27) for δ2 = Ts; for another δ2, of the same closed loop (4.24–4.25) with
    δ2 kept (``forcectl.stability.poles.loop_poles``).
    """
    G, R = delta1 / Ts, K / K_amb
    poles = force_loop_poles(G, R) if delta2 == Ts else loop_poles(Ts, delta1, delta2, K, K_amb)
    radius = float(np.max(np.abs(poles)))
    if radius >= 1.0 - 1e-9:
        mags = ", ".join(f"{abs(p):.3f}" for p in poles)
        why = (
            f"delta1 = {delta1:g} s must be greater than the cycle time Ts = {Ts:g} s"
            if G <= 1.0
            else f"delta1 = {delta1:g} s, delta2 = {delta2:g} s with K/K_amb = {R:g}"
        )
        raise SpecProblem(
            "delta1",
            f"{why}: the force loop (4.27) with G = δ1/Ts = {G:.3g}, R = {R:.3g} has pole "
            f"magnitudes {mags} (needs < 1; G = 1 is the stability limit of 4.28)",
        )
    if delta2 > delta1:
        raise SpecProblem(
            "delta2",
            f"delta2 = {delta2:g} s exceeds delta1 = {delta1:g} s; δ1 is the dominant "
            "time constant of (4.14)",
        )


def loop_parameters(
    spec: Any, env: CompileEnv
) -> tuple[float, float, float, StiffnessEstimate | None, Delta1Schedule | None]:
    """(δ1, δ2, K, the estimate, the schedule) with the defaults of the spec filled in,
    checked for stability. An estimate is the task's one of its settings
    (``CompileEnv.estimates``: rows and phases that ask alike share it); δ1 and K
    start at the schedule's value for the whole range and at the guess."""
    delta2 = spec.delta2 if spec.delta2 is not None else env.Ts
    estimate, schedule = _estimate(spec, env), _schedule(spec, env, delta2)
    if estimate is None:
        K = spec.stiffness if spec.stiffness is not None else env.contact_stiffness
    else:
        K = estimate.K
    if schedule is None:
        delta1 = spec.delta1
        check_force_loop(delta1, delta2, K, env.contact_stiffness, env.Ts)
    else:  # safe for the whole range by construction
        assert estimate is not None
        delta1 = schedule.at(K, estimate.low, estimate.high).delta1
    return delta1, delta2, K, estimate, schedule


def _estimate(spec: Any, env: CompileEnv) -> StiffnessEstimate | None:
    """The task's estimate of the spec's settings (None: a constant stiffness)."""
    settings = estimate_settings(spec.stiffness)
    if settings is None:
        return None
    try:
        resolved = Resolved.of(settings, env.contact_stiffness, env.Ts)
    except ValueError as exc:
        raise SpecProblem("stiffness", str(exc)) from None
    if resolved not in env.estimates:
        env.estimates[resolved] = StiffnessEstimate(resolved)
    return env.estimates[resolved]


def _schedule(spec: Any, env: CompileEnv, delta2: float) -> Delta1Schedule | None:
    """The spec's δ1 schedule (None: a constant δ1); its goal checked against the cycle."""
    settings = auto_settings(spec.delta1)
    if settings is None:
        return None
    if delta2 != env.Ts:
        raise SpecProblem(
            "delta2",
            f"delta1: auto schedules δ1 on the loop (4.27) with δ2 = Ts = {env.Ts:g} s; "
            f"delta2 = {delta2:g} s is not",
        )
    goal = settings.bandwidth
    if goal is None:
        default = bandwidth(max(THESIS_DELTA1 / env.Ts, 2.0), 1.0, env.Ts)
        assert default is not None
        goal = default
    try:
        return Delta1Schedule(env.Ts, goal)
    except ValueError as exc:
        raise SpecProblem("delta1", str(exc)) from None


def worst_radius(
    Ts: float, delta1: float, delta2: float, K: float, K_low: float, K_high: float
) -> float:
    """The largest pole radius of the loop over the interval [K_low, K_high] of the true
    stiffness: at one of its ends (|p| falls with R while the poles are complex, |p|² =
    a0 of 4.27, and rises once they are real: no maximum inside, checked on a grid of
    G from 1.001 to 5000 and R from 1e-4 to 1e4)."""
    if delta2 == Ts:
        G = delta1 / Ts
        return max(pole_radius(G, K / K_high), pole_radius(G, K / K_low))
    return max(
        float(np.max(np.abs(loop_poles(Ts, delta1, delta2, K, end)))) for end in (K_low, K_high)
    )
