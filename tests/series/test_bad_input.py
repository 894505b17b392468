"""Bad input to ``forcectl sweep`` is one line on stderr, exit 2, and nothing written; the
checks all come before the first run (and before Ray is asked for anything)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from forcectl.cli import app
from forcectl.series import ray_cluster
from tests.locations import TASKS
from tests.series.connect_waits import record_connect_waits

WIPE = str(TASKS / "wipe_circle.yaml")
DELTA1 = "phases.wipe.force.delta1"

runner = CliRunner()


def one_error(tmp_path: Path, *args: str) -> str:
    """Run ``forcectl sweep ARGS --results tmp/results``; exit 2, one line, no folder."""
    results = tmp_path / "results"
    result = runner.invoke(app, ["sweep", *args, "--results", str(results), "-q"])
    assert result.exit_code == 2, (result.exit_code, result.stdout, result.stderr)
    assert isinstance(result.exception, SystemExit), repr(result.exception)
    lines = result.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: "), result.stderr
    assert "Traceback" not in result.stderr
    assert not results.exists() or not any(results.iterdir())
    return lines[0]


def sweep_file(tmp_path: Path, text: str) -> Path:
    """A sweep file of ``wipe_circle``: line 1 names the task, ``text`` follows."""
    path = tmp_path / "sweep.yaml"
    path.write_text(f"task: {WIPE}\n" + text)
    return path


def test_an_unknown_key_names_the_nearest(tmp_path: Path) -> None:
    message = one_error(tmp_path, WIPE, "--grid", "phases.wipe.force.delta_1=0.03,0.3")
    assert message == (
        "error: --grid phases.wipe.force.delta_1: no key 'delta_1' in "
        "phases.wipe.force (did you mean 'delta1'?)"
    )


def test_an_unknown_set_key_too(tmp_path: Path) -> None:
    message = one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=0.03", "--set", "scene.wavines=null")
    assert (
        "--set scene.wavines=null: no key 'wavines' in scene (did you mean 'waviness'?)" in message
    )


def test_a_value_of_the_wrong_type_names_the_point_and_the_field(tmp_path: Path) -> None:
    message = one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=0.03,soft")
    assert message.startswith(f"error: --grid {DELTA1}=soft: point 'delta1=soft': ")
    assert "wipe_circle.yaml:" in message and "force.delta1" in message
    assert "(got 'soft')" in message


def test_of_two_axes_the_value_that_breaks_the_point_is_named(tmp_path: Path) -> None:
    message = one_error(
        tmp_path,
        WIPE,
        "--grid",
        "phases.wipe.path.circle.turns=0.1,0.2",
        "--grid",
        f"{DELTA1}=0.03,-1",
    )
    assert message.startswith(f"error: --grid {DELTA1}=-1: point 'turns=0.1,delta1=-1': ")


def test_duplicate_labels(tmp_path: Path) -> None:
    message = one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=0.03,0.03")
    assert "duplicate label 'delta1=0.03' (points 1 and 2)" in message


def test_an_empty_grid(tmp_path: Path) -> None:
    assert one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=") == (
        f"error: --grid {DELTA1}: no values (an empty grid)"
    )


def test_no_grid_at_all(tmp_path: Path) -> None:
    assert "nothing to sweep" in one_error(tmp_path, WIPE)


def test_zip_with_axes_of_different_lengths(tmp_path: Path) -> None:
    message = one_error(
        tmp_path,
        WIPE,
        "--grid",
        f"{DELTA1}=0.03,0.3",
        "--grid",
        "scene.surface.stiffness=1000",
        "--zip",
    )
    assert (
        f"zip: the axes have different lengths ({DELTA1}: 2, scene.surface.stiffness: 1)" in message
    )


def test_an_unreachable_ray_address_fails_within_a_bounded_wait(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The address is tried once, waiting at most ``CONNECT_TIMEOUT``, before Ray is asked
    for anything (Ray's own wait for a head that does not answer is minutes)."""
    waits = record_connect_waits(monkeypatch)
    message = one_error(
        tmp_path, WIPE, "--grid", f"{DELTA1}=0.03", "--executor", "ray", "--address", "127.0.0.1:1"
    )
    assert waits == [ray_cluster.CONNECT_TIMEOUT]
    assert "cannot reach Ray at 127.0.0.1:1" in message
    assert f"(waited at most {ray_cluster.CONNECT_TIMEOUT:g} s)" in message


def test_ray_not_installed_gives_the_install_command(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    message = one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=0.03", "--executor", "ray")
    assert message == "error: Ray is not installed: pip install 'forcectl[ray]'"


def test_an_unwritable_results_folder(tmp_path: Path) -> None:
    blocker = tmp_path / "file"
    blocker.write_text("not a folder")
    result = runner.invoke(
        app,
        ["sweep", WIPE, "--grid", f"{DELTA1}=0.03", "--results", str(blocker / "results"), "-q"],
    )
    assert result.exit_code == 2, result.stderr
    assert result.stderr.startswith(f"error: cannot write the results in {blocker / 'results'}")
    assert len(result.stderr.splitlines()) == 1


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--executor", "dask"], "--executor 'dask': expected one of local, ray"),
        (["--workers", "0"], "--workers must be >= 1, got 0"),
        (["--address", "auto"], "--address applies to --executor ray"),
    ],
)
def test_bad_options(tmp_path: Path, args: list[str], message: str) -> None:
    assert one_error(tmp_path, WIPE, "--grid", f"{DELTA1}=0.03", *args) == f"error: {message}"


def test_a_sweep_file_error_names_file_line_and_field(tmp_path: Path) -> None:
    path = sweep_file(tmp_path, f"axes:\n  - key: {DELTA1}\n    values: [0.03]\n    lables: [a]\n")
    expected = f"error: {path}:5: axes[0].lables: unknown key (did you mean 'labels'?)"
    assert one_error(tmp_path, str(path)) == expected


@pytest.mark.parametrize(
    ("body", "line", "message"),
    [
        (
            f"axes:\n  - key: {DELTA1}\n    values: [0.03, 0.3]\n    labels: [a]\n",
            3,
            "axes[0]: 1 labels for 2 values",
        ),
        (
            f"axes:\n  - key: {DELTA1}\n    values: [0.03, 0.3]\n    labels: [a, a]\n",
            3,
            "axes[0]: duplicate labels: a",
        ),
        (
            f"axes:\n  - key: {DELTA1}\n    values: []\n",
            4,
            "axes[0].values: List should have at least 1 item",
        ),
        (
            f"axes:\n  - key: {DELTA1}\n    values: [0.03]\nfigures: [force_x]\n",
            5,
            "figures[0]: Input should be 'force_time', 'force_s' or 'path_error'",
        ),
        (
            f"axes:\n  - key: {DELTA1.replace('delta1', 'delta_1')}\n    values: [0.03]\n",
            3,
            "axes[0].key: no key 'delta_1' in phases.wipe.force (did you mean 'delta1'?)",
        ),
        (
            f"set:\n  phases.wipe.path.circle.turn: 0.1\naxes:\n  - key: {DELTA1}\n"
            "    values: [0.03]\n",
            3,
            "set.phases.wipe.path.circle.turn: no key 'turn' in phases.wipe.path.circle",
        ),
        (
            f"axes:\n  - key: {DELTA1}\n    values: [0.03, -1]\n    labels: [ok, bad]\n",
            4,
            "axes[0].values[1]: point 'bad': ",
        ),
    ],
)
def test_sweep_file_defects(tmp_path: Path, body: str, line: int, message: str) -> None:
    path = sweep_file(tmp_path, body)
    got = one_error(tmp_path, str(path))
    assert got.startswith(f"error: {path}:{line}: {message}"), got


def test_a_metric_of_a_phase_the_task_lacks(tmp_path: Path) -> None:
    body = f"axes:\n  - key: {DELTA1}\n    values: [0.03]\nmetrics: [phases.wpe.force.error_rms]\n"
    assert one_error(tmp_path, str(sweep_file(tmp_path, body))).endswith(
        "metrics: metric 'phases.wpe.force.error_rms': the task has no phase 'wpe' "
        "(did you mean 'wipe'?)"
    )


def test_a_sweep_file_names_a_missing_task(tmp_path: Path) -> None:
    path = tmp_path / "sweep.yaml"
    path.write_text(f"task: nowhere.yaml\naxes:\n  - key: {DELTA1}\n    values: [0.03]\n")
    assert one_error(tmp_path, str(path)) == (
        f"error: {path}:1: task: task file {tmp_path / 'nowhere.yaml'} not found"
    )


def test_a_sweep_file_takes_no_grid(tmp_path: Path) -> None:
    path = sweep_file(tmp_path, f"axes:\n  - key: {DELTA1}\n    values: [0.03]\n")
    assert "it declares the axes" in one_error(tmp_path, str(path), "--grid", f"{DELTA1}=0.1")


def test_resume_of_a_folder_that_is_no_sweep(tmp_path: Path) -> None:
    message = one_error(tmp_path, "--resume", str(tmp_path))
    assert message == f"error: --resume {tmp_path}: no sweep.json there (not a sweep folder)"
    assert "drop TASK" in one_error(tmp_path, WIPE, "--resume", str(tmp_path))


def test_the_sweep_schema() -> None:
    result = runner.invoke(app, ["schema", "--sweep"])
    assert result.exit_code == 0, result.stderr
    schema = json.loads(result.stdout)
    assert {"task", "axes", "metrics", "figures", "set", "mode"} <= set(schema["properties"])
    assert schema["additionalProperties"] is False
    task_schema = json.loads(runner.invoke(app, ["schema"]).stdout)
    assert "phases" in task_schema["properties"]


SETS = """axes:
  - key: scene.surface.stiffness
    values: [300, 3000]
  - key: gains
    sets:
      - {phases.wipe.force.stiffness: 1000}
      - {phases.wipe.force.stiffness: estimate, phases.wipe.force.delta1: {auto: {bandwidth: 500}}}
    labels: [fixed, estimated]
"""


def test_a_bad_value_in_a_set_names_the_set_s_line_and_the_point(tmp_path: Path) -> None:
    """The set's second override fails (a bandwidth goal above Nyquist; line 8 of the
    file, its line 1 the task): the point and the set's own line, not a traceback."""
    path = sweep_file(tmp_path, SETS)
    message = one_error(tmp_path, str(path))
    assert message.startswith(
        f"error: {path}:8: axes[1].sets[1]: point 'stiffness=300,estimated': "
    ), message
    assert "force.delta1: bandwidth goal 500 Hz is at or above Nyquist" in message


def test_an_unknown_key_in_a_set_is_located_at_the_set(tmp_path: Path) -> None:
    path = sweep_file(tmp_path, SETS.replace("force.stiffness: 1000", "force.stifness: 1000"))
    message = one_error(tmp_path, str(path))
    assert f"{path}:7: axes[1].sets[0]" in message and "did you mean 'stiffness'" in message
