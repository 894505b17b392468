"""``forcectl identify-friction``: friction parameters and deadzones from a logged motion.

Reads the ``/joint_state`` channel of a forcectl log (positions, velocities, accelerations
and measured joint torques, ``effort``), or the ``sensor_msgs/msg/JointState`` channel of a
ROS 2 bag recorded as MCAP (``forcectl.recording.ros2``), fits (6.12) per joint
(``forcectl.estimation.identification``) and writes a friction file the task files can
name (``sensing.friction``), with the 2σ of (6.13) that the deadzone (6.16) uses, and a
report: the table in the shape of Table 7.1, the error histogram and error against
velocity (Fig. 6.2), measured against reconstructed torque (Fig. 6.3).

Accelerations: a forcectl log's torque at one message reflects the *previous* message's
applied acceleration (``docs/log-format.md``), which is used as is; a log without
accelerations has them differentiated from the velocities (zero phase, see
``differentiate``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from forcectl.estimation.friction import save_friction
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
from forcectl.report.document import clean_json, fmt, markdown_table
from forcectl.report.figures import pyplot, save_figure
from forcectl.spec.load import load_robot

TABLE_HEADER = ["joint", "2σ [%]", "d_p [N·m·s/rad]", "tc_p [N·m]", "d_n [N·m·s/rad]", "tc_n [N·m]"]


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


def _forcectl_joint_states(log_path: Path) -> tuple[dict[str, dict[str, str]], list[Any]]:
    log = read_log(log_path)
    return log.metadata, log.messages.get("/joint_state", [])


def identify_log(
    log_path: Path, robot_path: Path | None = None, topic: str | None = None
) -> Identification:
    """Fit the friction of every joint to a log's joint states; nothing is written.

    A forcectl log's JSON ``/joint_state`` is used unless ``topic`` names a ROS 2
    ``JointState`` channel; a file without the JSON channel (a ROS 2 bag) is read through
    its ``JointState`` channel, and needs ``robot_path``.
    """
    metadata, messages = _forcectl_joint_states(log_path)
    if messages and topic is None:
        names = list(messages[0].get("name", []))
        t = np.array([m["t"] for m in messages], dtype=float)
        position, velocity = _matrix(messages, "position"), _matrix(messages, "velocity")
        effort, acc = _matrix(messages, "effort"), _matrix(messages, "acceleration")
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
        robot_path = _robot_file(metadata, log_path)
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
    return Identification(log_path, robot_path, fit, t[keep], qd[keep], tau[keep], how)


def _matrix(messages: list[Any], key: str) -> np.ndarray:
    rows = [m.get(key) for m in messages]
    width = max((len(r) for r in rows if r is not None), default=0)
    out = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        if r is not None and len(r) == width:
            out[i] = r
    return out


def _table(fit: FrictionFit) -> list[list[str]]:
    return [
        [name, f"{100 * s:.4f}", *(f"{v:.4f}" for v in row)]
        for name, s, row in zip(fit.model.joints, fit.two_sigma, fit.model.theta, strict=True)
    ]


def _error_figure(ident: Identification, path: Path) -> None:
    """Fig. 6.2 per joint: histogram of ε_rel (6.13), and ε_rel against q̇."""
    plt = pyplot()
    fit, n = ident.fit, len(ident.fit.model.joints)
    fig, axes = plt.subplots(n, 2, figsize=(9, 1.6 * n), squeeze=False)
    for i, name in enumerate(fit.model.joints):
        e = 100 * fit.error[:, i]
        axes[i, 0].hist(e, bins=60, color="tab:blue")
        axes[i, 0].set_ylabel(name, fontsize=7)
        axes[i, 1].plot(ident.qd[:, i], e, ".", ms=1, color="tab:blue")
        for ax in axes[i]:
            ax.tick_params(labelsize=6)
            ax.grid(alpha=0.3)
    axes[-1, 0].set_xlabel("ε_rel [% of τ_max] (6.13)")
    axes[-1, 1].set_xlabel("q̇ [rad/s]")
    save_figure(fig, path)


def _reconstruction_figure(ident: Identification, path: Path, joint: int) -> None:
    """Fig. 6.3: measured and reconstructed torque of one joint, with its velocity."""
    plt = pyplot()
    fit = ident.fit
    stretch = ident.t <= ident.t[0] + 10.0  # the first 10 s
    t = ident.t[stretch] - ident.t[0]
    fig, ax = plt.subplots(figsize=(9, 3.4))
    ax.plot(t, ident.tau[stretch, joint], color="tab:blue", lw=1, label="τ measured")
    ax.plot(t, fit.tau_model[stretch, joint], color="tab:green", lw=1, label="τ reconstructed")
    ax.set_xlabel("t − t₀ [s]")
    ax.set_ylabel(f"{fit.model.joints[joint]} torque [N·m]")
    twin = ax.twinx()
    twin.plot(t, ident.qd[stretch, joint], color="tab:red", lw=0.8, label="q̇")
    twin.set_ylabel("q̇ [rad/s]")
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    save_figure(fig, path)


def write_identification(
    ident: Identification, out_dir: Path, extra: Path | None
) -> list[list[str]]:
    """``friction.yaml``, ``identify.json``, ``report.md`` and figures; returns the table.
    ``extra`` (``--out``) is written last, once everything else succeeded."""
    fit = ident.fit
    header = (
        f"identified by forcectl identify-friction from {ident.log}\n"
        f"robot {ident.robot}; accelerations {ident.accelerations}; "
        f"weighted deadzone (6.16) {100 * fit.deadzone:.4f} %"
    )
    save_friction(fit.model, out_dir / "friction.yaml", header)
    joint = 1 if len(fit.model.joints) > 1 else 0  # the thesis shows joint 2
    _error_figure(ident, out_dir / "error.png")
    _reconstruction_figure(ident, out_dir / "reconstruction.png", joint)
    rows = _table(fit)
    data: dict[str, Any] = {
        "log": str(ident.log),
        "robot": str(ident.robot),
        "accelerations": ident.accelerations,
        "samples": len(ident.t),
        "deadzone_weighted": fit.deadzone,
        "joints": {
            name: {
                "two_sigma": float(fit.two_sigma[i]),
                **dict(
                    zip(("d_p", "tc_p", "d_n", "tc_n"), map(float, fit.model.theta[i]), strict=True)
                ),
                "std_error": [float(v) for v in fit.std_error[i]],
                "samples_pos_neg_band": list(fit.samples[name]),
            }
            for i, name in enumerate(fit.model.joints)
        },
    }
    (out_dir / "identify.json").write_text(json.dumps(clean_json(data), indent=2) + "\n")
    se_rows = [
        [name, *(fmt(v, digits=2) for v in fit.std_error[i])]
        for i, name in enumerate(fit.model.joints)
    ]
    lines = [
        "# forcectl identify-friction",
        "",
        f"- log: `{ident.log}` ({len(ident.t)} samples, accelerations {ident.accelerations})",
        f"- robot: `{ident.robot}`",
        f"- weighted deadzone (6.16): **{100 * fit.deadzone:.4f} %**",
        "",
        "## Friction model (6.11), in the shape of Table 7.1",
        "",
        *markdown_table(TABLE_HEADER, rows),
        "",
        "Standard errors of the parameters (a parameter whose error is not small against its "
        "value was not excited by the motions: more speed, more samples):",
        "",
        *markdown_table(["joint", "d_p", "tc_p", "d_n", "tc_n"], se_rows),
        "",
        "![error](error.png)",
        "",
        "*Relative error (6.13) per joint: histogram, and against velocity (cf. Fig. 6.2).*",
        "",
        "![reconstruction](reconstruction.png)",
        "",
        f"*Measured and reconstructed torque of {fit.model.joints[joint]} (cf. Fig. 6.3).*",
        "",
    ]
    (out_dir / "report.md").write_text("\n".join(lines))
    if extra is not None:
        save_friction(fit.model, extra, header)
    return rows
