"""What a robot file gives forcectl, and what its URDF lacks (``forcectl robot``).

Per arm and joint: position limits and effort from the URDF, the velocity limit (the
URDF's or the robot file's) and the acceleration limit (always the robot file's: URDFs have
none); the tool frame. Then what would make a run wrong or impossible: a joint without
position, velocity or effort limits, a link of an arm without mass (the dynamics of
``sensing: observer`` would be wrong), and a missing friction file for the observer.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from forcectl.model.robot import RobotModel

HEADER = [
    "arm",
    "joint",
    "lower [rad]",
    "upper [rad]",
    "q̇ max [rad/s]",
    "q̈ max [rad/s²]",
    "τ max [N·m]",
]


@dataclass
class RobotCheck:
    rows: list[list[str]]
    notes: list[str] = field(default_factory=list)
    """What the file gives beyond the table (tool frames, the friction file)."""
    warnings: list[str] = field(default_factory=list)
    """What is missing or suspicious."""
    header: list[str] = field(default_factory=lambda: list(HEADER))


def check_robot(model: RobotModel, robot_path: Path) -> RobotCheck:
    """The joints' limits and what the robot file and its URDF lack."""
    pin_model = model.model
    effort = np.asarray(pin_model.effortLimit)
    rows: list[list[str]] = []
    out = RobotCheck(rows)
    for arm_name, arm in model.arms.items():
        spec = model.spec.arms[arm_name]
        for i in arm.joint_indices:
            name = model.names[i]
            jid = pin_model.getJointId(name)
            idx_v = pin_model.joints[jid].idx_v
            tau = float(effort[idx_v])
            velocity_source = "" if spec.velocity_limits is None else " (robot file)"
            rows.append(
                [
                    arm_name,
                    name,
                    f"{model.lower[i]:.4g}",
                    f"{model.upper[i]:.4g}",
                    f"{model.vel_max[i]:.4g}{velocity_source}",
                    f"{model.acc_max[i]:.4g}",
                    f"{tau:.4g}" if tau > 0 else "–",
                ]
            )
            if not (np.isfinite(model.lower[i]) and np.isfinite(model.upper[i])):
                out.warnings.append(f"{name}: no finite position limits in the URDF")
            elif model.upper[i] - model.lower[i] >= 4 * np.pi:
                out.warnings.append(
                    f"{name}: position limits span {model.upper[i] - model.lower[i]:.3g} rad "
                    "(a continuous joint?): the joint-limit constraint never binds"
                )
            if not model.vel_max[i] > 0:
                out.warnings.append(
                    f"{name}: no velocity limit in the URDF; give velocity_limits in the "
                    f"robot file (arm {arm_name!r})"
                )
            if not tau > 0:
                out.warnings.append(
                    f"{name}: no effort limit in the URDF: torques are not checked, and the "
                    "friction error of (6.13) has no τ_max to be relative to"
                )
            mass = float(pin_model.inertias[jid].mass)
            if not mass > 0:
                out.warnings.append(
                    f"{name}: its link has no mass: the dynamics of sensing: observer are "
                    "wrong for it"
                )
        tool = spec.tool.position
        out.notes.append(
            f"arm {arm_name!r}: tool frame {list(tool)} m from flange {spec.flange!r}; "
            "acceleration limits from the robot file (URDFs carry none)"
        )
    friction = robot_path.parent / f"{model.name}_friction.yaml"
    if friction.is_file():
        out.notes.append(f"friction file for sensing: observer: {friction}")
    else:
        out.notes.append(
            f"no {friction.name} beside the robot file: sensing: observer needs one "
            "(forcectl identify-friction writes it)"
        )
    out.notes.append(f"URDF: {model.urdf}")
    return out
