"""``forcectl run`` with no task: the default, ``tasks/wipe_circle.yaml``, is found here or
in the checkout forcectl was installed from, and where there is none the error says what
to pass, on one line."""

from __future__ import annotations

from pathlib import Path

import pytest
from typer.testing import CliRunner

from forcectl import api
from forcectl.cli import app
from tests.clirun import forcectl
from tests.locations import TASKS


@pytest.mark.slow
def test_outside_the_checkout_it_runs_the_checkouts_default(tmp_path: Path) -> None:
    results = tmp_path / "results"
    proc = forcectl(
        "run",
        "--set",
        "phases.wipe.path.circle.turns=0.02",
        "--results",
        str(results),
        "-q",
        cwd=tmp_path,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    default = TASKS / "wipe_circle.yaml"
    assert proc.stderr.splitlines()[0] == f"no task given: running the default, {default}"
    (run_dir,) = results.iterdir()
    assert run_dir.name.startswith("wipe_circle-") and (run_dir / "summary.json").is_file()


def test_without_a_checkout_it_says_what_to_pass(tmp_path: Path, monkeypatch) -> None:
    """A wheel installed without the repository: no task file anywhere."""
    monkeypatch.setattr(api, "shipped_task", lambda name: tmp_path / "tasks" / f"{name}.yaml")
    result = CliRunner().invoke(app, ["run", "--results", str(tmp_path / "results")])
    assert result.exit_code == 2
    assert result.stdout == ""
    (line,) = result.stderr.splitlines()
    assert line.startswith("error: no task given, and no tasks/wipe_circle.yaml here")
    assert "forcectl run TASK.yaml" in line
    assert not (tmp_path / "results").exists()
