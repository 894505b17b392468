"""``forcectl identify-friction``: friction parameters and deadzones from a logged motion.

Reads the ``/joint_state`` channel of a forcectl log (positions, velocities, accelerations
and measured joint torques, ``effort``), or the ``sensor_msgs/msg/JointState`` channel of a
ROS 2 bag recorded as MCAP (``forcectl.recording.ros2``), and fits (6.12) per joint
(``forcectl.estimation.identification``); ``forcectl.identify.document`` writes the friction
file the task files can name (``sensing.friction``) and the report.

Accelerations: a forcectl log's torque at one message reflects the *previous* message's
applied acceleration (``docs/log-format.md``), which is used as is; a log without
accelerations has them differentiated from the velocities (zero phase, see
``differentiate``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from forcectl.estimation.friction import FrictionModel
from forcectl.estimation.identification import (
    FrictionFit,
    IdentificationError,
    differentiate,
    identify_friction,
)
from forcectl.model.dynamics import RobotDynamics
from forcectl.model.robot import RobotModel
from forcectl.recording.reader import read_log
from forcectl.recording.ros2 import read_joint_states
from forcectl.spec.load import load_robot


@dataclass
class Identification:
    log: Path
    robot: Path
    fit: FrictionFit
    t: np.ndarray
    qd: np.ndarray
    tau: np.ndarray
    accelerations: str
    """``logged`` or ``differentiated``."""
    truth: FrictionModel | None = None
    """The simulator's friction, in the fit's joint order, when the log records it."""
    log_note: str | None = None
    """Where and why the log ends early, or what of it was damaged (``RunLog``); None for
    a whole log."""


def _robot_file(log_meta: dict[str, dict[str, str]], log_path: Path) -> Path:
    task = log_meta.get("task", {})
    try:
        robot = yaml.safe_load(task.get("yaml", "")) or {}
        path = Path(task["path"]).parent / str(robot["robot"])
    except (KeyError, TypeError, yaml.YAMLError):
        raise IdentificationError(
            f"{log_path}: the log does not say which robot it comes from; give --robot FILE"
        ) from None
    if not path.is_file():
        raise IdentificationError(
            f"{log_path}: the log's robot file {path} is not there; give --robot FILE"
        )
    return path


def identify_log(
    log_path: Path, robot_path: Path | None = None, topic: str | None = None
) -> Identification:
    """Fit the friction of every joint to a log's joint states; nothing is written.

    A forcectl log's JSON ``/joint_state`` is used unless ``topic`` names a ROS 2
    ``JointState`` channel; a file without the JSON channel (a ROS 2 bag) is read through
    its ``JointState`` channel, and needs ``robot_path``.
    """
    log = read_log(log_path)
    messages = log.messages.get("/joint_state", [])
    if messages and topic is None:
        names = list(messages[0].get("name", []))
        t = log.column("/joint_state", "t")
        position, velocity, effort, acc = (
            log.matrix("/joint_state", key, full_rows_only=True)
            for key in ("position", "velocity", "effort", "acceleration")
        )
    else:
        states = read_joint_states(log_path, topic)
        names, t = states.names, states.t
        position, velocity, effort = states.position, states.velocity, states.effort
        acc = np.full_like(position, np.nan)
    if not np.isfinite(effort).any():
        raise IdentificationError(
            f"{log_path}: the joint states have no measured torques ('effort'); record the "
            f"motions with 'sensing: observer' (simulation) or log the robot's joint efforts"
        )
    if robot_path is None:
        if not messages:
            raise IdentificationError(f"{log_path}: not a forcectl log; give --robot FILE")
        robot_path = _robot_file(log.metadata, log_path)
    spec, _ = load_robot(robot_path)
    model = RobotModel(spec, robot_path.resolve())
    missing = [n for n in model.names if n not in names]
    if missing:
        raise IdentificationError(
            f"{log_path}: the log's joints {names} lack the robot's {missing} ({robot_path})"
        )
    order = [names.index(n) for n in model.names]
    if not (np.diff(t) > 0).all():
        k = int(np.argmax(np.diff(t) <= 0))
        raise IdentificationError(
            f"{log_path}: time stamps must increase; message {k + 1} (t = {t[k + 1]:.6f} s) "
            f"follows t = {t[k]:.6f} s"
        )
    q, qd, tau = position[:, order], velocity[:, order], effort[:, order]
    if np.isfinite(acc).all():
        qdd = np.vstack([np.full((1, len(order)), np.nan), acc[:-1, order]])
        how = "logged"
    else:
        qdd = differentiate(t, qd)
        how = "differentiated"
    if not np.isfinite(qd).any() or not np.isfinite(q).any():
        what = "velocities" if np.isfinite(q).any() else "positions"
        raise IdentificationError(f"{log_path}: the joint states have no {what}")
    keep = (
        np.isfinite(tau).all(axis=1)
        & np.isfinite(qdd).all(axis=1)
        & np.isfinite(qd).all(axis=1)
        & np.isfinite(q).all(axis=1)
    )
    fit = identify_friction(RobotDynamics(model), q[keep], qd[keep], qdd[keep], tau[keep])
    truth = _true_friction(log.metadata, list(fit.model.joints))
    note = log.truncated or log.damaged
    return Identification(log_path, robot_path, fit, t[keep], qd[keep], tau[keep], how, truth, note)


def _true_friction(meta: dict[str, dict[str, str]], joints: list[str]) -> FrictionModel | None:
    """The friction a simulated run used (its log's ``true_friction``), if recorded."""
    record = meta.get("true_friction")
    if not record:
        return None
    try:
        model = FrictionModel(tuple(json.loads(record["joints"])), json.loads(record["theta"]))
    except (KeyError, TypeError, ValueError):
        return None
    return model.for_joints(joints)
