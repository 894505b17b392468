"""``forcectl run`` as CI and schedulers use it: SIGTERM finalises the run, and output that
is not a terminal keeps whole table cells and the units in the headers."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest

from tests.clirun import FORCECTL, forcectl
from tests.locations import TASKS


@pytest.mark.slow
def test_sigterm_finalises_the_run_and_exits_143(tmp_path: Path) -> None:
    env = {**os.environ, "NO_COLOR": "1"}
    proc = subprocess.Popen(
        [
            str(FORCECTL),
            "run",
            str(TASKS / "wipe_circle.yaml"),
            "--results",
            str(tmp_path),
            "-q",
            "--set",
            "phases.wipe.path.circle.turns=3",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=env,
    )
    deadline = time.monotonic() + 60
    while not list(tmp_path.glob("*/log.mcap")) and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.5)  # well inside the run (three turns: 10 s and more of wall time)
    proc.send_signal(signal.SIGTERM)
    out, _ = proc.communicate(timeout=60)
    assert proc.returncode == 143
    (run_dir,) = tmp_path.iterdir()
    summary = json.loads((run_dir / "summary.json").read_text())
    assert summary["outcome"]["status"] == "terminated"
    assert any(e["kind"] == "terminated" for e in summary["events"])
    assert "did not complete" in (run_dir / "report.md").read_text()
    assert "terminated" in out


def test_piped_tables_are_not_cut(tmp_path: Path) -> None:
    """Piped (as in a CI log), the phase table keeps every name, number and unit whole."""
    result = forcectl(
        "run",
        str(TASKS / "wipe_circle.yaml"),
        "--set",
        "phases.wipe.path.circle.turns=0.01",
        "--results",
        str(tmp_path),
        "-q",
        timeout=120,
    )
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for header in ("time [s]", "f ref (bounds) [N]", "path err [mm]"):
        assert header in out
    assert "approach" in out and "…" not in out
