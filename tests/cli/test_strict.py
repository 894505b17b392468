"""``--strict`` on ``run``, ``check`` and ``sweep``: a run that broke a declared limit
(summary.json ``checks``) makes the command exit 4, for CI; without it the command exits
as before and says which limits were not held. A fault (3) or a regression (1) keeps its
own code. The terminal shows each failed check on one line of at most 80 columns, or one
line that all held.

The runs are a Panda joint move of 0.8 s: its own robot file holds every limit; a copy
that declares 20 N·m for every joint is broken by the gravity load of joint 2.
"""

from __future__ import annotations

from pathlib import Path

from typer.testing import CliRunner, Result

from forcectl.cli import app
from forcectl.run.outcome import EXIT_FAULT, EXIT_LIMIT_NOT_HELD
from tests.locations import ROBOTS

runner = CliRunner()
PANDA = ROBOTS / "panda.yaml"


def weak_panda(where: Path) -> Path:
    path = where / "panda_weak.yaml"
    path.write_text(PANDA.read_text() + "    torque_limits: [20, 20, 20, 20, 20, 20, 20]\n")
    return path


def nudge(where: Path, robot: Path, extra: str = "") -> Path:
    """A task of one joint move of the Panda (0.8 s simulated), at a 20 ms cycle: its
    compute stays far inside it (cycle_budget, a timing, holds on a loaded machine too)."""
    task = where / "nudge.yaml"
    task.write_text(
        f"robot: {robot}\ntask_arm: arm\ncycle_time: 0.02\n"
        "scene: {surface: {pose: {position: [0.5, 0, 0.1]}, stiffness: 1000}}\n"
        "phases:\n  - name: nudge\n    joint_move: {arm: [0.01, 0, 0, -1.5, 0, 1.5, 0]}\n" + extra
    )
    return task


def invoke(*args: str) -> Result:
    return runner.invoke(app, [*args, "-q"])


def run(task: Path, results: Path, *flags: str) -> Result:
    return invoke("run", str(task), "--results", str(results), "--no-log-process", *flags)


def test_run_strict_exits_4_when_a_limit_is_not_held(tmp_path: Path) -> None:
    task = nudge(tmp_path, weak_panda(tmp_path))
    plain = run(task, tmp_path / "r1")
    assert plain.exit_code == 0, plain.output
    # the one limit the task breaks (a loaded machine may add cycle_budget, a timing)
    (line,) = [ln for ln in plain.stdout.splitlines() if ln.startswith("✗ joint_torque ")]
    assert "> 20, margin -" in line
    assert "panda_joint2, nudge" in line and len(line) <= 80
    strict = run(task, tmp_path / "r2", "--strict")
    assert strict.exit_code == EXIT_LIMIT_NOT_HELD == 4, strict.output
    assert line in strict.stdout


def test_run_strict_exits_0_when_every_limit_held(tmp_path: Path) -> None:
    result = run(nudge(tmp_path, PANDA), tmp_path / "r", "--strict")
    assert result.exit_code == 0, result.output
    assert "limits: all 5 declared limits held (4 not applicable)\n" in result.stdout
    assert "✗" not in result.stdout


def test_a_fault_keeps_its_exit_code_under_strict(tmp_path: Path) -> None:
    """The move times out (exit 3) after breaking the weak τ_max: 3, not 4."""
    task = nudge(tmp_path, weak_panda(tmp_path), "    timeout: 0.7\n")
    result = run(task, tmp_path / "r", "--strict")
    assert result.exit_code == EXIT_FAULT, result.output
    assert "✗ joint_torque" in result.stdout


def baseline(where: Path, task: Path, metrics: str) -> Path:
    path = where / "nudge_baseline.yaml"
    path.write_text(f"task: {task}\nmetrics:\n{metrics}")
    return path


def check(path: Path, results: Path, *flags: str) -> Result:
    return invoke("check", str(path), "--results", str(results), "--workers", "1", *flags)


def test_check_strict_fails_a_baseline_whose_run_broke_a_limit(tmp_path: Path) -> None:
    task = nudge(tmp_path, weak_panda(tmp_path))
    path = baseline(tmp_path, task, "  solver_status.failed: {max: 0}\n")
    plain = check(path, tmp_path / "r1")
    assert plain.exit_code == 0, plain.output
    assert "limit not held, nudge_baseline: ✗ joint_torque" in plain.stdout
    strict = check(path, tmp_path / "r2", "--strict")
    assert strict.exit_code == EXIT_LIMIT_NOT_HELD, strict.output
    assert "FAIL nudge_baseline checks.joint_torque: ✗ joint_torque" in strict.stdout
    rows = [ln for ln in strict.stdout.splitlines() if "checks." in ln and "│" in ln]
    assert len(rows) == 5  # the limits that apply to a joint move, one row each
    (report,) = (tmp_path / "r2").glob("check-*/report.md")
    assert "**1 declared limit not held**" in report.read_text()


def test_check_strict_reports_a_regression_as_one(tmp_path: Path) -> None:
    """A metric out of its bound and a limit not held: 1, the regression's code."""
    task = nudge(tmp_path, weak_panda(tmp_path))
    path = baseline(tmp_path, task, "  phases.nudge.cycles: {max: 1}\n")
    result = check(path, tmp_path / "r", "--strict")
    assert result.exit_code == 1, result.output


def test_sweep_strict_names_the_points_that_broke_a_limit(tmp_path: Path) -> None:
    task = nudge(tmp_path, PANDA)
    weak = weak_panda(tmp_path)
    args = ["sweep", str(task), "--grid", f"robot={PANDA},{weak}", "--workers", "1"]
    plain = invoke(*args, "--results", str(tmp_path / "r1"))
    assert plain.exit_code == 0, plain.output
    rows = {ln.split("│")[1].strip(): ln for ln in plain.stdout.splitlines() if "│" in ln}
    (weak_row,) = [r for label, r in rows.items() if "weak" in label]
    (held_row,) = [r for label, r in rows.items() if label.startswith("robot=") and r != weak_row]
    assert "joint_torque" in weak_row and "held" in held_row
    assert "✗ joint_torque" in plain.stdout  # the notes under the table
    strict = invoke(*args, "--results", str(tmp_path / "r2"), "--strict")
    assert strict.exit_code == EXIT_LIMIT_NOT_HELD, strict.output
