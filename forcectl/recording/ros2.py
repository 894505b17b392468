"""ROS 2 ``sensor_msgs/msg/JointState`` in MCAP: written by forcectl, read from real bags.

Writing: forcectl's logs carry a standard ``/joint_states`` channel (schema encoding
``ros2msg``, message encoding ``cdr``) beside their JSON channels, so ROS 2 tools and
Foxglove show familiar data. The CDR encoding of this one message type is written here
(little-endian, XCDR1 plain: 4-byte encapsulation header, 4-byte aligned lengths, 8-byte
aligned doubles); the tests decode it with ``mcap-ros2-support``.

Reading: ``read_joint_states`` decodes any bag's ``JointState`` channel from the schema
embedded in the file (``mcap-ros2-support``, no ROS install), with the header stamps.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from mcap.reader import make_reader

from forcectl import _kernels
from forcectl.errors import ForcectlError
from forcectl.types import Matrix, Vector

JOINT_STATE = "sensor_msgs/msg/JointState"
JOINT_STATE_MSGDEF = """std_msgs/Header header
string[] name
float64[] position
float64[] velocity
float64[] effort
================================================================================
MSG: std_msgs/Header
builtin_interfaces/Time stamp
string frame_id
================================================================================
MSG: builtin_interfaces/Time
int32 sec
uint32 nanosec
"""
"""The message definition, with its dependencies, as ROS 2 bags embed it."""


class _Cdr:
    def __init__(self) -> None:
        self.buf = bytearray(b"\x00\x01\x00\x00")  # CDR_LE encapsulation

    def _align(self, n: int) -> None:
        pad = (-(len(self.buf) - 4)) % n  # alignment counts from after the header
        self.buf += b"\x00" * pad

    def u32(self, v: int) -> None:
        self._align(4)
        self.buf += struct.pack("<I", v)

    def string(self, s: str) -> None:
        data = s.encode() + b"\x00"
        self.u32(len(data))
        self.buf += data


def encode_joint_state(
    t: float,
    names: list[str],
    position: Vector,
    velocity: Vector,
    effort: Vector | None,
    frame_id: str = "",
) -> bytes:
    """CDR bytes of a ``sensor_msgs/msg/JointState`` stamped ``t`` [s]: the layout cached
    for the names and sizes, its stamp and doubles filled in by a compiled kernel (one call,
    where the bytearray, the stamp and three ``tobytes`` in Python cost a share of every
    cycle)."""
    sizes = (len(position), len(velocity), 0 if effort is None else len(effort))
    template, (p_at, v_at, e_at) = _layout(frame_id, names, sizes)
    sec, nanosec = divmod(round(t * 1e9), 1_000_000_000)
    return _kernels.joint_state_cdr(
        template, sec, nanosec, p_at, _floats(position), v_at, _floats(velocity), e_at,
        None if effort is None else _floats(effort),
    )  # fmt: skip


def _floats(values: Vector) -> Vector:
    return np.asarray(values, dtype=float)


_LAYOUTS: dict[tuple[str, tuple[str, ...], tuple[int, ...]], tuple[bytes, tuple[int, ...]]] = {}
"""Per (frame_id, names, array sizes): the message's bytes with zero stamp and values, and
where each array's doubles start. Only the values change from cycle to cycle."""


def _layout(
    frame_id: str, names: list[str], sizes: tuple[int, ...]
) -> tuple[bytes, tuple[int, ...]]:
    key = (frame_id, tuple(names), sizes)
    layout = _LAYOUTS.get(key)
    if layout is None:
        w = _Cdr()
        w.buf += bytes(8)  # the stamp, then the header's frame_id and the joint names
        w.string(frame_id)
        w.u32(len(names))
        for name in names:
            w.string(name)
        offsets = []
        for size in sizes:
            w.u32(size)
            if size:
                w._align(8)
            offsets.append(len(w.buf))
            w.buf += bytes(8 * size)
        layout = _LAYOUTS[key] = (bytes(w.buf), tuple(offsets))
    return layout


@dataclass(frozen=True)
class JointStates:
    t: Vector
    """Header stamps [s] (log times where a stamp is zero)."""
    names: list[str]
    position: Matrix
    velocity: Matrix
    effort: Matrix
    topic: str


def joint_state_topics(path: Path) -> list[str]:
    """Topics of ``path`` whose schema is ``sensor_msgs/msg/JointState``."""
    with path.open("rb") as f:
        summary = make_reader(f).get_summary()
    if summary is None:
        return []
    return sorted(
        channel.topic
        for channel in summary.channels.values()
        if channel.schema_id in summary.schemas
        and summary.schemas[channel.schema_id].name == JOINT_STATE
        and channel.message_encoding == "cdr"
    )


def read_joint_states(path: Path, topic: str | None = None) -> JointStates:
    """Every ``JointState`` of one topic (the only one, or ``topic``), as arrays."""
    from mcap_ros2.decoder import DecoderFactory

    topics = joint_state_topics(path)
    if topic is None:
        if not topics:
            raise ForcectlError(f"{path}: no {JOINT_STATE} channel (CDR) in this file")
        if len(topics) > 1:
            raise ForcectlError(
                f"{path}: several {JOINT_STATE} topics {topics}; pick one with --topic"
            )
        topic = topics[0]
    elif topic not in topics:
        raise ForcectlError(f"{path}: no {JOINT_STATE} topic {topic!r}; found {topics or 'none'}")
    # Drivers often publish several joint groups on one topic (Baxter: arms, head and
    # grippers in separate messages): the messages are grouped by their joint names and
    # the most frequent group is the one returned.
    groups: dict[tuple[str, ...], list[tuple[float, Vector, Vector, Vector]]] = {}
    with path.open("rb") as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for _, _, message, msg in reader.iter_decoded_messages(topics=[topic]):
            names = tuple(msg.name)
            stamp = msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9
            n = len(names)
            groups.setdefault(names, []).append(
                (
                    stamp if stamp > 0 else message.log_time * 1e-9,
                    _row(msg.position, n),
                    _row(msg.velocity, n),
                    _row(msg.effort, n),
                )
            )
    if not groups:
        raise ForcectlError(f"{path}: {topic} has no messages")
    names_key = max(groups, key=lambda k: len(groups[k]))
    rows = groups[names_key]
    t, pos, vel, eff = (np.array(column) for column in zip(*rows, strict=True))
    return JointStates(t, list(names_key), pos, vel, eff, topic)


def _row(values: list[float], n: int) -> Vector:
    """A message field as a row; an empty field (not reported) becomes NaN."""
    return np.asarray(values, dtype=float) if len(values) == n else np.full(n, np.nan)
