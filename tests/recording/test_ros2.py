"""The standard /joint_states channel (CDR) and reading JointState from ROS 2 bags."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import Writer

from forcectl.api import load, run
from forcectl.errors import ForcectlError
from forcectl.recording.ros2 import (
    JOINT_STATE,
    JOINT_STATE_MSGDEF,
    encode_joint_state,
    joint_state_topics,
    read_joint_states,
)
from forcectl.recording.writer import LogWriter
from tests.locations import TASKS


def test_our_cdr_decodes_with_mcap_ros2_support(tmp_path: Path):
    """Encoded here, decoded by the independent ROS 2 decoder from the embedded schema."""
    writer = LogWriter(tmp_path / "log.mcap")
    names = ["a", "bb", "ccc"]
    q, qd, tau = np.array([0.1, -2.0, 3.5]), np.array([1e-9, 0.0, -7.25]), np.array([1.0, 2.0, 3.0])
    writer.write_raw(
        "/joint_states", 12.345678901, encode_joint_state(12.345678901, names, q, qd, tau)
    )
    writer.write_raw("/joint_states", 13.0, encode_joint_state(13.0, names, q, qd, None))
    writer.close()
    with (tmp_path / "log.mcap").open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        first, second = (m for *_, m in reader.iter_decoded_messages(topics=["/joint_states"]))
    msg = first
    assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (12, 345678901)
    assert list(msg.name) == names
    np.testing.assert_array_equal(msg.position, q)
    np.testing.assert_array_equal(msg.velocity, qd)
    np.testing.assert_array_equal(msg.effort, tau)
    assert list(second.effort) == []  # no torques measured: an empty field


@pytest.mark.slow
def test_runs_write_joint_states_beside_the_json_channel(tmp_path: Path):
    result = run(
        load(TASKS / "wipe_circle.yaml", ["phases.wipe.path.circle.turns=0.02"]), results=tmp_path
    )
    log_path = result.out_dir / "log.mcap"
    assert joint_state_topics(log_path) == ["/joint_states"]
    states = read_joint_states(log_path)
    assert states.names == result.log.messages["/joint_state"][0]["name"]
    np.testing.assert_array_equal(states.position, result.log.matrix("/joint_state", "position"))
    np.testing.assert_allclose(states.t, result.log.column("/joint_state", "t"), atol=1e-9)
    assert np.isnan(states.effort).all()  # ideal sensing: no torques


def _bag(path: Path, topics: dict[str, list[str]]) -> None:
    """A ROS 2 bag written by mcap-ros2-support's own writer."""
    with path.open("wb") as f:
        w = Writer(f)
        schema = w.register_msgdef(JOINT_STATE, JOINT_STATE_MSGDEF)
        for topic, names in topics.items():
            for k in range(5):
                ns = 1_000_000_000 + k * 4_000_000
                msg = {
                    "header": {
                        "stamp": {"sec": ns // 10**9, "nanosec": ns % 10**9},
                        "frame_id": "",
                    },
                    "name": names,
                    "position": [0.1 * k] * len(names),
                    "velocity": [0.2] * len(names),
                    "effort": [],
                }
                w.write_message(topic, schema, msg, log_time=ns, publish_time=ns)
        w.finish()


def _bag_groups(path: Path, topic: str, groups: dict[tuple[str, ...], int]) -> None:
    with path.open("wb") as f:
        w = Writer(f)
        schema = w.register_msgdef(JOINT_STATE, JOINT_STATE_MSGDEF)
        ns = 1_000_000_000
        for names, count in groups.items():
            for _ in range(count):
                ns += 4_000_000
                stamp = {"sec": ns // 10**9, "nanosec": ns % 10**9}
                msg = {
                    "header": {"stamp": stamp, "frame_id": ""},
                    "name": list(names),
                    "position": [0.0] * len(names),
                    "velocity": [],
                    "effort": [],
                }
                w.write_message(topic, schema, msg, log_time=ns, publish_time=ns)
        w.finish()


def test_read_a_bag_and_its_errors(tmp_path: Path):
    _bag(tmp_path / "one.mcap", {"/arm/joint_states": ["j1", "j2"]})
    states = read_joint_states(tmp_path / "one.mcap")
    assert states.topic == "/arm/joint_states" and states.names == ["j1", "j2"]
    np.testing.assert_allclose(states.t, 1.0 + 0.004 * np.arange(5))
    np.testing.assert_allclose(states.position[:, 0], 0.1 * np.arange(5))
    assert np.isnan(states.effort).all()
    # a driver publishing two joint groups on one topic: the more frequent group is read
    _bag_groups(tmp_path / "groups.mcap", "/robot/joint_states", {("j1", "j2"): 5, ("head",): 2})
    assert read_joint_states(tmp_path / "groups.mcap").names == ["j1", "j2"]
    _bag(tmp_path / "two.mcap", {"/a/joint_states": ["j"], "/b/joint_states": ["j"]})
    with pytest.raises(ForcectlError, match=r"several .* pick one with --topic"):
        read_joint_states(tmp_path / "two.mcap")
    with pytest.raises(ForcectlError, match="no sensor_msgs/msg/JointState topic '/c'"):
        read_joint_states(tmp_path / "two.mcap", "/c")
