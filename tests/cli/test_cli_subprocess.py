"""A few corpus files through the installed ``forcectl`` script, as a user runs it.

Closer to a user than CliRunner: real exit codes, and the process's stderr file descriptor,
which also catches what C/C++ libraries (urdfdom, pinocchio) print behind Python's back.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.clirun import forcectl
from tests.locations import CORPUS, TASKS

# (file, where the error is, line, tokens): the same expectations as the file's header
CASES = [
    ("bad_yaml_indentation.yaml", None, 10, ("malformed YAML",)),
    ("bad_unknown_constraint_key.yaml", None, 25, ("force.gain", "unknown key")),
    ("bad_units_stiffness.yaml", None, 10, ("scene.surface.stiffness", "1000 N/m")),
    ("bad_delta1_equals_ts.yaml", None, 22, ("force.delta1", "4.28")),
    ("bad_joint_outside_limits.yaml", None, 15, ("joint_move.left[3]", "left_e1")),
    ("bad_robot_missing.yaml", None, 2, ("robot", "not found")),
    ("bad_robot_urdf_missing.yaml", "robots/urdf_missing.yaml", 5, ("urdf.path",)),
    ("bad_robot_urdf_unparseable.yaml", "robots/urdf_unparseable.yaml", 5, ("urdf.path",)),
]


@pytest.mark.parametrize(("name", "error_file", "line", "tokens"), CASES)
def test_run_fails_with_one_line_and_no_results(
    name: str, error_file: str | None, line: int, tokens: tuple[str, ...], tmp_path: Path
):
    task = CORPUS / name
    where = (CORPUS / error_file).resolve() if error_file else task
    results = tmp_path / "results"
    proc = forcectl("run", str(task), "--results", str(results))
    assert proc.returncode == 2, proc.stderr
    assert proc.stdout == ""
    assert "Traceback" not in proc.stderr
    assert len(proc.stderr.splitlines()) == 1, proc.stderr
    assert f"{where}:{line}:" in proc.stderr
    for token in tokens:
        assert token in proc.stderr
    assert not results.exists() or not any(results.iterdir())


def test_validate_with_a_relative_path_names_it_as_given():
    proc = forcectl("validate", "bad_negative_stiffness.yaml", cwd=CORPUS)
    assert proc.returncode == 2
    assert proc.stderr.startswith(
        "error: bad_negative_stiffness.yaml:10: scene.surface.stiffness: "
    )
    assert len(proc.stderr.splitlines()) == 1


def test_validate_accepts_the_valid_corpus_task():
    proc = forcectl("validate", str(CORPUS / "valid_minimal.yaml"))
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip().endswith("ok (2 phases: home, wipe)")
    assert proc.stderr == ""


def test_validate_warns_of_a_path_out_of_reach_with_its_line():
    task = TASKS / "wipe_circle.yaml"
    proc = forcectl("validate", str(task), "--set", "phases.wipe.path.circle.radius=0.12")
    assert proc.returncode == 0, proc.stderr
    (warning,) = proc.stderr.splitlines()
    line = next(i for i, text in enumerate(task.read_text().splitlines(), 1) if "circle:" in text)
    assert warning.startswith(f"warning: {task}:{line}: phase 'wipe': the path leaves")


def test_run_of_a_task_that_is_a_directory_is_one_line(tmp_path: Path):
    (tmp_path / "task.yaml").mkdir()
    proc = forcectl("run", str(tmp_path / "task.yaml"), "--results", str(tmp_path / "r"))
    assert proc.returncode == 2
    assert len(proc.stderr.splitlines()) == 1
    assert "cannot read" in proc.stderr
    assert not (tmp_path / "r").exists()
