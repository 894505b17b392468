"""Pinocchio model of the robot: joints in the robot file's order, tool frames, kinematics."""

from __future__ import annotations

import contextlib
import importlib.metadata
import os
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pinocchio as pin

from forcectl.errors import SpecError
from forcectl.model.chain import joint_tree
from forcectl.model.kinematics import Kinematics
from forcectl.spec.robot import RobotSpec
from forcectl.types import Matrix, Vector


class _Captured:
    """What was written to file descriptor 2 inside ``_native_stderr``."""

    def __init__(self) -> None:
        self.data = b""

    def text(self) -> str:
        return self.data.decode(errors="replace")


@contextlib.contextmanager
def _native_stderr() -> Iterator[_Captured]:
    """Hold what C++ code (urdfdom) writes to file descriptor 2, for a one-line message."""
    sys.stderr.flush()
    saved = os.dup(2)
    captured = _Captured()
    with tempfile.TemporaryFile() as tmp:
        os.dup2(tmp.fileno(), 2)
        try:
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            tmp.seek(0)
            captured.data = tmp.read()


def resolve_urdf(spec: RobotSpec, robot_path: Path) -> Path:
    """The URDF file: inside an installed package's data, or relative to the robot file."""
    if spec.urdf.package is None:
        path = (robot_path.parent / spec.urdf.path).resolve()
    else:
        try:
            dist = importlib.metadata.distribution(spec.urdf.package)
        except importlib.metadata.PackageNotFoundError:
            raise SpecError(
                f"package {spec.urdf.package!r} is not installed (pip install {spec.urdf.package})",
                ("urdf", "package"),
            ) from None
        base = Path(str(dist.locate_file("")))
        # cmeel wheels (example-robot-data) keep their data under cmeel.prefix/share/<name>
        candidates = [
            base / spec.urdf.path,
            base / "cmeel.prefix/share" / spec.urdf.package / spec.urdf.path,
        ]
        path = next((c for c in candidates if c.is_file()), candidates[0])
    if not path.is_file():
        raise SpecError(f"URDF {path} not found", ("urdf", "path"))
    return path


@dataclass(frozen=True)
class Arm:
    name: str
    joint_indices: tuple[int, ...]
    """Indices into the robot's joint vector (robot file order)."""
    tool_frame: int
    """Pinocchio frame id of the tool (flange + tool offset)."""


class RobotModel:
    """The reduced Pinocchio model with joints reordered to the robot file's order.

    ``q`` and ``qd`` here are always in robot-file order: the arms' joints, arm after arm.
    """

    def __init__(self, spec: RobotSpec, robot_path: Path) -> None:
        urdf = resolve_urdf(spec, robot_path)
        with _native_stderr() as native:
            try:
                full = pin.buildModelFromUrdf(str(urdf))
            except (RuntimeError, ValueError) as exc:
                error: Exception | None = exc
            else:
                error = None
        if error is not None:
            detail = native.text().strip().splitlines()[:1] or [str(error)]
            raise SpecError(
                f"URDF {urdf} could not be parsed: {detail[0].strip()}", ("urdf", "path")
            ) from None
        lock_ids = []
        for k, name in enumerate(spec.locked_joints):
            if not full.existJointName(name):
                raise SpecError(
                    f"locked joint {name!r} is not in {urdf.name}", ("locked_joints", k)
                )
            lock_ids.append(full.getJointId(name))
        model = pin.buildReducedModel(full, lock_ids, pin.neutral(full))
        self.name = spec.name
        self.spec = spec
        self.robot_path = robot_path
        """The robot file (``RobotModel(spec, robot_path)`` builds the same model again)."""
        self.urdf = urdf
        self.names: list[str] = []
        perm: list[int] = []
        acc: list[float] = []
        vel: list[float] = []
        tau: list[float] = []
        arms: dict[str, Arm] = {}
        for arm_name, arm in spec.arms.items():
            indices = []
            for k, joint in enumerate(arm.joints):
                if not model.existJointName(joint):
                    raise SpecError(
                        f"arm {arm_name!r}: joint {joint!r} is not in {urdf.name}",
                        ("arms", arm_name, "joints", k),
                    )
                jmodel = model.joints[model.getJointId(joint)]
                if jmodel.nv != 1 or jmodel.nq != 1:
                    raise SpecError(
                        f"joint {joint!r} is not a 1-DoF joint", ("arms", arm_name, "joints", k)
                    )
                indices.append(len(self.names))
                self.names.append(joint)
                perm.append(jmodel.idx_v)
                acc.append(arm.acceleration_limits[k])
                vel.append(
                    arm.velocity_limits[k]
                    if arm.velocity_limits is not None
                    else float(model.velocityLimit[jmodel.idx_v])
                )
                tau.append(
                    arm.torque_limits[k]
                    if arm.torque_limits is not None
                    else float(model.effortLimit[jmodel.idx_v])
                )
            if not model.existFrame(arm.flange):
                raise SpecError(
                    f"arm {arm_name!r}: flange frame {arm.flange!r} is not in the URDF",
                    ("arms", arm_name, "flange"),
                )
            flange = model.getFrameId(arm.flange)
            parent = model.frames[flange].parentJoint
            placement = model.frames[flange].placement * pin.SE3(
                np.eye(3), np.array(arm.tool.position)
            )
            tool = model.addFrame(
                pin.Frame(f"{arm_name}_tool", parent, flange, placement, pin.FrameType.OP_FRAME)
            )
            arms[arm_name] = Arm(arm_name, tuple(indices), tool)
        if sorted(perm) != list(range(model.nv)):
            missing = [
                model.names[j] for j in range(1, model.njoints) if model.joints[j].idx_v not in perm
            ]
            raise SpecError(f"joints {missing} are neither in an arm nor locked", ("arms",))
        self.model = model
        self.arms = arms
        self._perm = np.array(perm)
        self.n = model.nv
        columns = np.empty(self.n, dtype=np.int64)
        columns[self._perm] = np.arange(self.n)
        self._chain = joint_tree(model, [a.tool_frame for a in arms.values()], columns)
        block = 18 + 6 * self.n  # per tool: position, rotation, J, J̇q̇ (Chain.update)
        self._at = {name: t * block for t, name in enumerate(arms)}
        self._snapshot = np.zeros(self._chain.size)
        self.in_pin_order = bool(np.array_equal(self._perm, np.arange(self.n)))
        """The robot file's joint order is Pinocchio's (Baxter, Panda): vectors and
        matrices pass without a permutation (a fancy index costs as much as a small kernel)."""
        self.lower = np.asarray(model.lowerPositionLimit)[self._perm].copy()
        self.upper = np.asarray(model.upperPositionLimit)[self._perm].copy()
        self.vel_max = np.array(vel)
        self.acc_max = np.array(acc)
        self.tau_max = np.array(tau)
        """Joint torque limits τ_max [N·m]: the robot file's, else the URDF's effort limits
        (0 where the URDF gives none)."""
        self.generation = 0
        """Counts ``update`` calls, so a stale ``Kinematics`` snapshot is noticed."""

    def to_pin(self, x: Vector) -> Vector:
        """``x`` in Pinocchio's joint order, for reading (``x`` itself when the orders agree)."""
        if self.in_pin_order:
            return np.asarray(x, dtype=float)
        out = np.empty(self.n)
        out[self._perm] = x
        return out

    def from_pin(self, x: Vector) -> Vector:
        """A vector of Pinocchio's (a result it returned, its own array) in the robot file's
        order."""
        return np.asarray(x) if self.in_pin_order else np.asarray(x)[self._perm]

    def update(self, q: Vector, qd: Vector) -> None:
        """Kinematics at (q, qd): every tool's pose, Jacobian and bias (qdd = 0)
        acceleration, into a new read-only snapshot (what an earlier update gave stays)."""
        snapshot = np.empty(self._chain.size)
        self._chain.update(np.asarray(q, dtype=float), np.asarray(qd, dtype=float), snapshot)
        snapshot.flags.writeable = False
        self._snapshot = snapshot
        self.generation += 1

    def kinematics(self, q: Vector, qd: Vector) -> Kinematics:
        """Update at (q, qd) and return the cycle's snapshot (tool poses, J, J̇q̇ per arm)."""
        self.update(q, qd)
        return Kinematics(self, q, qd)

    def tool_pose(self, arm: str) -> tuple[Vector, Matrix]:
        """World position [m] and rotation of the arm's tool frame (after ``update``)."""
        at, snapshot = self._at[arm], self._snapshot
        return snapshot[at : at + 3], snapshot[at + 3 : at + 12].reshape(3, 3)

    def tool_jacobian(self, arm: str) -> Matrix:
        """Geometric Jacobian (6 × n, robot-file column order), world-aligned at the tool (5.2)."""
        at = self._at[arm] + 12
        return self._snapshot[at : at + 6 * self.n].reshape(6, self.n)

    def tool_bias_acceleration(self, arm: str) -> Vector:
        """J̇ q̇ (6): the tool's classical acceleration with qdd = 0, world-aligned
        [linear; angular]."""
        at = self._at[arm] + 12 + 6 * self.n
        return self._snapshot[at : at + 6]
