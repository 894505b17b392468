"""The run's checks against its declared limits (``forcectl/report/checks.py``,
``check_rules.py``) on synthetic logs with known answers: the rules themselves, what
makes a check not applicable, and the lines and tables that show them.

Stated behaviour: a check passes while its margin (how far inside its limit the worst
value stayed, negative when broken) is at least −tolerance; the cycle budget is the p99
of the compute time against Ts; the force bounds are judged from 5 (δ1 + δ2) after the
phase starts or its contact begins, within the 2 % settling band (at least 0.02 N); the
contact force of a phase without force control is held to the largest force the task
declares; a check whose limit or values are missing is ``not applicable``.
"""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest

from forcectl.recording.reader import RunLog
from forcectl.report.check_rules import (
    contact_force,
    cycle_budget,
    force_bounds,
    joint_checks,
    path_speed,
    run_checks,
)
from forcectl.report.checks import FAIL, NOT_APPLICABLE, PASS, checks_json, failed_checks
from forcectl.report.run_report import LINE_WIDTH, check_line, check_rows, checks_verdict

TS = 0.004
"""Cycle time [s]."""
NAMES = ["j1", "j2"]
LIMITS = {
    "names": NAMES,
    "lower": [-1.0, -2.0],
    "upper": [1.0, 2.0],
    "velocity": [1.0, 2.0],
    "acceleration": [5.0, 10.0],
    "torque": [10.0, 0.0],  # j2: no effort limit in its URDF
}


def messages(t: np.ndarray, phase: str | list[str], **fields: Any) -> list[dict[str, Any]]:
    """One message per sample: ``t``, ``phase`` and each field's value at that sample."""
    phases = [phase] * len(t) if isinstance(phase, str) else phase
    columns = {k: list(v) for k, v in fields.items()}
    return [
        {"t": float(ti), "phase": p, **{k: v[i] for k, v in columns.items()}}
        for i, (ti, p) in enumerate(zip(t, phases, strict=True))
    ]


def log_of(task: dict[str, Any] | None = None, **topics: list[dict[str, Any]]) -> RunLog:
    """A log with these topics (keyword ``joint_state`` is ``/joint_state``, …), the
    robot's ``LIMITS`` and the resolved ``task``."""
    metadata = {
        "robot": {"limits": json.dumps(LIMITS)},
        "config": {"resolved": json.dumps({"cycle_time": TS, "phases": [], **(task or {})})},
    }
    return RunLog({f"/{k}": v for k, v in topics.items()}, metadata)


def force_phase(name: str, lower: float, upper: float, delta1: float) -> dict[str, Any]:
    """A path phase of the resolved task with ``force_bounds`` on a named level."""
    bounds = {"type": "force_bounds", "lower": lower, "upper": upper, "delta1": delta1}
    return {"name": name, "stack": [[{"type": "joint_limits"}], {"name": "f", "items": [bounds]}]}


def force_log(
    t: np.ndarray, f: np.ndarray, lower: float, upper: float, delta1: float = 0.03
) -> RunLog:
    nan = np.full_like(t, np.nan)
    lo, hi = np.full_like(t, lower), np.full_like(t, upper)
    force = messages(t, "press", measured=f, reference=nan, lower=lo, upper=hi)
    return log_of({"phases": [force_phase("press", lower, upper, delta1)]}, force=force)


# --- the cycle budget ---------------------------------------------------------------


def test_the_cycle_budget_is_held_by_the_p99_not_the_slowest_cycle() -> None:
    """5 of 1,000 cycles over Ts: the p99 is below it, the check passes."""
    compute = np.full(1000, 1e-3)
    compute[:5] = 9e-3
    t = TS * np.arange(compute.size)
    check = cycle_budget(log_of(solver=messages(t, "wipe", cycle_time=compute)))
    assert check.status == PASS
    assert check.worst == pytest.approx(1e6 * np.percentile(compute, 99), rel=1e-12)
    assert check.limit == 1e6 * TS
    assert "9000 µs" in check.note  # the slowest cycle is named, not judged


def test_a_p99_over_the_cycle_time_fails_it() -> None:
    """2 % of the cycles at 4.2 ms against Ts = 4 ms (the issue's 4,200 µs)."""
    rng = np.random.default_rng(1)
    compute = rng.uniform(0.5e-3, 3e-3, 1000)
    compute[rng.choice(1000, 20, replace=False)] = 4.2e-3
    t = TS * np.arange(compute.size)
    check = cycle_budget(log_of(solver=messages(t, "wipe", cycle_time=compute)))
    p99 = 1e6 * np.percentile(compute, 99)
    assert check.status == FAIL
    assert check.worst == pytest.approx(p99, rel=1e-12)
    assert check.margin == pytest.approx(4000.0 - p99, rel=1e-12)
    assert check.unit == "µs"


def test_no_compute_times_no_cycle_budget() -> None:
    assert cycle_budget(log_of()).status == NOT_APPLICABLE


# --- force bounds: the settling window and the band ---------------------------------


def first_order(t: np.ndarray, t0: float, target: float, tau: float) -> np.ndarray:
    """From 0 N at ``t0`` towards ``target`` with time constant ``tau``; 0 before."""
    return np.where(t >= t0, target * (1.0 - np.exp(-(t - t0) / tau)), 0.0)


@pytest.mark.parametrize(("tau_over_delta1", "status"), [(1.0, PASS), (3.0, FAIL)])
def test_force_bounds_allow_the_declared_convergence_only(
    tau_over_delta1: float, status: str
) -> None:
    """A phase in contact from its start, the force rising from 0 towards the lower bound
    1 N: at δ1's own rate it is within the band 5 (δ1 + δ2) later; three times slower it
    is not, and the worst value is the first one judged."""
    delta1, t0 = 0.03, 2.0
    t = t0 + TS * np.arange(500)
    f = first_order(t, t0 - TS, 1.0, tau_over_delta1 * delta1)  # > 0 from the first cycle
    check = force_bounds(force_log(t, f, 1.0, 5.0, delta1))
    judged = t >= t0 + 5 * (delta1 + TS)
    assert check.status == status
    assert check.worst == np.min(f[judged])
    assert check.margin == pytest.approx(np.min(f[judged]) - 1.0, abs=1e-15)
    assert check.limit == 1.0 and check.tolerance == 0.02
    assert check.t == t[judged][0] and check.phase == "press"


def test_the_window_starts_at_contact_when_a_phase_starts_out_of_it() -> None:
    """No force for the first 0.5 s (moving towards the surface), then the same
    convergence as above: judged from contact, it passes; from the phase start the zero
    force at 0.17 s would have failed it."""
    delta1, t0, contact = 0.03, 2.0, 2.5
    t = t0 + TS * np.arange(500)
    f = first_order(t, contact - TS, 1.0, delta1)
    check = force_bounds(force_log(t, f, 1.0, 5.0, delta1))
    assert check.status == PASS
    first_contact = t[np.nonzero(f > 0)[0][0]]
    assert f"judged from t = {first_contact + 5 * (delta1 + TS):.3f} s" in check.note


def test_a_force_that_leaves_its_bounds_later_fails() -> None:
    """Held at 4 N, then 5.3 N for a moment against the upper bound 5 N (band 0.1 N)."""
    t = 1.0 + TS * np.arange(1000)
    f = np.full_like(t, 4.0)
    f[600:610] = 5.3
    check = force_bounds(force_log(t, f, 1.0, 5.0))
    assert check.status == FAIL
    assert (check.worst, check.limit, check.t) == (5.3, 5.0, t[600])
    assert check.margin == pytest.approx(-0.3, rel=1e-12)
    assert check.tolerance == pytest.approx(0.1, rel=1e-12)  # 2 % of 5 N


def test_no_force_bounds_not_applicable() -> None:
    t = TS * np.arange(10)
    nan = np.full_like(t, np.nan)
    force = messages(t, "move", measured=0 * t, reference=nan, lower=nan, upper=nan)
    assert force_bounds(log_of(force=force)).status == NOT_APPLICABLE


# --- contact force without force control --------------------------------------------


def test_the_contact_force_is_held_to_the_largest_declared_bound() -> None:
    """25 N while approaching (no force constraint), bounds 1–5 N and 2–8 N elsewhere:
    judged against 8 N, the largest."""
    t = TS * np.arange(200)
    nan = np.full_like(t, np.nan)
    f = np.where(t < 0.4, np.linspace(0.0, 25.0, t.size), 3.0)
    controlled = t >= 0.4
    phases = ["press" if c else "approach" for c in controlled]
    force = messages(
        t,
        phases,
        measured=f,
        reference=nan,
        lower=np.where(controlled, 1.0, nan),
        upper=np.where(controlled, 5.0, nan),
    )
    task = {"phases": [force_phase("press", 1, 5, 0.03), force_phase("later", 2, 8, 0.03)]}
    check = contact_force(log_of(task, force=force))
    worst = np.max(f[~controlled])
    assert check.status == FAIL
    assert (check.worst, check.limit, check.phase) == (worst, 8.0, "approach")
    assert check.margin == pytest.approx(8.0 - worst, rel=1e-12)
    assert "largest force bound the task declares (8 N, later)" in check.note


def test_without_bounds_the_largest_reference_is_the_limit() -> None:
    t = TS * np.arange(10)
    nan = np.full_like(t, np.nan)
    force = messages(t, "move", measured=np.full_like(t, 2.0), reference=nan, lower=nan, upper=nan)
    task = {"phases": [{"name": "press", "stack": [[{"type": "force", "reference": -3.0}]]}]}
    check = contact_force(log_of(task, force=force))
    assert (check.status, check.limit) == (PASS, 3.0)
    assert "largest force reference" in check.note
    assert contact_force(log_of(force=force)).status == NOT_APPLICABLE  # no force declared


# --- path speed ---------------------------------------------------------------------


def path_log(sd: np.ndarray, sd_max: float | None) -> RunLog:
    t = TS * np.arange(sd.size)
    stack = [[{"type": "clik"}]]
    if sd_max is not None:
        stack.append([{"type": "path_limits", "sd_max": sd_max, "sdd_max": 1.0}])
    phase = {"name": "wipe", "path": {"circle": {"radius": 0.05}, "segment": None}, "stack": stack}
    path = messages(t, "wipe", sd=sd, sd_max=np.full_like(t, sd_max or 1.0))
    return log_of({"phases": [phase]}, path=path)


def test_a_path_running_backwards_fails_path_forward_only() -> None:
    sd = np.concatenate([np.linspace(0.0, 0.1, 50), np.linspace(0.1, -0.03, 50)])
    speed, forward = path_speed(path_log(sd, 0.1))
    assert speed.status == PASS and speed.unit == "rad/s"  # s is an angle on a circle
    assert forward.status == FAIL
    assert forward.worst == np.min(sd) and forward.margin == np.min(sd)


def test_a_path_faster_than_its_limit_fails_path_speed() -> None:
    sd = np.linspace(0.0, 0.077, 100)  # the 0.077 against ṡ_max = 0.02
    speed, forward = path_speed(path_log(sd, 0.02))
    assert (speed.status, speed.worst, speed.limit) == (FAIL, 0.077, 0.02)
    assert speed.margin == pytest.approx(0.02 - 0.077, rel=1e-12)
    assert forward.status == PASS


def test_without_path_limits_the_path_checks_do_not_apply() -> None:
    checks = path_speed(path_log(np.linspace(0.0, 5.0, 10), None))
    assert [c.status for c in checks] == [NOT_APPLICABLE, NOT_APPLICABLE]


# --- joints -------------------------------------------------------------------------


def joint_log(q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, tau: np.ndarray | None) -> RunLog:
    t = TS * np.arange(len(q))
    torque = [None] * len(q) if tau is None else tau.tolist()
    js = messages(
        t, "move", position=q.tolist(), velocity=qd.tolist(), acceleration=qdd.tolist(),
        torque=torque,
    )  # fmt: skip
    return log_of(joint_state=js)


def test_the_worst_joint_of_each_limit() -> None:
    """j2 below its lower limit; j1 at 1.2 × its velocity limit; j2 at half its
    acceleration limit, j1 lower relative to its own; j1 the only τ_max (j2's 0 means
    none, and its 100 N·m are not judged)."""
    n = 20
    q = np.zeros((n, 2))
    q[7, 1] = -2.1
    qd = np.zeros((n, 2))
    qd[3, 0] = -1.2
    qdd = np.zeros((n, 2))
    qdd[:, 0], qdd[:, 1] = 2.0, 5.0
    tau = np.zeros((n, 2))
    tau[:, 1] = 100.0
    tau[11, 0] = 9.0
    position, velocity, acceleration, torque = joint_checks(joint_log(q, qd, qdd, tau))
    assert (position.status, position.joint, position.limit) == (FAIL, "j2", -2.0)
    assert position.margin == pytest.approx(-0.1, rel=1e-12) and position.t == 7 * TS
    assert (velocity.status, velocity.joint, velocity.worst) == (FAIL, "j1", 1.2)
    assert velocity.margin == pytest.approx(-0.2, rel=1e-12)
    assert (acceleration.status, acceleration.joint, acceleration.margin) == (PASS, "j2", 5.0)
    assert (torque.status, torque.joint, torque.worst, torque.margin) == (PASS, "j1", 9.0, 1.0)


def test_without_logged_torques_the_torque_check_does_not_apply() -> None:
    z = np.zeros((5, 2))
    *_, torque = joint_checks(joint_log(z, z, z, None))
    assert torque.status == NOT_APPLICABLE


def test_an_empty_log_has_every_check_not_applicable() -> None:
    checks = run_checks(RunLog({}, {}))
    assert len(checks) == 9
    assert {c.status for c in checks} == {NOT_APPLICABLE}


# --- how they are shown -------------------------------------------------------------


def test_failed_checks_are_one_line_each_within_80_columns() -> None:
    t = 1.0 + TS * np.arange(1000)
    f = np.full_like(t, 4.0)
    f[600] = 5.3
    checks = checks_json([force_bounds(force_log(t, f, 1.0, 5.0))])
    long = {**checks["force_bounds"], "phase": "a_phase_with_a_very_long_name_indeed", "joint": "j"}
    assert failed_checks({"checks": checks}) == checks
    line = check_line("force_bounds", checks["force_bounds"])
    assert line == "✗ force_bounds 5.3 N > 5, margin -0.3 (press, 3.400 s)"
    assert len(check_line("force_bounds", long)) == LINE_WIDTH
    assert checks_verdict(checks) == "1 of 1 declared limits not held"
    (row,) = check_rows(checks, only_failed=True)
    assert row[0] == "force_bounds" and row[2] == FAIL


def test_the_verdict_counts_only_the_checks_that_apply() -> None:
    checks = checks_json(run_checks(joint_log(*(np.zeros((5, 2)),) * 3, None)))
    assert checks_verdict(checks).startswith("all 3 declared limits held (not applicable: ")
    count = checks_verdict(checks, name_skipped=False)
    assert count == "all 3 declared limits held (6 not applicable)"
    assert not failed_checks({"checks": checks})
