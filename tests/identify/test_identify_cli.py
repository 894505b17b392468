"""``forcectl identify-friction`` on the shipped identification run, then the identified
friction in a sensorless wipe: the issue's acceptance path, as a user runs it."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from forcectl.api import load, run
from forcectl.estimation.friction import load_friction
from tests.clirun import forcectl

ROOT = Path(__file__).resolve().parents[2]
TRUE = load_friction(ROOT / "robots" / "baxter_friction.yaml")


pytestmark = pytest.mark.slow  # every test shares a 30-45 s identification run


@pytest.fixture(scope="module")
def identified(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path, Path]:
    base = tmp_path_factory.mktemp("identify")
    proc = forcectl(
        "run",
        str(ROOT / "tasks" / "identify_friction.yaml"),
        "--results",
        str(base / "runs"),
        "-q",
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    (run_dir,) = (base / "runs").iterdir()
    friction = base / "baxter_friction_identified.yaml"
    proc = forcectl(
        "identify-friction",
        str(run_dir),
        "--out",
        str(friction),
        "--results",
        str(base / "out"),
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "weighted deadzone" in proc.stdout
    (out_dir,) = (base / "out").iterdir()
    return friction, out_dir, run_dir


def test_identified_parameters_and_two_sigma(identified):
    friction, out_dir, _ = identified
    fit = load_friction(friction)
    truth = TRUE.for_joints(list(fit.joints))
    report = json.loads((out_dir / "identify.json").read_text())
    se = np.array([report["joints"][n]["std_error"] for n in fit.joints])
    excited = se / np.abs(fit.theta) < 0.015  # a 5 % error would be > 3 standard errors
    rel = np.abs(fit.theta - truth.theta) / np.abs(truth.theta)
    assert excited.sum() >= 28
    assert rel[excited].max() < 0.05, f"worst excited parameter off by {rel[excited].max():.1%}"
    # the task's torque noise is 0.5 % of τ_max: 2σ = 1 % on every joint
    assert fit.two_sigma is not None
    np.testing.assert_allclose(fit.two_sigma, 0.01, rtol=0.05)
    for name in ("report.md", "error.png", "reconstruction.png", "friction.yaml"):
        assert (out_dir / name).stat().st_size > 0


def test_the_report_compares_with_the_true_friction_the_run_used(identified):
    """In simulation the log records the simulator's friction; the report and identify.json
    set it beside the fit (the truth read here independently, from the robot's file)."""
    _, out_dir, _ = identified
    data = json.loads((out_dir / "identify.json").read_text())
    truth = TRUE.for_joints(list(data["joints"]))
    for i, name in enumerate(truth.joints):
        recorded = data["true_friction"][name]
        np.testing.assert_allclose(
            [recorded[k] for k in ("d_p", "tc_p", "d_n", "tc_n")], truth.theta[i], rtol=1e-12
        )
    report = (out_dir / "report.md").read_text()
    assert "## Against the simulator's true friction (recorded in the log)" in report
    first = truth.joints[0]
    assert f"| {first} | {truth.theta[0][0]:.4f} / " in report


def test_sensorless_wipe_on_the_identified_friction_holds_3_n(identified, tmp_path: Path):
    friction, _, _ = identified
    task = load(
        ROOT / "tasks" / "wipe_circle_sensorless.yaml",
        [
            "phases.wipe.path.circle.turns=0.1",
            f"sensing.friction={friction}",
            "sensing.torque_noise=0.005",
            "sensing.deadzone=none",
            "sensing.contact_threshold=1.0",
        ],
    )
    result = run(task, results=tmp_path)
    assert result.outcome.status == "completed", result.outcome.message
    log = result.log
    phase = np.array(log.strings("/force", "phase"))
    t, true = log.column("/force", "t"), log.column("/force", "true")
    wipe = phase == "wipe"
    steady = wipe & (t - t[wipe][0] >= 1.0)
    assert abs(true[steady].mean() - 3.0) < 0.05 * 3.0


@pytest.mark.parametrize(
    ("make", "token"),
    [
        ("missing", "no such log"),
        ("ideal", "no measured torques"),
        ("panda", "lack the robot's"),
    ],
)
def test_bad_logs_are_one_line_exit_2(make: str, token: str, identified, tmp_path: Path):
    args: list[str] = []
    if make == "missing":
        target = tmp_path / "nope.mcap"
    elif make == "panda":  # the identification log, against another robot's joints
        target = identified[2]
        args = ["--robot", str(ROOT / "robots" / "panda.yaml")]
    else:  # a run with ideal sensing logs no torques
        assert (
            forcectl(
                "run",
                str(ROOT / "tasks" / "wipe_circle.yaml"),
                "--set",
                "phases.wipe.path.circle.turns=0.02",
                "--results",
                str(tmp_path / "r"),
                "-q",
                timeout=300,
            ).returncode
            == 0
        )
        (target,) = (tmp_path / "r").iterdir()
    proc = forcectl("identify-friction", str(target), *args, "--results", str(tmp_path / "out"))
    assert proc.returncode == 2, proc.stderr
    assert token in proc.stderr and "Traceback" not in proc.stderr
    assert len(proc.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_ros2_bag_of_the_same_motions_identifies_the_same_friction(identified, tmp_path: Path):
    """The identification run rewritten as a ROS 2 bag by mcap-ros2-support's writer (no
    accelerations in it: they are differentiated, zero phase)."""
    from mcap_ros2.writer import Writer

    from forcectl.recording.reader import read_log
    from forcectl.recording.ros2 import JOINT_STATE, JOINT_STATE_MSGDEF

    friction, _, run_dir = identified
    bag = tmp_path / "bag.mcap"
    with bag.open("wb") as f:
        w = Writer(f)
        schema = w.register_msgdef(JOINT_STATE, JOINT_STATE_MSGDEF)
        for m in read_log(run_dir / "log.mcap").messages["/joint_state"]:
            if m["effort"] is None:
                continue
            ns = round(m["t"] * 1e9)
            stamp = {"sec": ns // 10**9, "nanosec": ns % 10**9}
            msg = {
                "header": {"stamp": stamp, "frame_id": ""},
                "name": m["name"],
                "position": m["position"],
                "velocity": m["velocity"],
                "effort": m["effort"],
            }
            w.write_message("/robot/joint_states", schema, msg, log_time=ns, publish_time=ns)
        w.finish()
    out = tmp_path / "from_bag.yaml"
    proc = forcectl(
        "identify-friction",
        str(bag),
        "--robot",
        str(ROOT / "robots" / "baxter.yaml"),
        "--out",
        str(out),
        "--results",
        str(tmp_path / "r"),
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    from_bag, from_log = load_friction(out), load_friction(friction)
    # differentiated q̈ smears the acceleration steps of the planner's profiles over two
    # samples: the fit is a little worse than from the logged accelerations
    rel = np.abs(from_bag.theta - from_log.theta) / np.abs(from_log.theta)
    assert np.median(rel) < 0.02 and rel.max() < 0.15
    proc = forcectl("identify-friction", str(bag), "--results", str(tmp_path / "r2"))
    assert proc.returncode == 2 and "give --robot" in proc.stderr
