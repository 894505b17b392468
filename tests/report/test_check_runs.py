"""Each declared limit broken by a task built to break it, and a shipped task that holds
them all: the run's checks (``summary.json`` ``checks``) fail exactly there, with the worst
value and margin the log's raw columns give (numpy on ``RunLog`` columns, not the checks'
own code path).

The tasks are short (a few seconds simulated, most a joint move and one path phase) and
break one family of limits each:

- joints: a path in the world frame without ``joint_limits`` in its stack, fast
  (ṡ_max 1 m/s, s̈_max 10 m/s²) and sideways past the left shoulder's yaw limit (s0
  starts at 1.6 rad of its 1.70);
- torque: the Panda with a robot file declaring 20 N·m for every joint;
- path speed: a circle at ṡ_max 3 rad/s (15 cm/s on 5 cm), more than the joints allow:
  the CLIK (above ``path_limits``) moves s wherever the saturated joints put the tool;
- force: ``wipe_circle`` whose approach runs to its end, 1 cm into the surface, and whose
  wipe has its force reference (3 N) above force bounds of 4–5 N;
- cycle budget: a joint move of 0.5 mrad at Ts = 10 µs, below any cycle's compute time.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from forcectl.api import load, run
from forcectl.recording.reader import RunLog
from forcectl.report.checks import FAIL, NOT_APPLICABLE, PASS
from forcectl.run.session import RunResult
from tests.locations import ROBOTS, TASKS

TIMING = "cycle_budget"
"""The one check that times the machine, not the task: a loaded machine may miss it."""

BAXTER_HOME = {
    "left": [0.012, 0.1923, -1.0409, 1.0827, -0.2463, 1.3036, 0.6746],
    "right": [0.5724, -0.4235, 1.206, 1.7253, -1.6928, 1.1226, -0.002],
}
WEAK_TAU = 20.0
"""[N·m] every Panda joint's τ_max in the torque task's robot file."""


def baxter_task(home_left: list[float], path: dict[str, Any], stack: list[Any]) -> dict[str, Any]:
    return {
        "robot": str(ROBOTS / "baxter.yaml"),
        "task_arm": "left",
        "scene": {"surface": {"held_by": "right", "stiffness": 1000}},
        "phases": [
            {"name": "home", "joint_move": {**BAXTER_HOME, "left": home_left}},
            {"name": "sweep", "path": path, "stack": stack, "until": "path_done"},
        ],
    }


def write(where: Path, name: str, task: dict[str, Any]) -> Path:
    path = where / f"{name}.yaml"
    path.write_text(yaml.safe_dump(task))
    return path


def tasks(where: Path) -> dict[str, tuple[Path, list[str]]]:
    """Each task built to break its checks, with its overrides."""
    weak_panda = where / "panda_weak.yaml"
    text = (ROBOTS / "panda.yaml").read_text()
    weak_panda.write_text(text + f"    torque_limits: [{', '.join([str(WEAK_TAU)] * 7)}]\n")
    tracking = [[{"path_tracking": {"qp": 0.01, "qv": 1}}], ["min_joint_velocity"]]
    sideways = baxter_task(
        [1.6, *BAXTER_HOME["left"][1:]],
        {"frame": "world", "segment": {"by": [0, -0.3, 0]}},
        [["clik"], [{"path_limits": {"sd_max": 1, "sdd_max": 10}}], *tracking],
    )
    fast_circle = baxter_task(
        BAXTER_HOME["left"],
        {"frame": "surface", "circle": {"radius": 0.05, "turns": 1}},
        [["joint_limits"], ["clik"], [{"path_limits": {"sd_max": 3, "sdd_max": 20}}], *tracking],
    )
    nudge = {
        "robot": str(weak_panda),
        "task_arm": "arm",
        "scene": {"surface": {"pose": {"position": [0.5, 0, 0.1]}, "stiffness": 1000}},
        "phases": [{"name": "nudge", "joint_move": {"arm": [0.01, 0, 0, -1.5, 0, 1.5, 0]}}],
    }
    tiny_ts = {**nudge, "robot": str(ROBOTS / "panda.yaml"), "cycle_time": 1e-5}
    tiny_ts["phases"] = [{"name": "nudge", "joint_move": {"arm": [0.0005, 0, 0, -0.12, 0, 0, 0]}}]
    force_above_bounds = [
        ["joint_limits"],
        [{"clik": {"rows": ["y", "z", "rx", "ry", "rz"]}}, {"force": {"reference": 3}}],
        [{"force_bounds": {"lower": 4, "upper": 5, "delta1": 0.03}}],
        [{"path_limits": {"sd_max": 0.1, "sdd_max": 0.5}}],
        *tracking,
    ]
    return {
        "joints": (write(where, "sideways", sideways), []),
        "torque": (write(where, "nudge", nudge), []),
        "path": (write(where, "fast_circle", fast_circle), []),
        "force": (
            TASKS / "wipe_circle.yaml",
            [
                "phases.wipe.path.circle.turns=0.02",
                "phases.approach.until=path_done",
                f"phases.wipe.stack={json.dumps(force_above_bounds)}",
            ],
        ),
        "cycle": (write(where, "tiny_ts", tiny_ts), []),
        "panda": (TASKS / "wipe_circle_panda.yaml", ["phases.wipe.path.circle.turns=0.02"]),
    }


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> dict[str, RunResult]:
    where = tmp_path_factory.mktemp("checks")
    return {
        name: run(load(path, overrides), results=where / "results")
        for name, (path, overrides) in tasks(where).items()
    }


def robot_limits(log: RunLog) -> dict[str, Any]:
    return dict(json.loads(log.metadata["robot"]["limits"]))


def worst_ratio(log: RunLog, field: str, key: str) -> tuple[str, float, float]:
    """The joint with the largest |x|/x_max of the log, its |x| and x_max."""
    values = np.abs(log.matrix("/joint_state", field, full_rows_only=True))
    limits = np.asarray(robot_limits(log)[key], dtype=float)
    ratio = np.nanmax(values, axis=0) / limits
    j = int(np.nanargmax(ratio))
    return robot_limits(log)["names"][j], float(np.nanmax(values[:, j])), float(limits[j])


def check(result: RunResult, name: str) -> dict[str, Any]:
    return result.metrics["checks"][name]


def test_a_fast_path_without_joint_limits_breaks_all_three(runs: dict[str, RunResult]) -> None:
    result = runs["joints"]
    assert result.outcome.status == "completed"
    log = result.log
    q = log.matrix("/joint_state", "position", full_rows_only=True)
    limits = robot_limits(log)
    excess = np.maximum(q - np.array(limits["upper"]), np.array(limits["lower"]) - q)
    j = int(np.argmax(excess.max(axis=0)))
    position = check(result, "joint_position")
    assert position["status"] == FAIL
    assert position["joint"] == limits["names"][j] == "left_s0"  # past its 1.70 rad yaw
    assert position["margin"] == pytest.approx(-excess[:, j].max(), rel=1e-12)
    assert position["limit"] == limits["upper"][j] and position["phase"] == "sweep"
    for name, field in (("joint_velocity", "velocity"), ("joint_acceleration", "acceleration")):
        joint, worst, limit = worst_ratio(log, field, field)
        found = check(result, name)
        assert (found["status"], found["joint"], found["phase"]) == (FAIL, joint, "sweep")
        assert found["worst"] == pytest.approx(worst, rel=1e-12)
        assert found["margin"] == pytest.approx(limit - worst, rel=1e-12)


def test_a_torque_limit_below_what_the_move_needs_fails(runs: dict[str, RunResult]) -> None:
    result = runs["torque"]
    joint, worst, limit = worst_ratio(result.log, "torque", "torque")
    assert limit == WEAK_TAU and worst > WEAK_TAU
    torque = check(result, "joint_torque")
    assert (torque["status"], torque["joint"], torque["limit"]) == (FAIL, joint, WEAK_TAU)
    assert torque["worst"] == pytest.approx(worst, rel=1e-12)
    assert torque["margin"] == pytest.approx(WEAK_TAU - worst, rel=1e-12)
    assert torque["unit"] == "N·m"
    # every other limit held (cycle_budget is a timing of the machine: not judged here)
    held = [c for n, c in result.metrics["checks"].items() if n not in ("joint_torque", TIMING)]
    assert all(c["status"] != FAIL for c in held)


def test_a_path_limit_beyond_the_joints_fails_both_sides(runs: dict[str, RunResult]) -> None:
    """The CLIK outranks path_limits: where the joints saturate, ṡ goes above 3 rad/s and
    below 0 (the path runs backwards), while the joint limits hold."""
    result = runs["path"]
    log = result.log
    in_sweep = np.array(log.strings("/path", "phase")) == "sweep"
    sd = log.column("/path", "sd")[in_sweep]
    speed, forward = check(result, "path_speed"), check(result, "path_forward")
    assert (speed["status"], speed["limit"], speed["unit"]) == (FAIL, 3.0, "rad/s")
    assert speed["worst"] == np.max(sd) and speed["margin"] == pytest.approx(3.0 - np.max(sd))
    assert (forward["status"], forward["worst"]) == (FAIL, np.min(sd))
    assert np.min(sd) < 0
    for name in ("joint_position", "joint_velocity", "joint_acceleration"):
        assert check(result, name)["status"] == PASS


def test_force_bounds_below_the_reference_and_a_push_without_force_control_fail(
    runs: dict[str, RunResult],
) -> None:
    result = runs["force"]
    log = result.log
    t, f = log.column("/force", "t"), log.column("/force", "measured")
    phase = np.array(log.strings("/force", "phase"))
    wipe = phase == "wipe"
    judged = wipe & (t >= t[wipe][0] + 5 * (0.03 + 0.004))  # in contact from its start
    bounds = check(result, "force_bounds")
    assert (bounds["status"], bounds["limit"], bounds["phase"]) == (FAIL, 4.0, "wipe")
    assert bounds["worst"] == np.min(f[judged])
    assert bounds["margin"] == pytest.approx(np.min(f[judged]) - 4.0, rel=1e-12)
    assert bounds["worst"] == pytest.approx(3.0, abs=1e-3)  # the reference wins
    free = np.isnan(log.column("/force", "reference")) & np.isnan(log.column("/force", "lower"))
    contact = check(result, "contact_force")
    assert (contact["status"], contact["limit"], contact["phase"]) == (FAIL, 5.0, "approach")
    assert contact["worst"] == np.max(f[free]) and contact["worst"] > 9  # 1 cm at 1000 N/m
    assert contact["margin"] == pytest.approx(5.0 - np.max(f[free]), rel=1e-12)
    report = (result.out_dir / "report.md").read_text().split("\n\n")
    failed = [n for n, c in result.metrics["checks"].items() if c["status"] == FAIL]
    assert report[1] == f"**{len(failed)} of 9 declared limits not held:**"
    table = report[2].splitlines()  # the failed checks first, before anything else
    assert [row.split(" | ")[0].lstrip("| ") for row in table[2:]] == failed


def test_a_cycle_time_below_the_compute_time_fails_the_budget(runs: dict[str, RunResult]) -> None:
    result = runs["cycle"]
    compute = result.log.column("/solver", "cycle_time")
    budget = check(result, "cycle_budget")
    assert (budget["status"], budget["limit"]) == (FAIL, pytest.approx(10.0))
    assert budget["worst"] == pytest.approx(1e6 * np.percentile(compute, 99), rel=1e-12)


def test_the_shipped_panda_task_holds_every_declared_limit(runs: dict[str, RunResult]) -> None:
    checks = runs["panda"].metrics["checks"]
    limits = {n: c for n, c in checks.items() if n != TIMING}  # the task's, not the machine's
    assert {c["status"] for c in limits.values()} == {PASS}, [
        n for n, c in limits.items() if c["status"] != PASS
    ]
    assert NOT_APPLICABLE not in {c["status"] for c in checks.values()}
    summary = json.loads((runs["panda"].out_dir / "summary.json").read_text())
    assert summary["checks"] == json.loads(json.dumps(checks))
    if checks[TIMING]["status"] == PASS:  # a loaded machine can miss the budget
        assert (
            (runs["panda"].out_dir / "report.md")
            .read_text()
            .splitlines()[2]
            .startswith("**all 9 declared limits held")
        )
