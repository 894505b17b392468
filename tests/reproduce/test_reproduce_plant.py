"""``forcectl reproduce --plant``: the findings judged on the plant named. A finding whose
studies need what the MuJoCo plant does not do (none of the shipped ones: here waviness
and the orientation error are taken out of what it builds, ``ON_MUJOCO``) is not run and
not judged, saying why, and does not make the reproduction exit 3; the report names the
plant and has a verdict for every finding. The shipped findings' own
verdicts on MuJoCo are CI's (``.ci/run``: ``reproduce --plant mujoco --quick --check``);
here a short study of one run stands for a judged finding."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from forcectl.reproduce.evidence import Evidence, Finding, Outcome, Study
from forcectl.reproduce.findings import FINDINGS
from forcectl.reproduce.workflow import Refusal, beyond, select, study_plan, study_points
from forcectl.reproduce.workflow import reproduce as run_findings
from forcectl.run.session import open_run
from forcectl.series.executors import ExecutorChoice
from forcectl.stack import plant as plant_checks
from tests.clirun import forcectl

BUILDS_NO_DISTURBANCE = ()
"""``ON_MUJOCO`` of a MuJoCo plant that built neither waviness nor an orientation error."""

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
def test_what_the_mujoco_plant_does_not_do_yet(
    finding: str, field: str, needs: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(plant_checks, "ON_MUJOCO", BUILDS_NO_DISTURBANCE)
    why = refusal(finding, "mujoco")
    assert why is not None
    assert why.why == f"{needs} is not built on the MuJoCo plant yet"
    assert why.message.startswith(f"{field}: ")
    assert why.point.startswith(f"{BY_NAME[finding].studies[0].name}/")  # the point refused
    assert str(why).startswith(f"{why.point} on the mujoco plant: {field}: ")
    assert refusal(finding, "kinematic") is None


@pytest.mark.parametrize("finding", sorted(BY_NAME))
def test_what_runs_on_mujoco(finding: str) -> None:
    """Every shipped finding: the waviness and the orientation error are built on MuJoCo,
    and the observer reads the engine's motor torques."""
    assert refusal(finding, "mujoco") is None


def reproduce(tmp_path: Path, *args: str) -> tuple[int, str, dict, str]:
    proc = forcectl(
        "reproduce", "--quick", "--check", "--quiet", "--results", str(tmp_path), *args,
        timeout=600,
    )  # fmt: skip
    (out_dir,) = tmp_path.glob("reproduction-*")
    data = json.loads((out_dir / "reproduction.json").read_text())
    return proc.returncode, proc.stdout + proc.stderr, data, (out_dir / "report.md").read_text()


def test_not_judged_on_the_plant_is_not_exit_3(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """soth1 and tilt beyond a MuJoCo plant that builds no disturbance (nothing runs),
    stability analytical: exit 0 with --check, a verdict and its reason for each, the plant
    named. In this process, so that the plant builds what the test says."""
    from typer.testing import CliRunner

    from forcectl.cli import app

    monkeypatch.setattr(plant_checks, "ON_MUJOCO", BUILDS_NO_DISTURBANCE)
    result = CliRunner().invoke(
        app,
        ["reproduce", "--quick", "--check", "--quiet", "--results", str(tmp_path),
         "--plant", "mujoco", "--only", "soth1,stability,tilt"],
    )  # fmt: skip
    code, out = result.exit_code, result.output
    (out_dir,) = tmp_path.glob("reproduction-*")
    data = json.loads((out_dir / "reproduction.json").read_text())
    report = (out_dir / "report.md").read_text()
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


def steady_force(ev: Evidence, quick: bool) -> Outcome:
    """A judge of one run: the steady force within 1 % of 3 N."""
    f = ev.metric("short", "run", "phases.wipe.force.steady_mean")
    return Outcome(abs(f - 3.0) < 0.03, [f"steady force {f:.6g} N"], checks={"3 N": True})


SHORT = Finding(
    "short",
    "A short wipe",
    "–",
    "The force settles on its reference.",
    (Study("short", "wipe_circle.yaml", ("phases.wipe.path.circle.turns=0.02",), quick=()),),
    steady_force,
)


def test_a_judged_finding_runs_on_the_plant(tmp_path: Path) -> None:
    """One short study on MuJoCo: its run's log and sweep are on the plant, the report
    names it, and the finding is judged on what ran there."""
    result = run_findings([SHORT], True, ExecutorChoice("local", 1, None), tmp_path, None, "mujoco")
    assert result.exit_code == 0
    (judged,) = result.results
    assert judged.outcome is not None and judged.outcome.holds is True
    (report,) = result.reports
    assert open_run(report.out_dir).log.metadata["plant"]["kind"] == "mujoco"
    assert open_run(report.out_dir).overrides[-1] == "plant=mujoco"
    data = json.loads((result.out_dir / "reproduction.json").read_text())
    assert (data["plant"], data["plants"]) == ("mujoco", ["mujoco"])
    text = (result.out_dir / "report.md").read_text()
    assert "plant: **mujoco** (`--plant mujoco`)" in text
    assert "A short wipe (–): holds" in text


def test_select_is_unchanged_by_the_plant() -> None:
    assert [f.name for f in select(["estimate"])] == ["estimate"]
