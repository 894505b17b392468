"""Every bad task file in tests/corpus/ fails with one clear line, exit code 2, no results.

Each ``tests/corpus/bad_*.yaml`` is ``valid_minimal.yaml`` with one defect. Its first line
says which defect, and what the error must point at::

    # defect: <what is wrong> [| file: <where the error is>] | line: <N> | expect: a, b

``file`` (relative to tests/corpus/) is given when the error is in the robot file the task
names rather than in the task file itself; ``line`` is the line of the offending field
(checked by hand); every ``expect`` token must appear in the message (field names, values).

These tests drive the CLI in-process (``typer.testing.CliRunner``); tests/cli/
test_cli_subprocess.py runs a few of the same files through the installed ``forcectl``.
"""

from __future__ import annotations

import difflib
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import pytest
from typer.testing import CliRunner

from forcectl.cli import app
from tests.locations import CORPUS, ROBOTS

VALID = CORPUS / "valid_minimal.yaml"


@dataclass(frozen=True)
class Case:
    path: Path
    defect: str
    line: int
    expect: tuple[str, ...]
    error_file: Path
    """The file the message must name (the task file, or the robot file it names)."""

    @property
    def name(self) -> str:
        return self.path.stem


def parse_header(path: Path) -> Case:
    first = path.read_text(encoding="utf-8").splitlines()[0]
    assert first.startswith("# defect: "), f"{path.name}: first line must be '# defect: ...'"
    parts = [p.strip() for p in first[2:].split(" | ")]
    fields = dict(p.split(": ", 1) for p in parts)
    assert set(fields) <= {"defect", "file", "line", "expect"}, f"{path.name}: {first}"
    expect = tuple(t.strip() for t in fields.get("expect", "").split(", ") if t.strip())
    error_file = (CORPUS / fields["file"]).resolve() if "file" in fields else path
    return Case(path, fields["defect"], int(fields["line"]), expect, error_file)


CASES = [parse_header(p) for p in sorted(CORPUS.glob("bad_*.yaml"))]


runner = CliRunner()


def invoke(*args: str):
    return runner.invoke(app, list(args))


def assert_one_clear_line(result, case: Case) -> str:
    """Exit 2, nothing on stdout, one line on stderr naming file, line and field."""
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert isinstance(result.exception, SystemExit), repr(result.exception)
    assert result.stdout == ""
    err = result.stderr
    assert "Traceback" not in err
    lines = err.splitlines()
    assert len(lines) == 1, err
    (message,) = lines
    assert message.startswith("error: ")
    assert f"{case.error_file}:{case.line}:" in message, message
    for token in case.expect:
        assert token in message, (token, message)
    return message


# --- the corpus itself ------------------------------------------------------------------


def test_the_valid_task_validates():
    result = invoke("validate", str(VALID))
    assert result.exit_code == 0, result.stderr
    assert "ok (2 phases: home, wipe)" in result.stdout


def test_the_corpus_covers_every_case():
    required = {
        "bad_yaml_indentation",
        "bad_yaml_unclosed_bracket",
        "bad_unknown_top_key",
        "bad_unknown_constraint_key",
        "bad_type_stiffness",
        "bad_units_stiffness",
        "bad_robot_missing",
        "bad_robot_urdf_missing",
        "bad_constraint_type",
        "bad_force_bounds_order",
        "bad_negative_stiffness",
        "bad_negative_delta1",
        "bad_delta1_equals_ts",
        "bad_joint_outside_limits",
        "bad_joint_count",
        "bad_unknown_arm",
        "bad_empty",
    }
    assert required <= {c.name for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_each_file_is_the_valid_task_with_one_defect(case: Case):
    """Headers parse, the line exists, and the file differs from valid_minimal.yaml a little."""
    target = case.error_file.read_text(encoding="utf-8").splitlines()
    assert 1 <= case.line <= len(target)
    assert case.expect or case.name.startswith("bad_yaml")
    if case.name == "bad_empty":
        return
    ours = case.path.read_text(encoding="utf-8").splitlines()[1:]
    base = VALID.read_text(encoding="utf-8").splitlines()[1:]
    changed = [d for d in difflib.ndiff(base, ours) if d.startswith(("+ ", "- "))]
    assert 1 <= len(changed) <= 6, changed


# --- validate and run -------------------------------------------------------------------


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_validate_rejects_with_one_line(case: Case):
    assert_one_clear_line(invoke("validate", str(case.path)), case)


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_run_rejects_and_leaves_no_results_folder(case: Case, tmp_path: Path):
    if invoke("validate", str(case.path)).exit_code == 0:
        pytest.fail("validate accepts this file; not running it (a run takes ~20 s)")
    results = tmp_path / "results"
    result = invoke("run", str(case.path), "--results", str(results), "--quiet")
    assert_one_clear_line(result, case)
    assert not results.exists() or not any(results.iterdir())


def test_run_and_validate_print_the_same_message():
    case = next(c for c in CASES if c.name == "bad_delta1_equals_ts")
    a = invoke("validate", str(case.path))
    b = invoke("run", str(case.path), "--results", "/nonexistent/never-created", "-q")
    assert a.stderr == b.stderr
    assert not Path("/nonexistent/never-created").exists()


def test_messages_use_the_path_as_given(monkeypatch: pytest.MonkeyPatch):
    monkeypatch.chdir(CORPUS)
    result = invoke("validate", "bad_negative_delta1.yaml")
    assert result.exit_code == 2
    assert result.stderr.startswith("error: bad_negative_delta1.yaml:22: ")


# --- unreadable and odd files (made in tmp_path) -----------------------------------------


def _task_naming_robot(tmp_path: Path, robot: Path) -> Path:
    text = VALID.read_text(encoding="utf-8").replace(
        "robot: ../../robots/baxter.yaml", f"robot: {robot}"
    )
    task = tmp_path / "task.yaml"
    task.write_text(text, encoding="utf-8")
    return task


def _reject(task: Path, tmp_path: Path) -> str:
    """validate and run both fail with one line and exit 2; run leaves no results."""
    messages = []
    for args in (("validate",), ("run", "--results", str(tmp_path / "results"), "-q")):
        result = invoke(args[0], str(task), *args[1:])
        assert result.exit_code == 2, (result.exit_code, result.stderr, result.exception)
        assert isinstance(result.exception, SystemExit), repr(result.exception)
        assert "Traceback" not in result.stderr
        assert len(result.stderr.splitlines()) == 1, result.stderr
        messages.append(result.stderr.strip())
    assert not (tmp_path / "results").exists()
    assert messages[0] == messages[1]
    return messages[0]


def test_unreadable_robot_file_chmod_000(tmp_path: Path):
    robot = tmp_path / "robot.yaml"
    shutil.copy(ROBOTS / "baxter.yaml", robot)
    robot.chmod(0)
    try:
        if os.access(robot, os.R_OK):
            pytest.skip("running as root: chmod 000 does not stop this process reading")
        message = _reject(_task_naming_robot(tmp_path, robot), tmp_path)
        assert str(robot) in message
        assert "cannot read" in message
    finally:
        robot.chmod(0o644)


def test_robot_file_that_is_a_directory(tmp_path: Path):
    robot = tmp_path / "robot.yaml"
    robot.mkdir()
    task = _task_naming_robot(tmp_path, robot)
    message = _reject(task, tmp_path)
    assert message.startswith(f"error: {task}:2: robot: ")
    assert str(robot) in message


def test_robot_file_that_is_not_text(tmp_path: Path):
    robot = tmp_path / "robot.yaml"
    robot.write_bytes(b"\xff\xfe\x00\x01 not yaml")
    message = _reject(_task_naming_robot(tmp_path, robot), tmp_path)
    assert str(robot) in message
    assert "UTF-8" in message


def test_unreadable_task_file_chmod_000(tmp_path: Path):
    task = tmp_path / "task.yaml"
    shutil.copy(VALID, task)
    task.chmod(0)
    try:
        if os.access(task, os.R_OK):
            pytest.skip("running as root: chmod 000 does not stop this process reading")
        assert f"{task}: cannot read" in _reject(task, tmp_path)
    finally:
        task.chmod(0o644)


def test_task_file_that_is_a_directory(tmp_path: Path):
    task = tmp_path / "task.yaml"
    task.mkdir()
    assert f"{task}: cannot read" in _reject(task, tmp_path)


def test_missing_task_file(tmp_path: Path):
    task = tmp_path / "nope.yaml"
    assert f"{task}: file not found" in _reject(task, tmp_path)


@pytest.mark.parametrize(
    "text", ["", "\n\n   \n", "# only a comment\n"], ids=["0-bytes", "blank", "comment"]
)
def test_empty_task_file(tmp_path: Path, text: str):
    task = tmp_path / "task.yaml"
    task.write_text(text, encoding="utf-8")
    assert f"{task}:1: " in _reject(task, tmp_path)


@pytest.mark.parametrize(
    "text", ["- 1\n- 2\n", "just a string\n", "42\n"], ids=["list", "str", "int"]
)
def test_task_file_that_is_not_a_mapping(tmp_path: Path, text: str):
    task = tmp_path / "task.yaml"
    task.write_text(text, encoding="utf-8")
    assert f"{task}:1: " in _reject(task, tmp_path)


def test_bad_override_is_one_line(tmp_path: Path):
    for assignment, token in [
        ("cycle_time", "expected dotted.key=value"),
        ("phases.nosuchphase.timeout=3", "nosuchphase"),
        ("cycle_time.x=1", "not a mapping"),
        ("cycle_time=fast", "cycle_time"),
    ]:
        result = invoke("validate", str(VALID), "--set", assignment)
        assert result.exit_code == 2, assignment
        assert len(result.stderr.splitlines()) == 1, result.stderr
        assert token in result.stderr, (assignment, result.stderr)


def test_unknown_solver_on_run_leaves_no_results(tmp_path: Path):
    results = tmp_path / "results"
    result = invoke("run", str(VALID), "--results", str(results), "--solver", "nosuch", "-q")
    assert result.exit_code == 2, (result.stderr, result.exception)
    assert len(result.stderr.splitlines()) == 1, result.stderr
    assert "nosuch" in result.stderr
    assert not results.exists()
