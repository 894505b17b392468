"""Run-time faults: solver failure, Ctrl-C, unreachable paths, no overwriting."""

from __future__ import annotations

import re

import numpy as np
import pytest

from forcectl.api import load, new_run_dir, run
from forcectl.run.reach import find_unreachable
from forcectl.solvers import HierarchicalProblem, Solution, SolveStatus, get_solver
from tests.locations import TASKS

SHORT = ["phases.wipe.path.circle.turns=0.02"]


class FailingAfter:
    """A real backend that starts reporting failure after ``n`` solves (fault injection)."""

    name = "failing-after"

    def __init__(self, n: int) -> None:
        self.inner = get_solver("hqp-proxsuite")
        self.n = n

    def solve(self, problem: HierarchicalProblem, warm_start=None) -> Solution:
        self.n -= 1
        if self.n > 0:
            return self.inner.solve(problem)
        x = np.full(problem.n_variables, np.nan)
        return Solution(x, SolveStatus.FAILED, problem.residuals(np.zeros_like(x)), 0.0)


@pytest.mark.slow
def test_solver_failure_brakes_to_rest_and_exits_3(tmp_path):
    task = load(TASKS / "wipe_circle.yaml", SHORT)
    result = run(task, results=tmp_path, solver=FailingAfter(1500))  # a backend object
    assert result.outcome.exit_code == 3
    assert result.outcome.status == "failed"
    log = result.log
    kinds = [e["kind"] for e in log.events]
    assert "solver_failure" in kinds and kinds[-1] == "stopped"
    qd = log.matrix("/joint_state", "velocity")
    assert np.all(qd[-1] == 0.0)
    qdd = log.matrix("/joint_state", "acceleration")
    assert np.all(np.abs(qdd) <= task.model.acc_max * (1 + 1e-9))
    assert result.metrics["outcome"]["status"] == "failed"
    assert "did not complete" in (result.out_dir / "report.md").read_text()


def test_ctrl_c_finalises_and_exits_130(tmp_path):
    task = load(TASKS / "wipe_circle.yaml", SHORT)
    calls = {"n": 0}

    def stop() -> bool:
        calls["n"] += 1
        return calls["n"] > 300

    result = run(task, results=tmp_path, should_stop=stop)
    assert result.outcome.exit_code == 130
    assert result.log.events[-1]["kind"] == "stopped"
    assert result.log.metadata["outcome"]["status"] == "interrupted"


@pytest.mark.slow
def test_unreachable_path_warns_once_and_is_reported(tmp_path):
    task = load(
        TASKS / "wipe_circle.yaml",
        [
            "phases.wipe.path.circle.radius=1.5",
            "phases.wipe.path.circle.turns=0.1",
            "phases.wipe.timeout=6",
        ],
    )
    result = run(task, results=tmp_path)
    # the arm stalls at the edge of its workspace: the phase times out, braked, exit 3
    assert result.outcome.exit_code == 3
    warnings = [e for e in result.log.events if e["kind"] == "warning"]
    assert len(warnings) == 1
    assert "wipe" in warnings[0]["message"] and "t =" in warnings[0]["message"]
    assert result.metrics["warnings"] == [warnings[0]["message"]]
    # the hierarchy keeps the tool on its path and gives way on s (a decision variable of
    # the CLIK level): the arm stalls at the edge of its workspace, and says so
    assert "stalled" in warnings[0]["message"] or "path error" in warnings[0]["message"]
    s = result.log.column("/path", "s")
    assert s[-1] < 0.5 * task.phases[2].spec.path.circle.turns * 2 * np.pi


def test_runs_never_overwrite(tmp_path):
    dirs = {new_run_dir(tmp_path, "same") for _ in range(3)}
    assert len(dirs) == 3


@pytest.mark.slow
def test_estimated_stiffness_is_independent_of_the_true_one(tmp_path):
    """K in the force row (4.18–4.19) is an estimate: with K = 0.5 K_amb the loop is still
    stable by (4.27) (G = 7.5, R = 0.5) and its static gain is one (4.29), so the wipe still
    settles on 3 N of *true* force — at a different speed than with K = K_amb."""
    from forcectl.stability.poles import is_asymptotically_stable

    assert is_asymptotically_stable(0.03 / 0.004, 0.5)
    runs = {}
    for K in (500.0, 1000.0):
        task = load(
            TASKS / "wipe_circle.yaml",
            [*SHORT, f"phases.wipe.force.stiffness={K}"],
        )
        assert task.phases[2].stack.levels[3].constraints[0].stiffness == K
        runs[K] = run(task, results=tmp_path / str(K))
    for K, result in runs.items():
        f = result.log.column("/force", "true")
        phases = np.array(result.log.strings("/force", "phase"))
        wipe = f[phases == "wipe"]
        assert abs(np.mean(wipe[-100:]) - 3.0) < 0.01, K
    # the two estimates give measurably different transients
    early = {
        K: r.log.column("/force", "true")[np.array(r.log.strings("/force", "phase")) == "wipe"][:40]
        for K, r in runs.items()
    }
    assert np.max(np.abs(early[500.0] - early[1000.0])) > 0.05


@pytest.mark.slow
def test_an_out_of_reach_circle_is_a_fault_within_the_stall_timeout(tmp_path):
    """A circle of 12 cm stalls the Baxter arm: the phase ends as a fault after
    stall_timeout (not at the 120 s phase timeout), naming the joint nearest its limit."""
    task = load(
        TASKS / "wipe_circle.yaml",
        ["phases.wipe.path.circle.radius=0.12", "phases.wipe.stall_timeout=2"],
    )
    result = run(task, results=tmp_path)
    assert result.outcome.exit_code == 3
    (stall,) = [e for e in result.log.events if e["kind"] == "stall"]
    assert "stalled for 2 s" in stall["message"] and "rad from its" in stall["message"]
    assert any(name in stall["message"] for name in task.model.names)
    # what holds the path, seen: the levels above the one with the CLIK (joint_limits)
    assert "the levels above" in stall["message"] and "(joint_limits)" in stall["message"]
    wipe = next(
        e["t"] for e in result.log.events if e["kind"] == "phase_start" and "wipe" in e["message"]
    )
    assert stall["t"] - wipe < 30.0  # well before the phase timeout of 120 s
    # the reach check, run before, foresaw where: within 5 % of the path
    found = find_unreachable(task)
    assert found is not None and found.phase.name == "wipe"
    circle = task.phases[2].spec.path.circle
    s_end = 2 * np.pi * circle.turns / circle.k
    stalled_at = float(re.search(r"at s = ([0-9.]+)", stall["message"]).group(1))
    assert stalled_at == pytest.approx(found.s, abs=0.05 * s_end)
