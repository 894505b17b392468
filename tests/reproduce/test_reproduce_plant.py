"""``forcectl reproduce --plant``: the findings judged on the plant named. A finding whose
studies need what the MuJoCo plant does not do yet (waviness, an orientation error) is
not run and not judged, saying why, and does not make the
reproduction exit 3; the report names the plant and has a verdict for every finding."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.reproduce.findings import FINDINGS
from forcectl.reproduce.workflow import Refusal, beyond, select, study_plan, study_points
from forcectl.run.session import open_run
from tests.clirun import forcectl

BY_NAME = {f.name: f for f in FINDINGS}


def refusal(finding: str, plant: str) -> Refusal | None:
    """Why ``plant`` cannot run the finding's studies (None: it runs them all)."""
    plans = [study_plan(s, True, plant) for s in BY_NAME[finding].studies]
    return next((w for w in (beyond(p, study_points(p)) for p in plans) if w), None)


@pytest.mark.parametrize(
    ("finding", "field", "needs"),
    [
        ("soth1", "scene.waviness", "waviness"),
        ("soth2", "scene.waviness", "waviness"),
        ("stiffness", "scene.waviness", "waviness"),
        ("speed", "scene.waviness", "waviness"),
        ("tilt", "scene.orientation_error", "orientation_error"),
    ],
)
def test_what_the_mujoco_plant_does_not_do_yet(finding: str, field: str, needs: str) -> None:
    why = refusal(finding, "mujoco")
    assert why is not None
    assert why.why == f"{needs} is not built on the MuJoCo plant yet"
    assert why.message.startswith(f"{field}: ")
    assert why.point.startswith(f"{BY_NAME[finding].studies[0].name}/")  # the point refused
    assert str(why).startswith(f"{why.point} on the mujoco plant: {field}: ")
    assert refusal(finding, "kinematic") is None


@pytest.mark.parametrize("finding", ["estimate", "sensorless"])
def test_what_runs_on_mujoco(finding: str) -> None:
    """The estimate's flat surface, and the observer (the engine's motor torques)."""
    assert refusal(finding, "mujoco") is None


def reproduce(tmp_path: Path, *args: str) -> tuple[int, str, dict, str]:
    proc = forcectl(
        "reproduce", "--quick", "--check", "--quiet", "--results", str(tmp_path), *args,
        timeout=600,
    )  # fmt: skip
    (out_dir,) = tmp_path.glob("reproduction-*")
    data = json.loads((out_dir / "reproduction.json").read_text())
    return proc.returncode, proc.stdout + proc.stderr, data, (out_dir / "report.md").read_text()


def test_not_judged_on_the_plant_is_not_exit_3(tmp_path: Path) -> None:
    """soth1 and tilt are beyond MuJoCo (nothing runs), stability is analytical: exit 0
    with --check, a verdict and its reason for each, the plant named."""
    code, out, data, report = reproduce(
        tmp_path, "--plant", "mujoco", "--only", "soth1,stability,tilt"
    )
    assert code == 0, out
    assert data["plant"] == "mujoco"
    assert data["plants"] == []  # no study ran
    assert "plant: **none run** (`--plant mujoco`)" in report
    verdicts = {f["name"]: f for f in data["findings"]}
    assert verdicts["stability"]["verdict"] == "holds"
    for name, needs in (("soth1", "waviness"), ("tilt", "orientation_error")):
        assert (
            verdicts[name]["verdict"] == f"not judged: {needs} is not built on the MuJoCo plant yet"
        )
        assert verdicts[name]["beyond_plant"] is True
        assert needs in verdicts[name]["problem"]
        assert f"{name}: " in out and needs in out  # the terminal's note under the table
        assert f"Not judged: {verdicts[name]['problem']}" in report
    (out_dir,) = tmp_path.glob("reproduction-*")
    assert not any((out_dir / d).exists() for d in ("soth1", "tilt_circle", "tilt_segment"))


def test_an_unknown_plant_is_one_line_exit_2(tmp_path: Path) -> None:
    proc = forcectl("reproduce", "--plant", "physx", "--only", "stability", "--results",
                    str(tmp_path), "-q")  # fmt: skip
    assert proc.returncode == 2
    assert proc.stderr.strip().splitlines() == [
        "error: --plant physx: a plant is one of kinematic, mujoco"
    ]
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_the_estimate_holds_on_mujoco(tmp_path: Path) -> None:
    """The δ1 and K orderings (Fig. 5.13–5.16) on physics: six quarter circles."""
    code, out, data, report = reproduce(tmp_path, "--plant", "mujoco", "--only", "estimate")
    assert code == 0, out
    assert data["plants"] == ["mujoco"]
    assert "plant: **mujoco** (`--plant mujoco`)" in report
    (estimate,) = data["findings"]
    assert estimate["verdict"] == "holds", estimate["checks"]
    (out_dir,) = tmp_path.glob("reproduction-*")
    sweep = json.loads((out_dir / "estimate" / "sweep.json").read_text())
    assert sweep["plant"] == "mujoco"
    for point in sweep["points"]:
        assert open_run(out_dir / "estimate" / point["run_dir"]).overrides[-1] == "plant=mujoco"


def test_select_is_unchanged_by_the_plant() -> None:
    assert [f.name for f in select(["estimate"])] == ["estimate"]
