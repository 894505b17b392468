"""``forcectl run --record-problems``, ``compare solvers`` and ``bench`` as a user runs them."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.recording.reader import read_log
from tests.clirun import forcectl

TASK = Path(__file__).resolve().parents[2] / "tasks" / "wipe_circle.yaml"
SHORT = "phases.wipe.path.circle.turns=0.02"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> Path:
    results = tmp_path_factory.mktemp("recorded")
    proc = forcectl(
        "run",
        str(TASK),
        "--set",
        SHORT,
        "--results",
        str(results),
        "-q",
        "--record-problems",
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    (run_dir,) = results.iterdir()
    return run_dir


@pytest.mark.slow
def test_record_problems_logs_one_problem_per_solver_cycle(recorded: Path):
    log = read_log(recorded / "log.mcap")
    problems = log.problems()
    assert len(problems) == len(log.column("/solver", "t"))
    assert [t for t, _, _ in problems] == list(log.column("/solver", "t"))
    names = {ph: [lv.name for lv in p.levels] for _, ph, p in problems}
    # the stack of every phase, as the solver saw it: same level names as /solver reports
    solver_levels = {m["phase"]: m["levels"] for m in log.messages["/solver"]}
    assert names == solver_levels


@pytest.mark.slow
def test_open_loop_compare_replays_every_nth_problem(recorded: Path, tmp_path: Path):
    proc = forcectl(
        "compare",
        "solvers",
        str(recorded),
        "--backends",
        "hqp-proxsuite,hqp-daqp",
        "--stride",
        "7",
        "--results",
        str(tmp_path),
        "-q",
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "hqp-daqp" in proc.stdout and "same as ref." in proc.stdout
    (out,) = tmp_path.glob("compare-*")
    summary = json.loads((out / "compare.json").read_text())
    n = len(read_log(recorded / "log.mcap").problems())
    assert summary["kind"] == "open_loop"
    assert summary["problems"] == len(range(0, n, 7))
    ref = summary["backends"]["hqp-proxsuite"]
    assert ref["agree"] == ref["compared"] == summary["problems"]
    assert set(summary["backends"]) == {"hqp-proxsuite", "hqp-daqp"}
    for name in ("report.md", "solve_time.png", "agreement.png"):
        assert (out / name).stat().st_size > 0


@pytest.mark.slow
def test_closed_loop_compare_runs_the_task_once_per_backend(tmp_path: Path):
    proc = forcectl(
        "compare",
        "solvers",
        str(TASK),
        "--set",
        SHORT,
        "--backends",
        "hqp-daqp,hqp-proxsuite",
        "--results",
        str(tmp_path),
        "-q",
        timeout=600,
    )
    assert proc.returncode == 0, proc.stderr
    (out,) = tmp_path.glob("compare-*")
    summary = json.loads((out / "compare.json").read_text())
    assert summary["kind"] == "closed_loop"
    assert list(summary["backends"]) == ["hqp-daqp", "hqp-proxsuite"]  # as asked
    for b in summary["backends"].values():
        assert b["outcome"] == "completed"
        assert Path(b["run_dir"], "log.mcap").is_file()
        # both are strict: the force reference of the wipe phase is held
        assert b["phases"]["wipe"]["force_steady_mean_abs_error"] < 0.03
    for name in ("force.png", "path_error.png", "cycle_time.png", "report.md"):
        assert (out / name).stat().st_size > 0


@pytest.mark.slow
def test_compare_on_a_run_without_problems_says_how_to_record_them(tmp_path: Path):
    results = tmp_path / "plain"
    assert (
        forcectl(
            "run", str(TASK), "--set", SHORT, "--results", str(results), "-q", timeout=300
        ).returncode
        == 0
    )
    (run_dir,) = results.iterdir()
    proc = forcectl("compare", "solvers", str(run_dir), "--results", str(tmp_path / "out"))
    assert proc.returncode == 2
    assert "--record-problems" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    ("args", "token"),
    [
        (["no/such/run"], "no such run folder"),
        ([str(TASK), "--backends", "hqp-nope"], "known:"),
        ([str(TASK), "--stride", "2"], "--stride applies to a recorded run"),
    ],
)
def test_compare_bad_input_is_one_line_exit_2(args: list[str], token: str, tmp_path: Path):
    proc = forcectl("compare", "solvers", *args, "--results", str(tmp_path / "out"))
    assert proc.returncode == 2
    assert token in proc.stderr and len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_bench_scaling_prints_figures_and_writes_plots(tmp_path: Path):
    proc = forcectl(
        "bench",
        "--scaling-only",
        "--repeats",
        "1",
        "--backends",
        "hqp-daqp,nullspace",
        "--results",
        str(tmp_path),
        "-q",
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "┃ levels " in proc.stdout and "┃ variables " in proc.stdout  # one table each
    (out,) = tmp_path.glob("bench-*")
    data = json.loads((out / "bench.json").read_text())
    assert data["scaling_levels"]["values"] == list(range(1, 11))
    assert data["scaling_variables"]["values"] == [8, 15, 29]
    assert len(data["scaling_levels"]["median_us"]["hqp-daqp"]) == 10
    assert (out / "scaling_levels.png").stat().st_size > 0


def test_bench_refuses_task_files_with_scaling_only(tmp_path: Path):
    proc = forcectl("bench", str(TASK), "--scaling-only", "--results", str(tmp_path / "out"))
    assert proc.returncode == 2 and "--scaling-only" in proc.stderr
    assert not (tmp_path / "out").exists()


def test_unavailable_backends_are_named_with_their_install_hint(monkeypatch):
    from forcectl.compare.solvers import unavailable_notes
    from forcectl.solvers import registry

    ghost = registry.BackendInfo(
        name="ghost",
        module="forcectl.solvers.ghost",
        cls="Ghost",
        packages=("no_such_pkg_x",),
        install="pip install g",
        strict=False,
        color="tab:gray",
        semantics="",
        agreement_tol=1e-6,
    )
    monkeypatch.setitem(registry._BACKENDS, "ghost", ghost)
    (note,) = [n for n in unavailable_notes(None) if "ghost" in n]
    assert "no_such_pkg_x" in note and "pip install g" in note
    assert unavailable_notes(["hqp-proxsuite"]) == []  # only when every backend was asked for
