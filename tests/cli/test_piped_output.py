"""Every command with its output piped (not a terminal), as CI logs and scripts see it:
no table cell cut short (rich marks a cut with "…"), and nothing printed by a third-party
library (solver banners, Python warnings, tracebacks)."""

from __future__ import annotations

import pytest

from tests.clirun import forcectl
from tests.locations import ROOT, TASKS

THIRD_PARTY = (
    "Polishing",
    "OSQP v",
    "ProxSuite",
    "DAQP",
    "Warning:",
    "UserWarning",
    "DeprecationWarning",
    "warnings.warn",
    "Traceback",
)
SHORT = ["--set", "phases.wipe.path.circle.turns=0.02"]


def assert_clean(proc, code: int = 0) -> None:
    assert proc.returncode == code, proc.stderr
    for stream in (proc.stdout, proc.stderr):
        assert "…" not in stream, stream
        for marker in THIRD_PARTY:
            assert marker not in stream, f"{marker!r} printed:\n{stream}"


@pytest.mark.parametrize(
    "args",
    [
        ["--version"],
        ["--help"],
        ["validate", str(TASKS / "wipe_circle.yaml")],
        ["schema"],
        ["schema", "--sweep"],
    ],
    ids=lambda a: " ".join(a[:2]),
)
def test_quick_commands(args: list[str]) -> None:
    assert_clean(forcectl(*args))


def test_analyze(tmp_path) -> None:
    assert_clean(
        forcectl("analyze", "stability", "--g", "25", "--r", "1", "--results", str(tmp_path))
    )


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    results = tmp_path_factory.mktemp("runs")
    proc = forcectl(
        "run",
        str(TASKS / "wipe_circle.yaml"),
        *SHORT,
        "--record-problems",
        "--results",
        str(results),
        timeout=120,
    )
    assert_clean(proc)
    (run_dir,) = results.iterdir()
    return proc, run_dir


@pytest.mark.slow
def test_run_and_report(recorded) -> None:
    proc, run_dir = recorded
    assert "approach" in proc.stdout and "path err [mm]" in proc.stdout
    assert_clean(forcectl("report", str(run_dir)))


@pytest.mark.slow
def test_compare_open_loop(recorded, tmp_path) -> None:
    _, run_dir = recorded
    proc = forcectl(
        "compare",
        "solvers",
        str(run_dir),
        "--stride",
        "40",
        "--results",
        str(tmp_path),
        timeout=300,
    )
    assert_clean(proc)
    assert "cascade-osqp" in proc.stdout


@pytest.mark.slow
def test_sweep_and_check(tmp_path) -> None:
    proc = forcectl(
        "sweep",
        str(TASKS / "wipe_circle.yaml"),
        *SHORT,
        "--grid",
        "phases.wipe.force.delta1=0.03,0.3",
        "--results",
        str(tmp_path / "s"),
        timeout=300,
    )
    assert_clean(proc)
    proc = forcectl(
        "check",
        str(ROOT / "results" / "baselines" / "wipe_circle.yaml"),
        "--results",
        str(tmp_path / "c"),
        timeout=300,
    )
    assert_clean(proc)
