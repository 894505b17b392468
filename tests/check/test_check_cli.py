"""``forcectl check`` as a user and a CI job run it: a shipped baseline passes; a perturbed
copy fails with exit 1, names the metric in the table and in the JUnit file, and
``--update`` writes the value back; bad input is one line and exit 2."""

from __future__ import annotations

import json
import subprocess
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from forcectl.check.baseline import load_baseline
from forcectl.check.workflow import FAIL, OUTCOME, check_baseline
from forcectl.series.runs import RunReport
from tests.clirun import forcectl
from tests.locations import ROBOTS, ROOT, TASKS

BASELINES = ROOT / "results" / "baselines"


def copy_baseline(name: str, where: Path) -> Path:
    """A shipped baseline under ``where``, its task named by absolute path."""
    text = (BASELINES / f"{name}.yaml").read_text()
    path = where / f"{name}.yaml"
    path.write_text(text.replace("task: ../../tasks/", f"task: {TASKS}/"))
    return path


def junit_cases(path: Path) -> dict[str, ET.Element]:
    return {case.get("name", ""): case for case in ET.parse(path).getroot().iter("testcase")}


@pytest.mark.slow
def test_a_shipped_baseline_passes(tmp_path: Path) -> None:
    """The quarter-circle wipe: every metric holds, exit 0, JUnit and Markdown written."""
    baseline = BASELINES / "wipe_circle.yaml"
    before = baseline.read_text()
    junit, markdown = tmp_path / "check.xml", tmp_path / "check.md"
    proc = forcectl(
        "check", str(baseline), "--results", str(tmp_path), "--junit", str(junit),
        "--markdown", str(markdown), "-q", timeout=300,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "everything holds" in proc.stdout
    assert baseline.read_text() == before  # no --update: the file is left alone
    cases = junit_cases(junit)
    n_metrics = len(load_baseline(baseline).spec.metrics)
    assert len(cases) == n_metrics + 1  # and the run's outcome
    assert not any(case.find("failure") is not None for case in cases.values())
    assert "everything holds" in markdown.read_text()
    (out_dir,) = tmp_path.glob("check-*")
    data = json.loads((out_dir / "check.json").read_text())
    assert data["exit_code"] == 0
    assert (out_dir / "runs" / "wipe_circle" / "summary.json").is_file()


@pytest.mark.slow
def test_a_perturbed_value_fails_and_update_writes_it_back(tmp_path: Path) -> None:
    path = copy_baseline("wipe_circle", tmp_path)
    original = path.read_text()
    stored = load_baseline(path).spec.metrics["phases.wipe.force.error_rms"].value
    assert stored is not None
    perturbed = original.replace(f"{{value: {stored}, rel: 0.01}}", "{value: 0.2, rel: 0.01}")
    assert perturbed != original
    path.write_text(perturbed)
    junit = tmp_path / "check.xml"
    proc = forcectl(
        "check", str(path), "--results", str(tmp_path / "r1"), "--junit", str(junit), "-q",
        timeout=300,
    )  # fmt: skip
    assert proc.returncode == 1, proc.stdout + proc.stderr
    table = [line for line in proc.stdout.splitlines() if "│" in line]
    (row,) = [line for line in table if "phases.wipe.force.error_rms" in line]
    assert "0.2" in row and FAIL in row
    assert sum(FAIL in line for line in table) == 1
    cases = junit_cases(junit)
    failure = cases["phases.wipe.force.error_rms"].find("failure")
    assert failure is not None
    message = failure.get("message", "")
    assert "stored 0.2" in message and f"now {stored:.4g}" in message, message
    assert [name for name, c in cases.items() if c.find("failure") is not None] == [
        "phases.wipe.force.error_rms"
    ]

    proc = forcectl("check", str(path), "--update", "--results", str(tmp_path / "r2"), "-q")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert f"updated: {path}" in proc.stdout
    # the value is back as the shipped file has it; comments and tolerances untouched
    assert path.read_text() == original


def tiny_task(where: Path) -> Path:
    """A task of one joint move (1.6 s simulated): enough for a run with a summary."""
    task = where / "home.yaml"
    task.write_text(
        f"robot: {ROBOTS / 'baxter.yaml'}\ntask_arm: left\n"
        "scene: {surface: {held_by: right, stiffness: 1000}}\n"
        "phases:\n  - name: home\n    joint_move:\n"
        "      left:  [0.012, 0.1923, -1.0409, 1.0827, -0.2463, 1.3036, 0.6746]\n"
        "      right: [0.5724, -0.4235, 1.206, 1.7253, -1.6928, 1.1226, -0.002]\n"
    )
    return task


def assert_one_line(proc: subprocess.CompletedProcess[str], *tokens: str) -> None:
    assert proc.returncode == 2, (proc.stdout, proc.stderr)
    err = proc.stderr
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err
    for token in tokens:
        assert token in err, err


@pytest.mark.slow
def test_an_unknown_metric_is_one_line_naming_the_nearest(tmp_path: Path) -> None:
    """Only the run can tell that a metric is missing: the line names it and its line."""
    task = tiny_task(tmp_path)
    path = tmp_path / "b.yaml"
    path.write_text(f"task: {task}\nmetrics:\n  phases.home.duraton: {{max: 5}}\n")
    proc = forcectl("check", str(path), "--results", str(tmp_path / "r"), "-q")
    assert_one_line(proc, f"{path}:3:", "phases.home.duraton", "did you mean phases.home.duration")


@pytest.mark.parametrize(
    ("body", "tokens"),
    [
        ("task: nowhere.yaml\nmetrics:\n  contact_peak: {max: 5}\n", (":1: task", "not found")),
        ("task: x.yaml\nmetrics: {a: [1,\n", ("malformed YAML",)),
        ("task: x.yaml\nmetrics:\n  contact_peak: {max: 5\n", ("malformed YAML",)),
    ],
)
def test_bad_baselines_are_one_line_and_nothing_is_written(
    tmp_path: Path, body: str, tokens: tuple[str, ...]
) -> None:
    path = tmp_path / "b.yaml"
    path.write_text(body)
    proc = forcectl("check", str(path), "--results", str(tmp_path / "r"))
    assert_one_line(proc, str(path), *tokens)
    assert not (tmp_path / "r").exists()


def test_a_stored_value_missing_asks_for_update(tmp_path: Path) -> None:
    path = tmp_path / "b.yaml"
    path.write_text(f"task: {tiny_task(tmp_path)}\nmetrics:\n  phases.home.duration: {{abs: 1}}\n")
    proc = forcectl("check", str(path), "--results", str(tmp_path / "r"))
    assert_one_line(proc, f"{path}:3:", "--update")
    assert not (tmp_path / "r").exists()


def test_no_baselines_and_bad_outputs_are_one_line(tmp_path: Path) -> None:
    proc = forcectl("check", str(tmp_path), "--results", str(tmp_path / "r"))
    assert_one_line(proc, "no baseline files")
    nowhere = tmp_path / "no" / "check.xml"
    proc = forcectl("check", str(BASELINES / "wipe_circle.yaml"), "--junit", str(nowhere))
    assert_one_line(proc, "does not exist")


def report(status: str, metrics: dict | None, out_dir: Path) -> RunReport:
    return RunReport("b", status, 0 if status == "completed" else 3, "why", metrics, out_dir, 1.0)


def test_a_run_that_did_not_complete_fails_every_row(tmp_path: Path) -> None:
    """A crashed or faulted run is a regression (exit 1), not bad input, even when its
    summary lacks the metrics."""
    path = tmp_path / "b.yaml"
    path.write_text(
        f"task: {TASKS / 'wipe_circle.yaml'}\nmetrics:\n"
        "  phases.wipe.force.peak: {max: 5}\n  contact_peak: {max: 5}\n"
    )
    baseline = load_baseline(path)
    for status, metrics in [("crashed", None), ("failed", {"contact_peak": 1.0, "phases": {}})]:
        rows, _ = check_baseline(baseline, report(status, metrics, tmp_path), metrics)
        assert rows[0].metric == OUTCOME and rows[0].failed
        assert rows[1].failed and "why" in rows[1].message  # phases.wipe.force.peak: missing
    metrics = {"contact_peak": None, "phases": {"wipe": {"force": {"peak": 2.0}}}}
    rows, _ = check_baseline(baseline, report("completed", metrics, tmp_path), metrics)
    assert [r.verdict for r in rows] == ["pass", "pass", FAIL]  # a NaN is never a pass
    assert "NaN" in rows[2].message
