"""The rules of the run's checks (``report.checks``), one function per declared limit, each
reading the log's columns: the robot's joint limits, the path speed of ``path_limits``,
the force bounds, the contact force where no constraint controls it, the cycle budget."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from forcectl.constraints.force_gains import THESIS_DELTA1
from forcectl.recording.reader import RunLog
from forcectl.report.checks import (
    PATH_UNITS,
    RELATIVE_TOLERANCE,
    SETTLING_TIME_CONSTANTS,
    Check,
    Rule,
    Where,
    force_band,
    judged,
    not_applicable,
    robot_limits,
    smallest,
    stack_items,
)

POSITION = Rule("joint_position", "lower ≤ q ≤ upper (the URDF's position limits)", "rad")
VELOCITY = Rule("joint_velocity", "|q̇| ≤ q̇_max (the robot's velocity limits)", "rad/s")
ACCELERATION = Rule("joint_acceleration", "|q̈| ≤ q̈_max (the robot file's limits)", "rad/s²")
TORQUE = Rule("joint_torque", "|τ| ≤ τ_max (joints with an effort limit; τ of 6.1)", "N·m")
PATH_SPEED = Rule("path_speed", "ṡ ≤ ṡ_max of path_limits (4.67–4.70)", "")
PATH_FORWARD = Rule("path_forward", "ṡ ≥ 0 where path_limits holds ṡ: no running back", "")
FORCE_BOUNDS = Rule("force_bounds", "lower ≤ f ≤ upper of force_bounds (4.16–4.19)", "N")
CONTACT_FORCE = Rule("contact_force", "f ≤ the largest declared force, without force control", "N")
CYCLE_BUDGET = Rule("cycle_budget", "p99 of the cycle's compute time ≤ the cycle time Ts", "µs")


def run_checks(log: RunLog) -> list[Check]:
    """Every check of the run, in the order the report lists them."""
    return [
        *joint_checks(log),
        *path_speed(log),
        force_bounds(log),
        contact_force(log),
        cycle_budget(log),
    ]


class _Cycles:
    """A topic's cycles: their times and phases, to say where a worst value was."""

    def __init__(self, log: RunLog, topic: str) -> None:
        self.t = log.column(topic, "t")
        self.phase = np.array(log.strings(topic, "phase"), dtype=object)

    def at(self, row: int, joint: str | None = None) -> Where:
        return Where(str(self.phase[row]), float(self.t[row]), joint)


def joint_checks(log: RunLog) -> list[Check]:
    """Position, velocity, acceleration and torque of every joint against the robot's
    limits, the worst joint reported."""
    robot = robot_limits(log)
    cycles = _Cycles(log, "/joint_state")
    names = list(robot.get("names", []))
    position = log.matrix("/joint_state", "position", full_rows_only=True)
    if not names or not position.size or position.shape[1] != len(names):
        why = "the log has no joint states or no robot limits"
        rules = (POSITION, VELOCITY, ACCELERATION, TORQUE)
        return [not_applicable(rule, why) for rule in rules]
    checks = [joint_position(position, robot, names, cycles)]
    for rule, field, key in (
        (VELOCITY, "velocity", "velocity"),
        (ACCELERATION, "acceleration", "acceleration"),
        (TORQUE, "torque", "torque"),
    ):
        values = log.matrix("/joint_state", field, full_rows_only=True)
        limits = np.asarray(robot.get(key, []), dtype=float)
        checks.append(symmetric_limit(rule, values, limits, names, cycles))
    return checks


def joint_position(
    q: np.ndarray, robot: dict[str, Any], names: Sequence[str], cycles: _Cycles
) -> Check:
    """lower ≤ q ≤ upper; the worst is the smallest distance to the nearer limit [rad]."""
    lower, upper = np.asarray(robot["lower"], float), np.asarray(robot["upper"], float)
    to_lower, to_upper = q - lower, upper - q
    tolerance = RELATIVE_TOLERANCE * (upper - lower)
    slack = np.minimum(to_lower, to_upper) + tolerance
    i = smallest(slack)
    if i is None:
        return not_applicable(POSITION, "no joint has finite position limits")
    row, col = divmod(i, q.shape[1])
    below = to_lower[row, col] <= to_upper[row, col]
    limit = lower[col] if below else upper[col]
    margin = to_lower[row, col] if below else to_upper[row, col]
    where = cycles.at(row, names[col])
    return judged(
        POSITION, float(q[row, col]), float(limit), float(margin), float(tolerance[col]), where
    )


def symmetric_limit(
    rule: Rule,
    values: np.ndarray,
    limits: np.ndarray,
    names: Sequence[str],
    cycles: _Cycles,
) -> Check:
    """|x| ≤ x_max per joint (joints whose limit is positive and finite); the worst is
    the largest |x|/x_max, its margin x_max − |x| in the joint's unit."""
    if values.shape[1:] != limits.shape or not np.isfinite(values).any():
        return not_applicable(rule, "the log does not have these values")
    known = (limits > 0.0) & np.isfinite(limits)
    if not known.any():
        return not_applicable(rule, "no joint declares this limit")
    with np.errstate(invalid="ignore", divide="ignore"):
        slack = np.where(known, 1.0 + RELATIVE_TOLERANCE - np.abs(values) / limits, np.nan)
    i = smallest(slack)
    if i is None:
        return not_applicable(rule, "the log does not have these values")
    row, col = divmod(i, values.shape[1])
    worst, limit = abs(float(values[row, col])), float(limits[col])
    where = cycles.at(row, names[col])
    return judged(rule, worst, limit, limit - worst, RELATIVE_TOLERANCE * limit, where)


def declared_speeds(log: RunLog) -> dict[str, tuple[float, str]]:
    """Per phase whose stack has ``path_limits``, its ṡ_max (the tightest if several) and
    the unit of ṡ (the path's kind)."""
    out = {}
    for phase in log.task.get("phases", []):
        limits = [float(i["sd_max"]) for i in stack_items(phase, "path_limits")]
        path = phase.get("path") or {}
        kind = next((k for k in PATH_UNITS if path.get(k) is not None), "segment")
        if limits:
            out[str(phase.get("name"))] = (min(limits), PATH_UNITS[kind])
    return out


def path_speed(log: RunLog) -> list[Check]:
    """0 ≤ ṡ ≤ ṡ_max (4.69) in the phases that declare ``path_limits``: ``path_speed`` the
    upper side, ``path_forward`` the lower (a path running backwards). The worst is the
    smallest margin relative to the phase's ṡ_max."""
    declared = declared_speeds(log)
    cycles = _Cycles(log, "/path")
    sd = log.column("/path", "sd")
    sd_max = np.array([declared.get(p, (np.nan, ""))[0] for p in cycles.phase], dtype=float)
    if not declared or not np.isfinite(sd_max).any():
        why = "no phase declares path_limits" if not declared else "no path cycle was logged"
        return [not_applicable(PATH_SPEED, why), not_applicable(PATH_FORWARD, why)]
    tolerance = RELATIVE_TOLERANCE * sd_max
    out = []
    for rule, margin, limit in (
        (PATH_SPEED, sd_max - sd, sd_max),
        (PATH_FORWARD, sd, np.zeros_like(sd)),
    ):
        with np.errstate(invalid="ignore"):
            i = smallest((margin + tolerance) / sd_max)
        assert i is not None  # some cycle has a finite ṡ_max
        unit = declared[str(cycles.phase[i])][1]
        out.append(
            judged(
                rule._replace(unit=unit),
                float(sd[i]),
                float(limit[i]),
                float(margin[i]),
                float(tolerance[i]),
                cycles.at(i),
            )
        )
    return out


def _settling_window(log: RunLog, phase: str) -> float:
    """``SETTLING_TIME_CONSTANTS`` (δ1 + δ2) of the phase's slowest ``force_bounds`` [s]
    (δ2 defaults to Ts, as the compiler has it; a scheduled δ1, ``auto``, is the largest
    the phase logged); 0 when the task does not say."""
    Ts = float(log.task.get("cycle_time", 0.0))
    phases: list[dict[str, Any]] = log.task.get("phases", [])
    spec = next((p for p in phases if p.get("name") == phase), {})
    sums = [
        _delta1(log, phase, i.get("delta1", THESIS_DELTA1)) + float(i.get("delta2") or Ts)
        for i in stack_items(spec, "force_bounds")
    ]
    return SETTLING_TIME_CONSTANTS * max(sums, default=0.0)


def _delta1(log: RunLog, phase: str, value: Any) -> float:
    """A ``force_bounds``' δ1 [s]: its number, or the largest a schedule logged in the phase."""
    if isinstance(value, int | float):
        return float(value)
    delta1 = log.column("/contact_estimate", "delta1")
    mine = delta1[np.array(log.strings("/contact_estimate", "phase")) == phase]
    return float(np.nanmax(mine)) if mine.size else 0.0


def force_bounds(log: RunLog) -> Check:
    """lower ≤ f ≤ upper (4.16–4.19) on the measured force, in the phases that declare
    bounds, from ``SETTLING_TIME_CONSTANTS`` (δ1 + δ2) after the phase starts or, if it
    starts out of contact, after its contact begins (the force above the task's
    ``contact_threshold``): the constraint's first-order convergence (4.14) is what the
    task declares there, not the bound. Tolerance: the force band (``force_band``)."""
    cycles = _Cycles(log, "/force")
    f = log.column("/force", "measured")
    lower, upper = log.column("/force", "lower"), log.column("/force", "upper")
    bounded = np.isfinite(lower) & np.isfinite(upper)
    if not bounded.any():
        return not_applicable(FORCE_BOUNDS, "no phase declares force_bounds")
    threshold = float((log.task.get("sensing") or {}).get("contact_threshold", 0.0))
    judged_from: dict[str, float] = {}
    judge = np.zeros_like(bounded)
    for phase in dict.fromkeys(cycles.phase[bounded]):
        rows = np.nonzero(bounded & (cycles.phase == phase))[0]
        touching = rows[f[rows] > threshold]
        start = cycles.t[touching[0]] if touching.size else cycles.t[rows[0]]
        judged_from[phase] = float(start + _settling_window(log, phase))
        judge[rows] = cycles.t[rows] >= judged_from[phase]
    if not judge.any():
        return not_applicable(
            FORCE_BOUNDS, "no cycle after the settling window (the phases are shorter)"
        )
    to_lower, to_upper = f - lower, upper - f
    slack_lower, slack_upper = to_lower + force_band(lower), to_upper + force_band(upper)
    i = smallest(np.where(judge, np.minimum(slack_lower, slack_upper), np.nan))
    assert i is not None
    below = slack_lower[i] <= slack_upper[i]
    bound = lower[i] if below else upper[i]
    phase = str(cycles.phase[i])
    note = (
        f"measured force, judged from t = {judged_from[phase]:.3f} s in {phase}: "
        f"{SETTLING_TIME_CONSTANTS:g} (δ1 + δ2) after the phase starts or contact begins; "
        "tolerance the 2 % settling band"
    )
    return judged(
        FORCE_BOUNDS,
        float(f[i]),
        float(bound),
        float(to_lower[i] if below else to_upper[i]),
        float(force_band(bound)),
        cycles.at(i),
        note,
    )


def largest_value(value: Any) -> float:
    """A declared force's largest value [N]: the number, or a profile's (``{ramp: {start,
    end, …}}``, ``{smooth_step: …}``, ``{table: {points: [[x, f], …]}}``)."""
    if not isinstance(value, dict):
        return float(value)
    ((kind, spec),) = ((k, v) for k, v in value.items() if v is not None)
    if kind == "table":
        return max(float(f) for _, f in spec["points"])
    return max(float(spec["start"]), float(spec["end"]))


def declared_force_limit(log: RunLog) -> tuple[float, str] | None:
    """The largest force the task declares anywhere, and what it is: the largest upper
    force bound, else the largest |reference| (None: the task declares no force); a
    profile's largest value."""
    phases = log.task.get("phases", [])
    uppers = [
        (largest_value(i["upper"]), p["name"])
        for p in phases
        for i in stack_items(p, "force_bounds")
    ]
    if uppers:
        value, phase = max(uppers)
        return value, f"the largest force bound the task declares ({value:g} N, {phase})"
    refs = [
        (abs(largest_value(i["reference"])), p["name"])
        for p in phases
        for i in stack_items(p, "force")
    ]
    if refs:
        value, phase = max(refs)
        return value, f"the largest force reference the task declares ({value:g} N, {phase})"
    return None


def contact_force(log: RunLog) -> Check:
    """The measured force in the phases without force control (no reference, no bounds)
    against the largest force the task declares anywhere: a phase that declares none
    should not push harder than the task allows where it does. Tolerance: the force band
    of that limit."""
    cycles = _Cycles(log, "/force")
    f = log.column("/force", "measured")
    controlled = np.zeros(f.shape, dtype=bool)
    for field in ("reference", "lower", "upper"):
        controlled |= np.isfinite(log.column("/force", field))
    free = ~controlled & np.isfinite(f)
    limit = declared_force_limit(log)
    if limit is None:
        return not_applicable(CONTACT_FORCE, "the task declares no force")
    if not free.any():
        return not_applicable(CONTACT_FORCE, "every phase controls the force")
    value, origin = limit
    i = smallest(np.where(free, -f, np.nan))
    assert i is not None
    phases = ", ".join(dict.fromkeys(cycles.phase[free]))
    note = f"measured force in {phases}, against {origin}; tolerance the 2 % settling band"
    worst = float(f[i])
    return judged(
        CONTACT_FORCE, worst, value, value - worst, float(force_band(value)), cycles.at(i), note
    )


def cycle_budget(log: RunLog) -> Check:
    """The 99th percentile of the cycle's compute time (``/solver`` ``cycle_time``)
    within the cycle time Ts: a wall-clock figure, the machine's and its load's."""
    cycles = _Cycles(log, "/solver")
    compute = log.column("/solver", "cycle_time")
    Ts = log.task.get("cycle_time")
    finite = np.isfinite(compute)
    if Ts is None or not finite.any():
        return not_applicable(CYCLE_BUDGET, "no cycle time or compute time in the log")
    p99 = 1e6 * float(np.percentile(compute[finite], 99))
    budget = 1e6 * float(Ts)
    slowest = int(np.argmax(np.where(finite, compute, -np.inf)))
    note = (
        f"over {int(finite.sum())} cycles; the slowest {1e6 * compute[slowest]:.0f} µs at "
        f"t = {cycles.t[slowest]:.3f} s ({cycles.phase[slowest]}); wall-clock: the "
        "machine's and its load's"
    )
    return judged(
        CYCLE_BUDGET,
        p99,
        budget,
        budget - p99,
        RELATIVE_TOLERANCE * budget,
        Where(),
        note,
    )
