"""Acceptance behaviours of the shipped tasks, checked from their logs (issue: forcectl run)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from mcap.reader import make_reader

from forcectl.api import SHIPPED_TASKS
from forcectl.recording.reader import read_log

TOL = 1e-9

pytestmark = pytest.mark.slow  # every test here uses the session fixture ``shipped_runs``


@pytest.mark.parametrize("name", SHIPPED_TASKS)
def test_completes_with_every_artifact(shipped_runs, name):
    result = shipped_runs[name]
    assert result.outcome.status == "completed", result.outcome.message
    assert result.outcome.exit_code == 0
    for f in ("log.mcap", "summary.json", "report.md", "force.png", "compute_time.png"):
        assert (result.out_dir / f).is_file(), f
    summary = json.loads((result.out_dir / "summary.json").read_text())
    assert summary["outcome"]["status"] == "completed"
    assert summary["warnings"] == []  # no path trouble, every solver answer verified
    assert "contact_peak" in summary


@pytest.mark.parametrize("name", SHIPPED_TASKS)
def test_log_is_a_standard_mcap_with_schemas(shipped_runs, name):
    path = shipped_runs[name].out_dir / "log.mcap"
    with path.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert summary is not None
        topics = {c.topic for c in summary.channels.values()}
        assert {"/joint_state", "/path", "/tool", "/force", "/solver", "/events"} <= topics
        for channel in summary.channels.values():
            schema = summary.schemas[channel.schema_id]
            if channel.topic == "/joint_states":  # the standard ROS 2 channel
                assert (channel.message_encoding, schema.encoding) == ("cdr", "ros2msg")
                assert schema.name == "sensor_msgs/msg/JointState"
                continue
            assert channel.message_encoding == "json"
            assert schema.encoding == "jsonschema"
            json.loads(schema.data)
        names = {m.name for m in reader.iter_metadata()}
    assert {"task", "config", "robot", "outcome"} <= names


@pytest.mark.parametrize("name", SHIPPED_TASKS)
def test_phases_in_order_contact_in_approach_retract_ends_free(shipped_runs, name):
    log = shipped_runs[name].log
    starts = [e["phase"] for e in log.events if e["kind"] == "phase_start"]
    assert starts == ["home", "approach", "wipe", "retract"]
    ends = {e["phase"]: e["message"] for e in log.events if e["kind"] == "phase_end"}
    assert ends["approach"].endswith("contact")
    force = log.column("/force", "true")
    phases = np.array(log.strings("/force", "phase"))
    assert force[phases == "retract"][-1] == 0.0
    # contact happened at the end of the approach, not before it
    approach = force[phases == "approach"]
    assert np.all(approach == 0.0)
    assert force[phases == "wipe"][0] > 0.0


@pytest.mark.parametrize("name", SHIPPED_TASKS)
def test_limits_hold_at_every_cycle(shipped_runs, name):
    log = shipped_runs[name].log
    limits = json.loads(log.metadata["robot"]["limits"])
    q = log.matrix("/joint_state", "position")
    qd = log.matrix("/joint_state", "velocity")
    qdd = log.matrix("/joint_state", "acceleration")
    assert np.all(q >= np.array(limits["lower"]) - TOL)
    assert np.all(q <= np.array(limits["upper"]) + TOL)
    assert np.all(np.abs(qd) <= np.array(limits["velocity"]) * (1 + TOL))
    assert np.all(np.abs(qdd) <= np.array(limits["acceleration"]) * (1 + TOL))
    sd = log.column("/path", "sd")
    assert np.all(sd >= -TOL)
    assert np.all(sd <= log.column("/path", "sd_max") + TOL)


def _steady(log, phase, after):
    t = log.column("/force", "t")
    phases = np.array(log.strings("/force", "phase"))
    m = phases == phase
    t0 = t[m][0]
    return log.column("/force", "measured")[m][t[m] - t0 >= after]


@pytest.mark.parametrize("name", ["wipe_circle", "wipe_circle_panda"])
def test_force_reference_tracked_within_one_percent(shipped_runs, name):
    """SOTH2 (5.26), K = K_amb, flat surface: after the transient |f − 3 N| averages < 1 %."""
    log = shipped_runs[name].log
    f = _steady(log, "wipe", after=1.0)
    assert f.size > 1000
    assert np.mean(np.abs(f - 3.0)) < 0.01 * 3.0
    # the reported peak is the true maximum of the wipe phase
    peak = shipped_runs[name].metrics["phases"]["wipe"]["force"]["peak"]
    phases = np.array(log.strings("/force", "phase"))
    assert peak == pytest.approx(np.max(log.column("/force", "measured")[phases == "wipe"]))


def test_force_bounds_settle_on_the_bound_nearest_the_position_reference(shipped_runs):
    """SOTH1 (5.18): the normal position reference is the surface plane (zero penetration,
    f = K_amb·0 = 0 N), so the admissible force closest to it is the lower bound, 1 N."""
    log = shipped_runs["force_bounds_circle"].log
    f = _steady(log, "wipe", after=1.0)
    assert np.all(f >= 1.0 - 1e-6)
    assert np.all(f <= 5.0 + 1e-6)
    lower, upper, f_at_reference = 1.0, 5.0, 0.0
    nearest = lower if abs(f_at_reference - lower) < abs(f_at_reference - upper) else upper
    assert np.mean(np.abs(f - nearest)) < 0.01 * nearest


def test_report_rebuilds_from_the_log_alone(shipped_runs, tmp_path):
    import shutil

    from forcectl.api import rebuild_report

    src = shipped_runs["wipe_circle"].out_dir
    dst = tmp_path / "copy"
    dst.mkdir()
    shutil.copy(src / "log.mcap", dst / "log.mcap")
    metrics = rebuild_report(dst)
    original = json.loads((src / "summary.json").read_text())
    rebuilt = json.loads((dst / "summary.json").read_text())
    assert rebuilt["phases"] == original["phases"]
    assert (dst / "report.md").read_text().startswith("# forcectl run")
    assert metrics["outcome"]["status"] == "completed"


def test_read_log_roundtrip_counts(shipped_runs):
    result = shipped_runs["wipe_circle"]
    log = read_log(result.out_dir / "log.mcap")
    n = len(log.messages["/solver"])
    assert n == len(log.messages["/force"]) == len(log.messages["/tool"])
    assert n == sum(p["cycles"] for p in result.metrics["phases"].values())
