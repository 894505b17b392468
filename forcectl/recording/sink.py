"""Where encoded messages go (``MessageSink``), and the joint state that both a cycle's
row (``forcectl.recording.cycle_row``) and a stop's braking (``forcectl.run.cycle_log``)
write: the JSON ``/joint_state`` and the standard ROS 2 ``/joint_states`` beside it."""

from __future__ import annotations

from typing import Any, Protocol

from forcectl.recording.ros2 import encode_joint_state
from forcectl.types import Vector

ROS_JOINT_STATES = "/joint_states"
"""The standard ROS 2 channel (CDR ``sensor_msgs/msg/JointState``) beside the JSON ones."""


class MessageSink(Protocol):
    """Where encoded messages go."""

    def write(self, topic: str, t: float, message: dict[str, Any]) -> None: ...

    def write_raw(self, topic: str, t: float, data: bytes) -> None: ...


def write_joint_state(
    log: MessageSink,
    t: float,
    phase: str,
    names: list[str],
    q: Vector,
    qd: Vector,
    qdd: Vector,
    effort: Vector | None,
    torque: Vector | None,
) -> None:
    """``/joint_state`` (JSON, with q̈ and the motor torques τ of 6.1) and the standard
    ``/joint_states`` (CDR) at ``t`` [s]."""
    log.write(
        "/joint_state",
        t,
        {
            "t": t,
            "phase": phase,
            "name": names,
            "position": q,
            "velocity": qd,
            "acceleration": qdd,
            "effort": effort,
            "torque": torque,
        },
    )
    log.write_raw(ROS_JOINT_STATES, t, encode_joint_state(t, names, q, qd, effort))
